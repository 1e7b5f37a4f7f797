// quatvk bench, run as a process (tests/tools/run_cli.hpp): a small run (N = 1000, a crowd of 8)
// checked for what users read off it — the JSON's shape in Google Benchmark's format, every row's
// error within the engine's stated tolerance, the charts — and its refusals. Speed is not
// asserted: that is the benchmark's own output.
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <set>

using quatvk::clitest::read_file;
using quatvk::clitest::run_cli;

TEST_CASE("cli bench: a small run writes the table, Google Benchmark JSON and SVG charts", "[cli][bench]") {
    QUATVK_REQUIRE_DEVICE();
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("quatvk_bench_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    const std::string json_file = (dir / "bench.json").string();
    std::filesystem::create_directories(dir);
    const auto r = run_cli({"bench", "--quick", "--sizes", "1000", "--runs", "2", "--instances", "8", "--json",
                            json_file, "--plot", (dir / "plots").string()},
                           {"QUATVK_VALIDATION=1"});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    // The progress lines, and no validation message, on stderr.
    CHECK(r.err.find("interpolate/slerp, N = 1000") != std::string::npos);
    CHECK(r.err.find("Validation") == std::string::npos);
    CHECK(r.out.find("memory bandwidth") != std::string::npos);
    CHECK(r.out.find("targets (ratios of rows of this run)") != std::string::npos);
    // Issue 19's: the fixed cost of a one-instance crowd call over the driver's floor, and the
    // crowd's speed over scalar glm::slerp's with the processor named.
    CHECK(r.out.find("crowd call of 1 instance / empty submit + wait") != std::string::npos);
    CHECK(r.out.find("crowd joints/s / scalar glm::slerp/s, 1 thread, ") != std::string::npos);

    const auto j = nlohmann::json::parse(read_file(json_file));
    for (const char* key : {"date", "num_cpus", "library_build_type", "quatvk_version", "device", "driver",
                            "memory_bandwidth_bytes_per_second"})
        CHECK(j["context"].contains(key));
    CHECK(j["context"]["memory_bandwidth_bytes_per_second"].get<double>() > 0);
    // Frames in flight over one resident set (--quick: 6 clips): the set counted once, three
    // frames more than one but less than three sets, no pipeline made by frames 2 and 3.
    CHECK(r.out.find("frames in flight (1000 instances, 6 clips") != std::string::npos);
    const auto& fif = j["context"]["frames_in_flight"];
    const double set = fif["set_bytes"], one = fif["one_frame_bytes"], three = fif["three_frame_bytes"];
    CHECK(set > 0);
    CHECK(one > set);
    CHECK(three > one);
    CHECK(three < 3 * set);
    CHECK(fif["pipelines_added"].get<int>() == 0);
    std::set<std::string> names;
    for (const auto& b : j["benchmarks"]) {
        const std::string name = b["name"];
        INFO(name);
        names.insert(name);
        // What compare.py (libbenchmark-tools) reads.
        CHECK(b["run_type"] == "iteration");
        CHECK(b["time_unit"] == "ms");
        CHECK(b["real_time"].get<double>() > 0);
        CHECK(b["cpu_time"].get<double>() > 0);
        CHECK(b["iterations"].get<int>() >= 1);
        CHECK(b["items_per_second"].get<double>() > 0);
        // A fast wrong answer is not a result: every GPU row within the engine's stated bound.
        if (b.contains("tolerance")) {
            REQUIRE(b.contains("error"));
            CHECK(b["error"].get<double>() <= b["tolerance"].get<double>());
        }
    }
    for (const char* name : {"interpolate/slerp/gpu/N:1000", "interpolate/slerp/gpu zero-copy/N:1000",
                             "interpolate/slerp/cpu glm::slerp/N:1000", "interpolate/slerp/cpu vectorized/N:1000",
                             "interpolate/slerp/gpu copy shader/N:1000", "interpolate/nlerp/gpu/N:1000",
                             "compose/gpu/N:1000", "rotate/cpu reference/N:1000", "to-matrix/gpu/N:1000",
                             "normalize/gpu/N:1000", "submit/gpu/N:1", "submit/gpu crowd, 1 instance/N:1", "crowd/sample+hierarchy/gpu/N:512",
                             "crowd/blend 2 clips+hierarchy/gpu/N:512"})
        CHECK(names.count(name) == 1);
    // The skin cache (--quick: 8 instances of a 10240-vertex limb mesh): GPU LBS and DQS beside
    // the CPU reference, LBS with 0, 1, 4 and 8 morph targets, every row a positive speed (checked
    // above) and the ratios of rows: DQS over LBS, GPU over CPU, K targets over none.
    for (const char* name : {"skin/lbs/gpu/N:81920", "skin/lbs/cpu reference/N:81920", "skin/dqs/gpu/N:81920",
                             "skin/dqs/cpu reference/N:81920", "skin/lbs+morph/gpu 0 targets/N:81920",
                             "skin/lbs+morph/gpu 1 target/N:81920", "skin/lbs+morph/gpu 4 targets/N:81920",
                             "skin/lbs+morph/gpu 8 targets/N:81920"})
        CHECK(names.count(name) == 1);
    CHECK(r.out.find("skin/dqs, 81920 vertices") != std::string::npos);
    CHECK(r.out.find("ratios of rows of this run (measured, no goal):") != std::string::npos);
    std::set<std::string> ratios;
    for (const auto& x : j["context"]["ratios"]) {
        INFO(x["what"]);
        CHECK(x["value"].get<double>() > 0);
        ratios.insert(x["what"]);
    }
    for (const char* what : {"skin GPU time DQS / LBS, whole call (81920 vertices)",
                             "skin CPU reference time DQS / LBS (81920 vertices)",
                             "skin/lbs GPU speed / CPU reference (one thread) (81920 vertices)",
                             "skin/dqs GPU speed / CPU reference (one thread) (81920 vertices)",
                             "skin LBS time with 1 morph target / 0, whole call (81920 vertices)",
                             "skin LBS time with 8 morph targets / 0, whole call (81920 vertices)"})
        CHECK(ratios.count(what) == 1);
    // The vectorized CPU loop runs the shader's kernel: its error is the kernel's (3.1e-7 rad
    // measured on the GPU; 5e-7 is the slerp bound of README "Tolerances").
    for (const auto& b : j["benchmarks"])
        if (b["name"] == "interpolate/slerp/cpu vectorized/N:1000") CHECK(b["error"].get<double>() <= 5e-7);
    // Counted except in a sanitizer build (its runtime owns operator new), which says so.
    if (j["context"]["allocations_counted"].get<bool>())
        CHECK(j["context"]["warm_calls"].size() == 4);  // interpolate, compose, sample, a reused Frame
    else
        CHECK(j["context"]["warm_calls"].empty());
    for (const auto& w : j["context"]["warm_calls"]) CHECK(w["allocations"] == 0);

    // Charts: throughput per family with the bandwidth ceiling, and accuracy against speed.
    const std::string slerp = read_file(dir / "plots" / "throughput_interpolate_slerp.svg");
    CHECK(slerp.rfind("<svg", 0) == 0);
    CHECK(slerp.find("data-line=\"memory bandwidth / 52 B\"") != std::string::npos);
    CHECK(slerp.find("data-series=\"cpu glm::slerp\"") != std::string::npos);
    CHECK(slerp.find("data-series=\"gpu, dispatch only\"") != std::string::npos);
    CHECK(read_file(dir / "plots" / "accuracy.svg").find("data-series=\"gpu\"") != std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST_CASE("cli bench: bad options are one line on stderr and exit 2", "[cli][bench][errors]") {
    struct Case {
        std::vector<std::string> args;
        const char* says;
    } cases[] = {
        {{"bench", "--sizes", "0"}, "--sizes: '0' is not a whole number from 1 to 67108864"},
        {{"bench", "--sizes", "1000,abc"}, "'abc' is not a number"},
        {{"bench", "--sizes", "1.5"}, "'1.5' is not a whole number"},
        {{"bench", "--runs", "-1"}, "--runs must be between 1 and 1000"},
        {{"bench", "--instances", "0"}, "--instances must be between 1 and 100000"},
        {{"bench", "--gltf", "/nonexistent/model.gltf"}, "--gltf /nonexistent/model.gltf: no such file or folder"},
        {{"bench", "--json", "/nonexistent/dir/out.json"}, "cannot write /nonexistent/dir/out.json"},
    };
    for (const Case& c : cases) {
        const auto r = run_cli(c.args);
        INFO(c.args.back() << ": " << r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK(r.err.find(c.says) != std::string::npos);
    }
}

TEST_CASE("cli bench without a Vulkan driver: one line on stderr and exit 2", "[cli][bench][errors]") {
    // (Validation off: with the layer on, the loader's own "found no drivers" message is a second line.)
    const auto r = run_cli({"bench", "--quick", "--sizes", "1000"},
                           {"VK_ICD_FILENAMES=/nonexistent", "VK_DRIVER_FILES=/nonexistent", "QUATVK_VALIDATION=0"});
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err_lines() == 1);
    CHECK(r.err.rfind("quatvk: ", 0) == 0);
}
