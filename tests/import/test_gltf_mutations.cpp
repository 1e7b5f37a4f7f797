// Hostile-input sweep: every number in small valid glTF files replaced by awkward values
// (negative, zero, huge, just past 32 bits, ...), and a GLB cut at every length. Each load must
// either succeed or throw quatvk::InvalidInput naming the file — never crash, hang or throw
// anything else. (Run under -fsanitize=address,undefined to check for out-of-bounds reads.)
#include "import/gltf_writer.hpp"

#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

using quatvk::test::GltfWriter;
namespace gltf = quatvk::gltf;

namespace {

GltfWriter animated_skinned_file() {
    GltfWriter w;
    w.add_node({{"name", "root"}, {"children", {1, 2}}, {"skin", 0}});
    w.add_node({{"translation", {0, 1, 0}}, {"children", {3}}});
    w.add_node({{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}}});
    w.add_node({{"rotation", {0, 0, 0, 1}}, {"scale", {1, 2, 1}}});
    int t = w.add_floats({0, 0.5f, 1}, "SCALAR");
    int r = w.add_floats({0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0}, "VEC4");
    int tr = w.add_floats({0, 0, 0, 1, 0, 0, 2, 0, 0}, "VEC3");
    int cubic = w.add_floats(std::vector<float>(36, 0.5f), "VEC4");
    std::vector<std::int16_t> q = {0, 0, 0, 32767, 0, 0, 32767, 0, 0, 32767, 0, 0};
    int qr = w.add_ints(q, 5122, "VEC4");
    std::vector<float> ibm(32, 0.0f);
    for (int i = 0; i < 4; ++i) ibm[std::size_t(i * 5)] = ibm[std::size_t(16 + i * 5)] = 1;
    w.j["skins"] = {{{"joints", {1, 3}}, {"inverseBindMatrices", w.add_floats(ibm, "MAT4")}}};
    w.add_animation({{1, "rotation", t, r}, {0, "translation", t, tr}, {3, "rotation", t, cubic, "CUBICSPLINE"},
                     {2, "rotation", t, qr, "STEP"}});
    return w;
}

// Calls f on a pointer to every number in the JSON tree.
void for_each_number(nlohmann::json& j, const std::function<void(nlohmann::json&)>& f) {
    if (j.is_number()) {
        f(j);
    } else if (j.is_array() || j.is_object()) {
        for (auto& v : j) for_each_number(v, f);
    }
}

void load_or_invalid(const std::string& path, std::size_t& loaded, std::size_t& rejected);

// Every JSON number of `base` replaced, one at a time, by each of `awkward`; each file loads or is
// rejected cleanly. Returns how many numbers the file has.
std::size_t mutate_every_number(const GltfWriter& base, const std::vector<nlohmann::json>& awkward, const std::string& name,
                                std::size_t& loaded, std::size_t& rejected) {
    std::size_t leaves = 0;
    {
        nlohmann::json copy = base.j;
        for_each_number(copy, [&](nlohmann::json&) { ++leaves; });
    }
    for (std::size_t leaf = 0; leaf < leaves; ++leaf)
        for (const auto& value : awkward) {
            GltfWriter w = base;
            std::size_t k = 0;
            for_each_number(w.j, [&](nlohmann::json& v) {
                if (k++ == leaf) v = value;
            });
            INFO("number " << leaf << " set to " << value.dump());
            load_or_invalid(w.write_glb(name), loaded, rejected);
        }
    return leaves;
}

void load_or_invalid(const std::string& path, std::size_t& loaded, std::size_t& rejected) {
    try {
        gltf::Asset a = gltf::load(path);
        ++loaded;
    } catch (const quatvk::InvalidInput& e) {
        std::string msg = e.what();
        INFO(msg);
        REQUIRE(msg.rfind(path + ": ", 0) == 0);
        REQUIRE(msg.find('\n') == std::string::npos);
        ++rejected;
    }
}

}  // namespace

