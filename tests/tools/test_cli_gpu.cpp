// quatvk devices and quatvk batch, run as a process (tests/tools/run_cli.hpp).
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <quatvk/engine.hpp>
#include <quatvk/version.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

using quatvk::clitest::run_cli;


TEST_CASE("cli devices lists the Vulkan devices with their limits", "[cli][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    auto r = run_cli({"devices"});
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("max storage buffer range") != std::string::npos);
    auto j = run_cli({"devices", "--json"});
    REQUIRE(j.exit_code == 0);
    auto a = nlohmann::json::parse(j.out);
    REQUIRE(a.is_array());
    REQUIRE_FALSE(a.empty());
    CHECK(a[0].contains("name"));
    CHECK(a[0]["max_workgroup_count"][0].get<unsigned>() >= 65535u);
}

TEST_CASE("cli batch --json --verify: every op within tolerance on the GPU", "[cli][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    for (std::string op : {"interpolate", "compose", "rotate", "to-matrix", "normalize"}) {
        auto r = run_cli({"batch", "--op", op, "--n", "20001", "--random-seed", "7", "--verify", "--json"},
                         {"QUATVK_VALIDATION=1"});
        INFO(op << ": " << r.out << r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());  // no validation message
        auto j = nlohmann::json::parse(r.out);
        CHECK(j["op"] == op);
        CHECK(j["n"] == 20001);
        CHECK(j["device"] == "gpu");
        for (const char* key : {"elements_per_second", "dispatch_elements_per_second", "max_angle_vs_cpu",
                                "max_angle_vs_f64", "p999_angle_vs_f64"})
            CHECK(j[key].is_number());
        CHECK(j["within_tolerance"] == true);
        CHECK(j["max_angle_vs_f64"].get<double>() <= j["tolerance"].get<double>());
    }
}

TEST_CASE("cli batch: every interpolation mode, and the CPU device", "[cli][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    for (std::string mode : {"lerp", "nlerp", "slerp", "slerp-fast", "slerp-trig", "matrix-power"}) {
        auto r = run_cli({"batch", "--op", "interpolate", "--mode", mode, "--n", "5000", "--verify", "--json"});
        INFO(mode << ": " << r.out << r.err);
        REQUIRE(r.exit_code == 0);
        auto j = nlohmann::json::parse(r.out);
        CHECK(j["mode"] == mode);
        CHECK(j["within_tolerance"] == true);
    }
    auto cpu = run_cli({"batch", "--op", "interpolate", "--n", "5000", "--device", "cpu", "--verify", "--json"});
    REQUIRE(cpu.exit_code == 0);
    auto j = nlohmann::json::parse(cpu.out);
    CHECK(j["device"] == "cpu");
    CHECK(j["max_angle_vs_cpu"].get<double>() == 0.0);

    auto text = run_cli({"batch", "--op", "compose", "--n", "1000", "--verify"});
    CHECK(text.exit_code == 0);
    CHECK(text.out.find("M elements/s") != std::string::npos);
    CHECK(text.out.find("within") != std::string::npos);

    auto sci = run_cli({"batch", "--op", "compose", "--n", "1e3", "--json"});
    CHECK(sci.exit_code == 0);
    CHECK(nlohmann::json::parse(sci.out)["n"] == 1000);
    auto pow2 = run_cli({"batch", "--op", "compose", "--n", "2^10", "--json"});
    CHECK(nlohmann::json::parse(pow2.out)["n"] == 1024);

    auto zero = run_cli({"batch", "--op", "rotate", "--n", "0", "--json"});
    CHECK(zero.exit_code == 0);
    CHECK(nlohmann::json::parse(zero.out)["n"] == 0);
}

