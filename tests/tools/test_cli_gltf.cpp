// `quatvk sample` and `quatvk info`, run as a process: output format, --csv - and files, and the
// error policy (bad input: exit 2 and one line on stderr). Uses small glTF files written here;
// the shared sample models add an end-to-end check against reference_rotations.csv when present.
#include "device_skip.hpp"
#include "import/gltf_writer.hpp"
#include "import/gltfpack_files.hpp"
#include "tools/run_cli.hpp"

#include <quatvk/anim_build.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <sstream>

using quatvk::test::GltfWriter;
using quatvk::test::temp_dir;

namespace {

using CliResult = quatvk::clitest::CliRun;

std::string slurp(const std::filesystem::path& p) { return quatvk::clitest::read_file(p); }

CliResult run_quatvk(const std::vector<std::string>& args) { return quatvk::clitest::run_cli(args); }

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l)) out.push_back(l);
    return out;
}

std::vector<double> fields(const std::string& line) {
    std::vector<double> out;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) out.push_back(std::strtod(f.c_str(), nullptr));
    return out;
}

// Two nodes (root 0 → child 1); animation 0: node 1 turns 90° about z from 0.5 s to 1.5 s
// (channel 1; channel 0 moves node 0), animation 1: a STEP rotation of node 0 (channel 0).
std::string test_file() {
    GltfWriter w;
    w.add_node({{"name", "root"}, {"children", {1}}});
    w.add_node({{"name", "child"}, {"translation", {0, 1, 0}}});
    int t = w.add_floats({0.5f, 1.5f}, "SCALAR");
    const float s = std::sqrt(0.5f);
    int r = w.add_floats({0, 0, 0, 1, 0, 0, s, s}, "VEC4");
    int tr = w.add_floats({0, 0, 0, 2, 0, 0}, "VEC3");
    w.add_animation({{0, "translation", t, tr}, {1, "rotation", t, r}}, "turn");
    w.add_animation({{0, "rotation", t, r, "STEP"}}, "step");
    return w.write_glb("cli.glb");
}

// Bad input: exit 2, nothing on stdout, exactly one line on stderr starting "quatvk: ".
void require_usage_error(const CliResult& r, const std::string& problem) {
    INFO("stderr: " << r.err << "stdout: " << r.out);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    auto l = lines(r.err);
    REQUIRE(l.size() == 1);
    CHECK(l[0].rfind("quatvk: ", 0) == 0);
    CHECK(l[0].find(problem) != std::string::npos);
}

}  // namespace

