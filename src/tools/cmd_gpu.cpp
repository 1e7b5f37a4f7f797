// GPU subcommands of the quatvk CLI: `devices` (what the Vulkan loader sees) and `batch` (one
// batch of random input through the GPU engine or the CPU library, timed, optionally verified
// against the CPU library in float and against float64).
#include "tools/commands.hpp"
#include "tools/batch_check.hpp"

#include <quatvk/compare.hpp>
#include <quatvk/engine.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace quatvk::tools {

// Uniform unit quaternions (normalized 4D Gaussians); t in [0,1]; points in [−1,1]³,
// translations in [−10,10]³; for normalize, a[i] scaled by 10^u, u in [−3,3].
Inputs random_inputs(GpuOp op, std::size_t n, std::uint32_t seed) {
    Inputs in;
    std::mt19937 rng(seed);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), sym(-1.0f, 1.0f);
    auto quat = [&] {
        glm::quat q(g(rng), g(rng), g(rng), g(rng));
        float len = glm::length(q);
        return len > 1e-6f ? q / len : glm::quat(1, 0, 0, 0);
    };
    in.a.resize(n);
    for (auto& q : in.a) q = quat();
    if (op == GpuOp::interpolate || op == GpuOp::compose) {
        in.b.resize(n);
        for (auto& q : in.b) q = quat();
    }
    if (op == GpuOp::interpolate) {
        in.t.resize(n);
        for (auto& t : in.t) t = unit(rng);
    }
    if (op == GpuOp::rotate || op == GpuOp::to_matrix) {
        const float scale = op == GpuOp::rotate ? 1.0f : 10.0f;
        in.p.resize(n);
        for (auto& p : in.p) p = scale * glm::vec3(sym(rng), sym(rng), sym(rng));
    }
    if (op == GpuOp::normalize)
        for (auto& q : in.a) q *= std::pow(10.0f, 3.0f * sym(rng));
    return in;
}

void allocate(GpuOp op, std::size_t n, Outputs& o) {
    switch (op) {
        case GpuOp::rotate: o.p.resize(n); break;
        case GpuOp::to_matrix: o.m.resize(n); break;
        case GpuOp::normalize:
            o.q.resize(n);
            o.status.resize(n);
            break;
        default: o.q.resize(n); break;
    }
}

void run_gpu(Engine& gpu, GpuOp op, GpuMode mode, const Inputs& in, Outputs& o) {
    switch (op) {
        case GpuOp::interpolate: gpu.interpolate(mode, in.a, in.b, in.t, o.q); break;
        case GpuOp::compose: gpu.run(quatvk::ComposeJob{in.a, in.b, o.q}); break;
        case GpuOp::rotate: gpu.run(quatvk::RotateJob{in.a, in.p, o.p}); break;
        case GpuOp::to_matrix: gpu.run(quatvk::ToMatrixJob{in.a, in.p, o.m}); break;
        case GpuOp::normalize: gpu.run(quatvk::NormalizeJob{in.a, o.q, o.status}); break;
    }
}

void run_cpu(GpuOp op, GpuMode mode, const Inputs& in, Outputs& o) {
    switch (op) {
        case GpuOp::interpolate: cpu_interpolate(mode, in.a, in.b, in.t, o.q); break;
        case GpuOp::compose: cpu_compose(in.a, in.b, o.q); break;
        case GpuOp::rotate: cpu_rotate(in.a, in.p, o.p); break;
        case GpuOp::to_matrix: cpu_to_matrix(in.a, in.p, o.m); break;
        case GpuOp::normalize: cpu_normalize(in.a, o.q, o.status); break;
    }
}

namespace {
template <class T> std::vector<T> every(const std::vector<T>& v, std::size_t step) {
    if (step == 1 || v.empty()) return v;
    std::vector<T> out;
    out.reserve(v.size() / step + 1);
    for (std::size_t i = 0; i < v.size(); i += step) out.push_back(v[i]);
    return out;
}
}  // namespace


