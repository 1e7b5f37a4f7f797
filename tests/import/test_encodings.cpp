// Hand-made small files for every mesh attribute encoding of glTF 2.0 and KHR_mesh_quantization
// (each integer type, normalized or not, values worked out by hand from the spec's formulas),
// sparse quantized data (morph deltas through the accessor reader), EXT_meshopt_compression
// streams encoded here with libmeshoptimizer's own encoders (decoded, corrupt, misdeclared), and
// the refusals that name what is wrong.
#include "import/accessor.hpp"
#include "import/document.hpp"
#include "import/gltf_writer.hpp"

#include <quatvk/gltf.hpp>
#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <meshoptimizer.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace gltf = quatvk::gltf;
namespace detail = quatvk::gltf::detail;
using quatvk::InvalidInput;
using quatvk::test::GltfWriter;
using quatvk::test::load_error;
using Catch::Matchers::Contains;

namespace {

constexpr int BYTE = 5120, UBYTE = 5121, SHORT = 5122, USHORT = 5123, FLOAT = 5126;

// One skinned triangle: node 0 is the joint, node 1 holds mesh 0 with skin 0. `attributes` are
// added by the caller; JOINTS_0 (UBYTE zeros) and WEIGHTS_0 (FLOAT, all on joint 0) are set
// unless given.
GltfWriter skinned_triangle(GltfWriter w, nlohmann::json attributes) {
    if (!attributes.contains("JOINTS_0"))
        attributes["JOINTS_0"] = w.add_ints(std::vector<std::uint8_t>(12, 0), UBYTE, "VEC4", false);
    if (!attributes.contains("WEIGHTS_0"))
        attributes["WEIGHTS_0"] = w.add_floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4");
    w.add_node({{"name", "joint"}});
    w.add_node({{"mesh", 0}, {"skin", 0}});
    w.j["meshes"] = {{{"primitives", {{{"attributes", attributes}}}}}};
    w.j["skins"] = {{{"joints", {0}}}};
    return w;
}

gltf::Asset load_triangle(const GltfWriter& w, const std::string& name) {
    return gltf::load(w.write_glb(name));
}


template <class T>
std::vector<unsigned char> bytes_of(const std::vector<T>& v) {
    std::vector<unsigned char> b(v.size() * sizeof(T));
    std::memcpy(b.data(), v.data(), b.size());
    return b;
}

}  // namespace

TEST_CASE("POSITION in every encoding KHR_mesh_quantization allows: integers as values, normalized as the spec reads them",
          "[import][encodings]") {
    // Values chosen at the ends of each range: normalized BYTE −128 reads −1 (max(c/127, −1)).
    struct Case {
        int type;
        bool normalized;
        std::vector<double> stored;
        std::vector<float> expected;
    };
    const std::vector<Case> cases = {
        {BYTE, false, {-128, 127, 5}, {-128.0f, 127.0f, 5.0f}},
        {BYTE, true, {-128, 127, 64}, {-1.0f, 1.0f, float(64.0 / 127.0)}},
        {UBYTE, false, {0, 255, 17}, {0.0f, 255.0f, 17.0f}},
        {UBYTE, true, {0, 255, 51}, {0.0f, 1.0f, 0.2f}},
        {SHORT, false, {-32768, 32767, -3}, {-32768.0f, 32767.0f, -3.0f}},
        {SHORT, true, {-32768, 32767, 16384}, {-1.0f, 1.0f, float(16384.0 / 32767.0)}},
        {USHORT, false, {0, 65535, 16383}, {0.0f, 65535.0f, 16383.0f}},
        {USHORT, true, {0, 65535, 13107}, {0.0f, 1.0f, 0.2f}},
    };
    int n = 0;
    for (const Case& c : cases) {
        INFO("componentType " << c.type << (c.normalized ? " normalized" : ""));
        GltfWriter w;
        // Three vertices, each (stored[0], stored[1], stored[2]) rotated, padded to 4-byte elements.
        std::vector<unsigned char> data;
        const std::size_t size = c.type == BYTE || c.type == UBYTE ? 1 : 2;
        for (int v = 0; v < 3; ++v) {
            for (int k = 0; k < 3; ++k) {
                const auto value = static_cast<std::int32_t>(c.stored[std::size_t((v + k) % 3)]);
                for (std::size_t b = 0; b < size; ++b) data.push_back(static_cast<unsigned char>(value >> (8 * b)));
            }
            while (data.size() % 4) data.push_back(0);
        }
        const int view = w.add_view(data.data(), data.size(), data.size() / 3);
        const int pos = w.add_accessor(view, c.type, 3, "VEC3", c.normalized);
        const gltf::Asset a = load_triangle(skinned_triangle(w, {{"POSITION", pos}}), "pos" + std::to_string(n++) + ".glb");
        REQUIRE(a.meshes.size() == 1);
        for (int v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k) CHECK(a.meshes[0].positions[std::size_t(v)][k] == c.expected[std::size_t((v + k) % 3)]);
        CHECK(a.encodings.quantized.size() == 1);
        CHECK(a.encodings.quantized.count(std::string("POSITION ") + (c.normalized ? "normalized " : "") +
                                          detail::component_type_name(c.type)) == 1);
    }
}