TEST_CASE("every number of a valid file replaced by awkward values: loads or is rejected cleanly") {
    const GltfWriter base = animated_skinned_file();
    REQUIRE_NOTHROW(gltf::load(base.write_glb("mutation_base.glb")));
    const std::vector<nlohmann::json> awkward = {-1, 0, 1, 3, 255, 65536, 2147483647, 2147483648LL, 4294967297LL,
                                                 -2147483648LL, 9223372036854775807LL, 1e300, -0.5, 0.5};
    std::size_t loaded = 0, rejected = 0;
    CHECK(mutate_every_number(base, awkward, "mutation.glb", loaded, rejected) > 50);
    CHECK(loaded > 0);
    CHECK(rejected > 0);
}

TEST_CASE("a GLB cut at every length, and with every header byte changed, is rejected cleanly") {
    const auto bytes = animated_skinned_file().glb_bytes();
    auto path = (quatvk::test::temp_dir() / "cut.glb").string();
    std::size_t loaded = 0, rejected = 0;
    for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 7)) {
        quatvk::test::write_bytes(path, std::vector<unsigned char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
        INFO("cut at " << n << " of " << bytes.size());
        load_or_invalid(path, loaded, rejected);
    }
    for (std::size_t i = 0; i < 20; ++i) {
        for (unsigned char v : {0x00, 0x01, 0x7f, 0x80, 0xff}) {
            auto b = bytes;
            b[i] = v;
            quatvk::test::write_bytes(path, b);
            INFO("byte " << i << " set to " << int(v));
            load_or_invalid(path, loaded, rejected);
        }
    }
    CHECK(rejected > 0);
}

namespace {

// A .glb split into its JSON and BIN chunk, and put back together (GltfWriter writes the BIN).
GltfWriter read_glb(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    const std::vector<unsigned char> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    REQUIRE(b.size() > 28);
    auto u32 = [&](std::size_t at) {
        return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 | std::uint32_t(b[at + 3]) << 24;
    };
    const std::uint32_t json_length = u32(12);
    GltfWriter w;
    w.j = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_length);
    const std::size_t bin_at = 20 + json_length;
    const std::uint32_t bin_length = u32(bin_at);
    w.bin.assign(b.begin() + std::ptrdiff_t(bin_at + 8), b.begin() + std::ptrdiff_t(bin_at + 8 + bin_length));
    w.extra_buffers = nlohmann::json::array();
    for (std::size_t i = 1; i < w.j["buffers"].size(); ++i) w.extra_buffers.push_back(w.j["buffers"][i]);
    w.j.erase("buffers");
    return w;
}

}  // namespace

TEST_CASE("gltfpack's meshopt-compressed file (the fuzz seed) with every number and every stream byte changed: loads or is rejected cleanly",
          "[import][meshopt]") {
    const auto seed = std::filesystem::path(QUATVK_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "gltf" / "skinned_meshopt_filters.glb";
    const GltfWriter base = read_glb(seed);
    const gltf::Asset a = gltf::load(base.write_glb("meshopt_base.glb"));
    REQUIRE(a.meshes.size() == 1);
    REQUIRE(a.encodings.meshopt_views.size() == 5);
    const std::vector<nlohmann::json> awkward = {-1, 0, 1, 3, 255, 65536, 2147483647, 4294967297LL, 1e300, 0.5};
    std::size_t loaded = 0, rejected = 0;
    CHECK(mutate_every_number(base, awkward, "meshopt_mutation.glb", loaded, rejected) > 50);
    for (std::size_t i = 0; i < base.bin.size(); ++i) {
        GltfWriter w = base;
        w.bin[i] ^= 0x5a;
        INFO("BIN byte " << i);
        load_or_invalid(w.write_glb("meshopt_byte.glb"), loaded, rejected);
    }
    CHECK(loaded > 0);
    CHECK(rejected > 0);
}
