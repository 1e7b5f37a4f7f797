// quatvk info, build, sample and skin on model files read through the assimp importer (FBX, BVH,
// DirectX .x, Collada, SMD: five models of Debian's assimp-testmodels), run as a process, and the
// error policy on damaged files of those formats (exit 2, one line on stderr naming the file and
// the problem). Skipped, with a message, where this quatvk was built without the importer
// (QUATVK_ASSIMP off: QUATVK_TEST_HAVE_ASSIMP undefined) or the models are not installed; the
// GPU halves where there is no Vulkan device.
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <quatvk/compare.hpp>
#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using quatvk::clitest::CliRun;
using quatvk::clitest::read_file;
using quatvk::clitest::run_cli;

#ifdef QUATVK_TEST_HAVE_ASSIMP
constexpr bool kHaveAssimp = true;
const std::filesystem::path kModels = QUATVK_ASSIMP_MODELS;  // "" where assimp-testmodels was not found
#else
constexpr bool kHaveAssimp = false;
const std::filesystem::path kModels;
#endif

#define QUATVK_REQUIRE_ASSIMP()                                                                      \
    do {                                                                                             \
        if (!kHaveAssimp) {                                                                          \
            WARN("SKIPPED: this quatvk was built without the assimp importer (QUATVK_ASSIMP is off)"); \
            return;                                                                                  \
        }                                                                                            \
    } while (0)

#define QUATVK_REQUIRE_ASSIMP_MODELS()                                                                          \
    do {                                                                                                        \
        QUATVK_REQUIRE_ASSIMP();                                                                                \
        if (kModels.empty() || !std::filesystem::is_directory(kModels)) {                                       \
            WARN("SKIPPED: /usr/share/assimp/models is absent (install Debian's assimp-testmodels)");           \
            return;                                                                                             \
        }                                                                                                       \
    } while (0)

std::filesystem::path scratch() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("quatvk_cli_assimp_" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l)) out.push_back(l);
    return out;
}

std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
}

