// `quatvk verify`: runs the cases of verify_cases.cpp on each chosen device and reports them, one
// line per case on stdout, and optionally as JUnit XML, deqp-runner's results.csv and JSON.
// Exit status: 0 all passed or skipped, 1 a case failed, 2 bad usage or no device.
#include "tools/commands.hpp"
#include "tools/verify_run.hpp"

#include <quatvk/version.hpp>

#include <nlohmann/json.hpp>

#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <utility>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace quatvk::tools {

namespace {

using namespace quatvk::tools::verify;

std::string describe_failure(const CaseResult& r) {
    std::string s;
    for (const Measure& m : r.outcome.measures)
        if (!m.within())
            s += (s.empty() ? "" : "; ") + m.quantity + " worst " + number(m.worst) + " " + m.unit + " over the bound " +
                 number(m.bound) + " (p99.9 " + number(m.p999) + ")";
    if (r.injected) s += " [failure injected for testing: bounds set to -1, below anything measured]";
    return s;
}

CaseResult run_case(const Case& c, const CaseContext& context, const std::set<Feature>& features, const VerifyArgs& args) {
    CaseResult r;
    r.c = &c;
    const auto t0 = std::chrono::steady_clock::now();
    if (const std::optional<std::string> why = missing_feature(c.needs, features)) {
        r.status = Status::skip;
        r.message = *why;
        return r;
    }
    const ValidationCounts before = validation_counts();
    try {
        if (std::find(args.inject_exception.begin(), args.inject_exception.end(), c.name) != args.inject_exception.end())
            throw std::runtime_error("exception injected for testing (--inject-exception)");
        r.outcome = c.run(context);
        r.injected = std::find(args.inject_failure.begin(), args.inject_failure.end(), c.name) != args.inject_failure.end();
        if (r.injected)
            for (Measure& m : r.outcome.measures) m.bound = -1;  // nothing is within a negative bound
        const bool within = std::all_of(r.outcome.measures.begin(), r.outcome.measures.end(), [](const Measure& m) { return m.within(); });
        r.status = within && !r.outcome.measures.empty() ? Status::pass : Status::fail;
        if (r.status == Status::fail) r.message = r.outcome.measures.empty() ? "nothing measured" : describe_failure(r);
    } catch (const std::exception& e) {
        r.status = Status::fail;
        r.message = std::string("exception: ") + quatvk::printable_line(e.what());
    }
    // With the validation layer on (QUATVK_VALIDATION=1), a message during the case fails it, as
    // it fails the tests. The engines a case made are gone by now, so leaks count too.
    const std::uint64_t messages = validation_counts().total() - before.total();
    r.validation_messages = messages;
    if (messages > 0) {
        r.status = Status::fail;
        r.message += (r.message.empty() ? "" : "; ") + std::to_string(messages) + " validation-layer message(s), on stderr";
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

std::string case_line(const CaseResult& r, const std::string& prefix) {
    char buf[512];
    const Measure* m = r.headline();
    if (r.status == Status::skip || !m) {
        std::snprintf(buf, sizeof buf, "%-48s %s  %s", (prefix + r.c->name).c_str(), status_name(r.status), r.message.c_str());
        return buf;
    }
    std::snprintf(buf, sizeof buf, "%-48s %s  worst %-9s p99.9 %-9s bound %-9s %-12s %8.1f ms", (prefix + r.c->name).c_str(),
                  status_name(r.status), number(m->worst).c_str(), number(m->p999).c_str(),
                  number(m->bound).c_str(), m->unit.c_str(), r.seconds * 1e3);
    std::string line = buf;
    line += "  (" + m->quantity + ")";
    if (r.status == Status::fail) line += "  " + r.message;
    return line;
}

void write_file(const std::string& path, const std::string& option, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw UsageError(option + " " + path + ": cannot write the file");
}

// ----- devices and cases --------------------------------------------------------------------------
// The ContextOptions::device strings of the chosen devices: "" (quatvk's choice), every index for
// "all", or the one index or name part given, checked against the loader's list.
std::vector<std::string> chosen_devices(const std::string& device, const std::vector<DeviceInfo>& list) {
    if (list.empty()) throw Error("no Vulkan device (install mesa-vulkan-drivers for lavapipe)");
    if (device.empty()) return {""};
    std::vector<std::string> out;
    if (device == "all") {
        for (const DeviceInfo& d : list) out.push_back(std::to_string(d.index));
        return out;
    }
    std::string known;
    for (const DeviceInfo& d : list) known += (known.empty() ? "" : ", ") + std::to_string(d.index) + " " + d.name;
    if (!device.empty() && std::all_of(device.begin(), device.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
        if (device.size() > 9 || std::stoul(device) >= list.size())
            throw UsageError("--device " + device + ": no such device (the loader lists " + known + ")");
        return {device};
    }
    for (const DeviceInfo& d : list)
        if (d.name.find(device) != std::string::npos) return {std::to_string(d.index)};
    throw UsageError("--device '" + device + "': no device's name contains it (the loader lists " + known + ")");
}

std::vector<const Case*> selected_cases(const std::string& glob) {
    std::vector<const Case*> out;
    for (const Case& c : all_cases())
        if (fnmatch(glob.c_str(), c.name.c_str(), 0) == 0) out.push_back(&c);
    if (out.empty()) throw UsageError("--cases '" + glob + "' matches no case (quatvk verify --list shows them)");
    return out;
}

void check_case_names(const std::vector<std::string>& names, const char* option) {
    for (const std::string& n : names)
        if (std::none_of(all_cases().begin(), all_cases().end(), [&n](const Case& c) { return c.name == n; }))
            throw UsageError(std::string(option) + " '" + n + "': no such case");
}

int run_verify(const VerifyArgs& args) {
    if (args.list) {
        for (const Case& c : all_cases()) {
            std::string needs;
            for (Feature f : c.needs) needs += std::string(needs.empty() ? " [needs " : ", ") + feature_name(f);
            std::printf("%s\n    %s%s\n", c.name.c_str(), c.description.c_str(), needs.empty() ? "" : (needs + "]").c_str());
        }
        return 0;
    }
    const std::vector<const Case*> cases = selected_cases(args.cases);
    check_case_names(args.inject_failure, "--inject-failure");
    check_case_names(args.inject_exception, "--inject-exception");
    std::set<Feature> pretend;
    for (const std::string& f : args.pretend_missing) {
        if (f == "shaderInt64") pretend.insert(Feature::shader_int64);
        else if (f == "lavapipe") pretend.insert(Feature::lavapipe_bound);
        else if (f == "wide-chunks") pretend.insert(Feature::wide_chunks);
        else throw UsageError("--pretend-missing '" + f + "': expected shaderInt64, lavapipe or wide-chunks");
    }
    const std::pair<std::string, const char*> outputs[] = {{args.junit, "--junit"}, {args.csv, "--csv"}, {args.json, "--json"}};
    for (const auto& [path, option] : outputs)
        if (!path.empty()) write_file(path, option, "");  // refused before any work, not after minutes
    const std::vector<DeviceInfo> list = list_devices();  // throws Error without a loader or driver: exit 2
    const std::vector<std::string> devices = chosen_devices(args.device, list);

    std::vector<DeviceRun> runs;
    const ValidationCounts validation_before = validation_counts();
    std::uint64_t in_cases = 0;  // messages the cases were failed for
    for (const std::string& which : devices) {
        ContextOptions options;
        options.device = which;
        const Device device(options);  // throws Error naming what is missing: exit 2
        DeviceRun run;
        run.info = device.info();
        run.features = device_features(device, pretend);
        const std::string prefix = devices.size() > 1 ? std::to_string(run.info.index) + "/" : "";
        std::printf("# device %u: %s (%s, Vulkan %s, driver %s)%s\n", run.info.index, run.info.name.c_str(), run.info.type.c_str(),
                    run.info.api_version.c_str(), run.info.driver.c_str(), args.quick ? ", quick" : "");
        std::fflush(stdout);
        const auto t0 = std::chrono::steady_clock::now();
        {
            CaseContext context{device, args.quick, nullptr};
            for (const Case* c : cases) {
                run.results.push_back(run_case(*c, context, run.features, args));
                std::printf("%s\n", case_line(run.results.back(), prefix).c_str());
                std::fflush(stdout);
            }
        }
        run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("# %s: %zu cases, %zu passed, %zu failed, %zu skipped, %.1f s\n", run.info.name.c_str(), run.results.size(),
                    run.count(Status::pass), run.count(Status::fail), run.count(Status::skip), run.seconds);
        for (const CaseResult& r : run.results) in_cases += r.validation_messages;
        runs.push_back(std::move(run));
    }
    // Messages outside any case (an engine or device destroyed after the last one: leaks).
    const bool stray_messages = validation_counts().total() - validation_before.total() > in_cases;
    if (stray_messages) std::printf("# validation-layer messages outside the cases (on stderr): the run fails\n");
    if (!args.junit.empty()) write_file(args.junit, "--junit", junit_xml(runs));
    if (!args.csv.empty()) write_file(args.csv, "--csv", results_csv(runs));
    if (!args.json.empty()) write_file(args.json, "--json", results_json(runs, args).dump(2) + "\n");
    const bool failed = std::any_of(runs.begin(), runs.end(), [](const DeviceRun& d) { return d.count(Status::fail) > 0; });
    return failed || stray_messages ? 1 : 0;
}

}  // namespace

void add_verify_command(CLI::App& app, Action& action) {
    auto args = std::make_shared<VerifyArgs>();
    auto v = app.add_subcommand("verify", "Run the fixed list of accuracy cases (every batch operation and mode, hard inputs, "
                                          "large batches, crowds, blending, skinning) on a device against their references and "
                                          "stated bounds; exit 0 all pass or skip, 1 a case failed, 2 bad usage or no device");
    v->add_option("--device", args->device,
                  "a device index, a part of its name, or all (every device the loader lists); default: the one quatvk "
                  "picks (QUATVK_DEVICE)");
    v->add_flag("--quick", args->quick, "smaller batches and crowds (under 30 s on lavapipe); every case still runs");
    v->add_flag("--list", args->list, "print the case names and descriptions, run nothing");
    v->add_option("--cases", args->cases, "run the cases whose names match this glob (* and ?), e.g. 'batch.interpolate.*'");
    v->add_option("--junit", args->junit, "write JUnit XML: a <testsuite> per device, a <testcase> per case");
    v->add_option("--csv", args->csv, "write deqp-runner's results.csv: name,status,duration per case, no header "
                                      "(several devices: the name prefixed with INDEX/)");
    v->add_option("--json", args->json, "write every measure, bound and ULP histogram as JSON");
    // Test only: how tests/tools/test_cli_verify.cpp checks that a failing, throwing or unsupported
    // case is reported as such and the run goes on. Hidden from --help (empty group).
    v->add_option("--inject-failure", args->inject_failure, "test only: this case's bounds are set below anything measured")
        ->group("");
    v->add_option("--inject-exception", args->inject_exception, "test only: this case throws instead of running")->group("");
    v->add_option("--pretend-missing", args->pretend_missing,
                  "test only: the device's features are read as usual, then this one (shaderInt64, lavapipe, wide-chunks) is dropped")
        ->group("");
    v->callback([&action, args] { action = [args] { return run_verify(*args); }; });
}

}  // namespace quatvk::tools
