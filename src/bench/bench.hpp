// The benchmark behind `quatvk bench`: every batch operation and the crowd sampler on the GPU
// (through Vulkan) and their CPU peers, measured in one run beside the machine's own limits (its
// memory bandwidth, a copy shader that moves the same bytes, the fixed cost of one submit).
//
// Method (the same for every row, so rows of one run compare):
//  - warm-up calls first (pipelines compiled, buffers allocated, pages touched);
//  - the rows of one size are interleaved run by run (A, B, C, A, B, C, …): a core's speed
//    changes by up to 1.7× within seconds on a shared machine, and interleaving gives every row
//    the same share of it; medians with min–max;
//  - every run reads a different slice of a large input (≥ 64 MiB in all), so a small case does
//    not just measure a warm cache;
//  - each row's error against float64, computed on its last run's output: a fast wrong answer is
//    not a result.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace quatvk::bench {

struct Options {
    bool quick = false;                      // a subset in under a minute
    std::vector<std::size_t> sizes;          // batch sizes; empty: 1e3 … 1.6e7 (quick: 1e3, 1e5, 4e6)
    int runs = 0;                            // timed runs per row at large N; 0: 7 (quick: 5)
    std::vector<std::string> gltf_files;     // models sampled as crowds (their first animation)
    std::size_t crowd_instances = 1000;      // the procedural crowd
    std::size_t crowd_joints = 64;
    std::function<void(const std::string&)> progress;  // one line of what runs now (may be empty)
};

// Median, fastest and slowest of a row's timed runs, in seconds (runs = 0: not measured).
struct Stats {
    double median = 0, min = 0, max = 0;
    int runs = 0;
};
Stats stats(std::vector<double> seconds);

struct Result {
    std::string family;    // what is computed: "interpolate/slerp", "compose", "crowd/sample+hierarchy", …
    std::string device;    // who computes it: "gpu", "gpu zero-copy", "gpu copy shader", "cpu glm::slerp", …
    std::size_t n = 0;     // items per call
    std::string unit = "elements";  // or "joints"
    int threads = 1;       // host threads of a CPU row; 0 for a GPU row (the driver's own)
    Stats call;            // the whole call: upload + dispatch + read-back (or the CPU loop)
    Stats dispatch;        // device timestamps around the dispatches (GPU rows)
    double bytes_per_item = 0;  // bytes read + written per item by the operation itself
    double error = NAN;         // largest error against float64 on the last run's output
    std::string error_unit;     // "rad", "m", "component"
    double tolerance = NAN;     // the engine's stated bound for this case, where there is one
    std::string note;

    std::string name() const;   // "interpolate/slerp/gpu/N:4000000"
    double items_per_second() const { return call.runs ? double(n) / call.median : 0; }
    double dispatch_items_per_second() const { return dispatch.runs ? double(n) / dispatch.median : 0; }
};

struct Machine {
    std::string cpu;             // /proc/cpuinfo model name
    int threads = 1;             // hardware threads the CPU peers use
    std::string device, driver;  // the Vulkan device the GPU rows ran on
    std::string quatvk_version;
    Stats copy_all_threads;      // one large memcpy split over all threads (seconds per copy)
    Stats copy_one_thread;
    double copy_bytes = 0;       // bytes read + written by one copy
    double bandwidth() const { return copy_all_threads.runs ? copy_bytes / copy_all_threads.median : 0; }
    double bandwidth_one_thread() const { return copy_one_thread.runs ? copy_bytes / copy_one_thread.median : 0; }
};

// Checks of what a warm call does (the engine's claim: no pipeline, no allocation per call).
struct WarmCallCheck {
    std::string what;
    long long allocations = 0;  // operator new calls in the process over `calls` warm calls
    int calls = 0;
};

struct ColdStart {
    std::string what;  // "shader cache disabled", "shader cache empty", "shader cache warm"
    double seconds = 0;
};

// N frames in flight over one resident set (anim_resident.hpp): quatvk's device buffers
// (Device::buffer_bytes) with the set alone, then with 1 and 3 engines that each sampled the
// crowd, and the pipelines the 2nd and 3rd engine made.
struct FramesInFlight {
    std::size_t instances = 0, clips = 0, set_bytes = 0, one_frame_bytes = 0, three_frame_bytes = 0;
    std::size_t pipelines_added = 0;  // by engines 2 and 3
    double ratio() const { return one_frame_bytes ? double(three_frame_bytes) / double(one_frame_bytes) : 0; }
};

struct Report {
    Machine machine;
    FramesInFlight frames_in_flight;
    std::vector<Result> results;
    std::vector<WarmCallCheck> warm_calls;
    bool allocations_counted = false;  // false in a sanitizer build (no counting operator new)
    std::vector<ColdStart> cold_starts;
    bool quick = false;
    double seconds = 0;  // the whole run
    const Result* find(const std::string& family, const std::string& device, std::size_t n) const;
};

// Runs every case. Throws quatvk::Error without a Vulkan device (the caller says so; the CPU
// rows alone would not answer what the benchmark is for).
Report run(const Options& options);

// The speed targets of issue 10 as ratios of rows of this run (a row that was not measured,
// e.g. with --sizes, is left out).
struct Target {
    std::string what;
    double value = 0;
    std::string goal;  // "≥ 10", "≤ 1.5", "< 1e-4 s", ...
    bool met = false;
};
std::vector<Target> targets(const Report& report);

// Measured ratios of rows of this run that have no goal (skin_cases.cpp): the skin cache's DQS
// over LBS time, GPU over CPU reference speed, and LBS with K morph targets over K = 0.
struct Ratio {
    std::string what;
    double value = 0;
};
std::vector<Ratio> ratios(const Report& report);

// A readable table (one block per family and size), the machine first.
void print_table(const Report& report, std::FILE* out);
// Google Benchmark's JSON format (context + one entry per row, counters for the rest), so that
// compare.py from libbenchmark-tools diffs two runs.
std::string to_json(const Report& report);

}  // namespace quatvk::bench
