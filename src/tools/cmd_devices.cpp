// `quatvk devices`: the Vulkan devices the loader sees, with the limits the GPU engine uses.
#include "tools/commands.hpp"

#include <quatvk/device.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace quatvk::tools {

namespace {

int run_devices(bool json) {
    std::vector<DeviceInfo> devices = list_devices();
    if (json) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& d : devices)
            a.push_back({{"index", d.index},
                         {"name", d.name},
                         {"type", d.type},
                         {"api_version", d.api_version},
                         {"driver", d.driver},
                         {"max_workgroup_count", {d.max_workgroup_count[0], d.max_workgroup_count[1], d.max_workgroup_count[2]}},
                         {"max_workgroup_size", {d.max_workgroup_size[0], d.max_workgroup_size[1], d.max_workgroup_size[2]}},
                         {"max_workgroup_invocations", d.max_workgroup_invocations},
                         {"max_storage_buffer_range", d.max_storage_buffer_range},
                         {"subgroup_size", d.subgroup_size},
                         {"device_local_bytes", d.device_local_bytes},
                         {"compute_queue", d.has_compute_queue}});
        std::cout << a.dump() << "\n";
        return 0;
    }
    if (devices.empty()) {
        std::printf("no Vulkan devices (install mesa-vulkan-drivers for lavapipe)\n");
        return 0;
    }
    for (const auto& d : devices) {
        std::printf("%u: %s\n", d.index, d.name.c_str());
        std::printf("   type %s, Vulkan %s, driver %s%s\n", d.type.c_str(), d.api_version.c_str(), d.driver.c_str(),
                    d.has_compute_queue ? "" : ", NO compute queue");
        std::printf("   max workgroup count %u x %u x %u, size %u x %u x %u (%u invocations), subgroup %u\n",
                    d.max_workgroup_count[0], d.max_workgroup_count[1], d.max_workgroup_count[2],
                    d.max_workgroup_size[0], d.max_workgroup_size[1], d.max_workgroup_size[2],
                    d.max_workgroup_invocations, d.subgroup_size);
        std::printf("   max storage buffer range %llu bytes, device-local memory %.1f GiB\n",
                    static_cast<unsigned long long>(d.max_storage_buffer_range),
                    static_cast<double>(d.device_local_bytes) / (1024.0 * 1024.0 * 1024.0));
    }
    return 0;
}

}  // namespace

void add_devices_command(CLI::App& app, Action& action) {
    auto devices_json = std::make_shared<bool>(false);
    auto d = app.add_subcommand("devices", "List the Vulkan devices with the limits the GPU engine uses");
    d->add_flag("--json", *devices_json, "print JSON");
    d->callback([&action, devices_json] { action = [devices_json] { return run_devices(*devices_json); }; });
}

}  // namespace quatvk::tools