Verification verify_batch(GpuOp op, GpuMode mode, const Inputs& full_in, const Outputs& full_out) {
    const std::size_t n = full_in.a.size();
    const std::size_t step = n > kMaxVerified ? (n + kMaxVerified - 1) / kMaxVerified : 1;
    Inputs in{every(full_in.a, step), every(full_in.b, step), every(full_in.t, step), every(full_in.p, step)};
    Outputs got{every(full_out.q, step), every(full_out.p, step), every(full_out.m, step), every(full_out.status, step)};
    const std::size_t m = in.a.size();
    Verification v;
    v.elements = m;
    v.tolerance = gpu_tolerance(op, mode);
    Outputs cpu;
    allocate(op, m, cpu);
    run_cpu(op, mode, in, cpu);
    switch (op) {
        case GpuOp::interpolate: {
            std::vector<glm::dquat> f64(m), alt(m);
            reference_interpolate(mode, in.a, in.b, in.t, f64, alt);
            std::vector<glm::dquat> cpu64(cpu.q.begin(), cpu.q.end());
            if (mode == GpuMode::lerp) {  // not a rotation: raw components
                v.vs_cpu = compare_components(got.q, cpu64);
                v.vs_f64 = compare_components(got.q, f64);
                v.unit = "component";
                break;
            }
            v.vs_cpu = compare(got.q, cpu64, alt);  // either of two equally short paths is right
            v.vs_f64 = compare(got.q, f64, alt);
            break;
        }
        case GpuOp::compose: {
            std::vector<glm::dquat> f64(m);
            reference_compose(in.a, in.b, f64);
            v.vs_cpu = compare(got.q, std::span<const glm::quat>(cpu.q));
            v.vs_f64 = compare(got.q, f64);
            break;
        }
        case GpuOp::rotate: {
            std::vector<glm::dvec3> f64(m);
            reference_rotate(in.a, in.p, f64);
            v.vs_cpu = compare(got.p, std::span<const glm::vec3>(cpu.p));
            v.vs_f64 = compare(got.p, f64);
            v.unit = "distance";
            break;
        }
        case GpuOp::to_matrix: {
            std::vector<Mat3x4d> f64(m);
            reference_to_matrix(in.a, in.p, f64);
            v.vs_cpu = compare(got.m, std::span<const Mat3x4>(cpu.m));
            v.vs_f64 = compare(got.m, f64);
            v.unit = "matrix entry";
            break;
        }
        case GpuOp::normalize: {
            std::vector<glm::dquat> f64(m);
            std::vector<NormalizeStatus> status(m);
            reference_normalize(in.a, f64, status);
            v.vs_cpu = compare(got.q, std::span<const glm::quat>(cpu.q));
            v.vs_f64 = compare(got.q, f64);
            if (status != got.status) v.vs_f64.max_error = std::numeric_limits<double>::infinity();
            break;
        }
    }
    // Against float64: the documented tolerance. Against the CPU library in float: twice it, as
    // the CPU's float result has an error of the same size.
    v.within = v.vs_f64.max_error <= v.tolerance && v.vs_cpu.max_error <= 2 * v.tolerance &&
               v.vs_f64.non_finite == 0;
    return v;
}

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

// ----- --input / --output: the user's own data ----------------------------------------------
// Columns of one element, in file order (CSV header and .f32 layout alike).
std::vector<std::string> input_columns(GpuOp op) {
    switch (op) {
        case GpuOp::interpolate: return {"ax", "ay", "az", "aw", "bx", "by", "bz", "bw", "t"};
        case GpuOp::compose: return {"ax", "ay", "az", "aw", "bx", "by", "bz", "bw"};
        case GpuOp::rotate: return {"qx", "qy", "qz", "qw", "px", "py", "pz"};
        default: return {"qx", "qy", "qz", "qw"};  // to-matrix, normalize
    }
}
std::vector<std::string> output_columns(GpuOp op) {
    switch (op) {
        case GpuOp::rotate: return {"x", "y", "z"};
        case GpuOp::to_matrix: return {"m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13", "m20", "m21", "m22", "m23"};
        default: return {"x", "y", "z", "w"};
    }
}
std::string joined(const std::vector<std::string>& v) {
    std::string out;
    for (const std::string& c : v) out += (out.empty() ? "" : ",") + c;
    return out;
}
enum class FileFormat { csv, f32 };
FileFormat format_of(const std::string& path, const char* option) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".csv") return FileFormat::csv;
    if (ext == ".f32") return FileFormat::f32;
    throw UsageError(std::string(option) + " " + path + ": the file must end in .csv or .f32");
}
std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
    std::size_t i = 0;
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    return s.substr(i);
}
std::vector<std::string> split_commas(const std::string& line) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        out.push_back(trimmed(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) return out;
        start = comma + 1;
    }
}

// The values of one element, in input_columns order, into `in` at element i.
void store_element(GpuOp op, const float* v, std::size_t i, Inputs& in) {
    in.a[i] = glm::quat(v[3], v[0], v[1], v[2]);  // glm::quat(w, x, y, z)
    if (op == GpuOp::interpolate || op == GpuOp::compose) in.b[i] = glm::quat(v[7], v[4], v[5], v[6]);
    if (op == GpuOp::interpolate) in.t[i] = v[8];
    if (op == GpuOp::rotate) in.p[i] = glm::vec3(v[4], v[5], v[6]);
}
void size_inputs(GpuOp op, std::size_t n, Inputs& in) {
    in.a.resize(n);
    if (op == GpuOp::interpolate || op == GpuOp::compose) in.b.resize(n);
    if (op == GpuOp::interpolate) in.t.resize(n);
    if (op == GpuOp::rotate) in.p.resize(n);
}