TEST_CASE("cli batch: bad input is one line on stderr and exit 2", "[cli][gpu]") {
    struct Case {
        std::vector<std::string> args;
        const char* message;
    } cases[] = {
        {{"batch", "--op", "spin", "--n", "3"}, "unknown batch operation"},
        {{"batch", "--op", "interpolate", "--mode", "cubic", "--n", "3"}, "unknown GPU interpolation mode"},
        {{"batch", "--op", "compose", "--mode", "slerp", "--n", "3"}, "--mode applies to --op interpolate only"},
        {{"batch", "--op", "compose", "--n", "-5"}, "--n must be 0 or more"},
        {{"batch", "--op", "compose", "--n", "3", "--device", "tpu"}, "--device must be gpu or cpu"},
        {{"batch", "--op", "compose"}, "--n"},
        {{"batch", "--op", "compose", "--n", "abc"}, "--n 'abc' is not a number"},
        {{"batch", "--op", "compose", "--n", "2.5"}, "not a whole number"},
    };
    for (const auto& c : cases) {
        auto r = run_cli(c.args);
        INFO(r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK(r.err.find(c.message) != std::string::npos);
    }
}

TEST_CASE("cli batch: a batch larger than host memory is refused up front, saying how much it needs", "[cli][gpu]") {
    auto r = run_cli({"batch", "--op", "interpolate", "--n", "2^40"});
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err_lines() == 1);
    CHECK(r.err.find("--n 2^40: the batch needs about 53248.0 GiB of host memory") != std::string::npos);
    CHECK(r.err.find("available") != std::string::npos);
}

TEST_CASE("cli batch: a missing device is exit 2 with the reason", "[cli][gpu]") {
    // A device name that matches nothing (where there are devices to match).
    if (!quatvk::test::no_vulkan_device()) {
        auto r = run_cli({"batch", "--op", "compose", "--n", "10"}, {"QUATVK_DEVICE=no-such-gpu"});
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK(r.err.find("no Vulkan device has that in its name") != std::string::npos);
    }
    // No driver at all: point the loader at an empty ICD list.
    auto none = run_cli({"devices"}, {"VK_ICD_FILENAMES=/nonexistent.json", "VK_DRIVER_FILES=/nonexistent.json"});
    CHECK(none.exit_code == 2);
    CHECK(none.err_lines() == 1);
    CHECK(none.err.find("mesa-vulkan-drivers") != std::string::npos);
    // No loader at all.
    auto no_loader = run_cli({"batch", "--op", "compose", "--n", "10"},
                             {"QUATVK_VULKAN_LIBRARY=/nonexistent/libvulkan.so.1"});
    CHECK(no_loader.exit_code == 2);
    CHECK(no_loader.err_lines() == 1);
    CHECK(no_loader.err.find("libvulkan1") != std::string::npos);
}