double number(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

bool has_line(const std::string& text, const std::string& line) {
    const auto l = lines(text);
    return std::find(l.begin(), l.end(), line) != l.end();
}

// Bad input: exit 2, nothing on stdout, exactly one line on stderr: "quatvk: FILE: ...problem...".
void require_usage_error(const CliRun& r, const std::string& file, const std::string& problem) {
    INFO("stderr: " << r.err << "stdout: " << r.out);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    REQUIRE(r.err_lines() == 1);
    CHECK_THAT(r.err, Catch::StartsWith("quatvk: " + file + ": "));
    CHECK_THAT(r.err, Catch::Contains(problem));
}

// The five models, what `quatvk info` says of each (assimp 5.2.5, Debian 5.2.5~ds0), and sample
// times that cover each clip (and one past its end, clamped).
struct Model {
    const char* file;           // under /usr/share/assimp/models
    const char* format;         // the "format:" line
    const char* joints;         // the "joints:" line
    const char* animation;      // the first animation's line, up to its times
    double start, end;          // and its times (s)
    std::size_t joint_count, depth;
    int rotation_channels;
    bool skinned;               // `quatvk skin` has vertices to skin
    const char* times;
};

const Model kModelList[] = {
    {"BVH/01_01.bvh", "format: BVH Importer (MoCap) (through assimp)",
     "joints: 38 (all nodes), roots 1, depth 11, skins 1 (inverse bind matrices per joint)",
     "  0 'Motion': 93 channels (rotation 31, translation 31, scale 31); LINEAR 93; keys 1-2752; ",
     0, 22.924908,
     38, 11, 31, true, "0,0.5,1.25,7.3,22.9,30"},
    {"FBX/huesitos.fbx", "format: Autodesk FBX Importer (through assimp)",
     "joints: 16 (all nodes), roots 1, depth 9, skins 1 (inverse bind matrices per joint)",
     "  0 'Armature|Action': 30 channels (rotation 10, translation 10, scale 10); LINEAR 30; keys 2-40; ",
     0, 1.56,
     16, 9, 10, true, "0,0.3,0.77,1.2,1.56,2"},
    {"X/BCN_Epileptic.X", "format: Direct3D XFile Importer (through assimp)",
     "joints: 58 (all nodes), roots 1, depth 14, skins 3 (inverse bind matrices per joint)",
     "  0 'Epileptisch': 171 channels (rotation 57, translation 57, scale 57); LINEAR 171; keys 1-100; ",
     0, 3.3,
     58, 14, 57, true, "0,0.5,1.7,3.3,4"},
    {"Collada/anims_with_full_rotations_between_keys.DAE", "format: Collada Importer (through assimp)",
     "joints: 129 (all nodes), roots 1, depth 66, skins 0",
     "  0 'animation': 192 channels (rotation 64, translation 64, scale 64); LINEAR 192; keys 5; ",
     0.033333, 11.966667,
     129, 66, 64, false, "0,1,4.5,11.9,12"},
    {"SMD/WusonSMD.smd", "format: Valve SMD Importer (through assimp)",
     "joints: 2 (all nodes), roots 1, depth 2, skins 1 (inverse bind matrices per joint)",
     "  0 'animation 0': 3 channels (rotation 1, translation 1, scale 1); LINEAR 3; keys 1; ",
     0, 0,
     2, 2, 1, true, "0,1"},
};

std::size_t count_of(const char* list) { return std::size_t(std::count(list, list + std::strlen(list), ',')) + 1; }

// GPU against CPU sampling of the same file (quatvk sample --device gpu | cpu): the index and
// time columns equal; local rotations (x,y,z,w, sign aligned) within 2e-6 a component; the
// model-space 3x4 matrices, each entry's difference relative to max(1, the largest |entry| of
// the CPU matrix's column: translations reach 119 units), within 2.5e-7 per level of the
// hierarchy (both engines compose depth float products in their own order). Measured (lavapipe):
// rotations 1.6e-7; matrices 7.0e-7 (BVH, depth 11), 1.1e-6 (FBX, 9), 5.6e-7 (.x, 14),
// 8.5e-6 (Collada, 66), 0 (SMD, 2).
constexpr double kRotationTol = 2e-6;
constexpr double kMatrixTolPerLevel = 2.5e-7;
// GPU against CPU skinning (quatvk skin --device gpu | cpu) at 0.5 s: positions relative to the
// mesh's extent, normals as angles, as tests/tools/test_cli_skin.cpp measures them. Measured
// (lavapipe): positions 5.6e-7 at most (BVH, DQS), normals 9.3e-7 rad (BVH, DQS).
constexpr double kPositionTol = 2e-6;
constexpr double kDirectionTol = 2e-6;

}  // namespace

TEST_CASE("quatvk info on FBX, BVH, .x, Collada and SMD files: the format, joints, skins and animations", "[cli][assimp]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
    for (const Model& m : kModelList) {
        const std::string file = (kModels / m.file).string();
        INFO(file);
        const CliRun r = run_cli({"info", file});
        INFO("stderr: " << r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());
        const auto l = lines(r.out);
        REQUIRE(l.size() >= 4);
        CHECK(l[0] == file);
        CHECK(l[1] == m.format);
        CHECK(has_line(r.out, m.joints));
        CHECK(has_line(r.out, "animations: 1"));
        // The first animation: its channels and keys as printed, its times to float precision
        // (the last digits follow how the file's frame time is summed).
        const auto a = std::find_if(l.begin(), l.end(), [&](const std::string& x) { return x.rfind(m.animation, 0) == 0; });
        REQUIRE(a != l.end());
        const std::string times = a->substr(std::strlen(m.animation));
        INFO(*a);
        const std::size_t dash = times.find('-');
        REQUIRE(dash != std::string::npos);
        CHECK(number(times.substr(0, dash)) == Approx(m.start).margin(1e-5));
        CHECK(number(times.substr(dash + 1)) == Approx(m.end).epsilon(1e-6));
        // glTF's storage lines are not printed for an assimp import.
        CHECK(r.out.find("extensions:") == std::string::npos);
    }
    // FBX: centimetres to metres above the roots (huesitos.fbx is +Y up already).
    const CliRun fbx = run_cli({"info", (kModels / "FBX/huesitos.fbx").string()});
    CHECK(has_line(fbx.out, "root transform (units to meters, +Y up) applied above the roots: rows 0.01 0 0 0; 0 0.01 0 0; 0 0 0.01 0"));
}

