// The benchmark's parts (src/bench/*.cpp), called by run() in runner.cpp in this order.
#pragma once

#include "bench/bench.hpp"

#include <quatvk/engine.hpp>

#include <chrono>

namespace quatvk::bench {

// Host wall time of fn().
template <class Fn>
double time_seconds(Fn&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Timed runs of a row at size n: more at small n so each row runs ≥ ~50 ms in all.
int runs_for(std::size_t n, int base);

void measure_memory(Machine& machine, bool quick);                      // machine.cpp
void run_batch(Engine& engine, const Options& options, Report& report);  // batch_cases.cpp
void run_crowd(const Device& device, const Options& options, Report& report);  // crowd_cases.cpp
void run_skin(const Device& device, const Options& options, Report& report);   // skin_cases.cpp
void check_warm_calls(Report& report);                                   // machine.cpp
void measure_cold_start(Report& report);                                 // machine.cpp
void measure_frames_in_flight(const Device& device, bool quick, FramesInFlight& out);  // machine.cpp

}  // namespace quatvk::bench