// Reads the batch from a CSV file (a header naming input_columns, then one row per element) or
// a .f32 file (raw little-endian floats, the same columns). Every refusal names the file and
// the row (1-based, after the header), column or size. Blank lines are skipped.
Inputs read_inputs(const std::string& path, GpuOp op) {
    const std::vector<std::string> columns = input_columns(op);
    const std::size_t k = columns.size();
    std::ifstream f(path, std::ios::binary);
    if (!f) throw UsageError("--input " + path + ": cannot open the file");
    Inputs in;
    if (format_of(path, "--input") == FileFormat::f32) {
        std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        if (bytes.size() % (4 * k))
            throw UsageError("--input " + path + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of " +
                             std::to_string(k) + "-float elements (" + joined(columns) + ", " + std::to_string(4 * k) +
                             " bytes each)");
        const std::size_t n = bytes.size() / (4 * k);
        size_inputs(op, n, in);
        std::vector<float> v(k);
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t c = 0; c < k; ++c) {
                std::uint32_t w = 0;
                for (int b = 3; b >= 0; --b) w = (w << 8) | static_cast<unsigned char>(bytes[4 * (i * k + c) + std::size_t(b)]);
                std::memcpy(&v[c], &w, 4);  // little-endian on any host
            }
            store_element(op, v.data(), i, in);
        }
        return in;
    }
    std::string line;
    if (!std::getline(f, line)) throw UsageError("--input " + path + ": empty file (a CSV needs the header " + joined(columns) + ")");
    if (split_commas(trimmed(line)) != columns)
        throw UsageError("--input " + path + ": line 1 must be the header '" + joined(columns) + "' for --op " +
                         std::string(gpu_op_name(op)) + ", got '" + trimmed(line).substr(0, 80) + "'");
    std::vector<std::vector<float>> rows;
    std::size_t line_no = 1;
    while (std::getline(f, line)) {
        ++line_no;
        line = trimmed(line);
        if (line.empty()) continue;
        const std::vector<std::string> cells = split_commas(line);
        const std::string where = "--input " + path + ": row " + std::to_string(rows.size() + 1) + " (line " +
                                  std::to_string(line_no) + ")";
        if (cells.size() != k)
            throw UsageError(where + " has " + std::to_string(cells.size()) + " values, --op " +
                             std::string(gpu_op_name(op)) + " needs " + std::to_string(k) + " (" + joined(columns) + ")");
        std::vector<float> v(k);
        for (std::size_t c = 0; c < k; ++c) {
            const std::string& cell = cells[c];
            const char* first = cell.data() + (!cell.empty() && cell[0] == '+' ? 1 : 0);
            double d = 0;
            auto [ptr, ec] = std::from_chars(first, cell.data() + cell.size(), d);
            if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size())
                throw UsageError(where + ", column " + columns[c] + ": '" + cell.substr(0, 40) + "' is not a number");
            v[c] = static_cast<float>(d);
        }
        rows.push_back(std::move(v));
    }
    size_inputs(op, rows.size(), in);
    for (std::size_t i = 0; i < rows.size(); ++i) store_element(op, rows[i].data(), i, in);
    return in;
}

// An element the engine would not compute (the engine's own test, quatvk::input_status): a
// quaternion that is zero or not finite, or a t, point or translation that is not finite.
bool usable_element(GpuOp op, const Inputs& in, std::size_t i) {
    const bool two_quats = op == GpuOp::interpolate || op == GpuOp::compose;
    const bool vector = (op == GpuOp::rotate || op == GpuOp::to_matrix) && i < in.p.size();  // to-matrix: maybe none
    return input_status(in.a[i]) == InputStatus::ok && (!two_quats || input_status(in.b[i]) == InputStatus::ok) &&
           (op != GpuOp::interpolate || input_status(glm::vec4(in.t[i])) == InputStatus::ok) &&
           (!vector || input_status(glm::vec4(in.p[i], 0.0f)) == InputStatus::ok);
}
void refuse_invalid(const std::string& path, GpuOp op, const Inputs& in) {
    std::size_t count = 0, first = 0;
    for (std::size_t i = 0; i < in.a.size(); ++i)
        if (!usable_element(op, in, i)) first = count++ == 0 ? i : first;
    if (count == 0) return;
    const bool csv = format_of(path, "--input") == FileFormat::csv;
    throw UsageError("--input " + path + ": " + std::to_string(count) + " invalid element" + (count > 1 ? "s" : "") +
                     " (a zero, NaN or infinite quaternion, t, point or translation), the first at " +
                     (csv ? "row " + std::to_string(first + 1) : "element " + std::to_string(first) + " (0-based)"));
}