TEST_CASE("NORMAL, TANGENT, TEXCOORD_0 and WEIGHTS_0 in their quantized encodings", "[import][encodings]") {
    GltfWriter w;
    const int pos = w.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    // NORMAL as normalized BYTE (padded to 4 bytes), TANGENT as normalized SHORT.
    const std::vector<std::int8_t> n8 = {0, 0, 127, 0, -127, 0, 0, 0, 0, -128, 0, 0};
    const int nrm = w.add_accessor(w.add_view(n8.data(), n8.size(), 4), BYTE, 3, "VEC3", true);
    const std::vector<std::int16_t> t16 = {32767, 0, 0, 32767, 0, 32767, 0, -32767, 0, 0, -32768, 32767};
    const int tan = w.add_ints(t16, SHORT, "VEC4", true);
    const std::vector<std::uint16_t> uv = {0, 65535, 65535, 0, 13107, 4};
    const int tex = w.add_ints(uv, USHORT, "VEC2", false);  // not normalized: KHR_mesh_quantization
    const std::vector<std::uint16_t> wt = {65535, 0, 0, 0, 13107, 52428, 0, 0, 0, 0, 0, 65535};
    const int wgt = w.add_ints(wt, USHORT, "VEC4", true);
    const std::vector<std::uint8_t> jt = {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1};
    const int jnt = w.add_ints(jt, UBYTE, "VEC4", false);
    GltfWriter f = skinned_triangle(w, {{"POSITION", pos}, {"NORMAL", nrm}, {"TANGENT", tan}, {"TEXCOORD_0", tex},
                                        {"WEIGHTS_0", wgt}, {"JOINTS_0", jnt}});
    f.j["nodes"][0]["children"] = {2};
    f.add_node({{"name", "second joint"}});
    f.j["skins"][0]["joints"] = {0, 2};
    const gltf::Asset a = load_triangle(f, "attributes.glb");
    REQUIRE(a.meshes.size() == 1);
    const auto& m = a.meshes[0];
    CHECK(m.normals[0] == glm::vec3(0, 0, 1));
    CHECK(m.normals[1] == glm::vec3(-1, 0, 0));
    CHECK(m.normals[2] == glm::vec3(0, -1, 0));  // −128 reads −1
    CHECK(m.tangents[0] == glm::vec4(1, 0, 0, 1));
    CHECK(m.tangents[1] == glm::vec4(0, 1, 0, -1));
    CHECK(m.tangents[2] == glm::vec4(0, 0, -1, 1));  // −32768 reads −1
    CHECK(m.texcoords[0] == glm::vec2(0, 65535));
    CHECK(m.texcoords[2] == glm::vec2(13107, 4));
    CHECK(m.weights[0] == glm::vec4(1, 0, 0, 0));
    CHECK(m.weights[1] == glm::vec4(0.2f, 0.8f, 0, 0));
    CHECK(m.weights[2] == glm::vec4(0, 0, 0, 1));
    CHECK(a.encodings.quantized.count("NORMAL normalized BYTE") == 1);
    CHECK(a.encodings.quantized.count("TANGENT normalized SHORT") == 1);
    CHECK(a.encodings.quantized.count("TEXCOORD UNSIGNED_SHORT") == 1);
    CHECK(a.encodings.quantized.count("WEIGHTS normalized UNSIGNED_SHORT") == 1);
}

