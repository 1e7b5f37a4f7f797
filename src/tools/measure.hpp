// Timing helpers shared by the `crowd` command and the benchmarks (bench/), so a median or a
// CPU time means the same thing in every printed figure.
#pragma once

#include <algorithm>
#include <vector>

#include <sys/resource.h>

namespace quatvk::tools {

// The middle element (upper middle for an even count); 0 for an empty list.
inline double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

// CPU seconds of the process, every thread (lavapipe's workers included): on a shared machine
// this says what a call costs better than the wall clock, which includes waiting for a core.
inline double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace quatvk::tools
