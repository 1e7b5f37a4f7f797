// `quatvk batch`: one batch of random input (or the user's file, tools/batch_files.hpp) through
// the GPU engine or the CPU library, timed, optionally verified against the CPU library in float
// and against float64 (tools/batch_check.hpp).
#include "tools/commands.hpp"
#include "tools/batch_check.hpp"
#include "tools/batch_files.hpp"

#include <quatvk/engine.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace quatvk::tools {

namespace {

struct BatchArgs {
    std::string op = "interpolate";
    std::optional<std::string> mode;
    std::string n;  // an integer, or an exact integer in scientific notation ("4e6")
    std::uint32_t seed = 1;
    std::string device = "gpu";
    bool verify = false;
    bool json = false;
    std::string input, output;  // --input / --output files (CSV or .f32)
    bool seed_given = false;
};

// Host bytes one element of `op` takes in the inputs and outputs `batch` keeps.
std::size_t host_bytes_per_element(GpuOp op) {
    switch (op) {
        case GpuOp::interpolate: return 16 + 16 + 4 + 16;
        case GpuOp::compose: return 16 + 16 + 16;
        case GpuOp::rotate: return 16 + 12 + 12;
        case GpuOp::to_matrix: return 16 + 48;
        case GpuOp::normalize: return 16 + 16 + 1;
    }
    return 64;
}

// MemAvailable from /proc/meminfo (0 when unknown).
double available_host_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:") return kib * 1024.0;
    return 0;
}

std::string gib(double bytes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / double(1ull << 30));
    return buf;
}

// "4000000", "4e6", "2^26"; anything else, negative or fractional is a UsageError.
std::size_t parse_count(const std::string& text) {
    double v = -1;
    std::size_t used = 0;
    try {
        if (text.rfind("2^", 0) == 0) {
            v = std::ldexp(1.0, std::stoi(text.substr(2), &used));
            used += 2;
        } else {
            v = std::stod(text, &used);
        }
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || text.empty()) throw UsageError("--n '" + text + "' is not a number");
    if (!(v >= 0)) throw UsageError("--n must be 0 or more");
    if (v != std::floor(v) || v > 1e15) throw UsageError("--n '" + text + "' is not a whole number of elements");
    return static_cast<std::size_t>(v);
}

double rate(std::size_t n, double seconds) { return seconds > 0 ? static_cast<double>(n) / seconds : 0.0; }

// The batch the arguments ask for, every refusal made before any work: its operation and mode,
// and its inputs (the file's, or random).
struct Request {
    GpuOp op;
    GpuMode mode = GpuMode::slerp;
    std::size_t n = 0;
    bool on_gpu = true;
    Inputs in;
};

Request prepare(const BatchArgs& args) {
    Request r;
    try {
        r.op = parse_gpu_op(args.op);
        if (args.mode) r.mode = parse_gpu_mode(*args.mode);
    } catch (const InvalidInput& e) {
        throw UsageError(e.what());
    }
    const GpuOp op = r.op;
    if (args.mode && op != GpuOp::interpolate)
        throw UsageError("--mode applies to --op interpolate only");
    if (args.input.empty() == args.n.empty())
        throw UsageError(args.input.empty() ? "batch needs --n N (random input) or --input FILE"
                                            : "--n and --input exclude each other (the file gives the count)");
    if (!args.input.empty() && args.seed_given) throw UsageError("--random-seed applies to random input, not --input");
    if (!args.output.empty()) format_of(args.output, "--output");  // refused before any work
    std::optional<Inputs> file_input;
    if (!args.input.empty()) {
        file_input = read_inputs(args.input, op);
        refuse_invalid(args.input, op, *file_input);
    }
    const std::size_t n = file_input ? file_input->a.size() : parse_count(args.n);
    r.n = n;
    if (args.device != "gpu" && args.device != "cpu")
        throw UsageError("--device must be gpu or cpu, got '" + args.device + "'");
    r.on_gpu = args.device == "gpu";

    // A batch the host cannot hold is refused before anything is allocated (never bad_alloc).
    const double needed = double(n) * double(host_bytes_per_element(op)), available = available_host_bytes();
    if (available > 0 && needed > 0.8 * available)
        throw UsageError("--n " + args.n + ": the batch needs about " + gib(needed) + " of host memory for its inputs and " +
                         "outputs, and this machine has " + gib(available) + " available");
    r.in = file_input ? std::move(*file_input) : random_inputs(op, n, args.seed);
    return r;
}