TEST_CASE("an encoding the spec does not allow for the attribute is refused, naming the attribute and what it allows",
          "[import][encodings][errors]") {
    GltfWriter w;
    const int pos = w.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    {
        const std::vector<std::uint8_t> n8 = {0, 0, 255, 0, 0, 255, 0, 0, 0, 0, 255, 0};
        GltfWriter f = w;
        const int nrm = f.add_accessor(f.add_view(n8.data(), n8.size(), 4), UBYTE, 3, "VEC3", true);
        const std::string msg = load_error(skinned_triangle(f, {{"POSITION", pos}, {"NORMAL", nrm}}).write_glb("n_ubyte.glb"));
        CHECK_THAT(msg, Contains("NORMAL accessor") &&
                            Contains("componentType normalized UNSIGNED_BYTE, expected FLOAT, normalized BYTE or normalized SHORT"));
    }
    {
        const std::vector<std::int8_t> n8 = {0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0};
        GltfWriter f = w;
        const int nrm = f.add_accessor(f.add_view(n8.data(), n8.size(), 4), BYTE, 3, "VEC3", false);
        const std::string msg = load_error(skinned_triangle(f, {{"POSITION", pos}, {"NORMAL", nrm}}).write_glb("n_byte.glb"));
        CHECK_THAT(msg, Contains("has componentType BYTE but is not marked normalized"));
    }
    {
        GltfWriter f = w;
        const int wgt = f.add_ints(std::vector<std::int16_t>(12, 100), SHORT, "VEC4", true);
        const std::string msg = load_error(skinned_triangle(f, {{"POSITION", pos}, {"WEIGHTS_0", wgt}}).write_glb("w_short.glb"));
        CHECK_THAT(msg, Contains("WEIGHTS_0 accessor") && Contains("normalized SHORT, expected FLOAT"));
    }
    {
        GltfWriter f = w;
        const int jnt = f.add_ints(std::vector<std::uint8_t>(12, 0), UBYTE, "VEC4", true);
        const std::string msg = load_error(skinned_triangle(f, {{"POSITION", pos}, {"JOINTS_0", jnt}}).write_glb("j_norm.glb"));
        CHECK_THAT(msg, Contains("JOINTS_0 accessor") && Contains("is marked normalized, but holds indices"));
    }
}

