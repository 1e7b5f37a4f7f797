// quatvk verify, run as a process (tests/tools/run_cli.hpp): the quick run passes on this device and
// its JUnit XML, results.csv and JSON agree with its stdout; an injected failure or exception is
// that one case's Fail and the run goes on; a missing feature is a Skip decided by the device
// check; no driver and bad usage are exit 2 with one line.
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <quatvk/device.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using quatvk::clitest::CliRun;
using quatvk::clitest::read_file;
using quatvk::clitest::run_cli;

namespace {

// ----- a small tolerant XML reader: elements, attributes, text; enough for JUnit ---------------
struct XmlNode {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::vector<std::unique_ptr<XmlNode>> children;
    std::string text;
    std::vector<const XmlNode*> all(const std::string& n) const {
        std::vector<const XmlNode*> out;
        for (const auto& c : children)
            if (c->name == n) out.push_back(c.get());
        return out;
    }
    bool has(const std::string& a) const { return attributes.count(a) > 0; }
    const std::string& at(const std::string& a) const { return attributes.at(a); }
};

std::string unescape(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '&') {
            out += s[i];
            continue;
        }
        const std::size_t end = s.find(';', i);
        if (end == std::string::npos) throw std::runtime_error("xml: & without ;");
        const std::string e = s.substr(i + 1, end - i - 1);
        if (e == "amp") out += '&';
        else if (e == "lt") out += '<';
        else if (e == "gt") out += '>';
        else if (e == "quot") out += '"';
        else if (e == "apos") out += '\'';
        else throw std::runtime_error("xml: unknown entity &" + e + ";");
        i = end;
    }
    return out;
}

// Parses one document (prolog and comments skipped); throws std::runtime_error on malformed XML.
class XmlReader {
public:
    explicit XmlReader(std::string text) : s_(std::move(text)) {}
    std::unique_ptr<XmlNode> document() {
        skip_misc();
        auto root = element();
        skip_misc();
        if (i_ != s_.size()) throw std::runtime_error("xml: content after the root element");
        return root;
    }

private:
    void skip_space() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    void skip_misc() {
        for (;;) {
            skip_space();
            if (s_.compare(i_, 2, "<?") == 0) i_ = need(s_.find("?>", i_)) + 2;
            else if (s_.compare(i_, 4, "<!--") == 0) i_ = need(s_.find("-->", i_)) + 3;
            else return;
        }
    }
    std::size_t need(std::size_t p) {
        if (p == std::string::npos) throw std::runtime_error("xml: unterminated construct");
        return p;
    }
    std::string name() {
        const std::size_t start = i_;
        while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '-' ||
                                  s_[i_] == ':' || s_[i_] == '.'))
            ++i_;
        if (i_ == start) throw std::runtime_error("xml: expected a name at " + std::to_string(start));
        return s_.substr(start, i_ - start);
    }
    std::unique_ptr<XmlNode> element() {
        if (s_[i_] != '<') throw std::runtime_error("xml: expected <");
        ++i_;
        auto node = std::make_unique<XmlNode>();
        node->name = name();
        for (;;) {
            skip_space();
            if (s_.compare(i_, 2, "/>") == 0) {
                i_ += 2;
                return node;
            }
            if (s_[i_] == '>') {
                ++i_;
                break;
            }
            const std::string key = name();
            skip_space();
            if (s_[i_] != '=') throw std::runtime_error("xml: expected = after " + key);
            ++i_;
            skip_space();
            const char quote = s_[i_];
            if (quote != '"' && quote != '\'') throw std::runtime_error("xml: unquoted attribute " + key);
            const std::size_t end = need(s_.find(quote, i_ + 1));
            const std::string raw = s_.substr(i_ + 1, end - i_ - 1);
            if (raw.find('<') != std::string::npos) throw std::runtime_error("xml: < in attribute " + key);
            if (node->attributes.count(key)) throw std::runtime_error("xml: duplicate attribute " + key);
            node->attributes[key] = unescape(raw);
            i_ = end + 1;
        }
        for (;;) {
            const std::size_t lt = need(s_.find('<', i_));
            node->text += unescape(s_.substr(i_, lt - i_));
            i_ = lt;
            if (s_.compare(i_, 4, "<!--") == 0) {
                i_ = need(s_.find("-->", i_)) + 3;
            } else if (s_.compare(i_, 2, "</") == 0) {
                i_ += 2;
                if (name() != node->name) throw std::runtime_error("xml: mismatched end tag for " + node->name);
                skip_space();
                if (s_[i_] != '>') throw std::runtime_error("xml: expected > in end tag");
                ++i_;
                return node;
            } else {
                node->children.push_back(element());
            }
        }
    }
    std::string s_;
    std::size_t i_ = 0;
};

