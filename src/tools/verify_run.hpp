// `quatvk verify` (cmd_verify.cpp): its arguments and results, and the files it writes of them
// (verify_reports.cpp: JUnit XML, deqp-runner's results.csv, JSON). Internal to the command.
#pragma once

#include "tools/verify.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace quatvk::tools::verify {

struct VerifyArgs {
    std::string device;  // empty: the device quatvk picks (QUATVK_DEVICE); an index, a name part, or all
    bool quick = false;
    bool list = false;
    std::string cases = "*";
    std::string junit, csv, json;
    // Test only (hidden): make one case fail, or throw, or pretend the device lacks a feature.
    std::vector<std::string> inject_failure, inject_exception, pretend_missing;
};

enum class Status { pass, fail, skip };
const char* status_name(Status s);  // "Pass", "Fail", "Skip"

struct CaseResult {
    const Case* c = nullptr;
    Status status = Status::pass;
    std::string message;  // why it failed or was skipped
    Outcome outcome;
    double seconds = 0;
    bool injected = false;
    std::uint64_t validation_messages = 0;  // reported by the layer while the case ran
    // The measure nearest its bound (worst / bound largest): the one the line shows.
    const Measure* headline() const {
        const Measure* best = nullptr;
        double ratio = -1;
        for (const Measure& m : outcome.measures) {
            const double r = !m.within() ? std::numeric_limits<double>::infinity()
                             : m.bound > 0 ? m.worst / m.bound
                                           : 0;
            if (r > ratio) {
                ratio = r;
                best = &m;
            }
        }
        return best;
    }
};

struct DeviceRun {
    DeviceInfo info;
    std::set<Feature> features;
    std::vector<CaseResult> results;
    double seconds = 0;
    std::size_t count(Status s) const {
        return std::size_t(std::count_if(results.begin(), results.end(), [s](const CaseResult& r) { return r.status == s; }));
    }
};

std::string number(double v);  // "%.3g", "nan", "inf", "-inf"

std::string junit_xml(const std::vector<DeviceRun>& runs);
std::string results_csv(const std::vector<DeviceRun>& runs);  // deqp-runner's: no header, name,status,duration
nlohmann::json results_json(const std::vector<DeviceRun>& runs, const VerifyArgs& args);

}  // namespace quatvk::tools::verify
