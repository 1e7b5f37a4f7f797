#include "import/accessor.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

namespace quatvk::gltf::detail {

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian");

namespace {

// Accessors without a bufferView are materialized (zeros); refuse sizes no animation needs.
constexpr std::size_t max_zero_filled_floats = std::size_t(1) << 24;

std::size_t component_size(int type) {
    switch (type) {
        case component_byte:
        case component_unsigned_byte: return 1;
        case component_short:
        case component_unsigned_short: return 2;
        case component_unsigned_int:
        case component_float: return 4;
        default: return 0;
    }
}

std::string encoding_name(Encoding e) {
    return (e.normalized ? "normalized " : "") + component_type_name(e.component_type);
}

std::string join_encodings(const std::vector<Encoding>& encodings) {
    std::string out;
    for (std::size_t i = 0; i < encodings.size(); ++i) {
        if (i) out += i + 1 == encodings.size() ? " or " : ", ";
        out += encoding_name(encodings[i]);
    }
    return out;
}

const char* type_for_components(int n) {
    switch (n) {
        case 1: return "SCALAR";
        case 2: return "VEC2";
        case 3: return "VEC3";
        case 4: return "VEC4";
        case 16: return "MAT4";
        default: return "?";
    }
}

// The normalized reading of an integer component (the spec's formulas), or a float as stored.
float read_normalized(const unsigned char* p, int type) {
    switch (type) {
        case component_float: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case component_byte: {
            auto c = static_cast<std::int8_t>(*p);
            return static_cast<float>(std::max(double(c) / 127.0, -1.0));
        }
        case component_unsigned_byte: return static_cast<float>(double(*p) / 255.0);
        case component_short: {
            std::int16_t c;
            std::memcpy(&c, p, 2);
            return static_cast<float>(std::max(double(c) / 32767.0, -1.0));
        }
        case component_unsigned_short: {
            std::uint16_t c;
            std::memcpy(&c, p, 2);
            return static_cast<float>(double(c) / 65535.0);
        }
        default: return 0.0f;  // not reached: the type is checked first
    }
}

// An integer component as its value (not normalized).
std::int64_t read_integer(const unsigned char* p, int type) {
    switch (type) {
        case component_byte: return static_cast<std::int8_t>(*p);
        case component_unsigned_byte: return *p;
        case component_short: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        case component_unsigned_short: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        default: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
}

struct Span {
    const unsigned char* data = nullptr;
    std::size_t stride = 0;
};

// Checks that `count` elements of `elem_size` bytes, `offset` bytes into bufferView `view`, lie
// inside the view and the view inside its buffer. `stride_override` 0: the view's stride (or
// tightly packed); else forced tightly packed (sparse arrays).
Span locate(const Document& doc, int view_index, std::size_t offset, std::size_t count,
            std::size_t elem_size, bool allow_stride, const std::string& where) {
    const std::string& path = doc.path;
    if (view_index < 0 || std::size_t(view_index) >= doc.buffer_views.size())
        fail(path, where + ": bufferView " + std::to_string(view_index) + " does not exist (the file has " +
                       std::to_string(doc.buffer_views.size()) + ")");
    const BufferView& view = doc.buffer_views[std::size_t(view_index)];
    const std::string vname = "bufferView " + std::to_string(view_index);
    if (view.buffer < 0 || std::size_t(view.buffer) >= doc.buffers.size())
        fail(path, where + ": " + vname + " refers to buffer " + std::to_string(view.buffer) +
                       ", which does not exist (the file has " + std::to_string(doc.buffers.size()) + ")");
    const auto& buffer = doc.buffers[std::size_t(view.buffer)];
    if (buffer.empty() && std::size_t(view.buffer) < doc.fallback_byte_length.size() &&
        doc.fallback_byte_length[std::size_t(view.buffer)] != 0)
        fail(path, where + ": " + vname + " lies in buffer " + std::to_string(view.buffer) +
                       ", an EXT_meshopt_compression fallback that holds no data (only compressed bufferViews may use it)");
    if (view.byte_length > buffer.size() || view.byte_offset > buffer.size() - view.byte_length)
        fail(path, where + ": " + vname + " (byteOffset " + std::to_string(view.byte_offset) + ", byteLength " +
                       std::to_string(view.byte_length) + ") runs past the end of buffer " +
                       std::to_string(view.buffer) + " (" + std::to_string(buffer.size()) + " bytes)");
    std::size_t stride = elem_size;
    if (allow_stride && view.byte_stride != 0) {
        if (view.byte_stride < elem_size)
            fail(path, where + ": " + vname + " byteStride " + std::to_string(view.byte_stride) +
                           " is smaller than the element size " + std::to_string(elem_size));
        stride = view.byte_stride;
    }
    // offset + (count − 1)·stride + elem_size ≤ byte_length, without overflow.
    bool fits = count == 0 ? offset <= view.byte_length
                           : (offset <= view.byte_length && elem_size <= view.byte_length - offset &&
                              count - 1 <= (view.byte_length - offset - elem_size) / stride);
    if (!fits)
        fail(path, where + ": " + std::to_string(count) + " elements of " + std::to_string(elem_size) +
                       " bytes (stride " + std::to_string(stride) + ") at byteOffset " + std::to_string(offset) +
                       " do not fit in " + vname + " (byteLength " + std::to_string(view.byte_length) + ")");
    return {buffer.data() + view.byte_offset + offset, stride};
}

}  // namespace

std::string component_type_name(int t) {
    switch (t) {
        case component_byte: return "BYTE";
        case component_unsigned_byte: return "UNSIGNED_BYTE";
        case component_short: return "SHORT";
        case component_unsigned_short: return "UNSIGNED_SHORT";
        case component_unsigned_int: return "UNSIGNED_INT";
        case component_float: return "FLOAT";
        default: return "componentType " + std::to_string(t);
    }
}

std::size_t accessor_count(const Document& doc, int index, const std::string& what) {
    if (index < 0 || std::size_t(index) >= doc.accessors.size())
        fail(doc.path, what + " accessor " + std::to_string(index) + " does not exist (the file has " +
                           std::to_string(doc.accessors.size()) + " accessors)");
    return doc.accessors[std::size_t(index)].count;
}

const SemanticRule& rule(Semantic semantic) {
    constexpr int f = component_float, b = component_byte, ub = component_unsigned_byte, sh = component_short,
                  us = component_unsigned_short, ui = component_unsigned_int;
    // glTF 2.0 §3.7.2.1 (attributes), §3.7.2.2 (morph targets), §3.11 (animation samplers),
    // §3.8 (skins); KHR_mesh_quantization's table widens the mesh attributes and deltas.
    static const std::vector<Encoding> any_int = {{f, false}, {b, false}, {b, true},  {ub, false}, {ub, true},
                                                  {sh, false}, {sh, true}, {us, false}, {us, true}};
    static const std::vector<Encoding> unit_vector = {{f, false}, {b, true}, {sh, true}};
    static const std::vector<Encoding> signed_delta = {{f, false}, {b, false}, {b, true}, {sh, false}, {sh, true}};
    static const std::vector<Encoding> float_only = {{f, false}};
    static const std::vector<Encoding> normalized_any = {{f, false}, {b, true}, {ub, true}, {sh, true}, {us, true}};
    static const SemanticRule rules[] = {
        {"POSITION", 3, false, any_int},
        {"NORMAL", 3, false, unit_vector},
        {"TANGENT", 4, false, unit_vector},
        {"TEXCOORD", 2, false, any_int},
        {"JOINTS", 4, true, {{ub, false}, {us, false}}},
        {"WEIGHTS", 4, false, {{f, false}, {ub, true}, {us, true}}},
        {"indices", 1, true, {{ub, false}, {us, false}, {ui, false}}},
        {"morph POSITION", 3, false, signed_delta},
        {"morph NORMAL", 3, false, unit_vector},
        {"morph TANGENT", 3, false, unit_vector},
        {"morph TEXCOORD", 2, false,
         {{f, false}, {b, false}, {b, true}, {ub, true}, {sh, false}, {sh, true}, {us, true}}},
        {"key times", 1, false, float_only},
        {"translation output", 3, false, float_only},
        {"rotation output", 4, false, normalized_any},
        {"scale output", 3, false, float_only},
        {"weights output", 1, false, normalized_any},
        {"inverse bind matrices", 16, false, float_only},
    };
    return rules[static_cast<int>(semantic)];
}

std::vector<float> read_accessor(const Document& doc, int index, Semantic semantic, const std::string& what,
                                 EncodingTally* tally) {
    const std::string& path = doc.path;
    accessor_count(doc, index, what);
    const Accessor& a = doc.accessors[std::size_t(index)];
    const std::string where = what + " accessor " + std::to_string(index);
    const SemanticRule& r = rule(semantic);

    if (a.components != r.components)
        fail(path, where + " has type " + a.type_name + ", expected " + type_for_components(r.components));
    const Encoding enc{a.component_type, a.normalized && a.component_type != component_float};
    auto allowed = [&](Encoding e) {
        return std::any_of(r.encodings.begin(), r.encodings.end(), [&](Encoding x) {
            return x.component_type == e.component_type && x.normalized == e.normalized;
        });
    };
    if (!allowed(enc)) {
        const bool type_known = allowed({enc.component_type, !enc.normalized});
        if (type_known && r.integers)
            fail(path, where + " is marked normalized, but holds indices (integers)");
        if (type_known)
            fail(path, where + " has componentType " + component_type_name(a.component_type) +
                           " but is not marked normalized (" + r.name + " allows " + join_encodings(r.encodings) + ")");
        fail(path, where + " has componentType " + encoding_name(enc) + ", expected " + join_encodings(r.encodings));
    }
    if (tally && !r.integers && enc.component_type != component_float)
        ++tally->quantized[std::string(r.name) + " " + encoding_name(enc)];
    if (tally && a.sparse.present) ++tally->sparse;
    auto component = [&](const unsigned char* p) {
        return enc.normalized || enc.component_type == component_float
                   ? read_normalized(p, enc.component_type)
                   : static_cast<float>(read_integer(p, enc.component_type));
    };
    if (a.count == 0) fail(path, where + " has count 0");

    const std::size_t csize = component_size(a.component_type);
    const std::size_t elem_size = csize * std::size_t(r.components);
    const std::size_t ncomp = std::size_t(r.components);

    std::vector<float> out;
    if (a.buffer_view < 0) {
        if (!a.sparse.present) fail(path, where + " has no bufferView and no sparse data");
        if (a.count > max_zero_filled_floats / ncomp)
            fail(path, where + " has count " + std::to_string(a.count) + " without a bufferView (at most " +
                           std::to_string(max_zero_filled_floats / ncomp) + ")");
        out.assign(a.count * ncomp, 0.0f);
    } else {
        Span s = locate(doc, a.buffer_view, a.byte_offset, a.count, elem_size, true, where);
        // The data lies inside a loaded buffer, so count·elem_size is bounded by the file size.
        out.resize(a.count * ncomp);
        for (std::size_t i = 0; i < a.count; ++i) {
            const unsigned char* e = s.data + i * s.stride;
            for (std::size_t c = 0; c < ncomp; ++c) out[i * ncomp + c] = component(e + c * csize);
        }
    }

    if (a.sparse.present) {
        const SparseAccessor& sp = a.sparse;
        const std::string swhere = where + " sparse";
        if (sp.count == 0 || sp.count > a.count)
            fail(path, swhere + " count " + std::to_string(sp.count) + " must be between 1 and the accessor count " +
                           std::to_string(a.count));
        int it = sp.indices_component_type;
        if (it != component_unsigned_byte && it != component_unsigned_short && it != component_unsigned_int)
            fail(path, swhere + " indices have componentType " + component_type_name(it) +
                           ", expected UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        Span is = locate(doc, sp.indices_view, sp.indices_offset, sp.count, component_size(it), false,
                         swhere + " indices");
        Span vs = locate(doc, sp.values_view, sp.values_offset, sp.count, elem_size, false, swhere + " values");
        std::uint64_t previous = 0;
        for (std::size_t k = 0; k < sp.count; ++k) {
            const auto idx = std::uint32_t(read_integer(is.data + k * is.stride, it));
            if (idx >= a.count)
                fail(path, swhere + " index " + std::to_string(idx) + " (entry " + std::to_string(k) +
                               ") is out of range (count " + std::to_string(a.count) + ")");
            if (k > 0 && idx <= previous)
                fail(path, swhere + " indices are not strictly increasing at entry " + std::to_string(k));
            previous = idx;
            const unsigned char* e = vs.data + k * vs.stride;
            for (std::size_t c = 0; c < ncomp; ++c)
                out[std::size_t(idx) * ncomp + c] = component(e + c * csize);
        }
    }
    return out;
}

}  // namespace quatvk::gltf::detail
