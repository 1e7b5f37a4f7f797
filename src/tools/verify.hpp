// `quatvk verify`: a fixed list of named cases, each a GPU operation checked against a reference
// on one device with the bounds the README states. verify_cases.cpp holds the cases,
// cmd_verify.cpp the command (devices, filters, the stdout lines, JUnit, CSV and JSON).
#pragma once

#include <quatvk/compare.hpp>
#include <quatvk/device.hpp>
#include <quatvk/engine.hpp>

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace quatvk::tools::verify {

// What a case may need of a device beyond quatvk's baseline. A case needing one the device lacks
// is skipped with the reason, never failed.
enum class Feature {
    shader_int64,       // shaderInt64: the 64-bit buffer-access shaders
    lavapipe_bound,     // a bound measured on lavapipe only (slerp-trig: the driver's acos)
    wide_chunks,        // maxStorageBufferRange holds a chunk of more than one dispatch (kWideChunk vec4s)
};
// Elements of a chunk one dispatch of 65535 workgroups of 64 cannot cover: 65535 · 64 + 100.
constexpr std::size_t kWideChunk = 65535 * 64 + 100;
const char* feature_name(Feature f);  // "shaderInt64", "lavapipe", "wide-chunks"

// The features a device has, from the device itself (Device::shader_int64(), its driver), less
// those the caller pretends are absent (the test-only --pretend-missing).
std::set<Feature> device_features(const Device& device, const std::set<Feature>& pretend_absent);
// Why a case needing `needs` cannot run on a device with `present`, or nothing when it can.
std::optional<std::string> missing_feature(const std::vector<Feature>& needs, const std::set<Feature>& present);

// One measured quantity of a case and its bound: pass when worst <= bound (and finite).
struct Measure {
    std::string quantity;   // "vs float64", "local rotation", "wrong outputs", ...
    std::string unit;       // "rad", "component", "distance", "× extent", "count", ...
    double worst = 0, p999 = 0, bound = 0;
    bool within() const { return worst <= bound; }  // false for NaN
};

struct Outcome {
    std::vector<Measure> measures;
    // Batch operations: the GPU result against the float CPU library, elements per ULP bucket
    // (CompareReport::ulp_bucket_names()).
    std::optional<std::array<std::size_t, CompareReport::ulp_buckets>> ulp_histogram;
    std::size_t elements = 0;  // elements (or joints, vertices) compared with the reference
};

struct CaseContext {
    const Device& device;
    bool quick = false;
    // The batch engine the cases share on this device (made by the first that needs it, with
    // EngineOptions::check_inputs on, as the CLI's): pipelines are built once per device.
    mutable std::unique_ptr<Engine> batch;
};

struct Case {
    std::string name;         // hierarchical and stable: batch.interpolate.slerp.extrapolate
    std::string description;  // what runs, against which reference
    std::vector<Feature> needs;
    std::function<Outcome(const CaseContext&)> run;
    std::string family() const { return name.substr(0, name.rfind('.')); }
};

// Every case, in the order they run.
const std::vector<Case>& all_cases();

}  // namespace quatvk::tools::verify