TEST_CASE("quatvk build on FBX, BVH, .x, Collada and SMD files: a .qvk that quatvk info reads", "[cli][assimp]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
    for (const Model& m : kModelList) {
        const std::string file = (kModels / m.file).string();
        const std::string qvk = (scratch() / (std::filesystem::path(m.file).stem().string() + ".qvk")).string();
        INFO(file);
        const CliRun b = run_cli({"build", file, "-o", qvk});
        INFO("stderr: " << b.err);
        REQUIRE(b.exit_code == 0);
        CHECK(b.err.empty());
        CHECK_THAT(b.out, Catch::StartsWith("wrote " + qvk + ": 1 skeleton, " + std::to_string(m.joint_count) + " joints, 1 clip(s), "));
        const CliRun i = run_cli({"info", qvk});
        INFO("info stderr: " << i.err);
        REQUIRE(i.exit_code == 0);
        CHECK_THAT(i.out, Catch::StartsWith(qvk + ": built animation set (format "));
        CHECK(has_line(i.out, "skeletons: 1"));
        CHECK_THAT(i.out, Catch::Contains("  0: " + std::to_string(m.joint_count) + " joints, depth " + std::to_string(m.depth) +
                                          (m.skinned ? ", inverse bind matrices" : "")));
        CHECK(has_line(i.out, "clips: 1"));
        CHECK_THAT(i.out, Catch::Contains("  0: tracks (rotation " + std::to_string(m.rotation_channels) + ", "));
    }
}