TEST_CASE("sparse quantized accessors: morph deltas and positions, through the one reader", "[import][encodings]") {
    // A Document by hand: a SHORT (not normalized) morph POSITION delta accessor of 4 elements,
    // all zero but entries 1 and 3 (sparse, UBYTE indices), and a normalized BYTE NORMAL delta.
    detail::Document doc;
    doc.path = "sparse.gltf";
    const std::vector<std::int16_t> values = {-7, 8, 9, 32767, -32768, 1};
    const std::vector<std::uint8_t> indices = {1, 3, 0, 0};
    const std::vector<std::int8_t> normals = {127, 0, -128, 0};  // one VEC3 entry, padded
    std::vector<unsigned char> buffer = bytes_of(values);
    const std::size_t idx_offset = buffer.size();
    buffer.insert(buffer.end(), indices.begin(), indices.end());
    const std::size_t nrm_offset = buffer.size();
    for (auto c : normals) buffer.push_back(static_cast<unsigned char>(c));
    doc.buffers = {buffer};
    doc.fallback_byte_length = {0};
    doc.buffer_views = {{0, 0, values.size() * 2, 0, false, {}}, {0, idx_offset, 4, 0, false, {}}, {0, nrm_offset, 4, 0, false, {}}};
    detail::Accessor delta;
    delta.component_type = SHORT;
    delta.components = 3;
    delta.type_name = "VEC3";
    delta.count = 4;
    delta.sparse = {true, 2, 1, 0, UBYTE, 0, 0};
    detail::Accessor normal = delta;
    normal.component_type = BYTE;
    normal.normalized = true;
    normal.sparse = {true, 1, 1, 0, UBYTE, 2, 0};
    doc.accessors = {delta, normal};

    detail::EncodingTally tally;
    const std::vector<float> d = detail::read_accessor(doc, 0, detail::Semantic::morph_position, "target 0 POSITION", &tally);
    CHECK(d == std::vector<float>{0, 0, 0, -7, 8, 9, 0, 0, 0, 32767, -32768, 1});
    const std::vector<float> n = detail::read_accessor(doc, 1, detail::Semantic::morph_normal, "target 0 NORMAL", &tally);
    CHECK(n == std::vector<float>{0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0, 0});
    CHECK(tally.sparse == 2);
    CHECK(tally.quantized.at("morph POSITION SHORT") == 1);
    CHECK(tally.quantized.at("morph NORMAL normalized BYTE") == 1);
    // A morph POSITION delta may not be unsigned (deltas are signed): refused by name.
    doc.accessors[0].component_type = USHORT;
    CHECK_THROWS_WITH(detail::read_accessor(doc, 0, detail::Semantic::morph_position, "target 0 POSITION"),
                      Contains("target 0 POSITION accessor 0 has componentType UNSIGNED_SHORT, expected FLOAT, BYTE"));

    // In a file: USHORT positions (KHR_mesh_quantization) with a sparse substitution.
    GltfWriter w;
    const std::vector<std::uint16_t> base = {0, 0, 0, 0, 10, 0, 0, 0, 0, 20, 0, 0};  // padded to 8 bytes
    const int view = w.add_view(base.data(), base.size() * 2, 8);
    const std::vector<std::uint8_t> si = {2, 0, 0, 0};
    const std::vector<std::uint16_t> sv = {5, 6, 7, 0};
    const int iv = w.add_view(si.data(), 1), vv = w.add_view(sv.data(), 6);
    w.j["accessors"].push_back({{"bufferView", view}, {"componentType", USHORT}, {"count", 3}, {"type", "VEC3"},
                                {"sparse", {{"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", UBYTE}}},
                                            {"values", {{"bufferView", vv}}}}}});
    const int pos = int(w.j["accessors"].size()) - 1;
    const gltf::Asset a = load_triangle(skinned_triangle(w, {{"POSITION", pos}}), "sparse_positions.glb");
    CHECK(a.meshes[0].positions[0] == glm::vec3(0, 0, 0));
    CHECK(a.meshes[0].positions[1] == glm::vec3(10, 0, 0));
    CHECK(a.meshes[0].positions[2] == glm::vec3(5, 6, 7));
    CHECK(a.encodings.sparse_accessors == 1);
}