// ----- the runs ---------------------------------------------------------------------------------
std::filesystem::path temp_path(const std::string& leaf) {
    return std::filesystem::temp_directory_path() / ("quatvk_verify_" + std::to_string(::getpid()) + "_" + leaf);
}

struct VerifyRun {
    CliRun cli;
    std::string junit, csv, json;
    std::vector<std::string> case_lines;  // stdout lines that are not "# " comments
};

VerifyRun run_verify(std::vector<std::string> args, std::vector<std::string> env = {}) {
    const auto junit = temp_path("junit.xml"), csv = temp_path("results.csv"), json = temp_path("results.json");
    for (const std::string& a : {std::string("--junit"), junit.string(), std::string("--csv"), csv.string(), std::string("--json"),
                                 json.string()})
        args.push_back(a);
    args.insert(args.begin(), "verify");
    VerifyRun r;
    r.cli = run_cli(args, env);
    r.junit = read_file(junit);
    r.csv = read_file(csv);
    r.json = read_file(json);
    for (const auto& p : {junit, csv, json}) std::filesystem::remove(p);
    std::istringstream lines(r.cli.out);
    for (std::string line; std::getline(lines, line);)
        if (!line.empty() && line.rfind("# ", 0) != 0) r.case_lines.push_back(line);
    return r;
}

// The quick run, once per test process (SECTIONs re-enter the TEST_CASE).
const VerifyRun& quick_run() {
    static const VerifyRun r = run_verify({"--quick"}, {"QUATVK_VALIDATION=1"});
    return r;
}

// name → status of the stdout lines ("NAME  Pass  worst …").
std::map<std::string, std::string> statuses(const VerifyRun& r) {
    std::map<std::string, std::string> out;
    for (const std::string& line : r.case_lines) {
        std::istringstream in(line);
        std::string name, status;
        in >> name >> status;
        out[name] = status;
    }
    return out;
}

std::vector<std::string> listed_names() {
    const CliRun r = run_cli({"verify", "--list"});
    std::vector<std::string> names;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != ' ') names.push_back(line);
    return names;
}

}  // namespace

