// Compiled with OpenMP and -fno-math-errno (CMakeLists.txt): without the latter GCC keeps sqrt's
// errno branch and vectorizes nothing ("control flow in loop"); results are IEEE either way.
#include "bench/cpu_peers.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstring>

#include <omp.h>

namespace quatvk::bench {

// The shader's kernel, compiled as C++ with GLM standing in for GLSL's built-ins.
namespace kernel {
using glm::abs;
using glm::dot;
using glm::inversesqrt;
using glm::min;
using glm::vec2;
using glm::vec4;
#include "slerp_kernel.h"
}  // namespace kernel

namespace {

// One thread's share. target_clones: one copy per instruction set, picked when the program
// loads (an installed quatvk runs on any x86-64, unlike -march=native).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void slerp_range(const glm::vec4* __restrict a, const glm::vec4* __restrict b, const float* __restrict t,
                 glm::vec4* __restrict out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out[i] = kernel::slerp_unit_interval_scalar(a[i], b[i], t[i]);
}

// Splits [0, n) into `threads` contiguous ranges and calls fn(first, count) on each in parallel.
template <class Fn>
void parallel_ranges(std::size_t n, int threads, Fn fn) {
    threads = std::max(1, threads);
#pragma omp parallel num_threads(threads)
    {
        const auto k = static_cast<std::size_t>(omp_get_thread_num()), m = static_cast<std::size_t>(omp_get_num_threads());
        const std::size_t lo = n * k / m, hi = n * (k + 1) / m;
        if (hi > lo) fn(lo, hi - lo);
    }
}

}  // namespace

int cpu_threads() { return std::max(1, omp_get_max_threads()); }

void slerp_vectorized(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<const float> t,
                      std::span<glm::quat> out, int threads) {
    // glm::quat and glm::vec4 are both x, y, z, w in memory (GLM's default layout, static_assert below).
    static_assert(sizeof(glm::quat) == sizeof(glm::vec4));
    const auto* av = reinterpret_cast<const glm::vec4*>(a.data());
    const auto* bv = reinterpret_cast<const glm::vec4*>(b.data());
    auto* ov = reinterpret_cast<glm::vec4*>(out.data());
    parallel_ranges(out.size(), threads,
                    [&](std::size_t i, std::size_t n) { slerp_range(av + i, bv + i, t.data() + i, ov + i, n); });
}

void slerp_glm_scalar(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<const float> t,
                      std::span<glm::quat> out) {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = glm::slerp(a[i], b[i], t[i]);
}

void parallel_copy(void* dst, const void* src, std::size_t bytes, int threads) {
    parallel_ranges(bytes, threads, [&](std::size_t i, std::size_t n) {
        std::memcpy(static_cast<char*>(dst) + i, static_cast<const char*>(src) + i, n);
    });
}

}  // namespace quatvk::bench