TEST_CASE("cli batch: an unwritable shader-cache folder still works (Mesa only loses its disk cache)", "[cli][gpu][faults]") {
    QUATVK_REQUIRE_DEVICE();
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("quatvk_cache_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    // A regular file where the cache folder would go: no one can create a folder inside it, root
    // included. And a folder without write permission (unwritable for anyone but root).
    const fs::path file = dir / "not-a-folder";
    std::ofstream(file) << "x";
    const fs::path read_only = dir / "read-only";
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
    for (const std::string& cache : {file.string(), (file / "sub").string(), read_only.string()}) {
        auto r = run_cli({"batch", "--op", "interpolate", "--n", "5000", "--random-seed", "3", "--verify", "--json"},
                         {"XDG_CACHE_HOME=" + cache, "MESA_SHADER_CACHE_DIR=" + cache + "/mesa", "QUATVK_VALIDATION=1"});
        INFO("cache " << cache << ": " << r.out << r.err);
        REQUIRE(r.exit_code == 0);
        // Mesa may say that it disables its cache ("Failed to create … for shader cache …
        // ---disabling."); nothing else may be on stderr (no validation message, no error).
        std::istringstream lines(r.err);
        for (std::string line; std::getline(lines, line);) CHECK(line.find("shader cache") != std::string::npos);
        CHECK(nlohmann::json::parse(r.out)["within_tolerance"] == true);
    }
    fs::permissions(read_only, fs::perms::owner_all);
    fs::remove_all(dir);
}

TEST_CASE("cli --version: the library version, the Vulkan loader and the driver in use", "[cli][gpu]") {
    const std::string want = std::string("quatvk ") + quatvk::version_string + "\n";
    auto r = run_cli({"--version"});
    INFO(r.out << r.err);
    CHECK(r.exit_code == 0);
    REQUIRE(r.out.rfind(want, 0) == 0);  // first line
    if (quatvk::test::no_vulkan_device()) {
        CHECK(r.out.find("Vulkan not available") != std::string::npos);
    } else {
        CHECK(r.out.find("Vulkan loader 1.") != std::string::npos);
        CHECK(r.out.find("driver ") != std::string::npos);
        CHECK(r.out.find(quatvk::list_devices().front().name.substr(0, 8)) != std::string::npos);
    }
    // Without a loader it still prints the version, and says why there is no Vulkan.
    auto no_loader = run_cli({"--version"}, {"QUATVK_VULKAN_LIBRARY=/nonexistent/libvulkan.so.1"});
    CHECK(no_loader.exit_code == 0);
    CHECK(no_loader.out.rfind(want, 0) == 0);
    CHECK(no_loader.out.find("Vulkan not available: Vulkan loader") != std::string::npos);
}

namespace {

// A file of this test process's own (removed by the caller).
std::filesystem::path batch_file(const std::string& name, const std::string& text) {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / ("quatvk_batch_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

std::vector<std::vector<double>> csv_rows(const std::string& text) {
    std::vector<std::vector<double>> rows;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        for (char& c : line) c = c == ',' ? ' ' : c;
        rows.push_back(quatvk::clitest::numbers_of(line));
    }
    return rows;
}

}  // namespace

TEST_CASE("cli batch --input/--output: the user's own CSV and .f32 data, hand-checked results", "[cli][gpu][files]") {
    QUATVK_REQUIRE_DEVICE();
    const double s = std::sqrt(0.5), s8 = std::sin(M_PI / 8), c8 = std::cos(M_PI / 8);
    struct Case {
        const char* op;
        std::string csv;
        std::string header;
        std::vector<std::vector<double>> want;  // worked out by hand
    } cases[] = {
        // identity → 90° about z at t = ½: 45° about z; t = 1 to the half turn about z: itself.
        {"interpolate", "ax,ay,az,aw,bx,by,bz,bw,t\n0,0,0,1,0,0,0.70710678,0.70710678,0.5\n0,0,0,1,0,0,1,0,1\n",
         "x,y,z,w", {{0, 0, s8, c8}, {0, 0, 1, 0}}},
        // 90° about z twice: the half turn; identity ⊗ 90° about x: 90° about x.
        {"compose", "ax,ay,az,aw,bx,by,bz,bw\n0,0,0.70710678,0.70710678,0,0,0.70710678,0.70710678\n0,0,0,1,0.70710678,0,0,0.70710678\n",
         "x,y,z,w", {{0, 0, 1, 0}, {s, 0, 0, s}}},
        // 90° about z takes x to y; the half turn about x takes (1,2,3) to (1,−2,−3).
        {"rotate", "qx,qy,qz,qw,px,py,pz\n0,0,0.70710678,0.70710678,1,0,0\n1,0,0,0,1,2,3\n", "x,y,z",
         {{0, 1, 0}, {1, -2, -3}}},
        // 90° about z: rows [0 −1 0 | 0], [1 0 0 | 0], [0 0 1 | 0].
        {"to-matrix", "qx,qy,qz,qw\n0,0,0.70710678,0.70710678\n", "m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23",
         {{0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0}}},
        {"normalize", "qx,qy,qz,qw\n0,0,0,2\n3,0,4,0\n", "x,y,z,w", {{0, 0, 0, 1}, {0.6, 0, 0.8, 0}}},
    };
    for (const Case& c : cases) {
        INFO(c.op);
        const auto in = batch_file(std::string(c.op) + "_in.csv", c.csv);
        const auto out = batch_file(std::string(c.op) + "_out.csv", "");
        const auto r = run_cli({"batch", "--op", c.op, "--input", in.string(), "--output", out.string(), "--verify"},
                               {"QUATVK_VALIDATION=1"});
        INFO(r.out << r.err);
        REQUIRE(r.exit_code == 0);
        const std::string text = quatvk::clitest::read_file(out);
        CHECK(text.rfind(c.header + "\n", 0) == 0);
        const auto rows = csv_rows(text);
        REQUIRE(rows.size() == c.want.size());
        for (std::size_t i = 0; i < rows.size(); ++i) {
            REQUIRE(rows[i].size() == c.want[i].size());
            for (std::size_t k = 0; k < rows[i].size(); ++k) CHECK(rows[i][k] == Approx(c.want[i][k]).margin(1e-6));
        }
        // The same batch as raw little-endian floats gives the same bits.
        std::vector<float> floats;
        for (const auto& row : csv_rows(c.csv))
            for (double v : row) floats.push_back(float(v));
        std::string raw(floats.size() * 4, '\0');
        std::memcpy(raw.data(), floats.data(), raw.size());  // this test runs on little-endian hosts
        const auto fin = batch_file(std::string(c.op) + "_in.f32", raw), fout = batch_file(std::string(c.op) + "_out.f32", "");
        const auto rf = run_cli({"batch", "--op", c.op, "--input", fin.string(), "--output", fout.string()});
        REQUIRE(rf.exit_code == 0);
        const std::string bytes = quatvk::clitest::read_file(fout);
        REQUIRE(bytes.size() == 4 * c.want.size() * c.want[0].size());
        for (std::size_t i = 0; i < bytes.size() / 4; ++i) {
            float v;
            std::memcpy(&v, bytes.data() + 4 * i, 4);
            CHECK(double(v) == Approx(c.want[i / c.want[0].size()][i % c.want[0].size()]).margin(1e-6));
        }
        for (const auto& p : {in, out, fin, fout}) std::filesystem::remove(p);
    }
}

TEST_CASE("cli batch --input: bad files are one line on stderr naming the row or size, exit 2", "[cli][files][errors]") {
    struct Case {
        const char* op;
        const char* name;
        std::string text;
        const char* says;
    } cases[] = {
        {"interpolate", "short.csv", "ax,ay,az,aw,bx,by,bz,bw,t\n0,0,0,1,0,0,0,1,0.5\n0,0,0,1,0,0,0,1\n",
         "row 2 (line 3) has 8 values, --op interpolate needs 9"},
        {"compose", "word.csv", "ax,ay,az,aw,bx,by,bz,bw\n0,0,0,1,0,0,zero,1\n", "row 1 (line 2), column bz: 'zero' is not a number"},
        {"rotate", "header.csv", "x,y,z\n", "line 1 must be the header 'qx,qy,qz,qw,px,py,pz' for --op rotate"},
        // Rows 2 (zero quaternion) and 4 (NaN t) are invalid: counted, the first named.
        {"interpolate", "invalid.csv",
         "ax,ay,az,aw,bx,by,bz,bw,t\n0,0,0,1,0,0,0,1,0.5\n0,0,0,0,0,0,0,1,0.5\n0,0,0,1,0,0,0,1,1\n0,0,0,1,0,0,0,1,nan\n",
         "2 invalid elements (a zero, NaN or infinite quaternion, t, point or translation), the first at row 2"},
        {"normalize", "odd.f32", std::string(20, '\0'), "20 bytes is not a whole number of 4-float elements"},
        {"to-matrix", "empty.csv", "", "empty file"},
        {"compose", "name.txt", "ax\n", "the file must end in .csv or .f32"},
    };
    for (const Case& c : cases) {
        const auto p = batch_file(c.name, c.text);
        const auto r = run_cli({"batch", "--op", c.op, "--input", p.string()});
        INFO(c.name << ": " << r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK(r.err.find(c.says) != std::string::npos);
        std::filesystem::remove(p);
    }
    const auto r = run_cli({"batch", "--op", "compose", "--input", "/nonexistent/in.csv"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("cannot open the file") != std::string::npos);
    const auto both = run_cli({"batch", "--op", "compose", "--n", "10", "--input", "x.csv"});
    CHECK(both.exit_code == 2);
    CHECK(both.err.find("--n and --input exclude each other") != std::string::npos);
    const auto neither = run_cli({"batch", "--op", "compose"});
    CHECK(neither.exit_code == 2);
    CHECK(neither.err.find("batch needs --n N (random input) or --input FILE") != std::string::npos);
}
