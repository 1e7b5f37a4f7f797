// One batch of the GPU engine and its check against the CPU library in float and against
// float64 (batch_check.hpp): what `quatvk batch` and `quatvk verify` share.
#include "tools/batch_check.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <span>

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

}  // namespace quatvk::tools
