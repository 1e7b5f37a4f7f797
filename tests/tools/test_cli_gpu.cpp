// quatvk devices and quatvk batch, run as a process (tests/tools/run_cli.hpp).
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <quatvk/engine.hpp>
#include <quatvk/version.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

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