TEST_CASE("quatvk sample on FBX, BVH, .x, Collada and SMD files: --device gpu agrees with --device cpu", "[cli][assimp]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
    const bool gpu = !quatvk::test::no_vulkan_device();
    if (!gpu) WARN("SKIPPED (the GPU half): no Vulkan device (install mesa-vulkan-drivers for lavapipe)");
    double worst_rotation = 0;
    for (const Model& m : kModelList) {
        const std::string file = (kModels / m.file).string();
        double worst_matrix = 0;
        for (const bool model_space : {false, true}) {
            INFO(file << (model_space ? " --model-space" : ""));
            std::vector<std::string> args = {"sample", file, "--times", m.times, "--csv", "-"};
            if (model_space) args.push_back("--model-space");
            auto cpu_args = args;
            cpu_args.insert(cpu_args.end(), {"--device", "cpu"});
            const CliRun c = run_cli(cpu_args);
            INFO("cpu stderr: " << c.err);
            REQUIRE(c.exit_code == 0);
            CHECK(c.err.empty());
            const auto cl = lines(c.out);
            // One row per rotation channel (or node) and time, after the header.
            const std::size_t rows = (model_space ? m.joint_count : std::size_t(m.rotation_channels)) * count_of(m.times);
            REQUIRE(cl.size() == rows + 1);
            CHECK(cl[0] == (model_space ? "animation,node,time,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23"
                                        : "animation,channel,node,time,x,y,z,w"));
            if (!gpu) continue;
            auto gpu_args = args;
            gpu_args.insert(gpu_args.end(), {"--device", "gpu"});
            const CliRun g = run_cli(gpu_args);
            INFO("gpu stderr: " << g.err);
            REQUIRE(g.exit_code == 0);
            CHECK(g.err.empty());
            const auto gl = lines(g.out);
            REQUIRE(gl.size() == cl.size());
            CHECK(gl[0] == cl[0]);
            const std::size_t key = model_space ? 3 : 4;  // index and time columns
            for (std::size_t i = 1; i < gl.size(); ++i) {
                const auto a = fields(gl[i]), b = fields(cl[i]);
                REQUIRE(a.size() == b.size());
                REQUIRE(a.size() == (model_space ? 15u : 8u));
                for (std::size_t k = 0; k < key; ++k) CHECK(a[k] == b[k]);
                if (model_space) {
                    for (std::size_t col = 0; col < 4; ++col) {
                        double scale = 1;
                        for (std::size_t r = 0; r < 3; ++r) scale = std::max(scale, std::abs(number(b[key + 4 * r + col])));
                        for (std::size_t r = 0; r < 3; ++r)
                            worst_matrix = std::max(worst_matrix, std::abs(number(a[key + 4 * r + col]) - number(b[key + 4 * r + col])) / scale);
                    }
                } else {
                    double dot = 0;
                    for (std::size_t k = key; k < 8; ++k) dot += number(a[k]) * number(b[k]);
                    const double s = dot < 0 ? -1 : 1;
                    for (std::size_t k = key; k < 8; ++k) worst_rotation = std::max(worst_rotation, std::abs(s * number(a[k]) - number(b[k])));
                }
            }
        }
        if (gpu) {
            WARN(m.file << " sample gpu vs cpu: model-space matrices " << worst_matrix << " relative (depth " << m.depth << ")");
            CHECK(worst_matrix <= kMatrixTolPerLevel * double(m.depth));
        }
    }
    if (gpu) {
        WARN("assimp models, sample gpu vs cpu: rotations " << worst_rotation << " a component");
        CHECK(worst_rotation <= kRotationTol);
    }
}

TEST_CASE("quatvk skin on the skinned FBX, BVH, .x and SMD files: gpu and cpu agree, lbs and dqs", "[cli][assimp]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
    QUATVK_REQUIRE_DEVICE();
    for (const Model& m : kModelList) {
        if (!m.skinned) continue;
        const std::string file = (kModels / m.file).string();
        for (const char* method : {"lbs", "dqs"}) {
            INFO(file << " --method " << method);
            std::vector<std::string> csv[2];
            for (int d = 0; d < 2; ++d) {
                const std::string device = d ? "cpu" : "gpu";
                const auto out = scratch() / ("skin_" + std::string(method) + "_" + device + ".csv");
                const CliRun r = run_cli({"skin", file, "--time", "0.5", "--method", method, "--device", device, "--csv", out.string()});
                INFO("stderr: " << r.err);
                REQUIRE(r.exit_code == 0);
                CHECK(r.err.empty());
                CHECK(lines(r.out).size() == 1);
                CHECK_THAT(r.out, Catch::StartsWith(file + ": "));
                CHECK_THAT(r.out, Catch::Contains(std::string(method) + " on the " + device + ", "));
                csv[d] = lines(read_file(out));
                std::filesystem::remove(out);
            }
            REQUIRE(csv[0].size() == csv[1].size());
            REQUIRE(csv[0].size() > 1);
            CHECK(csv[0][0] == "mesh,primitive,vertex,x,y,z,nx,ny,nz");
            double extent = 0, position = 0, direction = 0;
            std::vector<glm::dvec3> g_pos, c_pos;
            for (std::size_t i = 1; i < csv[0].size(); ++i) {
                const auto g = fields(csv[0][i]), c = fields(csv[1][i]);
                REQUIRE(g.size() == 9);
                REQUIRE(c.size() == 9);
                CHECK(g[0] + "," + g[1] + "," + g[2] == c[0] + "," + c[1] + "," + c[2]);
                auto vec = [](const std::vector<std::string>& f, std::size_t first) {
                    return glm::dvec3(number(f[first]), number(f[first + 1]), number(f[first + 2]));
                };
                g_pos.push_back(vec(g, 3));
                c_pos.push_back(vec(c, 3));
                extent = std::max({extent, std::abs(c_pos.back().x), std::abs(c_pos.back().y), std::abs(c_pos.back().z)});
                REQUIRE(g[6].empty() == c[6].empty());
                if (!c[6].empty()) direction = std::max(direction, quatvk::angle_between_directions(vec(g, 6), vec(c, 6)));
            }
            REQUIRE(extent > 0);
            for (std::size_t i = 0; i < g_pos.size(); ++i) position = std::max(position, glm::distance(g_pos[i], c_pos[i]) / extent);
            WARN(m.file << " skin " << method << ": " << g_pos.size() << " vertices, gpu vs cpu positions " << position
                        << " of the extent, normals " << direction << " rad");
            CHECK(position <= kPositionTol);
            CHECK(direction <= kDirectionTol);
        }
    }
}