TEST_CASE("quatvk sample: rotation rows per channel and time, clamped times, --csv -") {
    std::string file = test_file();
    CliResult r = run_quatvk({"sample", file, "--times", "0,1,1.5,7", "--device", "cpu", "--csv", "-"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    auto l = lines(r.out);
    REQUIRE(l.size() == 5);
    CHECK(l[0] == "animation,channel,node,time,x,y,z,w");
    CHECK(l[1] == "0,1,1,0.5,0,0,0,1");  // t = 0 is clamped to the clip's start, 0.5 s
    auto mid = fields(l[2]);
    REQUIRE(mid.size() == 8);
    CHECK(mid[3] == 1.0);
    CHECK(std::abs(mid[6]) == Approx(std::sin(M_PI / 8)).margin(1e-6));
    CHECK(std::abs(mid[7]) == Approx(std::cos(M_PI / 8)).margin(1e-6));
    CHECK(l[3].rfind("0,1,1,1.5,", 0) == 0);
    CHECK(l[4].rfind("0,1,1,1.5,", 0) == 0);  // 7 s clamped to the end

    CliResult step = run_quatvk({"sample", file, "--animation", "1", "--times", "0.9", "--device", "cpu", "--csv", "-"});
    REQUIRE(step.exit_code == 0);
    CHECK(lines(step.out) == std::vector<std::string>{"animation,channel,node,time,x,y,z,w", "1,0,0,0.9,0,0,0,1"});
}

TEST_CASE("quatvk sample --model-space: each node's 3x4 model matrix, to a file") {
    std::string file = test_file();
    auto csv = (temp_dir() / "model.csv").string();
    CliResult r = run_quatvk({"sample", file, "--times", "1.5", "--model-space", "--device", "cpu", "--csv", csv});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.empty());
    auto l = lines(slurp(csv));
    REQUIRE(l.size() == 3);
    CHECK(l[0] == "animation,node,time,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23");
    // Node 0 moved to x = 2; node 1 at (2, 1, 0), turned 90° about z.
    auto root = fields(l[1]);
    REQUIRE(root.size() == 15);
    CHECK(root[1] == 0);
    CHECK(root[6] == Approx(2));
    auto child = fields(l[2]);
    REQUIRE(child.size() == 15);
    CHECK(child[1] == 1);
    CHECK(child[6] == Approx(2));
    CHECK(child[10] == Approx(1));
    CHECK(child[3] == Approx(0).margin(1e-6));   // m00 = cos 90°
    CHECK(child[4] == Approx(-1).margin(1e-6));  // m01 = −sin 90°
    CHECK(child[7] == Approx(1).margin(1e-6));   // m10 = sin 90°
}

TEST_CASE("quatvk info: animations, channels, interpolation, keys, joints, depth, durations") {
    CliResult r = run_quatvk({"info", test_file()});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    auto l = lines(r.out);
    REQUIRE(l.size() == 7);
    CHECK(l[1] == "joints: 2 (all nodes), roots 1, depth 2, skins 0");
    CHECK(l[2] == "animations: 2");
    CHECK(l[3] ==
          "  0 'turn': 2 channels (rotation 1, translation 1, scale 0); LINEAR 2; keys 2; 0.5-1.5 s (duration 1 s)");
    CHECK(l[4] ==
          "  1 'step': 1 channels (rotation 1, translation 0, scale 0); STEP 1; keys 2; 0.5-1.5 s (duration 1 s)");
    CHECK(l[5] == "extensions: required none; used none");
    CHECK(l[6] == "encodings: quantized none; sparse accessors 0; meshopt-compressed bufferViews none");
}

TEST_CASE("quatvk sample and info: bad input exits 2 with one line on stderr") {
    std::string file = test_file();
    auto missing = (temp_dir() / "nope.glb").string();
    require_usage_error(run_quatvk({"info", missing}), missing + ": cannot open file");
    require_usage_error(run_quatvk({"sample", missing, "--times", "0", "--csv", "-"}), missing);
    require_usage_error(run_quatvk({"sample", file, "--times", "0,abc", "--csv", "-"}), "--times: argument 2 'abc' is not a number");
    require_usage_error(run_quatvk({"sample", file, "--times", "0,nan", "--csv", "-"}), "--times: argument 2 is NaN");
    require_usage_error(run_quatvk({"sample", file, "--times", "", "--csv", "-"}), "--times");
    require_usage_error(run_quatvk({"sample", file, "--times", "0", "--animation", "2", "--csv", "-"}),
                        "--animation 2: " + file + " has 2 animation(s)");
    require_usage_error(run_quatvk({"sample", file, "--times", "0", "--device", "tpu", "--csv", "-"}),
                        "unknown device 'tpu'");
    require_usage_error(run_quatvk({"sample", file, "--csv", "-"}), "--times");
    require_usage_error(run_quatvk({"sample", file, "--times", "0"}), "--csv");
    require_usage_error(run_quatvk({"sample", file, "--times", "0", "--device", "cpu", "--csv",
                                    (temp_dir() / "no/such/dir.csv").string()}),
                        "cannot open for writing");

    GltfWriter bad;
    bad.add_node({{"children", {0}}});
    std::string cyc = bad.write_gltf("cli_cycle.gltf");
    require_usage_error(run_quatvk({"info", cyc}), cyc + ": cycle in the node hierarchy");
    require_usage_error(run_quatvk({"sample", cyc, "--times", "0", "--csv", "-"}), cyc + ": cycle");

    GltfWriter none;
    none.add_node();
    std::string still = none.write_gltf("cli_still.gltf");
    require_usage_error(run_quatvk({"sample", still, "--times", "0", "--csv", "-"}), "has no animations");
}

TEST_CASE("quatvk sample (cpu and gpu) on the shared BoxAnimated and CesiumMan matches reference_rotations.csv") {
    const auto shared = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf";
    if (!std::filesystem::is_directory(shared)) {
        WARN("skipped: " << shared.string() << " is absent");
        return;
    }
    for (const std::string device : {"cpu", "gpu"})
    for (const char* model : {"BoxAnimated", "CesiumMan"}) {
        INFO(model << " --device " << device);
        if (device == "gpu") QUATVK_REQUIRE_DEVICE();
        auto ref = lines(slurp(shared / model / "reference_rotations.csv"));
        REQUIRE(ref.size() > 1);
        // The 7th time of each channel is its last key; in these two models it is the clip end.
        auto last = fields(ref[7]);
        std::string times = "0,0.1,0.37,0.5,1.0,1.733," + std::to_string(last[3]);
        CliResult r = run_quatvk({"sample", (shared / model / (std::string(model) + ".glb")).string(), "--times", times,
                                  "--device", device, "--csv", "-"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        auto got = lines(r.out);
        REQUIRE(got.size() == ref.size());
        CHECK(got[0] == ref[0]);
        for (std::size_t i = 1; i < ref.size(); ++i) {
            auto a = fields(got[i]), b = fields(ref[i]);
            REQUIRE(a.size() == 8);
            for (int k = 0; k < 3; ++k) CHECK(a[std::size_t(k)] == b[std::size_t(k)]);
            CHECK(float(a[3]) == Approx(float(b[3])).epsilon(1e-6));
            double dot = a[4] * b[4] + a[5] * b[5] + a[6] * b[6] + a[7] * b[7];
            double s = dot < 0 ? -1 : 1;
            for (int k = 4; k < 8; ++k) CHECK(std::abs(s * a[std::size_t(k)] - b[std::size_t(k)]) < 2e-6);
        }
    }
}

TEST_CASE("quatvk sample --weights: bad combinations exit 2 with one line") {
    const std::string file = test_file();
    require_usage_error(run_quatvk({"sample", file, "--times", "0", "--weights", "--model-space", "--csv", "-"}),
                        "--weights and --model-space: choose one output");
    // A file without morph targets: the header only.
    CliResult r = run_quatvk({"sample", file, "--times", "0", "--weights", "--csv", "-", "--device", "cpu"});
    CHECK(r.exit_code == 0);
    CHECK(r.out == "animation,channel,node,time\n");
}

// The weights within 1e-6 of the float64 reference (the import tests measure 1.3e-7 at most).
TEST_CASE("quatvk sample --weights (cpu and gpu) on the shared morph models matches reference_weights.csv") {
    const auto shared = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf";
    if (!std::filesystem::is_directory(shared)) {
        WARN("skipped: " << shared.string() << " is absent");
        return;
    }
    for (const std::string device : {"cpu", "gpu"})
    for (const auto& [model, file] : {std::pair{"AnimatedMorphCube", "AnimatedMorphCube.glb"},
                                      std::pair{"SimpleMorph", "SimpleMorph.gltf"},
                                      std::pair{"MorphStressTest", "MorphStressTest.glb"}}) {
        if (device == "gpu") QUATVK_REQUIRE_DEVICE();
        auto ref = lines(slurp(shared / model / "reference_weights.csv"));
        REQUIRE(ref.size() > 1);
        // Seven rows per channel (one channel per animation here), the seventh at its last key.
        for (std::size_t first = 1; first + 6 < ref.size(); first += 7) {
            const auto last = fields(ref[first + 6]);
            const std::string animation = std::to_string(int(last[0]));
            std::ostringstream times;
            times << "0,0.1,0.37,0.5,1.0,1.733," << std::setprecision(9) << last[3];
            CliResult r = run_quatvk({"sample", (shared / model / file).string(), "--animation", animation, "--weights",
                                      "--times", times.str(), "--device", device, "--csv", "-"});
            INFO(model << " animation " << animation << " --device " << device << ": " << r.err);
            REQUIRE(r.exit_code == 0);
            auto got = lines(r.out);
            REQUIRE(got.size() == 8);
            CHECK(got[0] == ref[0]);
            for (std::size_t i = 1; i < 8; ++i) {
                auto a = fields(got[i]), b = fields(ref[first + i - 1]);
                REQUIRE(a.size() == b.size());
                for (int k = 0; k < 3; ++k) CHECK(a[std::size_t(k)] == b[std::size_t(k)]);
                CHECK(a[3] == Approx(b[3]).epsilon(1e-6));
                for (std::size_t k = 4; k < a.size(); ++k) CHECK(std::abs(a[k] - b[k]) <= 1e-6);
            }
        }
    }
}

TEST_CASE("quatvk sample --device gpu agrees with --device cpu (rotations and model-space matrices)") {
    QUATVK_REQUIRE_DEVICE();
    std::string file = test_file();
    for (bool model : {false, true}) {
        std::vector<std::string> args = {"sample", file, "--times", "0,0.7,1,1.2,9", "--csv", "-"};
        if (model) args.push_back("--model-space");
        auto gpu_args = args, cpu_args = args;
        gpu_args.insert(gpu_args.end(), {"--device", "gpu"});
        cpu_args.insert(cpu_args.end(), {"--device", "cpu"});
        CliResult g = run_quatvk(gpu_args), c = run_quatvk(cpu_args);
        INFO("gpu stderr: " << g.err << " cpu stderr: " << c.err);
        REQUIRE(g.exit_code == 0);
        REQUIRE(c.exit_code == 0);
        CHECK(g.err.empty());
        auto gl = lines(g.out), cl = lines(c.out);
        REQUIRE(gl.size() == cl.size());
        REQUIRE(gl.size() == (model ? 11u : 6u));
        CHECK(gl[0] == cl[0]);
        const std::size_t key = model ? 3 : 4;  // leading index/time columns
        for (std::size_t i = 1; i < gl.size(); ++i) {
            auto a = fields(gl[i]), b = fields(cl[i]);
            REQUIRE(a.size() == b.size());
            for (std::size_t k = 0; k < key; ++k) CHECK(a[k] == b[k]);
            double dot = 0;
            for (std::size_t k = key; k < a.size(); ++k) dot += a[k] * b[k];
            double s = model || dot >= 0 ? 1 : -1;
            for (std::size_t k = key; k < a.size(); ++k) CHECK(std::abs(s * a[k] - b[k]) < 1e-5);
        }
    }
}

TEST_CASE("quatvk build writes a .qvk that info and sample read, and sample gives the glTF file's results") {
    const std::string file = test_file();
    const std::string qvk = (temp_dir() / "cli.qvk").string();
    CliResult b = run_quatvk({"build", file, "-o", qvk});
    INFO(b.err);
    REQUIRE(b.exit_code == 0);
    CHECK(b.out.find("wrote " + qvk + ": 1 skeleton, 2 joints, 2 clip(s)") != std::string::npos);

    CliResult i = run_quatvk({"info", qvk});
    REQUIRE(i.exit_code == 0);
    CHECK(i.out.find("built animation set (format " + std::to_string(quatvk::anim::gpu_animation_format_version) + ")") !=
          std::string::npos);
    CHECK(i.out.find("0: 2 joints, depth 2") != std::string::npos);
    CHECK(i.out.find("0: tracks (rotation 1, translation 1, scale 0), grid (one key-time array); 0.5-1.5 s") !=
          std::string::npos);
    CHECK(i.out.find("1: tracks (rotation 1, translation 0, scale 0); 0.5-1.5 s") != std::string::npos);

    QUATVK_REQUIRE_DEVICE();  // sampling a built set runs on the GPU
    // Nodes of this file are joints in the same order, so rows line up one to one.
    for (bool model : {false, true}) {
        std::vector<std::string> args = {"--times", "0,0.7,1,1.2,9", "--csv", "-"};
        if (model) args.push_back("--model-space");
        auto from_qvk = args, from_gltf = args;
        from_qvk.insert(from_qvk.begin(), {"sample", qvk});
        from_gltf.insert(from_gltf.begin(), {"sample", file});
        CliResult q = run_quatvk(from_qvk), g = run_quatvk(from_gltf);
        INFO("qvk: " << q.err << " gltf: " << g.err);
        REQUIRE(q.exit_code == 0);
        REQUIRE(g.exit_code == 0);
        const auto ql = lines(q.out), gl = lines(g.out);
        REQUIRE(ql.size() == gl.size());
        CHECK(ql[0] == (model ? "animation,joint,time,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23"
                              : "animation,joint,time,x,y,z,w"));
        for (std::size_t k = 1; k < ql.size(); ++k) {
            const auto a = fields(ql[k]), c = fields(gl[k]);
            // (glTF rotation rows have a channel column before the node.)
            const std::size_t skip = model ? 0 : 1;
            REQUIRE(a.size() + skip == c.size());
            CHECK(a[1] == c[1 + skip]);  // joint = node
            for (std::size_t f = 2; f < a.size(); ++f) CHECK(a[f] == c[f + skip]);  // the same GPU bits
        }
    }
}

TEST_CASE("quatvk build, info and sample: bad or damaged files exit 2 with one line") {
    const std::string file = test_file();
    const std::string qvk = (temp_dir() / "cli_bad.qvk").string();
    REQUIRE(run_quatvk({"build", file, "-o", qvk}).exit_code == 0);
    require_usage_error(run_quatvk({"sample", qvk, "--times", "0", "--device", "tpu", "--csv", "-"}), "tpu");
    require_usage_error(run_quatvk({"build", file, "-o", qvk, "--error", "0.001"}), "--error, --shell and --unit go with --compress");
    require_usage_error(run_quatvk({"sample", qvk, "--times", "0", "--animation", "5", "--csv", "-"}),
                        "has 2 clip(s)");
    std::string bytes = slurp(qvk);
    bytes[bytes.size() - 3] ^= 0x01;
    const std::string damaged = (temp_dir() / "cli_damaged.qvk").string();
    std::ofstream(damaged, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    require_usage_error(run_quatvk({"info", damaged}), damaged + ": corrupt (checksum mismatch)");
    require_usage_error(run_quatvk({"sample", damaged, "--times", "0", "--csv", "-"}), "checksum mismatch");
    require_usage_error(run_quatvk({"build", file, "-o", (temp_dir() / "no/such/dir.qvk").string()}),
                        "cannot open for writing");
    require_usage_error(run_quatvk({"build", (temp_dir() / "nope.glb").string(), "-o", qvk}), "cannot open file");
    GltfWriter none;
    none.add_node();
    require_usage_error(run_quatvk({"build", none.write_gltf("cli_build_still.gltf"), "-o", qvk}), "has no animations");
}

TEST_CASE("error messages are printable: bytes from a file escaped, long messages cut") {
    // A JSON string with bytes that are not UTF-8: tinygltf's message quotes them.
    const auto file = temp_dir() / "not_utf8.gltf";
    std::ofstream(file, std::ios::binary) << "{\"asset\":{\"version\":\"2.0\"}, \"x\": \"\xee\x80\"}";
    const CliResult r = run_quatvk({"info", file.string()});
    INFO(r.err);
    CHECK(r.exit_code == 2);
    REQUIRE(lines(r.err).size() == 1);
    CHECK(r.err.find("\\xee\\x80") != std::string::npos);  // escaped, as text
    for (unsigned char c : r.err) CHECK((c == '\n' || (c >= 0x20 && c < 0x7f)));  // nothing raw reaches the terminal
    // A message over 400 characters (a long file name) is cut.
    const std::string long_name = (temp_dir() / std::string(600, 'a')).string() + ".glb";
    const CliResult l = run_quatvk({"info", long_name});
    CHECK(l.exit_code == 2);
    REQUIRE(lines(l.err).size() == 1);
    CHECK(lines(l.err)[0].size() <= 420);
    CHECK(lines(l.err)[0].find("...") != std::string::npos);
}

TEST_CASE("quatvk info, sample and build on gltfpack's files: encodings shown, -c samples row for row as the uncompressed file") {
    const std::string plain = quatvk::test::gltfpack_file("CesiumMan", "default");
    const std::string compressed = quatvk::test::gltfpack_file("CesiumMan", "c");
    const std::string filtered = quatvk::test::gltfpack_file("CesiumMan", "cc");
    if (plain.empty() || compressed.empty() || filtered.empty()) return;
    {
        const CliResult r = run_quatvk({"info", filtered});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.out.find("extensions: required KHR_mesh_quantization, EXT_meshopt_compression;") != std::string::npos);
        CHECK(r.out.find("POSITION UNSIGNED_SHORT (1)") != std::string::npos);
        CHECK(r.out.find("rotation output normalized SHORT (19)") != std::string::npos);
        CHECK(r.out.find("ATTRIBUTES QUATERNION (1)") != std::string::npos);
        CHECK(r.out.find("meshes: 1 primitive(s), 1 skinned, 0 with morph targets (3273 vertices, 4672 triangles)") != std::string::npos);
    }
    const std::string times = "0,0.1,0.37,0.5,1.0,1.733,2.0";
    for (const char* device : {"cpu", "gpu"}) {
        if (std::string(device) == "gpu" && !!quatvk::test::no_vulkan_device()) continue;
        for (const char* space : {"", "--model-space"}) {
            INFO(device << " " << space);
            std::vector<std::string> out;
            for (const std::string& file : {plain, compressed}) {
                std::vector<std::string> args = {"sample", file, "--times", times, "--device", device, "--csv", "-"};
                if (*space) args.push_back(space);
                const CliResult r = run_quatvk(args);
                INFO(r.err);
                REQUIRE(r.exit_code == 0);
                out.push_back(r.out);
            }
            CHECK(lines(out[0]).size() > 100);
            CHECK(out[0] == out[1]);  // bit for bit: the shortest text of each float is the same
        }
    }
    // It builds into a .qvk set as any file does.
    const auto qvk = temp_dir() / "cesium_cc.qvk";
    const CliResult b = run_quatvk({"build", filtered, "-o", qvk.string()});
    INFO(b.err);
    CHECK(b.exit_code == 0);
    CHECK(b.out.find("1 skeleton, 23 joints, 1 clip(s)") != std::string::npos);
}
