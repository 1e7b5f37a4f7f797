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

std::vector<double> parse_numbers(const std::vector<std::string>& args) {
    std::vector<double> out;
    out.reserve(args.size());
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& s = args[i];
        double v = 0;
        const char* first = s.data();
        const char* last = s.data() + s.size();
        if (!s.empty() && *first == '+') ++first;
        auto [ptr, ec] = std::from_chars(first, last, v);
        if (s.empty() || ec != std::errc() || ptr != last)
            throw UsageError("argument " + std::to_string(i + 1) + " '" + s + "' is not a number");
        if (std::isnan(v)) throw UsageError("argument " + std::to_string(i + 1) + " is NaN");
        if (std::isinf(v)) throw UsageError("argument " + std::to_string(i + 1) + " is infinite");
        out.push_back(v);
    }
    return out;
}

void expect_count(const std::vector<double>& numbers, std::size_t expected, const std::string& what) {
    if (numbers.size() != expected)
        throw UsageError(what + " needs " + std::to_string(expected) + " numbers, got " +
                         std::to_string(numbers.size()));
}

std::string format_float(double value) {
    // Shortest decimal text that parses back to the same float.
    float f = static_cast<float>(value);
    if (f == 0.0f) f = 0.0f;  // print -0 as 0
    char buf[64];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, f);
    (void)ec;
    return std::string(buf, ptr);
}

// A message as one printable line: bytes that are not printable UTF-8 (control characters, stray
// or overlong bytes from a hostile file) become \xNN, line breaks spaces, and a message longer
// than 400 characters is cut (at a character boundary) with "...".
std::string printable(const std::string& text) {
    std::string out;
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    auto hex = [&out](unsigned char c) {
        static const char digits[] = "0123456789abcdef";
        out += "\\x";
        out += digits[c >> 4];
        out += digits[c & 15];
    };
    for (std::size_t i = 0; i < n && out.size() < 400;) {
        const unsigned char c = s[i];
        if (c == '\n' || c == '\r' || c == '\t') {
            out += ' ';
            ++i;
        } else if (c < 0x20 || c == 0x7f) {
            hex(c);
            ++i;
        } else if (c < 0x80) {
            out += char(c);
            ++i;
        } else {
            // A well-formed UTF-8 sequence of a code point from U+00A0 (no C1 controls), no surrogates.
            const std::size_t len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c <= 0xdf ? 2 : 0;
            bool ok = len > 0 && i + len <= n;
            std::uint32_t cp = len == 2 ? c & 0x1f : len == 3 ? c & 0x0f : c & 0x07;
            for (std::size_t k = 1; ok && k < len; ++k) {
                ok = (s[i + k] & 0xc0) == 0x80;
                cp = (cp << 6) | (s[i + k] & 0x3f);
            }
            ok = ok && cp >= 0xa0 && !(cp >= 0xd800 && cp <= 0xdfff) && cp <= 0x10ffff &&
                 !(len == 3 && cp < 0x800) && !(len == 4 && cp < 0x10000);
            if (ok) {
                out.append(text, i, len);
                i += len;
            } else {
                hex(c);
                ++i;
            }
        }
        if (i < n && out.size() >= 400) out += "...";
    }
    return out;
}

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
    add_math_commands(app, action);
    add_gpu_commands(app, action);
    add_anim_commands(app, action);
    add_gltf_commands(app, action);
    add_render_commands(app, action);
    add_view_commands(app, action);
    add_bench_commands(app, action);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "quatvk: %s (see quatvk --help)\n", printable(e.what()).c_str());
        return 2;
    }
    try {
        if (!action) return run_default_job();
        return action();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "quatvk: %s\n", printable(e.what()).c_str());
        return 2;
    } catch (const quatvk::Error& e) {
        std::fprintf(stderr, "quatvk: %s\n", printable(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "quatvk: internal error: %s\n", printable(e.what()).c_str());
        return 3;
    }
}