TEST_CASE("quatvk on damaged FBX and BVH files: exit 2, one line naming the file and the problem", "[cli][assimp]") {
    QUATVK_REQUIRE_ASSIMP();
    // BVH files of our own: Hips (6 channels) > Chest (3 channels) > End Site, 2 frames.
    const std::string hierarchy =
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
        "\tJOINT Chest\n\t{\n\t\tOFFSET 0 5 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n";
    auto write = [](const std::string& name, const std::string& text) {
        const std::string path = (scratch() / name).string();
        std::ofstream(path, std::ios::binary) << text;
        return path;
    };
    // The same file well-formed reads (so that each damage below is what is refused).
    const std::string good = write("good.bvh", hierarchy + "0 0 0 0 0 0 0 0 0\n1 0 0 10 0 0 0 20 0\n");
    const CliRun ok = run_cli({"info", good});
    INFO("good.bvh: " << ok.err);
    REQUIRE(ok.exit_code == 0);
    CHECK(has_line(ok.out, "joints: 3 (all nodes), roots 1, depth 3, skins 1 (inverse bind matrices per joint)"));
    // A frame line (line 19) with one value too many: assimp 5.2.5 would read it; quatvk refuses it.
    const std::string extra = write("extra_value.bvh", hierarchy + "0 0 0 0 0 0 0 0 0 1\n1 0 0 10 0 0 0 20 0\n");
    for (const char* command : {"info", "sample", "build"}) {
        INFO(command);
        std::vector<std::string> args = {command, extra};
        if (std::string(command) == "sample") args.insert(args.end(), {"--times", "0", "--device", "cpu", "--csv", "-"});
        if (std::string(command) == "build") args.insert(args.end(), {"-o", (scratch() / "extra.qvk").string()});
        require_usage_error(run_cli(args), extra, "line 19 (frame 0) has 10 values, but the CHANNELS declare 9");
    }
    // "nan" in frame 1 (line 20), Chest's Yrotation (the 8th value).
    const std::string nan = write("nan.bvh", hierarchy + "0 0 0 0 0 0 0 0 0\n1 0 0 10 0 0 0 nan 0\n");
    require_usage_error(run_cli({"info", nan}), nan, "line 20: frame 1 value 7 'nan' is not a finite number");
    require_usage_error(run_cli({"sample", nan, "--times", "0", "--device", "cpu", "--csv", "-"}), nan, "'nan' is not a finite number");

    QUATVK_REQUIRE_ASSIMP_MODELS();
    // The first 40% of a binary FBX: assimp's own error, quoted.
    const std::string fbx = read_file(kModels / "FBX/huesitos.fbx");
    REQUIRE(fbx.size() > 1000);
    const std::string truncated = write("huesitos_40.fbx", fbx.substr(0, fbx.size() * 2 / 5));
    require_usage_error(run_cli({"info", truncated}), truncated, "assimp cannot read it: FBX-");
    require_usage_error(run_cli({"skin", truncated, "--time", "0", "--device", "cpu", "--csv", "-"}), truncated, "assimp cannot read it");
}

