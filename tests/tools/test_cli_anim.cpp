// quatvk crowd, run as a process (tests/tools/run_cli.hpp): text and JSON output, --verify,
// --device cpu, the hierarchy schemes, and bad input (exit 2, one line on stderr).
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <quatvk/compare.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using quatvk::clitest::run_cli;
using Catch::Matchers::Contains;
using quatvk::check::crowd_bounds;  // the bounds of crowd --verify

TEST_CASE("cli crowd --verify --json on a small crowd", "[cli][anim]") {
    QUATVK_REQUIRE_DEVICE();
    const auto r = run_cli({"crowd", "--instances", "50", "--joints", "20", "--calls", "3", "--verify", "--json"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["instances"] == 50);
    CHECK(j["joints"] == 20);
    CHECK(j["device"] == "gpu");
    CHECK(j["joints_per_second"].get<double>() > 0);
    CHECK(j["within_tolerance"] == true);
    CHECK(j["max_angle_vs_cpu"].get<double>() <= crowd_bounds.angle);  // the --verify tolerance
    CHECK(j["max_translation_vs_cpu"].get<double>() < 1e-4);
    CHECK(j["scheme"] == "serial");
}

TEST_CASE("cli crowd text output names the call rate and the comparison", "[cli][anim]") {
    QUATVK_REQUIRE_DEVICE();
    const auto r = run_cli({"crowd", "--instances", "20", "--joints", "10", "--calls", "2", "--verify"});
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Contains("joints per second:") && Contains("within tolerance") && Contains("20 instances x 10 joints"));
}

TEST_CASE("cli crowd: every scheme, the CPU device, random skeletons", "[cli][anim]") {
    const auto c = run_cli({"crowd", "--instances", "5", "--joints", "8", "--calls", "2", "--device", "cpu", "--json"});
    REQUIRE(c.exit_code == 0);
    const auto j = nlohmann::json::parse(c.out);
    CHECK(j["device"] == "cpu");
    CHECK_FALSE(j.contains("within_tolerance"));
    QUATVK_REQUIRE_DEVICE();  // the rest runs on the GPU
    for (const char* scheme : {"serial", "levels", "dispatch-per-level"}) {
        const auto r = run_cli({"crowd", "--instances", "9", "--joints", "33", "--calls", "2", "--scheme", scheme,
                                "--shape", "random", "--local", "--verify", "--json"});
        REQUIRE(r.exit_code == 0);
        const auto g = nlohmann::json::parse(r.out);
        CHECK(g["scheme"] == scheme);
        CHECK(g["within_tolerance"] == true);
    }
}

