// `quatvk bench`: the benchmark of src/bench on this machine — a table on stdout, a progress
// line on stderr, Google Benchmark JSON (--json) and SVG charts (--plot).
#include "bench/bench.hpp"
#include "tools/commands.hpp"
#include "tools/svg.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include <unistd.h>

namespace quatvk::tools {
namespace {

struct BenchArgs {
    bool quick = false;
    std::vector<std::string> sizes;
    int runs = 0;
    std::string json, plot;
    std::vector<std::string> gltf;
    long long instances = 1000, joints = 64;
};

const char* color_of(const std::string& device) {
    static const std::map<std::string, const char*> colors = {
        {"gpu", "#1f77b4"},          {"gpu zero-copy", "#17becf"},  {"gpu copy shader", "#7f7f7f"},
        {"cpu glm::slerp", "#d62728"}, {"cpu reference", "#ff7f0e"}, {"cpu vectorized", "#2ca02c"},
        {"gpu storage-buffer reads", "#9467bd"}, {"gpu quantized keys", "#8c564b"}};
    const auto it = colors.find(device);
    return it == colors.end() ? "#9467bd" : it->second;
}

// Throughput against N for each batch family, per device (whole call solid, GPU dispatch
// dashed), with the memory-bandwidth ceiling for the family's bytes per element; and accuracy
// against throughput at the largest N.
std::vector<std::string> write_plots(const bench::Report& report, const std::filesystem::path& dir) {
    std::vector<std::string> written;
    std::vector<std::string> families;
    for (const bench::Result& r : report.results)
        if (r.unit == "elements" && r.family != "submit" &&
            std::find(families.begin(), families.end(), r.family) == families.end())
            families.push_back(r.family);
    std::size_t largest = 0;
    for (const bench::Result& r : report.results)
        if (r.unit == "elements" && r.family != "submit") largest = std::max(largest, r.n);
    Chart accuracy{"Accuracy against speed, N = " + std::to_string(largest) + " (whole call)",
                   "million elements per second", "largest error against float64 (rad, or component)", true, true,
                   {}, {}};
    std::map<std::string, ChartSeries> accuracy_by_device;
    for (const std::string& family : families) {
        Chart chart{family + ": throughput against batch size", "N (elements per call)",
                    "million elements per second", true, true, {}, {}};
        std::map<std::string, ChartSeries> whole, dispatch;
        std::vector<std::string> order;
        double bytes = 0;
        for (const bench::Result& r : report.results) {
            if (r.family != family) continue;
            bytes = r.bytes_per_item;
            if (!whole.count(r.device)) {
                order.push_back(r.device);
                whole[r.device] = {r.device + (r.threads > 1 ? " (" + std::to_string(r.threads) + " threads)" : ""),
                                   color_of(r.device), {}, {}, false, true, {}, false};
                dispatch[r.device] = {r.device + ", dispatch only", color_of(r.device), {}, {}, true, false, {}, false};
            }
            if (r.device != "gpu copy shader") {  // the copy shader has no whole call
                whole[r.device].x.push_back(double(r.n));
                whole[r.device].y.push_back(r.items_per_second() / 1e6);
            }
            if (r.dispatch.runs) {
                dispatch[r.device].x.push_back(double(r.n));
                dispatch[r.device].y.push_back(r.dispatch_items_per_second() / 1e6);
            }
            if (r.n == largest && !std::isnan(r.error) && r.error > 0) {
                ChartSeries& a = accuracy_by_device[r.device];
                if (a.name.empty()) a = {r.device, color_of(r.device), {}, {}, false, true, {}, true};
                a.x.push_back(r.items_per_second() / 1e6);
                a.y.push_back(r.error);
                a.labels.push_back(family);
            }
        }
        for (const std::string& d : order) {
            if (!whole[d].x.empty()) chart.series.push_back(whole[d]);
            if (!dispatch[d].x.empty()) chart.series.push_back(dispatch[d]);
        }
        if (report.machine.bandwidth() > 0 && bytes > 0)
            chart.lines.push_back({"memory bandwidth / " + std::to_string(int(bytes)) + " B", "#000000",
                                   report.machine.bandwidth() / bytes / 1e6});
        std::string file = "throughput_" + family + ".svg";
        std::replace(file.begin(), file.end(), '/', '_');
        write_text_file(dir / file, svg_chart(chart));
        written.push_back((dir / file).string());
    }
    for (auto& [device, series] : accuracy_by_device) {
        (void)device;
        series.points_only = true;  // a scatter: one point per family
        accuracy.series.push_back(series);
    }
    write_text_file(dir / "accuracy.svg", svg_chart(accuracy));
    written.push_back((dir / "accuracy.svg").string());
    return written;
}

// Sizes as given ("1000,1e5,4e6"): whole numbers from 1 to 2^26.
std::vector<std::size_t> parse_sizes(const std::vector<std::string>& items) {
    std::vector<std::size_t> out;
    for (const std::string& item : items) {
        std::size_t start = 0;
        while (start <= item.size()) {
            const std::size_t comma = std::min(item.find(',', start), item.size());
            const std::string text = item.substr(start, comma - start);
            const std::vector<double> v = parse_numbers({text});
            if (v[0] < 1 || v[0] > double(std::size_t(1) << 26) || v[0] != std::floor(v[0]))
                throw UsageError("--sizes: '" + text + "' is not a whole number from 1 to 67108864");
            out.push_back(static_cast<std::size_t>(v[0]));
            start = comma + 1;
        }
    }
    return out;
}

// glTF files given directly, and the .gltf/.glb files in folders and their subfolders (sorted;
// sample-model collections keep one model per folder).
std::vector<std::string> model_files(const std::vector<std::string>& paths) {
    std::vector<std::string> out;
    for (const std::string& p : paths) {
        std::error_code ec;
        if (std::filesystem::is_directory(p, ec)) {
            std::set<std::string> found;
            for (const auto& entry : std::filesystem::recursive_directory_iterator(p, ec)) {
                const std::string ext = entry.path().extension().string();
                if (entry.is_regular_file() && (ext == ".gltf" || ext == ".glb")) found.insert(entry.path().string());
            }
            if (found.empty()) throw UsageError("--gltf " + p + ": no .gltf or .glb file in the folder");
            out.insert(out.end(), found.begin(), found.end());
        } else if (std::filesystem::is_regular_file(p, ec)) {
            out.push_back(p);
        } else {
            throw UsageError("--gltf " + p + ": no such file or folder");
        }
    }
    return out;
}

int run_bench(const BenchArgs& a) {
    if (a.runs < 0 || a.runs > 1000) throw UsageError("--runs must be between 1 and 1000");
    if (a.instances < 1 || a.instances > 100000) throw UsageError("--instances must be between 1 and 100000");
    if (a.joints < 1 || a.joints > 1024) throw UsageError("--joints must be between 1 and 1024");
    bench::Options o;
    o.quick = a.quick;
    o.sizes = parse_sizes(a.sizes);
    o.runs = a.runs;
    o.gltf_files = model_files(a.gltf);
    o.crowd_instances = static_cast<std::size_t>(a.instances);
    o.crowd_joints = static_cast<std::size_t>(a.joints);
    if (!a.plot.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(a.plot, ec);
        if (!std::filesystem::is_directory(a.plot)) throw UsageError("--plot " + a.plot + ": cannot create the folder");
    }
    if (!a.json.empty()) write_text_file(a.json, "");  // fail now, not after minutes of measuring
    // Progress on stderr, one line rewritten in place on a terminal, a line each otherwise.
    const auto t0 = std::chrono::steady_clock::now();
    const bool tty = isatty(fileno(stderr));
    o.progress = [&](const std::string& what) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, tty ? "\r\033[K[%6.1f s] %s" : "[%6.1f s] %s\n", s, what.c_str());
        std::fflush(stderr);
    };
    const bench::Report report = bench::run(o);
    if (tty) std::fprintf(stderr, "\r\033[K");
    bench::print_table(report, stdout);
    if (!a.json.empty()) {
        write_text_file(a.json, bench::to_json(report));
        std::printf("wrote %s\n", a.json.c_str());
    }
    if (!a.plot.empty())
        for (const std::string& f : write_plots(report, a.plot)) std::printf("wrote %s\n", f.c_str());
    return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
    auto args = std::make_shared<BenchArgs>();
    auto* c = app.add_subcommand(
        "bench",
        "Measure every batch operation and the crowd sampler on the GPU and the CPU peers in one run, against "
        "the machine's memory bandwidth and a copy shader; a table, --json (Google Benchmark format), --plot");
    c->add_flag("--quick", args->quick, "a subset in under a minute: N = 1e3, 1e5, 4e6; slerp and nlerp");
    c->add_option("--sizes", args->sizes, "batch sizes, e.g. 1000,1e5,4e6 (default 1e3 ... 1.6e7)");
    c->add_option("--runs", args->runs, "timed runs per row at large N (default 7, quick 5; more at small N)");
    c->add_option("--json", args->json, "also write the results in Google Benchmark's JSON format");
    c->add_option("--plot", args->plot, "also write SVG charts into this folder");
    c->add_option("--gltf", args->gltf, "glTF files or folders of them: each model sampled as a crowd");
    c->add_option("--instances", args->instances, "instances of the crowd cases (default 1000)");
    c->add_option("--joints", args->joints, "joints of the procedural character (default 64)");
    c->callback([&action, args] { action = [args] { return run_bench(*args); }; });
}

}  // namespace quatvk::tools
