// `quatvk convert`, `check`, `interp` and the tour, run as a process: exact output formats and the
// error policy (bad input: one line on stderr, exit 2; a failed check: exit 1).
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using quatvk::clitest::CliRun;
using quatvk::clitest::numbers_of;
using quatvk::clitest::run_cli;

namespace {

// A run that succeeded with nothing on stderr.
CliRun ok(const std::vector<std::string>& args) {
    CliRun r = run_cli(args);
    INFO("quatvk stderr: " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
    return r;
}

// The error policy: exit 2, nothing on stdout, exactly one line "quatvk: ..." on stderr that
// contains `needle`.
void bad(const std::vector<std::string>& args, const std::string& needle) {
    const CliRun r = run_cli(args);
    std::string cmd;
    for (const auto& a : args) cmd += " " + a;
    INFO("quatvk" << cmd << "\nstdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err_lines() == 1);
    CHECK(r.err.rfind("quatvk: ", 0) == 0);
    CHECK(r.err.find(needle) != std::string::npos);
}

std::size_t lines(const std::string& s) {
    std::size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

void near(const std::vector<double>& got, const std::vector<double>& want, double tol) {
    REQUIRE(got.size() == want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        INFO("number " << i << ": got " << got[i] << ", want " << want[i]);
        CHECK(std::abs(got[i] - want[i]) <= tol);
    }
}

const double s45 = std::sqrt(0.5);
// Printed values are floats (shortest round-trip text): 1e-6 covers float rounding of results
// computed in double.
constexpr double kTol = 1e-6;

}  // namespace

TEST_CASE("cli convert: quaternion, matrix, angle-axis, rotvec and Euler formats", "[cli][math]") {
    // Exact text: numbers only, one space apart, a float's shortest round-trip form.
    CHECK(ok({"convert", "--from", "euler-ZYX", "--to", "quat", "--degrees", "--", "0", "90", "0"}).out ==
          "0 0.70710677 0 0.70710677\n");
    // w ≥ 0: −q is printed as q.
    CHECK(ok({"convert", "--from", "quat", "--to", "quat", "--", "0", "0", "-0.7071068", "-0.7071068"}).out ==
          "0 0 0.70710677 0.70710677\n");
    // Input quaternions are normalized.
    CHECK(ok({"convert", "--from", "quat", "--to", "quat", "--", "0", "0", "0", "-5"}).out == "0 0 0 1\n");

    const CliRun m = ok({"convert", "--from", "quat", "--to", "matrix", "--", "0", "0", "0.70710677", "0.70710677"});
    CHECK(lines(m.out) == 3);  // a matrix is three rows, row-major
    near(numbers_of(m.out), {0, -1, 0, 1, 0, 0, 0, 0, 1}, kTol);

    near(numbers_of(ok({"convert", "--from", "matrix", "--to", "axis-angle", "--degrees", "--", "0", "-1", "0", "1", "0", "0", "0", "0",
                        "1"})
                        .out),
         {0, 0, 1, 90}, kTol);
    near(numbers_of(ok({"convert", "--from", "axis-angle", "--to", "quat", "--degrees", "--", "0", "0", "2", "90"}).out), {0, 0, s45, s45},
         kTol);
    near(numbers_of(ok({"convert", "--from", "axis-angle", "--to", "rotvec", "--", "0", "3", "0", "0.5"}).out), {0, 0.5, 0}, kTol);
    near(numbers_of(ok({"convert", "--from", "rotvec", "--to", "axis-angle", "--", "0", "0", "-0.25"}).out), {0, 0, -1, 0.25}, kTol);
    near(numbers_of(ok({"convert", "--from", "rotvec", "--to", "quat", "--", "0", "0", "0"}).out), {0, 0, 0, 1}, 0);
    // Extrinsic "zyx" by (a,b,c) = Rot(x,c)·Rot(y,b)·Rot(z,a) = intrinsic "XYZ" by (c,b,a).
    near(numbers_of(ok({"convert", "--from", "euler-zyx", "--to", "euler-XYZ", "--degrees", "--", "10", "20", "30"}).out), {30, 20, 10},
         1e-4);
    // Radians by default.
    near(numbers_of(ok({"convert", "--from", "euler-XYZ", "--to", "axis-angle", "--", "0", "0", "1.5"}).out), {0, 0, 1, 1.5}, kTol);
    // A hand-typed matrix (4 digits) is accepted and projected onto the nearest rotation.
    near(numbers_of(ok({"convert", "--from", "matrix", "--to", "quat", "--", "0.7071", "-0.7071", "0", "0.7071", "0.7071", "0", "0", "0",
                        "1"})
                        .out),
         {0, 0, std::sin(M_PI / 8), std::cos(M_PI / 8)}, kTol);
}

TEST_CASE("cli convert: printed numbers round-trip in float", "[cli][math]") {
    const CliRun r = ok({"convert", "--from", "axis-angle", "--to", "quat", "--", "0.3", "-0.5", "0.8", "2.1"});
    const std::vector<double> v = numbers_of(r.out);
    REQUIRE(v.size() == 4);
    // Feeding the output back in gives the same text: nothing lost in printing.
    std::vector<std::string> args = {"convert", "--from", "quat", "--to", "quat", "--"};
    std::istringstream in(r.out);
    std::string tok;
    while (in >> tok) args.push_back(tok);
    CHECK(ok(args).out == r.out);
}

TEST_CASE("cli convert: gimbal lock warns on stderr and sets the third angle to 0", "[cli][math]") {
    const CliRun r = run_cli({"convert", "--from", "euler-XYX", "--to", "euler-XYX", "--degrees", "--", "20", "0", "30"});
    CHECK(r.exit_code == 0);
    CHECK(r.out == "50 0 0\n");
    CHECK(r.err.find("warning: gimbal lock in euler-XYX") != std::string::npos);
    CHECK(r.err_lines() == 1);
    const CliRun z = run_cli({"convert", "--from", "euler-ZYX", "--to", "euler-ZYX", "--degrees", "--", "90", "90", "90"});
    CHECK(z.exit_code == 0);
    CHECK(z.err.find("gimbal lock") != std::string::npos);
    const std::vector<double> v = numbers_of(z.out);
    REQUIRE(v.size() == 3);
    CHECK(v[2] == 0.0);
    CHECK(std::abs(v[1] - 90) < 1e-3);
}

TEST_CASE("cli convert --json", "[cli][math]") {
    const nlohmann::json j = nlohmann::json::parse(
        ok({"convert", "--from", "quat", "--to", "matrix", "--json", "--", "0", "0", "0.70710677", "0.70710677"}).out);
    CHECK(j["from"] == "quat");
    CHECK(j["to"] == "matrix");
    CHECK(j["degrees"] == false);
    REQUIRE(j["result"].size() == 3);
    CHECK(std::abs(j["result"][0][1].get<double>() + 1) < kTol);
    CHECK(std::abs(j["result"][1][0].get<double>() - 1) < kTol);
    const nlohmann::json e = nlohmann::json::parse(
        ok({"convert", "--from", "euler-XYX", "--to", "euler-XYX", "--json", "--degrees", "--", "20", "10", "30"}).out);
    CHECK(e["gimbal_locked"] == false);
    near(e["result"].get<std::vector<double>>(), {20, 10, 30}, 1e-4);
}

TEST_CASE("cli check: rotation, not a rotation with every failed property", "[cli][math]") {
    const CliRun r = run_cli({"check", "--", "0", "-1", "0", "1", "0", "0", "0", "0", "1"});
    CHECK(r.exit_code == 0);
    CHECK(r.out == "rotation\n");
    CHECK(r.err.empty());

    const CliRun n = run_cli({"check", "--", "1", "-1", "1", "1", "1", "-1", "1", "0", "1"});
    CHECK(n.exit_code == 1);
    CHECK(n.err.empty());
    CHECK(n.out.rfind("not a rotation:\n", 0) == 0);
    CHECK(n.out.find("  column 0 has norm 1.7320508 (should be 1)\n") != std::string::npos);
    CHECK(n.out.find("  column 1 has norm 1.4142136 (should be 1)\n") != std::string::npos);
    CHECK(n.out.find("columns 1 and 2 are not orthogonal (dot -2, should be 0)") != std::string::npos);
    CHECK(n.out.find("determinant is 2 (should be 1)") != std::string::npos);
    CHECK(lines(n.out) == 12);  // header + 3 column norms + 3 row norms + 4 dot products + det

    const CliRun mirror = run_cli({"check", "--", "-1", "0", "0", "0", "1", "0", "0", "0", "1"});
    CHECK(mirror.exit_code == 1);
    CHECK(mirror.out == "not a rotation:\n  determinant is -1: a mirror (reflection), not a rotation\n");

    // --tol: 4-digit entries fail the default 1e-6 and pass 1e-3.
    const std::vector<std::string> typed = {"0.7071", "-0.7071", "0", "0.7071", "0.7071", "0", "0", "0", "1"};
    std::vector<std::string> strict = {"check", "--"}, loose = {"check", "--tol", "1e-3", "--"};
    strict.insert(strict.end(), typed.begin(), typed.end());
    loose.insert(loose.end(), typed.begin(), typed.end());
    CHECK(run_cli(strict).exit_code == 1);
    CHECK(run_cli(loose).exit_code == 0);

    const CliRun j = run_cli({"check", "--json", "--", "-1", "0", "0", "0", "1", "0", "0", "0", "1"});
    CHECK(j.exit_code == 1);
    const nlohmann::json v = nlohmann::json::parse(j.out);
    CHECK(v["rotation"] == false);
    REQUIRE(v["defects"].size() == 1);
    CHECK(v["defects"][0]["kind"] == "mirror");
    CHECK(v["defects"][0]["value"] == -1.0);
}

TEST_CASE("cli interp: every mode at one t", "[cli][math]") {
    const std::vector<std::string> id_rz90 = {"--", "0", "0", "0", "1", "0", "0", "0.70710677", "0.70710677"};
    auto args = [&](std::vector<std::string> head) {
        head.insert(head.end(), id_rz90.begin(), id_rz90.end());
        return head;
    };
    const double c = std::cos(M_PI / 8), s = std::sin(M_PI / 8);
    near(numbers_of(ok(args({"interp", "--mode", "slerp", "--t", "0.5"})).out), {0, 0, s, c}, kTol);
    near(numbers_of(ok(args({"interp", "--mode", "nlerp", "--t", "0.5"})).out), {0, 0, s, c}, kTol);
    // lerp is raw: (0, 0, 0.3536, 0.8536), not unit length.
    near(numbers_of(ok(args({"interp", "--mode", "lerp", "--t", "0.5"})).out), {0, 0, s45 / 2, 0.5 + s45 / 2}, kTol);
    near(numbers_of(ok(args({"interp", "--mode", "euler-lerp", "--seq", "ZYX", "--t", "0.5"})).out), {0, 0, s, c}, kTol);
    const CliRun mp = ok(args({"interp", "--mode", "matrix-power", "--t", "0.5"}));
    CHECK(lines(mp.out) == 3);
    near(numbers_of(mp.out), {s45, -s45, 0, s45, s45, 0, 0, 0, 1}, kTol);  // the notes: Rot(z,45°)
    near(numbers_of(ok(args({"interp", "--mode", "matrix-lerp", "--t", "0.5"})).out), {0.5, -0.5, 0, 0.5, 0.5, 0, 0, 0, 1}, kTol);
    // Shortest path: Q2 given with the other sign gives the same result.
    near(numbers_of(ok({"interp", "--mode", "slerp", "--t", "0.5", "--", "0", "0", "0", "1", "0", "0", "-0.70710677", "-0.70710677"}).out),
         {0, 0, s, c}, kTol);
    const nlohmann::json j = nlohmann::json::parse(ok(args({"interp", "--mode", "slerp", "--t", "0.25", "--json"})).out);
    CHECK(j["mode"] == "slerp");
    CHECK(j["result"].size() == 4);
}

TEST_CASE("cli interp --steps: N+1 rows with the angle travelled, slerp even, lerp not", "[cli][math]") {
    const std::vector<std::string> q = {"--", "0", "0", "0", "1", "0", "0.8660254", "0", "0.5"};  // identity → Rot(y,120°)
    auto run = [&](const std::string& mode) {
        std::vector<std::string> a = {"interp", "--mode", mode, "--steps", "4", "--degrees"};
        a.insert(a.end(), q.begin(), q.end());
        return ok(a).out;
    };
    const std::string sl = run("slerp");
    REQUIRE(lines(sl) == 5);
    std::istringstream rows(sl);
    std::string row;
    for (int i = 0; i <= 4; ++i) {
        std::getline(rows, row);
        const std::vector<double> v = numbers_of(row);
        REQUIRE(v.size() == 6);  // t x y z w angle
        CHECK(v[0] == Approx(i / 4.0));
        CHECK(std::abs(v[5] - 30.0 * i) < 1e-4);  // evenly spaced: 0, 30, 60, 90, 120 degrees
    }
    const std::vector<double> lv = numbers_of(run("lerp"));
    REQUIRE(lv.size() == 30);
    CHECK(std::abs(lv[6 + 5] - 30.0) > 1.0);  // t = 0.25: lerp has not travelled a quarter of the way
    CHECK(std::abs(lv[24 + 5] - 120.0) < 1e-4);
    // Matrix modes: t, the 9 entries, angle.
    std::vector<std::string> a = {"interp", "--mode", "matrix-power", "--steps", "2"};
    a.insert(a.end(), q.begin(), q.end());
    const std::vector<double> mv = numbers_of(ok(a).out);
    REQUIRE(mv.size() == 3 * 11);
    CHECK(std::abs(mv[11 + 10] - M_PI / 3) < kTol);
    const nlohmann::json j = nlohmann::json::parse(
        ok({"interp", "--mode", "nlerp", "--steps", "3", "--json", "--", "0", "0", "0", "1", "1", "0", "0", "0"}).out);
    CHECK(j["steps"].size() == 4);
}

TEST_CASE("cli tour prints the notes' examples", "[cli][math]") {
    const CliRun t = ok({"tour"});
    CHECK(t.out.find("column 0 has norm 1.7320508") != std::string::npos);
    CHECK(t.out.find("a mirror") != std::string::npos);
    CHECK(t.out.find("XYX(50,0,0), gimbal locked") != std::string::npos);
    CHECK(t.out.find("i*j =  k") != std::string::npos);
    CHECK(t.out.find("j*i = -k") != std::string::npos);
    CHECK(t.out.find("Rot(z, 45deg)") != std::string::npos);
}

TEST_CASE("cli with no arguments runs the main job: the default crowd, verified", "[cli][anim]") {
    if (quatvk::test::no_vulkan_device()) {  // then it says what is missing, as any GPU command does
        const CliRun r = run_cli({});
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK(r.err.find("mesa-vulkan-drivers") != std::string::npos);
        QUATVK_REQUIRE_DEVICE();
    }
    const CliRun d = ok({});
    CHECK(d.out.find("1000 instances") != std::string::npos);
    CHECK(d.out.find("within tolerance") != std::string::npos);
}

TEST_CASE("cli math commands: every kind of bad input is one line on stderr and exit 2", "[cli][math][errors]") {
    // counts
    bad({"convert", "--from", "quat", "--to", "matrix", "--", "0", "0", "1"}, "convert --from quat needs 4 numbers, got 3");
    bad({"convert", "--from", "matrix", "--to", "quat", "--", "1", "0", "0"}, "needs 9 numbers, got 3");
    bad({"convert", "--from", "euler-XYZ", "--to", "quat"}, "needs 3 numbers, got 0");
    bad({"check", "--", "1", "0", "0", "0", "1", "0", "0", "0"}, "check needs 9 numbers, got 8");
    bad({"interp", "--mode", "slerp", "--t", "0.5", "--", "0", "0", "0", "1"}, "interp needs 8 numbers, got 4");
    // not a number, NaN, infinity
    bad({"convert", "--from", "quat", "--to", "matrix", "--", "0", "abc", "0", "1"}, "argument 2 'abc' is not a number");
    bad({"convert", "--from", "quat", "--to", "matrix", "--", "0", "0", "nan", "1"}, "argument 3 is NaN");
    bad({"check", "--", "1", "0", "0", "0", "inf", "0", "0", "0", "1"}, "argument 5 is infinite");
    bad({"interp", "--mode", "slerp", "--t", "nan", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "--t 'nan' is not a finite number");
    bad({"interp", "--mode", "slerp", "--t", "x", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "--t 'x' is not a finite number");
    bad({"check", "--tol", "-1", "--", "1", "0", "0", "0", "1", "0", "0", "0", "1"}, "--tol '-1' must be greater than 0");
    bad({"check", "--tol", "abc", "--", "1", "0", "0", "0", "1", "0", "0", "0", "1"}, "--tol 'abc' is not a finite number");
    // zero quaternion
    bad({"convert", "--from", "quat", "--to", "matrix", "--", "0", "0", "0", "0"}, "quaternion is zero");
    bad({"interp", "--mode", "slerp", "--t", "0.5", "--", "0", "0", "0", "1", "0", "0", "0", "0"}, "quaternion 2: quaternion is zero");
    bad({"convert", "--from", "axis-angle", "--to", "quat", "--", "0", "0", "0", "1"}, "rotation axis is zero");
    // representations and sequences
    bad({"convert", "--from", "quaternion", "--to", "matrix", "--", "0", "0", "0", "1"}, "--from: unknown representation 'quaternion'");
    bad({"convert", "--from", "quat", "--to", "euler-XXY", "--", "0", "0", "0", "1"}, "'XXY' repeats axis X");
    bad({"convert", "--from", "euler-XyZ", "--to", "quat", "--", "0", "0", "0"}, "'XyZ' mixes upper case");
    bad({"convert", "--from", "euler-XY", "--to", "quat", "--", "0", "0", "0"}, "three letters");
    bad({"convert", "--from", "matrix", "--to", "quat", "--", "-1", "0", "0", "0", "1", "0", "0", "0", "1"}, "matrix is not a rotation: determinant is -1");
    bad({"convert", "--from", "matrix", "--to", "quat", "--", "1", "-1", "1", "1", "1", "-1", "1", "0", "1"}, "column 0 has norm 1.7320508");
    // modes and interp options
    bad({"interp", "--mode", "squad", "--t", "0.5", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "unknown interpolation mode 'squad'");
    bad({"interp", "--mode", "slerp", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "interp needs --t T or --steps N");
    bad({"interp", "--mode", "slerp", "--t", "0.5", "--steps", "3", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "not both");
    bad({"interp", "--mode", "slerp", "--steps", "0", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "--steps '0' must be a whole number");
    bad({"interp", "--mode", "slerp", "--steps", "2.5", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "--steps '2.5' must be a whole number");
    bad({"interp", "--mode", "euler-lerp", "--t", "0.5", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "needs --seq");
    bad({"interp", "--mode", "slerp", "--seq", "ZYX", "--t", "0.5", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "--seq is only used with --mode euler-lerp");
    bad({"interp", "--mode", "euler-lerp", "--seq", "ZZY", "--t", "0.5", "--", "0", "0", "0", "1", "0", "0", "0", "1"}, "repeats axis Z");
    // command-line syntax (CLI11): unknown option, missing required option
    bad({"convert", "--frm", "quat", "--to", "matrix", "--", "0", "0", "0", "1"}, "see quatvk --help");
    bad({"convert", "--to", "matrix", "--", "0", "0", "0", "1"}, "--from");
}

std::string commas_to_spaces(std::string s) {
    std::replace(s.begin(), s.end(), ',', ' ');
    return s;
}

TEST_CASE("cli plot: the angle travelled per mode, the lerped norm and determinant, as SVG and CSV", "[cli][math][plot]") {
    const auto dir = std::filesystem::temp_directory_path() / "quatvk_test_plot";
    std::filesystem::remove_all(dir);
    // From the identity to 90° about z, given as a quaternion and as Euler angles in degrees.
    for (const std::string to : {"0 0 0.70710678118654752 0.70710678118654752", "euler-ZYX:90,0,0"}) {
        const CliRun r = run_cli({"plot", "--from", "0 0 0 1", "--to", to, "--degrees", "--steps", "4", "-o", dir.string()});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        std::ifstream csv(dir / "plot.csv");
        std::string header, line;
        std::getline(csv, header);
        CHECK(header == "t,lerp,nlerp,slerp,matrix-lerp,matrix-power,euler-lerp,lerp_norm,matrix_lerp_det");
        std::vector<std::vector<double>> rows;
        while (std::getline(csv, line)) rows.push_back(numbers_of(commas_to_spaces(line)));
        REQUIRE(rows.size() == 5);
        const double s = std::sqrt(0.5), kDeg = 180.0 / 3.14159265358979323846;
        for (std::size_t i = 0; i < 5; ++i) {
            const double t = double(i) / 4;
            CHECK(rows[i][0] == Approx(t));
            CHECK(rows[i][3] == Approx(90 * t).margin(1e-9));  // slerp: constant speed
            CHECK(rows[i][5] == Approx(90 * t).margin(1e-9));  // matrix power: the same rotations
            // nlerp (and lerp: the same rotation): 2·atan2(t·s, (1 − t) + t·s), by hand.
            CHECK(rows[i][2] == Approx(2 * std::atan2(t * s, 1 - t + t * s) * kDeg).margin(1e-9));
            CHECK(rows[i][1] == Approx(rows[i][2]).margin(1e-9));
            // |lerp| = |(0, 0, t·s, 1 − t + t·s)|; det of (1−t)I + t·Rz(90°) = (1−t)² + t² (z row: 1).
            CHECK(rows[i][7] == Approx(std::hypot(t * s, 1 - t + t * s)).margin(1e-12));
            CHECK(rows[i][8] == Approx((1 - t) * (1 - t) + t * t).margin(1e-12));
        }
        CHECK(rows[1][2] < rows[1][3]);  // nlerp lags slerp in the first half ...
        CHECK(rows[3][2] > rows[3][3]);  // ... and leads it in the second
        CHECK(rows[2][8] == Approx(0.5));  // the matrix lerp's object has half its volume at t = ½
    }
    // The charts: one polyline per series, slerp's points on one straight line.
    const std::string angle = quatvk::clitest::read_file(dir / "angle.svg");
    CHECK(angle.rfind("<svg", 0) == 0);
    for (const char* series : {"lerp", "nlerp", "slerp", "matrix-lerp", "matrix-power", "euler-lerp XYZ"})
        CHECK(angle.find(std::string("data-series=\"") + series + "\"") != std::string::npos);
    const std::size_t at = angle.find("data-series=\"slerp\"");
    const std::size_t p0 = angle.find("points=\"", at) + 8;
    const std::vector<double> xy = numbers_of(commas_to_spaces(angle.substr(p0, angle.find('"', p0) - p0)));
    REQUIRE(xy.size() == 10);
    for (std::size_t k = 2; k < 5; ++k)  // equal steps in x and in y
        CHECK((xy[2 * k + 1] - xy[2 * k - 1]) == Approx(xy[3] - xy[1]).margin(0.02));
    CHECK(quatvk::clitest::read_file(dir / "norm.svg").find("det((1-t) R1 + t R2)") != std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST_CASE("cli plot: bad input is one line on stderr and exit 2", "[cli][math][plot][errors]") {
    const auto dir = (std::filesystem::temp_directory_path() / "quatvk_test_plot_bad").string();
    bad({"plot", "--from", "0 0 1", "--to", "0 0 0 1", "-o", dir}, "--from: --from quat needs 4 numbers, got 3");
    bad({"plot", "--from", "0 0 0 0", "--to", "0 0 0 1", "-o", dir}, "--from: quaternion: quaternion is zero");
    bad({"plot", "--from", "0 0 0 1", "--to", "euler-XXY:1,2,3", "-o", dir}, "--to");
    bad({"plot", "--from", "0 0 0 1", "--to", "cube:1", "-o", dir}, "unknown representation 'cube'");
    bad({"plot", "--from", "0 0 0 1", "--to", "0 0 0 1", "--steps", "1", "-o", dir}, "--steps");
    bad({"plot", "--from", "0 0 0 1", "--to", "0 0 nan 1", "-o", dir}, "NaN");
    const auto file = std::filesystem::temp_directory_path() / "quatvk_test_plot_file";
    std::ofstream(file) << "x";
    bad({"plot", "--from", "0 0 0 1", "--to", "0 0 0 1", "-o", (file / "sub").string()}, "cannot create the folder");
    std::filesystem::remove(file);
}