TEST_CASE("quatvk build of a model without animations (OBJ/box.obj): exit 2, the file has no animations", "[cli][assimp]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
    const std::string box = (kModels / "OBJ/box.obj").string();
    // assimp reads it: info shows it.
    const CliRun i = run_cli({"info", box});
    INFO("info stderr: " << i.err);
    REQUIRE(i.exit_code == 0);
    CHECK(has_line(i.out, "format: Wavefront Object Importer (through assimp)"));
    CHECK(has_line(i.out, "animations: 0"));
    const std::string qvk = (scratch() / "box.qvk").string();
    require_usage_error(run_cli({"build", box, "-o", qvk}), box, "the file has no animations");
    CHECK_FALSE(std::filesystem::exists(qvk));
    require_usage_error(run_cli({"sample", box, "--times", "0", "--device", "cpu", "--csv", "-"}), box, "the file has no animations");
}

#include <stb_image.h>

namespace {

// The pixels a render drew: anything but the background (0.96, 0.96, 0.94) in 8 bits, as
// test_cli_render.cpp reads them.
std::vector<bool> drawn_pixels(const std::filesystem::path& png, int& width, int& height) {
    int channels = 0;
    unsigned char* data = stbi_load(png.string().c_str(), &width, &height, &channels, 4);
    REQUIRE(data);
    std::vector<bool> drawn(std::size_t(width) * std::size_t(height));
    for (std::size_t i = 0; i < drawn.size(); ++i) {
        const unsigned char* p = data + 4 * i;
        drawn[i] = std::abs(p[0] - 245) > 6 || std::abs(p[1] - 245) > 6 || std::abs(p[2] - 240) > 6;
    }
    stbi_image_free(data);
    return drawn;
}

}  // namespace

TEST_CASE("cli render: an FBX and a .x file drawn straight from the file as from their assimp export to glb",
          "[cli][assimp][render]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
#ifdef QUATVK_TEST_HAVE_ASSIMP
    const std::string assimp_program = QUATVK_ASSIMP_PROGRAM;
#else
    const std::string assimp_program;
#endif
    if (assimp_program.empty()) {
        WARN("SKIPPED: the assimp program is absent (install Debian's assimp-utils)");
        return;
    }
    QUATVK_REQUIRE_DEVICE();
    // The renderer frames the joints' box, so FBX's root transform (cm to m) changes nothing on
    // the picture: the two routes must draw the same skinned mesh and bones, up to edge pixels.
    for (const auto& [file, time] : {std::pair<std::string, const char*>{"FBX/huesitos.fbx", "0.6"}, {"X/BCN_Epileptic.X", "1.2"}}) {
        const std::filesystem::path model = kModels / file, glb = scratch() / (model.stem().string() + "_export.glb");
        INFO(file);
        const CliRun exported = run_cli({"export", model.string(), glb.string()}, {}, assimp_program);
        REQUIRE(exported.exit_code == 0);
        const auto direct_png = scratch() / (model.stem().string() + "_direct.png");
        const auto glb_png = scratch() / (model.stem().string() + "_glb.png");
        for (const auto& [in, out] : {std::pair{model.string(), direct_png}, {glb.string(), glb_png}}) {
            const CliRun r = run_cli({"render", in, "--time", time, "--size", "240x240", "--no-labels", "-o", out.string()},
                                     {"QUATVK_VALIDATION=1"});
            INFO(r.err);
            REQUIRE(r.exit_code == 0);
            CHECK(r.err.empty());
        }
        int w1 = 0, h1 = 0, w2 = 0, h2 = 0;
        const std::vector<bool> a = drawn_pixels(direct_png, w1, h1), b = drawn_pixels(glb_png, w2, h2);
        REQUIRE((w1 == w2 && h1 == h2));
        std::size_t drawn = 0, differ = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
            drawn += a[i];
            differ += a[i] != b[i];
        }
        INFO("drawn " << drawn << ", differing " << differ);
        CHECK(drawn > a.size() / 50);    // the model covers more than 2 % of the picture
        CHECK(differ * 100 <= drawn);    // and both routes draw the same pixels, but for 1 % at the edges
    }
}