// The timed call: on the GPU a steady-state one after an untimed warm-up, on the CPU the
// computation alone.
struct Timed {
    std::string device_name = "CPU library, one thread";
    double call_s = 0, dispatch_s = 0;
};

Timed run_timed(const Request& r, Outputs& out) {
    const GpuOp op = r.op;
    const GpuMode mode = r.mode;
    const Inputs& in = r.in;
    const std::size_t n = r.n;
    Timed t;
    if (r.on_gpu) {
        EngineOptions options;
        options.check_inputs = true;  // the CLI always counts invalid elements (EngineOptions)
        Engine gpu(options);          // throws quatvk::Error naming what is missing: main prints it, exit 2
        t.device_name = gpu.device().name;
        // One untimed warm-up: the driver compiles the shader at first use, and the engine's
        // buffers (2 chunks of 2^19 elements by default) are allocated and first touched, which
        // costs page faults. The timed call is a steady-state call with reused buffers.
        {
            const std::size_t w = std::min<std::size_t>(n, std::size_t(1) << 22);
            auto prefix = [w](const auto& v) { return std::vector(v.begin(), v.begin() + std::min(w, v.size())); };
            Inputs win{prefix(in.a), prefix(in.b), prefix(in.t), prefix(in.p)};
            Outputs wout;
            allocate(op, w, wout);
            run_gpu(gpu, op, mode, win, wout);
        }
        run_gpu(gpu, op, mode, in, out);
        BatchTiming timing = gpu.last_timing();
        t.call_s = timing.call_seconds;
        t.dispatch_s = timing.dispatch_seconds;
    } else {
        auto t0 = std::chrono::steady_clock::now();
        run_cpu(op, mode, in, out);
        t.call_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        t.dispatch_s = t.call_s;  // no dispatch on the CPU: the computation alone
    }
    return t;
}

void print_json(const BatchArgs& args, const Request& r, const Timed& t, const std::optional<Verification>& v) {
    const GpuOp op = r.op;
    const std::size_t n = r.n;
    const double call_s = t.call_s, dispatch_s = t.dispatch_s;
    const std::string mode_text = op == GpuOp::interpolate ? std::string(gpu_mode_name(r.mode)) : "";
        nlohmann::json j = {{"op", std::string(gpu_op_name(op))},
                            {"mode", op == GpuOp::interpolate ? nlohmann::json(mode_text) : nlohmann::json(nullptr)},
                            {"n", n},
                            {"device", args.device},
                            {"device_name", t.device_name},
                            {"seed", args.input.empty() ? nlohmann::json(args.seed) : nlohmann::json(nullptr)},
                            {"input", args.input.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.input)},
                            {"seconds", call_s},
                            {"dispatch_seconds", dispatch_s},
                            {"elements_per_second", rate(n, call_s)},
                            {"dispatch_elements_per_second", rate(n, dispatch_s)}};
        if (v) {
            j["max_angle_vs_cpu"] = v->vs_cpu.max_error;
            j["p999_angle_vs_cpu"] = v->vs_cpu.p999_error;
            j["max_angle_vs_f64"] = v->vs_f64.max_error;
            j["p999_angle_vs_f64"] = v->vs_f64.p999_error;
            j["max_ulp_vs_f64"] = v->vs_f64.max_ulp;
            j["worst_index_vs_f64"] = v->vs_f64.worst_index * (n > kMaxVerified ? (n + kMaxVerified - 1) / kMaxVerified : 1);
            j["error_unit"] = v->unit;
            j["tolerance"] = v->tolerance;
            j["verified_elements"] = v->elements;
            j["within_tolerance"] = v->within;
        }
        std::cout << j.dump() << "\n";
}

