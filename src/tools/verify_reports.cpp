// The files `quatvk verify` writes of its results (verify_run.hpp): JUnit XML, deqp-runner's
// results.csv and JSON.
#include "tools/verify_run.hpp"

#include <quatvk/version.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace quatvk::tools::verify {

const char* status_name(Status s) { return s == Status::pass ? "Pass" : s == Status::fail ? "Fail" : "Skip"; }

std::string number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

namespace {

std::string xml_escape(const std::string& s) {
    std::string out;
    for (char ch : s) {
        switch (ch) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default:
                if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') out += ' ';  // not allowed in XML 1.0
                else out += ch;
        }
    }
    return out;
}
std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", s);
    return buf;
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(number(v)); }

}  // namespace

std::string junit_xml(const std::vector<DeviceRun>& runs) {
    std::size_t tests = 0, failures = 0, skipped = 0;
    double seconds = 0;
    for (const DeviceRun& d : runs) {
        tests += d.results.size();
        failures += d.count(Status::fail);
        skipped += d.count(Status::skip);
        seconds += d.seconds;
    }
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x << "<testsuites name=\"quatvk verify\" tests=\"" << tests << "\" failures=\"" << failures << "\" errors=\"0\" skipped=\""
      << skipped << "\" time=\"" << seconds_text(seconds) << "\">\n";
    for (const DeviceRun& d : runs) {
        x << "  <testsuite name=\"" << xml_escape(d.info.name) << "\" tests=\"" << d.results.size() << "\" failures=\""
          << d.count(Status::fail) << "\" errors=\"0\" skipped=\"" << d.count(Status::skip) << "\" time=\"" << seconds_text(d.seconds)
          << "\">\n";
        x << "    <properties>\n";
        x << "      <property name=\"device_index\" value=\"" << d.info.index << "\"/>\n";
        x << "      <property name=\"driver\" value=\"" << xml_escape(d.info.driver) << "\"/>\n";
        x << "      <property name=\"api_version\" value=\"" << xml_escape(d.info.api_version) << "\"/>\n";
        x << "      <property name=\"quatvk_version\" value=\"" << xml_escape(quatvk::version_string) << "\"/>\n";
        x << "    </properties>\n";
        for (const CaseResult& r : d.results) {
            x << "    <testcase classname=\"" << xml_escape(r.c->family()) << "\" name=\"" << xml_escape(r.c->name) << "\" time=\""
              << seconds_text(r.seconds) << "\"";
            const Measure* m = r.headline();
            if (r.status == Status::pass) {
                x << ">\n      <system-out>" << xml_escape(m ? m->quantity + " worst " + number(m->worst) + " " + m->unit + ", p99.9 " +
                                                                   number(m->p999) + ", bound " + number(m->bound)
                                                             : std::string())
                  << "</system-out>\n    </testcase>\n";
            } else if (r.status == Status::skip) {
                x << ">\n      <skipped message=\"" << xml_escape(r.message) << "\"/>\n    </testcase>\n";
            } else {
                x << ">\n      <failure message=\"" << xml_escape(r.message) << "\" type=\"over bound\">" << xml_escape(r.c->description)
                  << "</failure>\n    </testcase>\n";
            }
        }
        x << "  </testsuite>\n";
    }
    x << "</testsuites>\n";
    return x.str();
}

// deqp-runner's results.csv: no header, `name,status,duration` (seconds).
std::string results_csv(const std::vector<DeviceRun>& runs) {
    std::ostringstream c;
    for (const DeviceRun& d : runs)
        for (const CaseResult& r : d.results)
            c << (runs.size() > 1 ? std::to_string(d.info.index) + "/" : "") << r.c->name << ',' << status_name(r.status) << ','
              << seconds_text(r.seconds) << '\n';
    return c.str();
}

nlohmann::json results_json(const std::vector<DeviceRun>& runs, const VerifyArgs& args) {
    nlohmann::json devices = nlohmann::json::array();
    std::size_t passed = 0, failed = 0, skipped = 0;
    for (const DeviceRun& d : runs) {
        nlohmann::json cases = nlohmann::json::array();
        for (const CaseResult& r : d.results) {
            nlohmann::json measures = nlohmann::json::array();
            for (const Measure& m : r.outcome.measures)
                measures.push_back({{"quantity", m.quantity}, {"unit", m.unit}, {"worst", json_number(m.worst)},
                                    {"p999", json_number(m.p999)}, {"bound", json_number(m.bound)}, {"within", m.within()}});
            nlohmann::json j = {{"name", r.c->name},         {"family", r.c->family()},   {"description", r.c->description},
                                {"status", status_name(r.status)}, {"seconds", r.seconds}, {"elements", r.outcome.elements},
                                {"measures", measures}};
            j["message"] = r.message.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.message);
            if (const Measure* m = r.headline()) {
                j["worst"] = json_number(m->worst);
                j["p999"] = json_number(m->p999);
                j["bound"] = json_number(m->bound);
                j["unit"] = m->unit;
            }
            if (r.outcome.ulp_histogram) {
                nlohmann::json h = nlohmann::json::object();
                for (std::size_t b = 0; b < CompareReport::ulp_buckets; ++b)
                    h[CompareReport::ulp_bucket_names()[b]] = (*r.outcome.ulp_histogram)[b];
                j["ulp_histogram_vs_cpu"] = h;
            }
            if (r.injected) j["injected_failure"] = true;
            cases.push_back(j);
        }
        nlohmann::json features = nlohmann::json::array();
        for (Feature f : d.features) features.push_back(feature_name(f));
        devices.push_back({{"index", d.info.index},
                           {"name", d.info.name},
                           {"type", d.info.type},
                           {"api_version", d.info.api_version},
                           {"driver", d.info.driver},
                           {"features", features},
                           {"seconds", d.seconds},
                           {"passed", d.count(Status::pass)},
                           {"failed", d.count(Status::fail)},
                           {"skipped", d.count(Status::skip)},
                           {"cases", cases}});
        passed += d.count(Status::pass);
        failed += d.count(Status::fail);
        skipped += d.count(Status::skip);
    }
    return {{"quatvk_version", quatvk::version_string}, {"quick", args.quick}, {"cases_glob", args.cases},
            {"ulp_buckets", CompareReport::ulp_bucket_names()}, {"passed", passed}, {"failed", failed},
            {"skipped", skipped}, {"devices", devices}};
}

}  // namespace quatvk::tools::verify
