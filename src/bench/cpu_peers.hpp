// The CPU alternatives a user without quatvk's GPU path would run, and the machine's memory
// bandwidth: the peers and the ceiling `quatvk bench` measures the GPU rows against.
#pragma once

#include <glm/gtc/quaternion.hpp>

#include <cstddef>
#include <span>

namespace quatvk::bench {

// Hardware threads the parallel peers use.
int cpu_threads();

// out[i] = slerp_unit_interval_scalar(a[i], b[i], t[i]) (shaders/slerp_kernel.h: the very code of
// the GPU slerp), t in [0,1], split over `threads` threads, each running a loop GCC vectorizes
// for the best instruction set of the machine (AVX-512, AVX2 or SSE2, chosen at run time); one
// thread below 16384 elements.
void slerp_vectorized(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<const float> t,
                      std::span<glm::quat> out, int threads);

// memcpy of `bytes` from src to dst, split over `threads` threads (the bandwidth probe).
void parallel_copy(void* dst, const void* src, std::size_t bytes, int threads);

}  // namespace quatvk::bench