TEST_CASE("cli crowd --blend K --additive: the stages beside the plain path, verified", "[cli][anim]") {
    QUATVK_REQUIRE_DEVICE();
    const auto r = run_cli({"crowd", "--instances", "30", "--joints", "12", "--calls", "2", "--blend", "3", "--additive",
                            "--verify", "--json"}, {"QUATVK_VALIDATION=1"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["blend"] == 3);
    CHECK(j["additive"] == true);
    CHECK(j["blended_joints_per_second"].get<double>() > 0);
    CHECK(j["joints_per_second"].get<double>() > 0);
    CHECK(j["within_tolerance"] == true);
    CHECK(j["max_angle_vs_cpu"].get<double>() <= crowd_bounds.angle);
    const auto text = run_cli({"crowd", "--instances", "10", "--joints", "5", "--calls", "2", "--blend", "2", "--verify"});
    REQUIRE(text.exit_code == 0);
    CHECK_THAT(text.out, Contains("blended (stages: sample 2 clip(s) per instance") && Contains("blended: GPU vs CPU"));
}

TEST_CASE("cli crowd --keys quantized --trs: key bytes and the error quantized keys add, within their bound",
          "[cli][anim][quantize]") {
    QUATVK_REQUIRE_DEVICE();
    const auto f = run_cli({"crowd", "--instances", "40", "--joints", "16", "--calls", "2", "--trs", "--verify", "--json"});
    REQUIRE(f.exit_code == 0);
    const auto fj = nlohmann::json::parse(f.out);
    CHECK(fj["keys"] == "float");
    CHECK(fj["trs"] == true);
    CHECK(fj["key_count"] == 4 * 16 * 3 * 61);  // 4 clips, 16 joints × 3 tracks, 61 keys
    CHECK(fj["max_angle_vs_cpu"].get<double>() <= crowd_bounds.angle);
    const auto r = run_cli({"crowd", "--instances", "40", "--joints", "16", "--calls", "2", "--trs", "--keys", "quantized",
                            "--verify", "--json"}, {"QUATVK_VALIDATION=1"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["keys"] == "quantized");
    CHECK(j["within_tolerance"] == true);
    // The angle the 48-bit keys add (src/anim/quantize.hpp: ≤ 1.5e-4 rad), and fewer key bytes.
    CHECK(j["max_angle_vs_cpu"].get<double>() > crowd_bounds.angle);
    CHECK(j["max_angle_vs_cpu"].get<double>() <= quatvk::check::quantized_bounds(0).angle);
    CHECK(j["key_bytes"].get<double>() < 0.45 * j["key_bytes_float"].get<double>());
    CHECK(j["key_bytes_float"] == fj["key_bytes"]);
    const auto text = run_cli({"crowd", "--instances", "10", "--joints", "5", "--calls", "2", "--keys", "quantized-rotations",
                               "--verify"});
    REQUIRE(text.exit_code == 0);
    CHECK_THAT(text.out, Contains("keys: quantized-rotations (a rotation key 6 bytes, a translation or scale key 16)") &&
                             Contains("within tolerance"));
}

TEST_CASE("cli crowd rejects bad input with exit 2 and one line", "[cli][anim]") {
    const std::vector<std::vector<std::string>> bad = {
        {"crowd", "--instances", "0"},
        {"crowd", "--instances", "-3"},
        {"crowd", "--joints", "0"},
        {"crowd", "--joints", "100000"},
        {"crowd", "--keys-per-second", "0"},
        {"crowd", "--keys-per-second", "nan"},
        {"crowd", "--keys-per-second", "abc"},
        {"crowd", "--device", "tpu"},
        {"crowd", "--scheme", "magic"},
        {"crowd", "--instances", "100000000", "--joints", "64"},
        {"crowd", "--calls", "0"},
        {"crowd", "--blend", "9"},
        {"crowd", "--blend", "-1"},
        {"crowd", "--additive", "--calls", "2"},
        {"crowd", "--blend", "2", "--device", "cpu"},
        {"crowd", "--keys", "half"},
        {"crowd", "--keys", "quantized", "--device", "cpu"},
    };
    for (const auto& args : bad) {
        const auto r = run_cli(args);
        INFO(args[1] << " " << args[2]);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK_THAT(r.err, Contains("quatvk: "));
        CHECK(r.out.empty());
    }
}

// Compact keys on the generated crowd (issue 27): verified against the CPU reference of what the
// set holds, and within the requested bound of the float clips in the virtual-vertex metric.
TEST_CASE("cli crowd --compress: verified, and within the bound of the float clips", "[cli][anim][compact]") {
    QUATVK_REQUIRE_DEVICE();
    const auto r = run_cli({"crowd", "--instances", "60", "--calls", "2", "--compress", "--verify", "--json"}, {"QUATVK_VALIDATION=1"});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["compact"] == true);
    CHECK(j["within_tolerance"] == true);
    CHECK(j["max_angle_vs_cpu"].get<double>() <= crowd_bounds.angle);
    CHECK(j["virtual_vertex_vs_float"]["max"].get<double>() <= 1e-4);  // CompressOptions' default bound, meters
    CHECK(j["virtual_vertex_vs_float"]["max"].get<double>() > 0);
    CHECK(j["key_bytes"].get<double>() * 5 < j["key_bytes_float"].get<double>());
}

TEST_CASE("cli crowd --set and --compress: bad input, one line and exit 2", "[cli][anim][compact]") {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"crowd", "--compress", "--error", "-1"},
             {"crowd", "--compress", "--shell", "0"},
             {"crowd", "--compress", "--error", "nan"},
             {"crowd", "--error", "0.001"},
             {"crowd", "--compress", "--keys", "quantized"},
             {"crowd", "--set", "missing.qvk"},
             {"crowd", "--set", "missing.glb", "--blend", "2"}}) {
        const auto r = run_cli(args);
        INFO(args.back() << ": " << r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
    }
}