void print_text(const BatchArgs& args, const Request& r, const Timed& t, const std::optional<Verification>& v) {
    const GpuOp op = r.op;
    const std::size_t n = r.n;
    const bool on_gpu = r.on_gpu;
    const double call_s = t.call_s, dispatch_s = t.dispatch_s;
    const std::string& device_name = t.device_name;
    const std::string mode_text = op == GpuOp::interpolate ? std::string(gpu_mode_name(r.mode)) : "";
    const std::string source = args.input.empty() ? "seed " + std::to_string(args.seed) : "from " + args.input;
    std::printf("batch %s%s%s, n = %zu, %s, on %s (%s)\n", std::string(gpu_op_name(op)).c_str(),
                mode_text.empty() ? "" : " ", mode_text.c_str(), n, source.c_str(), args.device.c_str(),
                device_name.c_str());
    std::printf("  whole call:     %10.2f M elements/s  (%.3f ms%s)\n", rate(n, call_s) / 1e6, call_s * 1e3,
                on_gpu ? ", copies in and out included" : "");
    std::printf("  dispatch alone: %10.2f M elements/s  (%.3f ms%s)\n", rate(n, dispatch_s) / 1e6,
                dispatch_s * 1e3, on_gpu ? ", device timestamps" : "");
    if (v) {
        if (v->elements < n)
            std::printf("  verified 1 element in %zu, %zu in all (error in %s; indices below are of that sample)\n",
                        (n + kMaxVerified - 1) / kMaxVerified, v->elements, v->unit);
        else
            std::printf("  verified all %zu elements (error in %s)\n", v->elements, v->unit);
        std::printf("  vs CPU (float): %s\n", v->vs_cpu.summary().c_str());
        std::printf("  vs float64:     %s\n", v->vs_f64.summary().c_str());
        std::printf("  tolerance %.3g vs float64 (%.3g vs CPU): %s\n", v->tolerance, 2 * v->tolerance,
                    v->within ? "within" : "OVER");
    }
}

int run_batch(const BatchArgs& args) {
    Request r = prepare(args);
    Outputs out;
    allocate(r.op, r.n, out);
    const Timed t = run_timed(r, out);
    std::optional<Verification> v;
    if (args.verify) v = verify_batch(r.op, r.mode, r.in, out);
    if (!args.output.empty()) write_outputs(args.output, r.op, out, r.n);
    if (args.json)
        print_json(args, r, t, v);
    else
        print_text(args, r, t, v);
    return v && !v->within ? 1 : 0;
}

}  // namespace

void add_batch_command(CLI::App& app, Action& action) {
    auto args = std::make_shared<BatchArgs>();
    auto b = app.add_subcommand("batch", "Run one batch of random input on the GPU (or CPU), timed, optionally verified");
    b->add_option("--op", args->op, "interpolate, compose, rotate, to-matrix, normalize")->required();
    b->add_option("--mode", args->mode,
                  "interpolation mode: lerp, nlerp, slerp (default), slerp-fast, slerp-trig, matrix-power");
    b->add_option("--n", args->n, "number of random elements: 4000000, 4e6 or 2^26 (or --input)");
    auto* seed = b->add_option("--random-seed", args->seed, "seed of the random input (default 1)");
    b->add_option("--input", args->input,
                  "the batch from a file instead: .csv (header, then per row interpolate ax,ay,az,aw,bx,by,bz,bw,t; "
                  "compose ax..aw,bx..bw; rotate qx,qy,qz,qw,px,py,pz; to-matrix and normalize qx,qy,qz,qw) or .f32 "
                  "(raw little-endian floats in the same order)");
    b->add_option("--output", args->output,
                  "write the results: .csv (columns x,y,z,w; rotate x,y,z; to-matrix m00..m23) or .f32");
    b->add_option("--device", args->device, "gpu (default) or cpu (the CPU library, one thread)");
    b->add_flag("--verify", args->verify,
                "compare with the CPU library (float) and float64; exit 1 when over the tolerance");
    b->add_flag("--json", args->json, "print one JSON object");
    b->callback([&action, args, seed] {
        args->seed_given = seed->count() > 0;
        action = [args] { return run_batch(*args); };
    });
}

}  // namespace quatvk::tools
