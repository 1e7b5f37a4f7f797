// Compiled with -fno-math-errno (CMakeLists.txt): without it GCC keeps sqrt's errno branch and
// vectorizes nothing ("control flow in loop"); results are IEEE either way.
//
// Threads: std::thread per call, joined, no pool. An OpenMP team was tried first: its idle
// threads spin after each parallel region and took the cores from lavapipe's workers in the GPU
// rows interleaved with it.
#include "bench/cpu_peers.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstring>

#include <thread>
#include <vector>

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

// Splits [0, n) into `threads` contiguous ranges and calls fn(first, count) on each in parallel
// (the calling thread takes the first range). Below `serial_below` items one thread does it all:
// starting a thread costs tens of microseconds, what a few thousand slerps take.
template <class Fn>
void parallel_ranges(std::size_t n, int threads, std::size_t serial_below, Fn fn) {
    const std::size_t m = n < serial_below ? 1 : static_cast<std::size_t>(std::max(1, threads));
    std::vector<std::thread> workers;
    for (std::size_t k = 1; k < m; ++k)
        workers.emplace_back([&, k] {
            const std::size_t lo = n * k / m, hi = n * (k + 1) / m;
            if (hi > lo) fn(lo, hi - lo);
        });
    if (n / m > 0) fn(0, n / m);
    for (std::thread& w : workers) w.join();
}

}  // namespace

int cpu_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void slerp_vectorized(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<const float> t,
                      std::span<glm::quat> out, int threads) {
    // glm::quat and glm::vec4 are both x, y, z, w in memory (GLM's default layout, static_assert below).
    static_assert(sizeof(glm::quat) == sizeof(glm::vec4));
    const auto* av = reinterpret_cast<const glm::vec4*>(a.data());
    const auto* bv = reinterpret_cast<const glm::vec4*>(b.data());
    auto* ov = reinterpret_cast<glm::vec4*>(out.data());
    parallel_ranges(out.size(), threads, 16384,
                    [&](std::size_t i, std::size_t n) { slerp_range(av + i, bv + i, t.data() + i, ov + i, n); });
}

void parallel_copy(void* dst, const void* src, std::size_t bytes, int threads) {
    parallel_ranges(bytes, threads, 1 << 20, [&](std::size_t i, std::size_t n) {
        std::memcpy(static_cast<char*>(dst) + i, static_cast<const char*>(src) + i, n);
    });
}

}  // namespace quatvk::bench