namespace {

// A skinned triangle whose POSITION (USHORT, 8-byte stride) and indices are EXT_meshopt_compression
// views, encoded here by libmeshoptimizer: the compressed streams in buffer 0, the views in
// buffer 1, a fallback without a uri. Returns the writer; `positions` receives what was encoded.
struct MeshoptFile {
    GltfWriter w;
    int position_view = -1, index_view = -1;
    std::vector<std::uint16_t> positions;  // 3 vertices × (x, y, z, pad)
};
MeshoptFile meshopt_triangle() {
    MeshoptFile f;
    f.positions = {1, 2, 3, 0, 400, 500, 600, 0, 65535, 7, 8, 0};
    const std::vector<std::uint16_t> indices = {0, 1, 2};
    std::vector<unsigned char> vstream(meshopt_encodeVertexBufferBound(3, 8));
    vstream.resize(meshopt_encodeVertexBuffer(vstream.data(), vstream.size(), f.positions.data(), 3, 8));
    std::vector<unsigned char> istream(meshopt_encodeIndexBufferBound(3, 3));
    istream.resize(meshopt_encodeIndexBuffer(istream.data(), istream.size(), indices.data(), 3));
    GltfWriter& w = f.w;
    const int vs = w.add_view(vstream.data(), vstream.size());
    const int is = w.add_view(istream.data(), istream.size());
    auto compressed_view = [&](int stream, std::size_t length, std::size_t stride, std::size_t offset, const char* mode,
                               std::size_t count) {
        const auto& sv = w.j["bufferViews"][std::size_t(stream)];
        nlohmann::json v = {{"buffer", 1}, {"byteOffset", offset}, {"byteLength", length},
                            {"extensions",
                             {{"EXT_meshopt_compression",
                               {{"buffer", 0}, {"byteOffset", sv["byteOffset"]}, {"byteLength", sv["byteLength"]},
                                {"byteStride", stride}, {"mode", mode}, {"count", count}}}}}};
        if (std::string(mode) == "ATTRIBUTES") v["byteStride"] = stride;
        w.j["bufferViews"].push_back(v);
        return int(w.j["bufferViews"].size()) - 1;
    };
    f.position_view = compressed_view(vs, 24, 8, 0, "ATTRIBUTES", 3);
    f.index_view = compressed_view(is, 6, 2, 24, "TRIANGLES", 3);
    const int pos = w.add_accessor(f.position_view, USHORT, 3, "VEC3");
    const int idx = w.add_accessor(f.index_view, USHORT, 3, "SCALAR", false);
    w.extra_buffers.push_back({{"byteLength", 32}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    w.j["extensionsUsed"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    w.j["extensionsRequired"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    w = skinned_triangle(w, {{"POSITION", pos}});
    w.j["meshes"][0]["primitives"][0]["indices"] = idx;
    return f;
}

}  // namespace

TEST_CASE("EXT_meshopt_compression: streams from libmeshoptimizer's encoder decode to what was encoded", "[import][meshopt]") {
    MeshoptFile f = meshopt_triangle();
    for (const char* form : {"glb", "gltf"}) {
        INFO(form);
        const std::string path = std::string(form) == "glb" ? f.w.write_glb("meshopt.glb") : f.w.write_gltf("meshopt.gltf");
        const gltf::Asset a = gltf::load(path);
        REQUIRE(a.meshes.size() == 1);
        for (int v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k) CHECK(a.meshes[0].positions[std::size_t(v)][k] == float(f.positions[std::size_t(4 * v + k)]));
        CHECK(a.meshes[0].indices == std::vector<std::uint32_t>{0, 1, 2});
        CHECK(a.encodings.meshopt_views.at("ATTRIBUTES") == 1);
        CHECK(a.encodings.meshopt_views.at("TRIANGLES") == 1);
    }
    // Only used, not required: the fallback then holds the uncompressed data (here deliberately
    // other bytes), and the compressed views are still what is read.
    GltfWriter used = f.w;
    used.j["extensionsRequired"] = {"KHR_mesh_quantization"};
    used.extra_buffers[0]["uri"] = "data:application/octet-stream;base64," + quatvk::test::base64(std::vector<unsigned char>(32, 9));
    const gltf::Asset b = gltf::load(used.write_gltf("meshopt_used.gltf"));
    CHECK(b.meshes[0].positions[1] == glm::vec3(400, 500, 600));
}

TEST_CASE("EXT_meshopt_compression: a corrupt, truncated or misdeclared stream is refused naming the bufferView",
          "[import][meshopt][errors]") {
    auto require_error = [](const GltfWriter& w, const std::string& name, const std::string& problem) {
        const std::string path = w.write_glb(name);
        const std::string msg = load_error(path);
        INFO(msg);
        CHECK(msg.rfind(path + ": ", 0) == 0);
        CHECK_THAT(msg, Contains(problem));
        CHECK(msg.find('\n') == std::string::npos);
    };
    const MeshoptFile f = meshopt_triangle();
    const std::string pv = "bufferView " + std::to_string(f.position_view);
    const std::string iv = "bufferView " + std::to_string(f.index_view);
    auto ext = [](GltfWriter& w, int view) -> nlohmann::json& {
        return w.j["bufferViews"][std::size_t(view)]["extensions"]["EXT_meshopt_compression"];
    };
    {
        GltfWriter w = f.w;  // the vertex stream's header byte corrupted
        const std::size_t at = ext(w, f.position_view)["byteOffset"];
        w.bin[at] ^= 0xff;
        require_error(w, "corrupt.glb", pv + " (EXT_meshopt_compression, mode ATTRIBUTES): the compressed stream is corrupt");
    }
    {
        GltfWriter w = f.w;  // the index stream cut short
        ext(w, f.index_view)["byteLength"] = 3;
        require_error(w, "truncated.glb", iv + " (EXT_meshopt_compression, mode TRIANGLES): the compressed stream is corrupt");
    }
    {
        GltfWriter w = f.w;
        ext(w, f.position_view)["byteStride"] = 6;
        require_error(w, "stride.glb", pv + " (EXT_meshopt_compression, mode ATTRIBUTES): byteStride 6 must be a multiple of 4");
    }
    {
        GltfWriter w = f.w;
        ext(w, f.position_view)["filter"] = "SPHERICAL";
        require_error(w, "filter.glb", "unknown filter (expected NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL)");
        ext(w, f.position_view)["filter"] = "NONE";
        ext(w, f.index_view)["filter"] = "OCTAHEDRAL";
        require_error(w, "index_filter.glb", iv + " (EXT_meshopt_compression, mode TRIANGLES, filter OCTAHEDRAL): filters apply");
    }
    {
        GltfWriter w = f.w;
        ext(w, f.position_view)["mode"] = "LINES";
        require_error(w, "mode.glb", "unknown mode (expected ATTRIBUTES, TRIANGLES or INDICES)");
    }
    {
        GltfWriter w = f.w;
        ext(w, f.position_view)["count"] = 1000000;
        require_error(w, "count.glb", "count 1000000 × byteStride 8 does not fit in the bufferView's byteLength 24");
    }
    {
        GltfWriter w = f.w;
        ext(w, f.position_view)["byteLength"] = 100000;
        require_error(w, "past_end.glb", "the compressed stream (byteOffset 0, byteLength 100000) runs past the end of buffer 0");
    }
    {
        GltfWriter w = f.w;  // a hostile byteLength of the view and of its fallback: nothing allocated for it
        w.extra_buffers[0]["byteLength"] = 1LL << 40;
        w.j["bufferViews"][std::size_t(f.position_view)]["byteLength"] = 1LL << 39;
        const gltf::Asset a = gltf::load(w.write_glb("huge_view.glb"));  // decodes: 24 bytes
        CHECK(a.meshes[0].positions[2] == glm::vec3(65535, 7, 8));
        w.j["accessors"][0]["count"] = 4;  // one element past what the stream decodes to
        require_error(w, "past_decoded.glb", "do not fit in " + pv);
    }
    {
        GltfWriter w = f.w;  // an uncompressed view inside the data-less fallback
        w.j["bufferViews"][std::size_t(f.index_view)].erase("extensions");
        require_error(w, "in_fallback.glb", "an EXT_meshopt_compression fallback that holds no data");
    }
}
