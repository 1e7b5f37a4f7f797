// quatvk: command-line front end of the library. See commands.hpp for the error policy.
#include "tools/commands.hpp"

#include <quatvk/device.hpp>
#include <quatvk/rotation.hpp>
#include <quatvk/version.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>

namespace quatvk::tools {

// `quatvk --version`: the library's version, and the Vulkan loader and driver quatvk would use
// (the device a plain Device() picks). Without a loader or driver it says so and still succeeds.
std::string version_text() {
    std::string text = std::string("quatvk ") + quatvk::version_string;
    try {
        text += "\nVulkan loader " + quatvk::vulkan_loader_version();
        quatvk::ContextOptions options;
        options.validation = false;
        const quatvk::Device device(options);
        const quatvk::DeviceInfo& d = device.info();
        text += "\ndevice " + d.name + " (" + d.type + ", Vulkan " + d.api_version + "), driver " + d.driver;
    } catch (const quatvk::Error& e) {
        text += std::string("\nVulkan not available: ") + e.what();
    }
    return text;
}

}  // namespace quatvk::tools

int main(int argc, char** argv) {
    using namespace quatvk::tools;
    CLI::App app{"quatvk: bulk rotation interpolation and composition on Vulkan compute, with a CPU reference"};
    app.require_subcommand(0, 1);
    app.set_version_flag("--version", [] { return version_text(); }, "Print the version, the Vulkan loader and the driver in use");
    Action action;
    add_tour_command(app, action);
    add_convert_command(app, action);
    add_check_command(app, action);
    add_plot_command(app, action);
    add_interp_command(app, action);
    add_devices_command(app, action);
    add_batch_command(app, action);
    add_crowd_command(app, action);
    add_sample_command(app, action);
    add_info_command(app, action);
    add_build_command(app, action);
    add_skin_command(app, action);
    add_render_command(app, action);
    add_view_command(app, action);
    add_bench_command(app, action);
    add_verify_command(app, action);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "quatvk: %s (see quatvk --help)\n", quatvk::printable_line(e.what()).c_str());
        return 2;
    }
    try {
        if (!action) return run_default_job();
        return action();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "quatvk: %s\n", quatvk::printable_line(e.what()).c_str());
        return 2;
    } catch (const quatvk::Error& e) {
        std::fprintf(stderr, "quatvk: %s\n", quatvk::printable_line(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "quatvk: internal error: %s\n", quatvk::printable_line(e.what()).c_str());
        return 3;
    }
}