// Compact keys on real motion capture (issue 27): a BVH file has no unit, so --compress needs
// --unit; the measured error the command prints stays within the bound; the .qvk reads back with
// its key format, and the GPU samples it as the CPU reference of what it holds (anim::decode).
TEST_CASE("cli build --compress on CMU motion capture: within the bound, info, sample and crowd --set verified",
          "[cli][assimp][compact]") {
    QUATVK_REQUIRE_ASSIMP_MODELS();
    const std::string bvh = (kModels / "BVH" / "01_01.bvh").string();
    const std::string qvk = (scratch() / "01_01_compact.qvk").string();
    const CliRun no_unit = run_cli({"build", bvh, "-o", qvk, "--compress"});
    CHECK(no_unit.exit_code == 2);
    CHECK(no_unit.err_lines() == 1);
    CHECK_THAT(no_unit.err, Catch::Matchers::Contains("--unit"));
    const CliRun r = run_cli({"build", bvh, "-o", qvk, "--compress", "--unit", "0.0564"});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    const std::size_t at = r.out.find("error max ");
    REQUIRE(at != std::string::npos);
    CHECK_THAT(r.out, Catch::Matchers::Contains(": compact, 2752 samples at 120 Hz"));
    const double max_error = std::strtod(r.out.c_str() + at + std::strlen("error max "), nullptr);
    CHECK(max_error > 0);
    CHECK(max_error <= 1e-4 / 0.0564);  // 0.01 cm in CMU units
    const CliRun info = run_cli({"info", qvk});
    REQUIRE(info.exit_code == 0);
    CHECK_THAT(info.out, Catch::Matchers::Contains("compact keys"));
    QUATVK_REQUIRE_DEVICE();
    const CliRun crowd = run_cli({"crowd", "--set", qvk, "--instances", "40", "--calls", "2", "--verify"}, {"QUATVK_VALIDATION=1"});
    INFO(crowd.out << crowd.err);
    CHECK(crowd.exit_code == 0);
    CHECK(crowd.err.empty());
    CHECK_THAT(crowd.out, Catch::Matchers::Contains("within tolerance"));
    // sample: the GPU against the CPU reference of the built set, rotation by rotation.
    const std::string times = "0,3.3,7.77,12.01,22.9";
    const CliRun gpu = run_cli({"sample", qvk, "--times", times, "--csv", "-"});
    const CliRun cpu = run_cli({"sample", qvk, "--times", times, "--device", "cpu", "--csv", "-"});
    REQUIRE(gpu.exit_code == 0);
    REQUIRE(cpu.exit_code == 0);
    const auto g = lines(gpu.out), c = lines(cpu.out);
    REQUIRE(g.size() == c.size());
    REQUIRE(g.size() > 100);
    double worst = 0;
    for (std::size_t i = 1; i < g.size(); ++i) {
        const auto a = fields(g[i]), b = fields(c[i]);
        REQUIRE(a.size() == 7);
        REQUIRE(b.size() == 7);
        const glm::dquat qa(std::stod(a[6]), std::stod(a[3]), std::stod(a[4]), std::stod(a[5]));
        const glm::dquat qb(std::stod(b[6]), std::stod(b[3]), std::stod(b[4]), std::stod(b[5]));
        worst = std::max(worst, quatvk::angle_between(qa, qb));
    }
    CHECK(worst <= quatvk::check::pose_bounds.angle);  // the pose tolerance (docs/accuracy.md)
}