// Writes the results as CSV (header output_columns, shortest round-trip floats) or .f32.
void write_outputs(const std::string& path, GpuOp op, const Outputs& o, std::size_t n) {
    const FileFormat format = format_of(path, "--output");
    std::vector<float> v;
    v.reserve(n * output_columns(op).size());
    for (std::size_t i = 0; i < n; ++i) {
        if (op == GpuOp::rotate) {
            v.insert(v.end(), {o.p[i].x, o.p[i].y, o.p[i].z});
        } else if (op == GpuOp::to_matrix) {
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c) v.push_back(o.m[i].rows[r][c]);
        } else {
            v.insert(v.end(), {o.q[i].x, o.q[i].y, o.q[i].z, o.q[i].w});
        }
    }
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (format == FileFormat::f32) {
        for (float x : v) {
            std::uint32_t w = 0;
            std::memcpy(&w, &x, 4);
            const char b[4] = {char(w & 0xff), char((w >> 8) & 0xff), char((w >> 16) & 0xff), char(w >> 24)};
            f.write(b, 4);
        }
    } else {
        const std::size_t k = output_columns(op).size();
        f << joined(output_columns(op)) << "\n";
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t c = 0; c < k; ++c) f << format_float(v[i * k + c]) << (c + 1 < k ? "," : "\n");
    }
    f.close();
    if (!f) throw UsageError("--output " + path + ": cannot write the file");
}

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

int run_batch(const BatchArgs& args) {
    GpuOp op;
    GpuMode mode = GpuMode::slerp;
    try {
        op = parse_gpu_op(args.op);
        if (args.mode) mode = parse_gpu_mode(*args.mode);
    } catch (const InvalidInput& e) {
        throw UsageError(e.what());
    }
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
    if (args.device != "gpu" && args.device != "cpu")
        throw UsageError("--device must be gpu or cpu, got '" + args.device + "'");
    const bool on_gpu = args.device == "gpu";

    // A batch the host cannot hold is refused before anything is allocated (never bad_alloc).
    const double needed = double(n) * double(host_bytes_per_element(op)), available = available_host_bytes();
    if (available > 0 && needed > 0.8 * available)
        throw UsageError("--n " + args.n + ": the batch needs about " + gib(needed) + " of host memory for its inputs and " +
                         "outputs, and this machine has " + gib(available) + " available");
    Inputs in = file_input ? std::move(*file_input) : random_inputs(op, n, args.seed);
    Outputs out;
    allocate(op, n, out);
    std::string device_name = "CPU library, one thread";
    double call_s = 0, dispatch_s = 0;
    if (on_gpu) {
        EngineOptions options;
        options.check_inputs = true;  // the CLI always counts invalid elements (EngineOptions)
        Engine gpu(options);          // throws quatvk::Error naming what is missing: main prints it, exit 2
        device_name = gpu.device().name;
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
        call_s = timing.call_seconds;
        dispatch_s = timing.dispatch_seconds;
    } else {
        auto t0 = std::chrono::steady_clock::now();
        run_cpu(op, mode, in, out);
        call_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        dispatch_s = call_s;  // no dispatch on the CPU: the computation alone
    }

    std::optional<Verification> v;
    if (args.verify) v = verify_batch(op, mode, in, out);
    if (!args.output.empty()) write_outputs(args.output, op, out, n);
    const std::string mode_text = op == GpuOp::interpolate ? std::string(gpu_mode_name(mode)) : "";

    if (args.json) {
        nlohmann::json j = {{"op", std::string(gpu_op_name(op))},
                            {"mode", op == GpuOp::interpolate ? nlohmann::json(mode_text) : nlohmann::json(nullptr)},
                            {"n", n},
                            {"device", args.device},
                            {"device_name", device_name},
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
    } else {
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
    return v && !v->within ? 1 : 0;
}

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

void add_gpu_commands(CLI::App& app, Action& action) {
    auto devices_json = std::make_shared<bool>(false);
    auto d = app.add_subcommand("devices", "List the Vulkan devices with the limits the GPU engine uses");
    d->add_flag("--json", *devices_json, "print JSON");
    d->callback([&action, devices_json] { action = [devices_json] { return run_devices(*devices_json); }; });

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
