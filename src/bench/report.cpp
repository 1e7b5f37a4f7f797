// The benchmark's outputs: the table on stdout, and Google Benchmark's JSON format.
#include "bench/bench.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <string>

namespace quatvk::bench {

std::string Result::name() const { return family + "/" + device + "/N:" + std::to_string(n); }

const Result* Report::find(const std::string& family, const std::string& device, std::size_t n) const {
    for (const Result& r : results)
        if (r.family == family && r.device == device && r.n == n) return &r;
    return nullptr;
}

namespace {

// The row each family's ratios are taken against: scalar glm::slerp where the family has it
// (the naive baseline), else the library's CPU reference.
const Result* baseline_of(const Report& report, const Result& r) {
    if (const Result* g = report.find(r.family, "cpu glm::slerp", r.n)) return g;
    return report.find(r.family, "cpu reference", r.n);
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

}  // namespace

void print_table(const Report& report, std::FILE* out) {
    const Machine& m = report.machine;
    std::fprintf(out, "quatvk %s bench%s on %s, %d threads; device %s (%s)\n", m.quatvk_version.c_str(),
                 report.quick ? " --quick" : "", m.cpu.c_str(), m.threads, m.device.c_str(), m.driver.c_str());
    std::fprintf(out,
                 "memory bandwidth (memcpy of %.0f MiB, read + write counted): %.1f GB/s on %d threads "
                 "[%.1f-%.1f], %.1f GB/s on one\n",
                 m.copy_bytes / 2 / (1 << 20), m.bandwidth() / 1e9, m.threads,
                 m.copy_bytes / m.copy_all_threads.max / 1e9, m.copy_bytes / m.copy_all_threads.min / 1e9,
                 m.bandwidth_one_thread() / 1e9);
    std::fprintf(out,
                 "call = the whole call (upload + dispatch + read-back, or the CPU loop), median [fastest]; "
                 "dispatch = device timestamps; x base = speed over scalar glm::slerp (slerp) or the CPU "
                 "reference (others) in the same run; bw = bytes moved per second / memory bandwidth\n");
    std::string last;
    for (const Result& r : report.results) {
        const std::string block = r.family + " N=" + std::to_string(r.n);
        if (block != last) {
            std::fprintf(out, "\n%s, %zu %s\n", r.family.c_str(), r.n, r.unit.c_str());
            std::fprintf(out, "  %-24s %3s %10s %10s %9s %7s %6s %10s %7s %10s %9s\n", "device", "thr", "call ms",
                         "fastest", "M/s", "GB/s", "bw", "disp. M/s", "x base", "error", "tolerance");
            last = block;
        }
        const double rate = r.items_per_second();
        const double gbs = rate * r.bytes_per_item / 1e9;
        const Result* base = baseline_of(report, r);
        const std::string thr = r.threads ? std::to_string(r.threads) : "-";
        std::fprintf(out, "  %-24s %3s %10.3f %10.3f %9.1f %7.2f %5.0f%% %10s %7s %10s %9s\n", r.device.c_str(),
                     thr.c_str(), r.call.median * 1e3, r.call.min * 1e3, rate / 1e6, gbs,
                     m.bandwidth() > 0 ? 100 * gbs * 1e9 / m.bandwidth() : 0.0,
                     r.dispatch.runs ? fmt("%.1f", r.dispatch_items_per_second() / 1e6).c_str() : "-",
                     base && base->call.runs ? fmt("%.2f", base->call.median / r.call.median).c_str() : "-",
                     std::isnan(r.error) ? "-" : fmt("%.2g", r.error).c_str(),
                     std::isnan(r.tolerance) ? "-" : fmt("%.2g", r.tolerance).c_str());
    }
    if (!report.cold_starts.empty()) {
        std::fprintf(out, "\ncold start (new device + pipelines + first slerp of 1000):");
        for (const ColdStart& c : report.cold_starts) std::fprintf(out, "  %s %.1f ms;", c.what.c_str(), c.seconds * 1e3);
        std::fprintf(out, "\n");
    }
    for (const WarmCallCheck& w : report.warm_calls)
        std::fprintf(out, "warm calls, %s: %lld allocations (operator new) in %d calls\n", w.what.c_str(),
                     w.allocations, w.calls);
    if (const FramesInFlight& f = report.frames_in_flight; f.one_frame_bytes)
        std::fprintf(out,
                     "frames in flight (%zu instances, %zu clips, one resident set of %.1f MiB): 1 frame %.1f MiB, "
                     "3 frames %.1f MiB (%.2fx), %zu pipelines made by frames 2 and 3\n",
                     f.instances, f.clips, double(f.set_bytes) / 1048576.0, double(f.one_frame_bytes) / 1048576.0,
                     double(f.three_frame_bytes) / 1048576.0, f.ratio(), f.pipelines_added);
    if (const std::vector<Ratio> rs = ratios(report); !rs.empty()) {
        std::fprintf(out, "\nratios of rows of this run (measured, no goal):\n");
        for (const Ratio& r : rs) std::fprintf(out, "  %-72s %10.3g\n", r.what.c_str(), r.value);
    }
    std::fprintf(out, "\ntargets (ratios of rows of this run):\n");
    for (const Target& t : targets(report))
        std::fprintf(out, "  %-72s %10.3g  goal %-14s %s\n", t.what.c_str(), t.value, t.goal.c_str(),
                     t.met ? "met" : "MISSED");
    std::fprintf(out, "whole run: %.1f s\n", report.seconds);
}

std::string to_json(const Report& report) {
    using nlohmann::json;
    const Machine& m = report.machine;
    char date[32];
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));
    json context = {{"date", date},
                    {"executable", "quatvk bench"},
                    {"num_cpus", m.threads},
                    {"cpu", m.cpu},
                    {"library_build_type", "release"},
                    {"quatvk_version", m.quatvk_version},
                    {"device", m.device},
                    {"driver", m.driver},
                    {"quick", report.quick},
                    {"memory_bandwidth_bytes_per_second", m.bandwidth()},
                    {"memory_bandwidth_one_thread_bytes_per_second", m.bandwidth_one_thread()},
                    {"time_note", "real_time and cpu_time are both the median wall time of the whole call "
                                  "(the GPU's work is not this process's CPU time)"}};
    json cold = json::array(), warm = json::array();
    for (const ColdStart& c : report.cold_starts) cold.push_back({{"what", c.what}, {"seconds", c.seconds}});
    for (const WarmCallCheck& w : report.warm_calls)
        warm.push_back({{"what", w.what}, {"allocations", w.allocations}, {"calls", w.calls}});
    context["cold_start"] = cold;
    context["warm_calls"] = warm;
    const FramesInFlight& f = report.frames_in_flight;
    context["frames_in_flight"] = {{"instances", f.instances},          {"clips", f.clips},
                                   {"set_bytes", f.set_bytes},          {"one_frame_bytes", f.one_frame_bytes},
                                   {"three_frame_bytes", f.three_frame_bytes}, {"pipelines_added", f.pipelines_added}};
    context["allocations_counted"] = report.allocations_counted;
    json measured = json::array();
    for (const Ratio& r : ratios(report)) measured.push_back({{"what", r.what}, {"value", r.value}});
    context["ratios"] = measured;
    json benchmarks = json::array();
    std::map<std::string, int> family_index;
    for (const Result& r : report.results) {
        const auto [it, inserted] = family_index.emplace(r.family + "/" + r.device, int(family_index.size()));
        const double ms = r.call.median * 1e3;
        json b = {{"name", r.name()},
                  {"family_index", it->second},
                  {"run_name", r.name()},
                  {"run_type", "iteration"},
                  {"repetitions", 1},
                  {"repetition_index", 0},
                  {"threads", std::max(r.threads, 1)},
                  {"iterations", r.call.runs},
                  {"real_time", ms},
                  {"cpu_time", ms},
                  {"time_unit", "ms"},
                  {"items_per_second", r.items_per_second()},
                  {"bytes_per_second", r.items_per_second() * r.bytes_per_item},
                  {"N", r.n},
                  {"unit", r.unit},
                  {"min_ms", r.call.min * 1e3},
                  {"max_ms", r.call.max * 1e3},
                  {"bytes_per_item", r.bytes_per_item},
                  {"fraction_of_memory_bandwidth",
                   m.bandwidth() > 0 ? r.items_per_second() * r.bytes_per_item / m.bandwidth() : 0.0}};
        if (r.dispatch.runs) {
            b["dispatch_ms"] = r.dispatch.median * 1e3;
            b["dispatch_items_per_second"] = r.dispatch_items_per_second();
        }
        if (!std::isnan(r.error)) {
            b["error"] = r.error;
            b["error_unit"] = r.error_unit;
        }
        if (!std::isnan(r.tolerance)) b["tolerance"] = r.tolerance;
        if (!r.note.empty()) b["label"] = r.note;
        benchmarks.push_back(std::move(b));
    }
    return json{{"context", context}, {"benchmarks", benchmarks}}.dump(2) + "\n";
}

}  // namespace quatvk::bench
