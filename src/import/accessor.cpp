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

std::string join_types(std::initializer_list<int> types) {
    std::string out;
    for (int t : types) {
        if (!out.empty()) out += ", ";
        out += component_type_name(t);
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

float read_component(const unsigned char* p, int type) {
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

std::uint32_t read_index(const unsigned char* p, int type) {
    switch (type) {
        case component_unsigned_byte: return *p;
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

std::vector<float> read_accessor(const Document& doc, int index, const AccessorRequest& req,
                                 const std::string& what) {
    const std::string& path = doc.path;
    accessor_count(doc, index, what);
    const Accessor& a = doc.accessors[std::size_t(index)];
    const std::string where = what + " accessor " + std::to_string(index);

    if (a.components != req.components)
        fail(path, where + " has type " + a.type_name + ", expected " + type_for_components(req.components));
    if (std::find(req.component_types.begin(), req.component_types.end(), a.component_type) ==
        req.component_types.end())
        fail(path, where + " has componentType " + component_type_name(a.component_type) + ", expected " +
                       join_types(req.component_types));
    if (req.integers && a.normalized)
        fail(path, where + " is marked normalized, but holds indices (integers)");
    if (!req.integers && a.component_type != component_float && !a.normalized)
        fail(path, where + " has componentType " + component_type_name(a.component_type) +
                       " but is not marked normalized");
    // Integers as their values (exact in a float below 2^24), else the normalized reading.
    auto component = [&](const unsigned char* p) {
        return req.integers ? static_cast<float>(read_index(p, a.component_type)) : read_component(p, a.component_type);
    };
    if (a.count == 0) fail(path, where + " has count 0");

    const std::size_t csize = component_size(a.component_type);
    const std::size_t elem_size = csize * std::size_t(req.components);
    const std::size_t ncomp = std::size_t(req.components);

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
            std::uint32_t idx = read_index(is.data + k * is.stride, it);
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
