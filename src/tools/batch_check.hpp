// One batch of the GPU engine with its inputs and outputs, and its check against the CPU library in
// float and against float64: what `quatvk batch --verify` and `quatvk verify` share (batch_check.cpp).
#pragma once

#include <quatvk/compare.hpp>
#include <quatvk/engine.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace quatvk::tools {

// The check keeps float64 copies of the results: above this many elements it checks every k-th.
constexpr std::size_t kMaxVerified = std::size_t(1) << 22;

struct Inputs {
    std::vector<glm::quat> a, b;
    std::vector<float> t;
    std::vector<glm::vec3> p;  // points (rotate) or translations (to-matrix)
};

// The results of one batch, whichever kind the operation makes.
struct Outputs {
    std::vector<glm::quat> q;
    std::vector<glm::vec3> p;
    std::vector<Mat3x4> m;
    std::vector<NormalizeStatus> status;
};

// Uniform unit quaternions (normalized 4D Gaussians, mt19937 `seed`); t in [0,1]; points in
// [−1,1]³, translations in [−10,10]³; for normalize, a[i] scaled by 10^u, u in [−3,3].
Inputs random_inputs(GpuOp op, std::size_t n, std::uint32_t seed);
void allocate(GpuOp op, std::size_t n, Outputs& o);
void run_gpu(Engine& gpu, GpuOp op, GpuMode mode, const Inputs& in, Outputs& o);
void run_cpu(GpuOp op, GpuMode mode, const Inputs& in, Outputs& o);  // the CPU library in float

struct Verification {
    std::size_t elements = 0;  // how many were checked (all, or every k-th above kMaxVerified)
    CompareReport vs_cpu, vs_f64;
    double tolerance = 0;      // gpu_tolerance(op, mode)
    bool within = true;        // vs float64 within it, vs the CPU within twice it, all finite
    const char* unit = "rad";
};
// The GPU's `out` against the CPU library in float and against float64 (compare.hpp's metrics;
// lerp by components, interpolation with the equally short alternative at 180°; normalize's
// status must match exactly, else vs_f64 is infinite).
Verification verify_batch(GpuOp op, GpuMode mode, const Inputs& in, const Outputs& out);

}  // namespace quatvk::tools
