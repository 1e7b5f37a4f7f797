// glTF import on small files the tests write themselves (no shared/ needed): the formats
// (.gltf + data URI, .gltf + .bin, .glb), normalized integer rotations, hierarchy reordering,
// matrix nodes, skins, notes, and every malformed input the importer must reject.
#include "import/gltf_writer.hpp"

#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using quatvk::InvalidInput;
using quatvk::test::GltfWriter;
using quatvk::test::load_error;
namespace gltf = quatvk::gltf;
namespace anim = quatvk::anim;

namespace {

// Root node 0 with child node 1; node 1 has a LINEAR rotation channel (90° about z over 1 s,
// starting at 0.5 s) and node 0 a LINEAR translation channel.
GltfWriter simple_file() {
    GltfWriter w;
    w.add_node({{"name", "root"}, {"children", {1}}});
    w.add_node({{"name", "child"}, {"translation", {0, 1, 0}}});
    int t = w.add_floats({0.5f, 1.5f}, "SCALAR");
    const float s = std::sqrt(0.5f);
    int r = w.add_floats({0, 0, 0, 1, 0, 0, s, s}, "VEC4");
    int tr = w.add_floats({0, 0, 0, 1, 2, 3}, "VEC3");
    w.add_animation({{1, "rotation", t, r}, {0, "translation", t, tr}}, "turn");
    return w;
}


// The message must start with the file's path, name the problem, and be one line.
void require_error(const std::string& path, const std::string& problem) {
    std::string msg = load_error(path);
    INFO("message: " << msg);
    CHECK(msg.rfind(path + ": ", 0) == 0);
    CHECK(msg.find(problem) != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
}

void require_error(const GltfWriter& w, const std::string& name, const std::string& problem) {
    require_error(w.write_gltf(name), problem);
}

const anim::Track* find_track(const anim::Clip& clip, int channel) {
    for (const auto& t : clip.tracks)
        if (t.source_channel == channel) return &t;
    return nullptr;
}

}  // namespace

TEST_CASE("a small animated file loads the same from .gltf + data URI, .gltf + .bin and .glb") {
    GltfWriter w = simple_file();
    for (const std::string& path :
         {w.write_gltf("simple.gltf"), w.write_gltf_with_bin("simple_bin.gltf", "simple_bin.bin"), w.write_glb("simple.glb")}) {
        INFO(path);
        gltf::Asset a = gltf::load(path);
        CHECK(a.path == path);
        REQUIRE(a.skeleton.joint_count() == 2);
        CHECK(a.skeleton.parents == std::vector<int>{-1, 0});
        CHECK(a.node_of_joint == std::vector<int>{0, 1});
        CHECK(a.joint_of_node == std::vector<int>{0, 1});
        CHECK(a.skeleton.joint_names == std::vector<std::string>{"root", "child"});
        CHECK(a.skeleton.rest_pose[1].translation.y == 1.0f);
        CHECK(a.skeleton.inverse_bind.empty());
        REQUIRE(a.clips.size() == 1);
        const anim::Clip& c = a.clips[0];
        CHECK(c.name == "turn");
        CHECK(c.start_time == 0.5f);
        CHECK(c.end_time == 1.5f);
        REQUIRE(c.tracks.size() == 2);
        const anim::Track* rot = find_track(c, 0);
        REQUIRE(rot);
        CHECK(rot->joint == 1);
        CHECK(rot->path == anim::TrackPath::rotation);
        CHECK(rot->interpolation == anim::Interpolation::linear);
        CHECK(rot->values.size() == 8);
        const anim::Track* tr = find_track(c, 1);
        REQUIRE(tr);
        CHECK(tr->path == anim::TrackPath::translation);
        CHECK(tr->values[5] == 3.0f);
        REQUIRE(a.animations.size() == 1);
        CHECK(a.animations[0].rotation_channels == 1);
        CHECK(a.animations[0].translation_channels == 1);
        CHECK(a.animations[0].linear_channels == 2);
        CHECK(a.animations[0].min_keys == 2);
        CHECK(a.animations[0].max_keys == 2);
        CHECK(a.notes.empty());
    }
}

TEST_CASE("sampling an imported clip: held before its first key, 45° halfway") {
    gltf::Asset a = gltf::load(simple_file().write_glb("sample.glb"));
    anim::AnimationSet set{{a.skeleton}, a.clips};
    std::vector<anim::Instance> inst = {{0, 0, 0.0f, anim::WrapMode::clamp}, {0, 0, 1.0f, anim::WrapMode::clamp}};
    anim::PoseBatch pose = anim::sample_cpu(set, inst);
    CHECK(anim::clip_time(a.clips[0], 0.0f, anim::WrapMode::clamp) == 0.5f);
    glm::quat q0 = pose.local[pose.first_joint[0] + 1].rotation;
    glm::quat q1 = pose.local[pose.first_joint[1] + 1].rotation;
    CHECK(std::abs(q0.w) == Approx(1.0).margin(1e-6));
    CHECK(std::abs(q1.z) == Approx(std::sin(M_PI / 8)).margin(1e-6));
    CHECK(std::abs(q1.w) == Approx(std::cos(M_PI / 8)).margin(1e-6));
}

TEST_CASE("normalized integer rotation outputs are dequantized as the spec says") {
    struct Case {
        int type;
        std::vector<double> raw;  // two keys
        std::vector<double> expected;
    };
    // BYTE max(c/127, −1), UNSIGNED_BYTE c/255, SHORT max(c/32767, −1), UNSIGNED_SHORT c/65535.
    std::vector<Case> cases = {
        {5120, {0, 0, 0, 127, -128, 0, 0, 0}, {0, 0, 0, 1, -1, 0, 0, 0}},
        {5120, {0, 0, 90, 90, 0, -127, 0, 0}, {0, 0, 90 / 127.0, 90 / 127.0, 0, -1, 0, 0}},
        {5121, {0, 0, 0, 255, 0, 128, 0, 128}, {0, 0, 0, 1, 0, 128 / 255.0, 0, 128 / 255.0}},
        {5122, {0, 0, 0, 32767, -32768, 0, 0, 0}, {0, 0, 0, 1, -1, 0, 0, 0}},
        {5122, {0, 0, 23170, 23170, 0, 0, -16384, 16384}, {0, 0, 23170 / 32767.0, 23170 / 32767.0, 0, 0, -16384 / 32767.0, 16384 / 32767.0}},
        {5123, {0, 0, 0, 65535, 0, 0, 40000, 40000}, {0, 0, 0, 1, 0, 0, 40000 / 65535.0, 40000 / 65535.0}},
    };
    int n = 0;
    for (const auto& c : cases) {
        GltfWriter w;
        w.add_node();
        int t = w.add_floats({0, 1}, "SCALAR");
        int r = -1;
        if (c.type == 5120) r = w.add_ints(std::vector<std::int8_t>(c.raw.begin(), c.raw.end()), c.type, "VEC4");
        if (c.type == 5121) r = w.add_ints(std::vector<std::uint8_t>(c.raw.begin(), c.raw.end()), c.type, "VEC4");
        if (c.type == 5122) r = w.add_ints(std::vector<std::int16_t>(c.raw.begin(), c.raw.end()), c.type, "VEC4");
        if (c.type == 5123) r = w.add_ints(std::vector<std::uint16_t>(c.raw.begin(), c.raw.end()), c.type, "VEC4");
        w.add_animation({{0, "rotation", t, r}});
        std::string path = w.write_glb("quantized" + std::to_string(n++) + ".glb");
        INFO(path << " componentType " << c.type);
        gltf::Asset a = gltf::load(path);
        const auto& v = a.clips.at(0).tracks.at(0).values;
        REQUIRE(v.size() == 8);
        // Clip::build normalizes the keys: compare with the normalized expectation.
        for (int k = 0; k < 2; ++k) {
            double len = 0;
            for (int i = 0; i < 4; ++i) len += c.expected[k * 4 + i] * c.expected[k * 4 + i];
            len = std::sqrt(len);
            for (int i = 0; i < 4; ++i) CHECK(v[k * 4 + i] == Approx(c.expected[k * 4 + i] / len).margin(1e-6));
        }
    }
}

TEST_CASE("nodes are reordered parent-before-child, and several roots") {
    GltfWriter w;
    w.add_node({{"name", "leaf"}});                     // 0, child of 2
    w.add_node({{"name", "other root"}});               // 1
    w.add_node({{"name", "mid"}, {"children", {0}}});   // 2, child of 3
    w.add_node({{"name", "root"}, {"children", {2}}});  // 3
    int t = w.add_floats({0, 1}, "SCALAR");
    int r = w.add_floats({0, 0, 0, 1, 0, 1, 0, 0}, "VEC4");
    w.add_animation({{0, "rotation", t, r}});
    gltf::Asset a = gltf::load(w.write_gltf("reorder.gltf"));
    REQUIRE(a.skeleton.joint_count() == 4);
    CHECK(a.node_of_joint == std::vector<int>{1, 3, 2, 0});
    for (int node = 0; node < 4; ++node) CHECK(a.node_of_joint[std::size_t(a.joint_of_node[std::size_t(node)])] == node);
    CHECK(a.skeleton.parents == std::vector<int>{-1, -1, 1, 2});
    CHECK(a.skeleton.depth() == 3);
    CHECK(a.clips[0].tracks[0].joint == a.joint_of_node[0]);
}

TEST_CASE("a node matrix is decomposed into translation, rotation and scale") {
    GltfWriter w;
    // Column-major: 90° about z, scale (2, 3, 4), translation (5, 6, 7).
    w.add_node({{"matrix", {0, 2, 0, 0, -3, 0, 0, 0, 0, 0, 4, 0, 5, 6, 7, 1}}});
    // A mirror (det < 0): scale (−1, 1, 1).
    w.add_node({{"matrix", {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
    gltf::Asset a = gltf::load(w.write_gltf("matrix.gltf"));
    const anim::Transform& t = a.skeleton.rest_pose[0];
    CHECK(t.translation == glm::vec3(5, 6, 7));
    CHECK(t.scale.x == Approx(2));
    CHECK(t.scale.y == Approx(3));
    CHECK(t.scale.z == Approx(4));
    CHECK(std::abs(t.rotation.z) == Approx(std::sqrt(0.5)).margin(1e-6));
    CHECK(std::abs(t.rotation.w) == Approx(std::sqrt(0.5)).margin(1e-6));
    CHECK(t.rotation.z * t.rotation.w > 0);  // +90°, not −90°
    const anim::Transform& m = a.skeleton.rest_pose[1];
    CHECK(m.scale.x == Approx(-1));
    CHECK(std::abs(m.rotation.w) == Approx(1).margin(1e-6));

    GltfWriter shear;
    shear.add_node({{"matrix", {1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
    require_error(shear, "shear.gltf", "node 0 matrix has shear");
    GltfWriter proj;
    proj.add_node({{"matrix", {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
    require_error(proj, "projective.gltf", "not affine");
    GltfWriter zero;
    zero.add_node({{"matrix", {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
    require_error(zero, "zero_matrix.gltf", "zero-length column 0");
}

TEST_CASE("skins give inverse bind matrices per joint, and conflicting skins keep the first and say so") {
    GltfWriter w;
    w.add_node({{"children", {1}}});
    w.add_node();
    w.add_node({{"skin", 0}});
    std::vector<float> ibm0(32, 0.0f), ibm1(16, 0.0f);
    for (int i = 0; i < 4; ++i) {
        ibm0[std::size_t(i * 5)] = 1;
        ibm0[std::size_t(16 + i * 5)] = 1;
        ibm1[std::size_t(i * 5)] = 1;
    }
    ibm0[12] = 2;       // joint node 0: translation x 2
    ibm0[16 + 13] = 3;  // joint node 1: translation y 3
    ibm1[12] = -7;      // skin 1 gives node 0 another matrix
    w.j["skins"] = {{{"joints", {0, 1}}, {"inverseBindMatrices", w.add_floats(ibm0, "MAT4")}},
                    {{"joints", {0}}, {"inverseBindMatrices", w.add_floats(ibm1, "MAT4")}}};
    gltf::Asset a = gltf::load(w.write_gltf("skins.gltf"));
    REQUIRE(a.skeleton.inverse_bind.size() == 3);
    CHECK(a.skeleton.inverse_bind[std::size_t(a.joint_of_node[0])][3][0] == 2.0f);
    CHECK(a.skeleton.inverse_bind[std::size_t(a.joint_of_node[1])][3][1] == 3.0f);
    CHECK(a.skeleton.inverse_bind[std::size_t(a.joint_of_node[2])] == glm::mat4(1.0f));
    REQUIRE(a.notes.size() == 1);
    CHECK(a.notes[0].find("skins 0 and 1") != std::string::npos);

    GltfWriter bad = w;
    bad.j["skins"][0]["joints"] = {0, 9};
    require_error(bad, "skin_joint.gltf", "skin 0 joint 1 is node 9, which does not exist");
    GltfWriter count = w;
    count.j["skins"][0]["joints"] = {0, 1, 2};
    require_error(count, "skin_count.gltf", "has count 2, expected one per joint (3)");
    GltfWriter ref = w;
    ref.j["nodes"][2]["skin"] = 5;
    require_error(ref, "skin_ref.gltf", "node 2 refers to skin 5");
}

TEST_CASE("CUBICSPLINE and STEP tracks import, and a weights channel of a node without morph targets is refused") {
    GltfWriter w = simple_file();
    int t = w.add_floats({0, 1}, "SCALAR");
    int cubic = w.add_floats({0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}, "VEC4");
    int step = w.add_floats({1, 1, 1, 2, 2, 2}, "VEC3");
    GltfWriter weights = w;
    w.add_animation({{0, "rotation", t, cubic, "CUBICSPLINE"}, {1, "scale", t, step, "STEP"}});
    gltf::Asset a = gltf::load(w.write_glb("interp.glb"));
    REQUIRE(a.animations.size() == 2);
    const auto& s = a.animations[1];
    CHECK(s.ignored_channels == 0);
    CHECK(s.rotation_channels == 1);
    CHECK(s.scale_channels == 1);
    CHECK(s.cubic_spline_channels == 1);
    CHECK(s.step_channels == 1);
    CHECK(a.notes.empty());
    REQUIRE(a.clips[1].tracks.size() == 2);
    CHECK(a.clips[1].tracks[0].source_channel == 0);
    CHECK(a.clips[1].tracks[0].values.size() == 24);
    CHECK(a.clips[1].tracks[1].source_channel == 1);
    // Morph targets and their channels: tests/import/test_morph_import.cpp.
    int k = weights.add_floats({0, 1, 1, 0}, "SCALAR");
    weights.add_animation({{0, "weights", t, k}});
    require_error(weights, "weights.gltf", "animation 1 channel 0: weights channel of node 0, which has no mesh with morph targets");
}

TEST_CASE("sparse accessors and strided bufferViews are read") {
    GltfWriter w;
    w.add_node();
    int t = w.add_floats({0, 1, 2}, "SCALAR");
    // Rotations interleaved with padding: stride 20 bytes, 3 keys.
    std::vector<float> interleaved = {0, 0, 0, 1, 99, 0, 1, 0, 0, 99, 1, 0, 0, 0, 99};
    int view = w.add_view(interleaved.data(), interleaved.size() * 4, 20);
    int r = w.add_accessor(view, 5126, 3, "VEC4");
    // Translations: zeros except key 2, given sparsely.
    std::vector<std::uint8_t> idx = {2};
    std::vector<float> val = {4, 5, 6};
    int iv = w.add_view(idx.data(), 1);
    int vv = w.add_view(val.data(), 12);
    w.j["accessors"].push_back({{"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                                {"sparse", {{"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", 5121}}},
                                            {"values", {{"bufferView", vv}}}}}});
    int tr = int(w.j["accessors"].size()) - 1;
    w.add_animation({{0, "rotation", t, r}, {0, "translation", t, tr}});
    gltf::Asset a = gltf::load(w.write_gltf("sparse.gltf"));
    const auto& rv = a.clips[0].tracks[0].values;
    CHECK(rv == std::vector<float>{0, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0, 0});
    const auto& tv = a.clips[0].tracks[1].values;
    CHECK(tv == std::vector<float>{0, 0, 0, 0, 0, 0, 4, 5, 6});
}

TEST_CASE("malformed files: file level") {
    using quatvk::test::temp_dir;
    using quatvk::test::write_bytes;
    using quatvk::test::write_text;
    std::string missing = (temp_dir() / "does_not_exist.glb").string();
    require_error(missing, "no such file");

    auto empty = (temp_dir() / "empty.gltf").string();
    write_text(empty, "");
    require_error(empty, "file is empty");

    GltfWriter w = simple_file();
    auto glb = w.glb_bytes();
    auto cut = glb;
    cut.resize(glb.size() - 10);
    auto truncated = (temp_dir() / "truncated.glb").string();
    write_bytes(truncated, cut);
    require_error(truncated, "truncated GLB file");
    cut.resize(12);
    write_bytes(truncated, cut);
    require_error(truncated, "truncated GLB file");
    cut = glb;
    cut.resize(40);
    cut[8] = 40;  // header length made consistent: the JSON chunk still does not fit
    cut[9] = cut[10] = cut[11] = 0;
    write_bytes(truncated, cut);
    require_error(truncated, "truncated GLB file");

    std::string text = w.gltf_text_data_uri();
    auto half = (temp_dir() / "truncated.gltf").string();
    write_text(half, text.substr(0, text.size() / 2));
    require_error(half, "not a valid glTF file");

    auto garbage = (temp_dir() / "garbage.gltf").string();
    write_text(garbage, "this is not json");
    require_error(garbage, "not a valid glTF file");

    auto deep = (temp_dir() / "deep.gltf").string();
    write_text(deep, std::string(100000, '[') + std::string(100000, ']'));
    require_error(deep, "nested deeper");

    // .gltf whose .bin is missing, or shorter than its byteLength.
    std::string with_bin = w.write_gltf_with_bin("missing_bin.gltf", "missing_bin.bin");
    std::filesystem::remove(temp_dir() / "missing_bin.bin");
    require_error(with_bin, "missing buffer file 'missing_bin.bin'");
    std::string short_bin = w.write_gltf_with_bin("short_bin.gltf", "short_bin.bin");
    std::filesystem::resize_file(temp_dir() / "short_bin.bin", 8);
    require_error(short_bin, "File size mismatch");

    // A GLB whose buffer is bigger than its BIN chunk; a buffer without data.
    GltfWriter big = w;
    big.buffer_byte_length = (long long)w.padded_bin().size() + 4;
    require_error(big.write_glb("big_buffer.glb"), "binary size");
    GltfWriter no_buffers = w;
    no_buffers.j["buffers"] = nlohmann::json::array();
    auto nb = (temp_dir() / "no_buffers.gltf").string();
    write_text(nb, no_buffers.j.dump());
    require_error(nb, "buffer 0, which does not exist");
    // A required extension quatvk does not read is refused by name; one about materials only is not.
    for (const char* e : {"EXT_quatvk_unknown", "KHR_draco_mesh_compression", "KHR_meshopt_compression"}) {
        GltfWriter required = w;
        required.j["extensionsUsed"] = {e};
        required.j["extensionsRequired"] = {e};
        require_error(required, std::string(e) + ".gltf",
                      "requires extension " + std::string(e) + ", which quatvk does not support");
    }
    GltfWriter other = w;
    other.j["extensionsUsed"] = {"KHR_materials_unlit"};
    other.j["extensionsRequired"] = {"KHR_materials_unlit"};
    CHECK_NOTHROW(gltf::load(other.write_gltf("unlit.gltf")));
}

TEST_CASE("malformed files: indices out of range") {
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["samplers"][0]["input"] = 42;
        require_error(w, "bad_input.gltf", "animation 0 channel 0 (sampler 0) input accessor 42 does not exist");
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["samplers"][0]["output"] = -3;
        require_error(w, "bad_output.gltf", "output accessor -3 does not exist");
    }
    {
        GltfWriter w = simple_file();
        w.j["accessors"][0]["bufferView"] = 17;
        require_error(w, "bad_view.gltf", "bufferView 17 does not exist");
    }
    {
        GltfWriter w = simple_file();
        w.j["bufferViews"][0]["buffer"] = 3;
        std::string msg = load_error(w.write_gltf("bad_buffer.gltf"));
        INFO(msg);
        CHECK(msg.rfind((quatvk::test::temp_dir() / "bad_buffer.gltf").string() + ": ", 0) == 0);
        CHECK(msg.find("buffer 3") != std::string::npos);
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["channels"][0]["target"]["node"] = 5;
        require_error(w, "bad_target.gltf", "animation 0 channel 0: target node 5 does not exist");
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["channels"][1]["sampler"] = 7;
        require_error(w, "bad_sampler.gltf", "animation 0 channel 1: sampler 7 does not exist");
    }
    {
        GltfWriter w = simple_file();
        w.j["nodes"][0]["children"] = {1, 8};
        require_error(w, "bad_child.gltf", "node 0 has child 8, which does not exist");
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["channels"][1]["target"]["path"] = "colour";
        require_error(w, "bad_path.gltf", "unknown target path 'colour'");
    }
}

TEST_CASE("malformed files: accessors that do not fit, wrong types and counts") {
    {
        GltfWriter w = simple_file();
        w.j["bufferViews"][1]["byteLength"] = 1000;
        require_error(w, "view_past_buffer.gltf", "runs past the end of buffer 0");
    }
    {
        GltfWriter w = simple_file();
        w.j["bufferViews"][1]["byteOffset"] = std::numeric_limits<std::uint64_t>::max() - 4;
        require_error(w, "view_offset_overflow.gltf", "runs past the end of buffer 0");
    }
    {
        GltfWriter w = simple_file();
        w.j["accessors"][1]["byteOffset"] = 4;
        require_error(w, "accessor_past_view.gltf", "do not fit in bufferView 1");
    }
    {
        // Huge counts: input and output agree, the data cannot be there.
        GltfWriter w = simple_file();
        w.j["accessors"][0]["count"] = std::uint64_t(1) << 60;
        w.j["accessors"][1]["count"] = std::uint64_t(1) << 60;
        require_error(w, "huge_count.gltf", "do not fit in bufferView 0");
        w.j["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
        w.j["accessors"][1]["count"] = std::uint64_t(3) << 60;
        require_error(w, "huge_cubic.gltf", "do not fit in bufferView 0");
        w.j["accessors"][0]["count"] = std::numeric_limits<std::uint64_t>::max() / 3 + 1;
        w.j["accessors"][1]["count"] = std::numeric_limits<std::uint64_t>::max();
        require_error(w, "huge_cubic_overflow.gltf", "CUBICSPLINE needs 3 output values per key");
    }
    {
        GltfWriter w = simple_file();
        w.j["bufferViews"][1]["byteStride"] = 8;
        require_error(w, "small_stride.gltf", "byteStride 8 is smaller than the element size 16");
    }
    {
        GltfWriter w = simple_file();
        w.j["accessors"][1]["count"] = 1;
        require_error(w, "wrong_count.gltf", "LINEAR needs one output value per key: 2 keys, 1 output values");
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
        require_error(w, "cubic_count.gltf",
                      "CUBICSPLINE needs 3 output values per key (in-tangent, value, out-tangent): 2 keys, 2 output values");
    }
    {
        GltfWriter w = simple_file();
        w.j["accessors"][1]["type"] = "VEC3";
        w.j["accessors"][1]["count"] = 2;
        require_error(w, "rotation_vec3.gltf", "output accessor 1 has type VEC3, expected VEC4");
    }
    {
        GltfWriter w = simple_file();
        w.j["accessors"][0]["componentType"] = 5123;
        require_error(w, "times_ushort.gltf", "input accessor 0 has componentType UNSIGNED_SHORT, expected FLOAT");
    }
    {
        GltfWriter w;
        w.add_node();
        int t = w.add_floats({0, 1}, "SCALAR");
        int r = w.add_ints(std::vector<std::int16_t>{0, 0, 0, 32767, 0, 0, 32767, 0}, 5122, "VEC4", false);
        w.add_animation({{0, "rotation", t, r}});
        require_error(w, "not_normalized.gltf", "has componentType SHORT but is not marked normalized");
    }
}

TEST_CASE("malformed files: key times and values") {
    auto with_times = [](std::vector<float> times) {
        GltfWriter w = simple_file();
        w.bin.clear();
        w.j["bufferViews"] = nlohmann::json::array();
        w.j["accessors"] = nlohmann::json::array();
        w.j["animations"] = nlohmann::json::array();
        int t = w.add_floats(times, "SCALAR");
        std::vector<float> r;
        for (std::size_t i = 0; i < times.size(); ++i) r.insert(r.end(), {0, 0, 0, 1});
        w.add_animation({{1, "rotation", t, w.add_floats(r, "VEC4")}});
        return w;
    };
    require_error(with_times({0, 1, 0.5f}), "decreasing.gltf",
                  "key times are not strictly increasing (key 2 at 0.5 s after key 1 at 1 s)");
    require_error(with_times({0, 1, 1}), "repeated.gltf", "key times are not strictly increasing (key 2");
    require_error(with_times({0, std::nanf(""), 1}), "nan_time.gltf", "key time 1 is not finite");
    require_error(with_times({0, std::numeric_limits<float>::infinity()}), "inf_time.gltf", "key time 1 is not finite");
    {
        GltfWriter w = simple_file();
        float nan = std::nanf("");
        std::memcpy(&w.bin[8 + 4 * 5], &nan, 4);  // rotation key 1, y
        require_error(w, "nan_value.gltf", "output value of key 1 is not finite");
    }
    {
        GltfWriter w = simple_file();
        std::memset(&w.bin[8], 0, 16);  // rotation key 0 = (0, 0, 0, 0)
        require_error(w, "zero_rotation.gltf", "rotation key 0 has zero length");
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["samplers"][1]["interpolation"] = "BOUNCY";
        require_error(w, "interpolation.gltf", "animation 0 channel 1 (sampler 1): unknown interpolation 'BOUNCY'");
    }
    {
        GltfWriter w = simple_file();
        w.j["animations"][0]["channels"][1]["target"]["node"] = 1;
        w.j["animations"][0]["channels"][1]["target"]["path"] = "rotation";
        w.j["animations"][0]["channels"][1]["sampler"] = 0;
        require_error(w, "twice.gltf", "channels 0 and 1 both animate node 1 rotation");
    }
    {
        GltfWriter w = simple_file();
        w.j["nodes"][1]["rotation"] = {0, 0, 0, 0};
        require_error(w, "zero_node_rotation.gltf", "node 1 rotation has zero length");
        w.j["nodes"][1]["rotation"] = {0, 0, 1};
        require_error(w, "short_node_rotation.gltf", "node 1 rotation has 3 numbers, expected 4");
    }
}

TEST_CASE("malformed files: node hierarchy") {
    {
        GltfWriter w = simple_file();
        w.j["nodes"][1]["children"] = {0};  // 0 → 1 → 0
        require_error(w, "cycle.gltf", "cycle in the node hierarchy: nodes 0 → 1 → 0");
    }
    {
        GltfWriter w = simple_file();
        w.add_node({{"children", {3}}});
        w.add_node({{"children", {4}}});
        w.add_node({{"children", {2}}});  // 2 → 3 → 4 → 2, beside a valid tree
        require_error(w, "cycle3.gltf", "cycle in the node hierarchy: nodes 2 → 3 → 4 → 2");
    }
    {
        GltfWriter w = simple_file();
        w.j["nodes"][1]["children"] = {1};
        require_error(w, "self.gltf", "node 1 is its own child");
    }
    {
        GltfWriter w = simple_file();
        w.add_node({{"children", {1}}});
        require_error(w, "two_parents.gltf", "node 1 has two parents (nodes 0 and 2)");
    }
    {
        GltfWriter w = simple_file();
        w.j["nodes"][0]["children"] = {1, 1};
        require_error(w, "child_twice.gltf", "node 0 lists child 1 twice");
    }
}

TEST_CASE("malformed files: sparse accessors") {
    auto sparse_file = [](std::vector<std::uint8_t> idx, std::size_t count, std::size_t sparse_count) {
        GltfWriter w;
        w.add_node();
        int t = w.add_floats({0, 1, 2}, "SCALAR");
        std::vector<float> val(idx.size() * 3, 1.0f);
        int iv = w.add_view(idx.data(), idx.size());
        int vv = w.add_view(val.data(), val.size() * 4);
        w.j["accessors"].push_back({{"componentType", 5126}, {"count", count}, {"type", "VEC3"},
                                    {"sparse", {{"count", sparse_count}, {"indices", {{"bufferView", iv}, {"componentType", 5121}}},
                                                {"values", {{"bufferView", vv}}}}}});
        int tr = int(w.j["accessors"].size()) - 1;
        w.add_animation({{0, "translation", t, tr}});
        return w;
    };
    REQUIRE_NOTHROW(gltf::load(sparse_file({0, 2}, 3, 2).write_gltf("sparse_ok.gltf")));
    require_error(sparse_file({0, 3}, 3, 2), "sparse_range.gltf", "sparse index 3 (entry 1) is out of range (count 3)");
    require_error(sparse_file({2, 1}, 3, 2), "sparse_order.gltf", "sparse indices are not strictly increasing at entry 1");
    require_error(sparse_file({0, 1}, 3, 5), "sparse_count.gltf", "sparse count 5 must be between 1 and the accessor count 3");
    {
        GltfWriter w = sparse_file({0, 1}, 3, 2);
        w.j["accessors"][1]["count"] = std::uint64_t(1) << 40;
        w.j["accessors"][0]["count"] = std::uint64_t(1) << 40;
        require_error(w, "sparse_huge.gltf", "input accessor 0: 1099511627776 elements of 4 bytes (stride 4) at byteOffset 0 do not fit");
        w.j["accessors"][0] = w.j["accessors"][1];  // input: same huge count, no bufferView
        w.j["accessors"][0]["type"] = "SCALAR";
        require_error(w, "sparse_huge_zero.gltf", "without a bufferView (at most");
    }
    {
        GltfWriter w = sparse_file({0, 1}, 3, 2);
        w.j["accessors"][1]["sparse"]["values"]["byteOffset"] = 20;
        require_error(w, "sparse_values_past.gltf", "sparse values: 2 elements of 12 bytes");
        w.j["accessors"][1]["sparse"]["values"]["byteOffset"] = 0;
        w.j["accessors"][1]["sparse"]["indices"]["componentType"] = 5126;
        require_error(w, "sparse_index_type.gltf", "sparse indices have componentType FLOAT");
        w.j["accessors"][1].erase("sparse");
        require_error(w, "no_view.gltf", "has no bufferView and no sparse data");
    }
}

TEST_CASE("channels keep their file index when a channel without a target node comes first") {
    GltfWriter w = simple_file();
    // KHR_animation_pointer style: the target has no node. tinygltf drops such a channel; the
    // importer must still number the channels as the file does.
    nlohmann::json pointer = {{"sampler", 0}, {"target", {{"path", "pointer"}}}};
    w.j["animations"][0]["channels"].insert(w.j["animations"][0]["channels"].begin(), pointer);
    gltf::Asset a = gltf::load(w.write_gltf("pointer.gltf"));
    REQUIRE(a.clips[0].tracks.size() == 2);
    const anim::Track* rot = find_track(a.clips[0], 1);
    REQUIRE(rot);
    CHECK(rot->path == anim::TrackPath::rotation);
    CHECK(find_track(a.clips[0], 2));
    CHECK(a.animations[0].ignored_channels == 1);
    REQUIRE(a.notes.size() == 1);
    CHECK(a.notes[0].find("without a target node ignored") != std::string::npos);

    GltfWriter bad = simple_file();
    bad.j["animations"][0]["channels"][1]["target"]["node"] = "one";
    require_error(bad, "node_string.gltf", "animation 0 channel 1: target node is not an index");
    bad.j["animations"][0]["channels"][1]["target"]["node"] = -4;
    require_error(bad, "node_negative.gltf", "animation 0 channel 1: target node is not an index");
    GltfWriter nosampler = simple_file();
    nosampler.j["animations"][0]["channels"][1].erase("sampler");
    require_error(nosampler, "no_sampler.gltf", "animation 0 channel 1: sampler is missing or not an index");
}

TEST_CASE("one-key tracks (constant) load for every interpolation") {
    for (const char* interp : {"LINEAR", "STEP", "CUBICSPLINE"}) {
        INFO(interp);
        GltfWriter w;
        w.add_node();
        int t = w.add_floats({0.25f}, "SCALAR");
        bool cubic = std::string(interp) == "CUBICSPLINE";
        int r = w.add_floats(cubic ? std::vector<float>{0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0} : std::vector<float>{0, 0, 1, 0},
                             "VEC4");
        w.add_animation({{0, "rotation", t, r, interp}});
        gltf::Asset a = gltf::load(w.write_glb(std::string("one_key_") + interp + ".glb"));
        CHECK(a.clips[0].start_time == 0.25f);
        CHECK(a.clips[0].end_time == 0.25f);
        anim::AnimationSet set{{a.skeleton}, a.clips};
        std::vector<anim::Instance> inst = {{0, 0, 0.0f, anim::WrapMode::clamp}, {0, 0, 3.0f, anim::WrapMode::clamp}};
        anim::PoseBatch pose = anim::sample_cpu(set, inst);
        CHECK(std::abs(pose.local[0].rotation.z) == Approx(1).margin(1e-6));
        CHECK(std::abs(pose.local[1].rotation.z) == Approx(1).margin(1e-6));
    }
}

TEST_CASE("a message quoting the file's own text is one printable line (fuzz finding)", "[import][errors]") {
    // tests/fuzz found a target path with a line break echoed raw into the error message; every
    // quatvk::Error is now made one printable line (printable_line) when it is constructed.
    GltfWriter w = simple_file();
    w.j["animations"][0]["channels"][1]["target"]["path"] = "tr\nans\x01lation";
    const std::string msg = load_error(w.write_gltf("control_bytes.gltf"));
    INFO(msg);
    CHECK(msg.find('\n') == std::string::npos);
    CHECK(msg.find("unknown target path 'tr ans\\x01lation'") != std::string::npos);
    for (unsigned char c : msg) CHECK(c >= 0x20);
}