TEST_CASE("cli verify --list names every case once, hierarchical and stable", "[cli][verify]") {
    const CliRun r = run_cli({"verify", "--list"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const std::vector<std::string> names = listed_names();
    CHECK(names.size() >= 60);
    const std::set<std::string> unique(names.begin(), names.end());
    CHECK(unique.size() == names.size());
    const std::regex form("[a-z0-9-]+(\\.[a-z0-9-]+)+");
    for (const std::string& n : names) {
        INFO(n);
        CHECK(std::regex_match(n, form));
    }
    for (const char* n : {"batch.interpolate.slerp.extrapolate", "batch.interpolate.lerp.random", "batch.normalize.invalid",
                          "batch.interpolate.slerp.large", "batch.interpolate.slerp.dispatch-limit", "anim.crowd.grid.quantized", "anim.crowd.general.float",
                          "anim.blend.masks-additive", "anim.local-to-model", "anim.skin.lbs", "anim.skin.dqs", "anim.skin.morph"})
        CHECK(unique.count(n) == 1);
}

TEST_CASE("cli verify --quick passes on this device and its JUnit - CSV and JSON agree with stdout", "[cli][verify][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    const VerifyRun& r = quick_run();
    INFO(r.cli.out << r.cli.err);
    REQUIRE(r.cli.exit_code == 0);
    CHECK(r.cli.err.empty());  // no validation-layer message either
    const std::vector<std::string> names = listed_names();
    REQUIRE(r.case_lines.size() == names.size());  // one device, every case

    SECTION("stdout: one line per case, in list order, Pass or Skip with worst - p99.9 - bound and the quantity") {
        const std::regex pass(R"((\S+) +Pass +worst (\S+) +p99\.9 (\S+) +bound (\S+) .* ms  \(.+\))");
        for (std::size_t i = 0; i < names.size(); ++i) {
            INFO(r.case_lines[i]);
            CHECK(r.case_lines[i].rfind(names[i] + " ", 0) == 0);
            std::smatch m;
            if (std::regex_match(r.case_lines[i], m, pass)) {
                CHECK(std::stod(m[2]) <= std::stod(m[4]));
                CHECK(std::stod(m[3]) <= std::stod(m[2]));
            } else {
                CHECK(r.case_lines[i].find(" Skip ") != std::string::npos);
            }
        }
    }
    SECTION("JUnit XML: testsuites - one testsuite for the device - a testcase per case - counts consistent") {
        std::unique_ptr<XmlNode> root;
        REQUIRE_NOTHROW(root = XmlReader(r.junit).document());
        CHECK(root->name == "testsuites");
        const auto suites = root->all("testsuite");
        REQUIRE(suites.size() == 1);
        const XmlNode& suite = *suites[0];
        for (const char* a : {"name", "tests", "failures", "skipped", "time"}) CHECK(suite.has(a));
        CHECK_FALSE(suite.at("name").empty());
        const auto testcases = suite.all("testcase");
        CHECK(testcases.size() == names.size());
        CHECK(std::stoul(suite.at("tests")) == testcases.size());
        CHECK(std::stoul(root->at("tests")) == testcases.size());
        std::size_t failures = 0, skipped = 0;
        double time = 0;
        const auto status = statuses(r);
        for (std::size_t i = 0; i < testcases.size(); ++i) {
            const XmlNode& t = *testcases[i];
            REQUIRE(t.has("classname"));
            REQUIRE(t.has("name"));
            REQUIRE(t.has("time"));
            CHECK(t.at("name") == names[i]);
            CHECK(t.at("classname") == names[i].substr(0, names[i].rfind('.')));
            time += std::stod(t.at("time"));
            failures += t.all("failure").size();
            skipped += t.all("skipped").size();
            if (!t.all("skipped").empty()) {
                CHECK(status.at(names[i]) == "Skip");
                CHECK_FALSE(t.all("skipped")[0]->at("message").empty());
            } else {
                CHECK(status.at(names[i]) == "Pass");
            }
        }
        CHECK(failures == 0);
        CHECK(std::stoul(suite.at("failures")) == failures);
        CHECK(std::stoul(suite.at("skipped")) == skipped);
        CHECK(std::stod(suite.at("time")) >= time * 0.99);
    }
    SECTION("results.csv: name - status - duration per case as deqp-runner writes it") {
        std::istringstream in(r.csv);
        std::vector<std::string> rows;
        for (std::string line; std::getline(in, line);) rows.push_back(line);
        REQUIRE(rows.size() == names.size());
        const std::regex row(R"(([a-z0-9.-]+),(Pass|Fail|Skip),([0-9]+\.[0-9]+))");
        const auto status = statuses(r);
        for (std::size_t i = 0; i < rows.size(); ++i) {
            INFO(rows[i]);
            std::smatch m;
            REQUIRE(std::regex_match(rows[i], m, row));
            CHECK(m[1] == names[i]);
            CHECK(m[2] == status.at(names[i]));
        }
    }
    SECTION("JSON: every case with its measures - bounds and for batch cases a ULP histogram") {
        nlohmann::json j;
        REQUIRE_NOTHROW(j = nlohmann::json::parse(r.json));
        CHECK(j["quick"] == true);
        REQUIRE(j["devices"].size() == 1);
        const auto& cases = j["devices"][0]["cases"];
        REQUIRE(cases.size() == names.size());
        CHECK(j["failed"] == 0);
        for (std::size_t i = 0; i < cases.size(); ++i) {
            const auto& c = cases[i];
            INFO(c.dump());
            CHECK(c["name"] == names[i]);
            CHECK(c["description"].get<std::string>().size() > 10);
            if (c["status"] == "Skip") continue;
            CHECK(c["status"] == "Pass");
            REQUIRE_FALSE(c["measures"].empty());
            for (const auto& m : c["measures"]) {
                CHECK(m["worst"].get<double>() <= m["bound"].get<double>());
                CHECK(m["p999"].get<double>() <= m["worst"].get<double>());
            }
            if (names[i].rfind("batch.", 0) == 0) {
                REQUIRE(c.contains("ulp_histogram_vs_cpu"));
                std::size_t total = 0;
                for (const char* b : {"0", "1", "2", "3-4", "5-8", "9-16", ">16"}) total += c["ulp_histogram_vs_cpu"][b].get<std::size_t>();
                // Every element compared; the *.invalid cases histogram their valid elements only.
                if (names[i].find(".invalid") == std::string::npos) CHECK(total == c["elements"].get<std::size_t>());
                CHECK(total > 0);
                CHECK(total <= c["elements"].get<std::size_t>());
            }
        }
    }
}

TEST_CASE("cli verify: an injected failure fails that case alone - exit 1 - and the run goes on", "[cli][verify][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    SECTION("a bound set below anything measured") {
        const VerifyRun r = run_verify({"--quick", "--cases", "batch.interpolate.slerp.*", "--inject-failure",
                                        "batch.interpolate.slerp.random"});
        INFO(r.cli.out << r.cli.err);
        CHECK(r.cli.exit_code == 1);
        const auto status = statuses(r);
        REQUIRE(status.size() >= 8);
        CHECK(r.case_lines.front().rfind("batch.interpolate.slerp.random ", 0) == 0);  // the first: the rest ran after it
        for (const auto& [name, s] : status) CHECK(s == (name == "batch.interpolate.slerp.random" ? "Fail" : "Pass"));
        std::unique_ptr<XmlNode> root = XmlReader(r.junit).document();
        const XmlNode& suite = *root->all("testsuite").at(0);
        CHECK(suite.at("failures") == "1");
        std::size_t failures = 0;
        for (const XmlNode* t : suite.all("testcase"))
            for (const XmlNode* f : t->all("failure")) {
                ++failures;
                CHECK(t->at("name") == "batch.interpolate.slerp.random");
                CHECK(f->at("message").find("over the bound") != std::string::npos);
            }
        CHECK(failures == 1);
        CHECK(r.csv.find("batch.interpolate.slerp.random,Fail,") != std::string::npos);
        CHECK(nlohmann::json::parse(r.json)["failed"] == 1);
    }
    SECTION("an exception inside a case") {
        const VerifyRun r = run_verify({"--quick", "--cases", "batch.compose.*", "--inject-exception", "batch.compose.random"});
        INFO(r.cli.out << r.cli.err);
        CHECK(r.cli.exit_code == 1);
        const auto status = statuses(r);
        REQUIRE(status.size() == 3);
        CHECK(status.at("batch.compose.random") == "Fail");
        CHECK(status.at("batch.compose.invalid") == "Pass");
        CHECK(status.at("batch.compose.constant") == "Pass");
        CHECK(r.cli.out.find("exception injected") != std::string::npos);
    }
}

TEST_CASE("cli verify: a case the device lacks a feature for is skipped with the reason - never failed", "[cli][verify][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    const VerifyRun without = run_verify({"--quick", "--cases", "*.int64-access", "--pretend-missing", "shaderInt64"});
    INFO(without.cli.out << without.cli.err);
    CHECK(without.cli.exit_code == 0);
    const auto status = statuses(without);
    REQUIRE(status.size() == 2);
    for (const auto& [name, s] : status) CHECK(s == "Skip");
    CHECK(without.cli.out.find("no shaderInt64") != std::string::npos);
    std::unique_ptr<XmlNode> root = XmlReader(without.junit).document();
    const XmlNode& suite = *root->all("testsuite").at(0);
    CHECK(suite.at("skipped") == "2");
    CHECK(suite.at("failures") == "0");
    for (const XmlNode* t : suite.all("testcase")) {
        REQUIRE(t->all("skipped").size() == 1);
        CHECK(t->all("skipped")[0]->at("message").find("shaderInt64") != std::string::npos);
    }
    CHECK(without.csv.find(",Skip,") != std::string::npos);
    // A limit: a chunk larger than one dispatch needs maxStorageBufferRange ≥ 67,109,440 bytes.
    const VerifyRun narrow = run_verify({"--cases", "*.dispatch-limit", "--pretend-missing", "wide-chunks"});
    CHECK(narrow.cli.exit_code == 0);
    CHECK(statuses(narrow) == std::map<std::string, std::string>{{"batch.interpolate.slerp.dispatch-limit", "Skip"}});
    CHECK(narrow.cli.out.find("maxStorageBufferRange") != std::string::npos);
    // Without the pretence the device's own answer decides: these run where it has shaderInt64.
    if (quatvk::Device().shader_int64()) {
        const VerifyRun with = run_verify({"--quick", "--cases", "*.int64-access"});
        CHECK(with.cli.exit_code == 0);
        for (const auto& [name, s] : statuses(with)) CHECK(s == "Pass");
    }
}

TEST_CASE("cli verify without a Vulkan driver: exit 2 and one line on stderr", "[cli][verify]") {
    const CliRun r = run_cli({"verify", "--quick"}, {"VK_ICD_FILENAMES=/nonexistent", "VK_DRIVER_FILES=/nonexistent"});
    INFO(r.out << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err_lines() == 1);
    CHECK(r.err.rfind("quatvk: ", 0) == 0);
    CHECK(r.out.empty());
}

TEST_CASE("cli verify: bad usage is exit 2 with one line on stderr", "[cli][verify]") {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"verify", "--bogus"}, {"verify", "--cases", "nothing.matches.*"}, {"verify", "--device", "99"},
          {"verify", "--device", "no-such-device-name"}, {"verify", "--pretend-missing", "wings"},
          {"verify", "--inject-failure", "no.such.case"}, {"verify", "--quick", "extra"},
          {"verify", "--junit", "/nonexistent-dir/results.xml"}}) {
        const CliRun r = run_cli(args);
        INFO(args.back() << ": " << r.out << r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK(r.err.rfind("quatvk: ", 0) == 0);
        CHECK(r.out.empty());
    }
    const CliRun nothing = run_cli({"verify", "--cases", "nothing.matches.*"});
    CHECK(nothing.err.find("matches no case") != std::string::npos);
    if (!quatvk::test::no_vulkan_device()) {
        const CliRun r = run_cli({"verify", "--device", "99"});
        CHECK(r.err.find("no such device") != std::string::npos);
    }
}
