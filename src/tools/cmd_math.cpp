// Math subcommands of the quatvk CLI: convert, check, interp, and the tour of the lecture notes.
// All computation is in double on the CPU library; numbers are printed so they round-trip in float.
#include "tools/commands.hpp"
#include "tools/svg.hpp"

#include <quatvk/rotation.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace quatvk::tools {

namespace {

using Q = Quat<double>;
using V = Vec3<double>;
using M = Mat3<double>;
// JSON whose numbers are floats, so dump() prints the shortest text that reads back as the float.
using FJson = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t, std::uint64_t, float>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// Hand-typed matrices carry about four digits; within this they are accepted and projected.
constexpr double kMatrixInputTol = 1e-3;

// ----- representations -------------------------------------------------------------------------

struct Repr {
    enum class Kind { quat, matrix, axis_angle, rotvec, euler } kind;
    EulerSequence seq;  // for euler
    std::size_t count() const {
        switch (kind) {
        case Kind::quat: return 4;
        case Kind::matrix: return 9;
        case Kind::axis_angle: return 4;
        case Kind::rotvec: return 3;
        case Kind::euler: return 3;
        }
        return 0;
    }
};

Repr parse_repr(const std::string& text, const std::string& option) {
    if (text == "quat") return {Repr::Kind::quat, {}};
    if (text == "matrix") return {Repr::Kind::matrix, {}};
    if (text == "axis-angle") return {Repr::Kind::axis_angle, {}};
    if (text == "rotvec") return {Repr::Kind::rotvec, {}};
    if (text.rfind("euler-", 0) == 0) return {Repr::Kind::euler, EulerSequence::parse(text.substr(6))};
    throw UsageError(option + ": unknown representation '" + text +
                     "' (known: quat, matrix, axis-angle, rotvec, euler-SEQ such as euler-ZYX or euler-zyx)");
}

// Row-major 9 numbers (as written on paper) ↔ GLM's column-major matrix.
M matrix_from_rows(const double* v) {
    M m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[c][r] = v[3 * r + c];
    return m;
}
std::vector<double> rows_of(const M& m) {
    std::vector<double> out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out.push_back(m[c][r]);
    return out;
}

// "normalize or explain which input is bad" for the CLI.
Q unit_quat(const Q& q, const std::string& which) {
    try {
        return normalized(q);
    } catch (const InvalidInput& e) {
        throw UsageError(which + ": " + e.what());
    }
}

std::string describe_defects(const RotationCheck& c) {
    std::string s;
    for (const RotationDefect& d : c.defects) s += (s.empty() ? "" : "; ") + d.describe();
    return s;
}

// Reads a rotation in any representation; angles scaled by `unit` (1 or degrees → radians).
Q read_rotation(const Repr& r, const std::vector<double>& v, double unit) {
    switch (r.kind) {
    case Repr::Kind::quat: return unit_quat(make_quat(v[0], v[1], v[2], v[3]), "quaternion");
    case Repr::Kind::matrix: {
        const M m = matrix_from_rows(v.data());
        const RotationCheck c = check_rotation(m, kMatrixInputTol);
        if (!c.is_rotation()) throw UsageError("matrix is not a rotation: " + describe_defects(c));
        return quat_from_matrix(project_to_rotation(m));  // remove the typing noise first
    }
    case Repr::Kind::axis_angle: return quat_from_axis_angle(V(v[0], v[1], v[2]), v[3] * unit);
    case Repr::Kind::rotvec: return quat_from_rotvec(V(v[0], v[1], v[2]) * unit);
    case Repr::Kind::euler: return quat_from_euler(r.seq, V(v[0], v[1], v[2]) * unit);
    }
    throw UsageError("unknown representation");
}

struct Written {
    std::vector<std::vector<double>> rows;  // one row, or three for a matrix
    bool gimbal_locked = false;
};

Written write_rotation(const Repr& r, const Q& q, double unit) {
    Written w;
    switch (r.kind) {
    case Repr::Kind::quat: {
        const Q c = canonical_sign(q);
        w.rows = {{c.x, c.y, c.z, c.w}};
        break;
    }
    case Repr::Kind::matrix: {
        const std::vector<double> m = rows_of(matrix_from_quat(q));
        for (int i = 0; i < 3; ++i) w.rows.push_back({m[3 * i], m[3 * i + 1], m[3 * i + 2]});
        break;
    }
    case Repr::Kind::axis_angle: {
        const AxisAngle<double> a = axis_angle_from_quat(q);
        w.rows = {{a.axis.x, a.axis.y, a.axis.z, a.angle / unit}};
        break;
    }
    case Repr::Kind::rotvec: {
        const V a = rotvec_from_quat(q) / unit;
        w.rows = {{a.x, a.y, a.z}};
        break;
    }
    case Repr::Kind::euler: {
        const EulerAngles<double> e = euler_from_quat(r.seq, q);
        w.rows = {{e.angles.x / unit, e.angles.y / unit, e.angles.z / unit}};
        w.gimbal_locked = e.gimbal_locked;
        break;
    }
    }
    return w;
}

std::string join(const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : " ") + format_float(x);
    return s;
}

FJson json_numbers(const std::vector<double>& v) {
    FJson a = FJson::array();
    for (double x : v) a.push_back(static_cast<float>(x) == 0.0f ? 0.0f : static_cast<float>(x));
    return a;
}
FJson json_rows(const std::vector<std::vector<double>>& rows) {
    if (rows.size() == 1) return json_numbers(rows[0]);
    FJson a = FJson::array();
    for (const auto& r : rows) a.push_back(json_numbers(r));
    return a;
}

// A numeric option value with the CLI's error policy (finite, one line naming the option).
double option_number(const std::string& text, const std::string& option) {
    try {
        return parse_numbers({text}).at(0);
    } catch (const UsageError&) {
        throw UsageError(option + " '" + text + "' is not a finite number");
    }
}

void warn_gimbal_lock(const EulerSequence& seq, const std::string& what) {
    std::fprintf(stderr, "quatvk: warning: gimbal lock in euler-%s%s: only the sum/difference of the first and third "
                         "angles is defined, third angle set to 0\n",
                 seq.name().c_str(), what.c_str());
}

// ----- convert ---------------------------------------------------------------------------------

struct ConvertArgs {
    std::string from, to;
    bool degrees = false, json = false;
    std::vector<std::string> numbers;
};

int run_convert(const ConvertArgs& a) {
    const Repr from = parse_repr(a.from, "--from");
    const Repr to = parse_repr(a.to, "--to");
    const std::vector<double> v = parse_numbers(a.numbers);
    expect_count(v, from.count(), "convert --from " + a.from);
    const double unit = a.degrees ? kDegree : 1.0;
    const Written w = write_rotation(to, read_rotation(from, v, unit), unit);
    if (w.gimbal_locked) warn_gimbal_lock(to.seq, "");
    if (a.json) {
        FJson j = {{"from", a.from}, {"to", a.to}, {"degrees", a.degrees}, {"result", json_rows(w.rows)}};
        if (to.kind == Repr::Kind::euler) j["gimbal_locked"] = w.gimbal_locked;
        std::cout << j.dump() << "\n";
    } else {
        for (const auto& row : w.rows) std::cout << join(row) << "\n";
    }
    return 0;
}

// ----- check -----------------------------------------------------------------------------------

struct CheckArgs {
    std::string tol = "1e-6";
    bool json = false;
    std::vector<std::string> numbers;
};

const char* kind_name(RotationDefect::Kind k) {
    using K = RotationDefect::Kind;
    switch (k) {
    case K::not_finite: return "not_finite";
    case K::column_not_unit: return "column_not_unit";
    case K::row_not_unit: return "row_not_unit";
    case K::columns_not_orthogonal: return "columns_not_orthogonal";
    case K::rows_not_orthogonal: return "rows_not_orthogonal";
    case K::mirror: return "mirror";
    case K::determinant_not_one: return "determinant_not_one";
    }
    return "unknown";
}

int run_check(const CheckArgs& a) {
    const double tol = option_number(a.tol, "--tol");
    if (!(tol > 0)) throw UsageError("--tol '" + a.tol + "' must be greater than 0");
    const std::vector<double> v = parse_numbers(a.numbers);
    expect_count(v, 9, "check");
    const RotationCheck c = check_rotation(matrix_from_rows(v.data()), tol);
    if (a.json) {
        FJson defects = FJson::array();
        for (const RotationDefect& d : c.defects) {
            FJson j = {{"kind", kind_name(d.kind)}, {"value", static_cast<float>(d.value)}, {"message", d.describe()}};
            if (d.index >= 0) j["index"] = d.index;
            if (d.other >= 0) j["other"] = d.other;
            defects.push_back(j);
        }
        std::cout << FJson{{"rotation", c.is_rotation()}, {"tol", static_cast<float>(tol)}, {"defects", defects}}.dump()
                  << "\n";
    } else if (c.is_rotation()) {
        std::cout << "rotation\n";
    } else {
        std::cout << "not a rotation:\n";
        for (const RotationDefect& d : c.defects) std::cout << "  " << d.describe() << "\n";
    }
    return c.is_rotation() ? 0 : 1;
}

// ----- interp ----------------------------------------------------------------------------------

struct InterpArgs {
    std::string mode, t, steps, seq;
    bool degrees = false, json = false;
    std::vector<std::string> numbers;
};

struct Interpolator {
    InterpMode mode;
    Q q1, q2;
    std::optional<EulerSequence> seq;
    V e1{0}, e2{0};

    bool is_matrix() const { return mode == InterpMode::matrix_lerp || mode == InterpMode::matrix_power; }

    // The result at t as printed numbers (quaternion x y z w with w ≥ 0, or a matrix row-major),
    // plus the rotation it stands for (the nearest one for matrix lerp; NaN where there is none).
    std::pair<std::vector<double>, std::optional<Q>> at(double t) const {
        switch (mode) {
        case InterpMode::lerp: return quat_result(lerp(q1, q2, t));
        case InterpMode::nlerp: return quat_result(nlerp(q1, q2, t));
        case InterpMode::slerp: return quat_result(slerp(q1, q2, t));
        case InterpMode::euler_lerp: return quat_result(quat_from_euler(*seq, euler_lerp(e1, e2, t)));
        case InterpMode::matrix_power: {
            const M m = matrix_power(matrix_from_quat(q1), matrix_from_quat(q2), t);
            return {rows_of(m), quat_from_matrix(m)};
        }
        case InterpMode::matrix_lerp: {
            const M m = matrix_lerp(matrix_from_quat(q1), matrix_from_quat(q2), t);
            std::optional<Q> r;
            try {
                r = quat_from_matrix(project_to_rotation(m));
            } catch (const InvalidInput&) {
                // Halfway between opposite rotations the lerped matrix is singular: no rotation.
            }
            return {rows_of(m), r};
        }
        }
        return {};
    }
    static std::pair<std::vector<double>, std::optional<Q>> quat_result(const Q& q) {
        const Q c = canonical_sign(q);
        std::optional<Q> rot;
        if (norm(q) > 0) rot = q;
        return {{c.x, c.y, c.z, c.w}, rot};
    }
};

int run_interp(const InterpArgs& a) {
    const InterpMode mode = parse_mode(a.mode);
    if (a.t.empty() == a.steps.empty())
        throw UsageError(a.t.empty() ? "interp needs --t T or --steps N" : "interp takes --t or --steps, not both");
    if (!a.seq.empty() && mode != InterpMode::euler_lerp) throw UsageError("--seq is only used with --mode euler-lerp");
    if (a.seq.empty() && mode == InterpMode::euler_lerp) throw UsageError("--mode euler-lerp needs --seq SEQ (e.g. --seq ZYX)");
    const std::vector<double> v = parse_numbers(a.numbers);
    expect_count(v, 8, "interp");
    Interpolator in{mode, unit_quat(make_quat(v[0], v[1], v[2], v[3]), "quaternion 1"),
                    unit_quat(make_quat(v[4], v[5], v[6], v[7]), "quaternion 2"), std::nullopt};
    if (mode == InterpMode::euler_lerp) {
        in.seq = EulerSequence::parse(a.seq);
        const EulerAngles<double> e1 = euler_from_quat(*in.seq, in.q1), e2 = euler_from_quat(*in.seq, in.q2);
        if (e1.gimbal_locked) warn_gimbal_lock(*in.seq, " (quaternion 1)");
        if (e2.gimbal_locked) warn_gimbal_lock(*in.seq, " (quaternion 2)");
        in.e1 = e1.angles;
        in.e2 = e2.angles;
    }
    const double unit = a.degrees ? kDegree : 1.0;

    if (!a.t.empty()) {
        const double t = option_number(a.t, "--t");
        const std::vector<double> r = in.at(t).first;
        if (a.json) {
            std::vector<std::vector<double>> rows;
            if (in.is_matrix())
                for (int i = 0; i < 3; ++i) rows.push_back({r[3 * i], r[3 * i + 1], r[3 * i + 2]});
            else
                rows = {r};
            std::cout << FJson{{"mode", std::string(mode_name(mode))}, {"t", static_cast<float>(t)}, {"result", json_rows(rows)}}.dump()
                      << "\n";
        } else if (in.is_matrix()) {
            for (int i = 0; i < 3; ++i) std::cout << join({r[3 * i], r[3 * i + 1], r[3 * i + 2]}) << "\n";
        } else {
            std::cout << join(r) << "\n";
        }
        return 0;
    }

    double steps_value = option_number(a.steps, "--steps");
    if (steps_value != std::floor(steps_value) || steps_value < 1 || steps_value > 1e6)
        throw UsageError("--steps '" + a.steps + "' must be a whole number from 1 to 1000000");
    const int steps = static_cast<int>(steps_value);
    const std::optional<Q> start = in.at(0.0).second;
    FJson rows = FJson::array();
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        const auto [numbers, rot] = in.at(t);
        // Angle travelled from the start, as a rotation (q and −q alike); NaN where the mode's
        // result is no rotation at all.
        const double angle = (rot && start) ? angle_between(*start, *rot) / unit : std::nan("");
        if (a.json) {
            rows.push_back({{"t", static_cast<float>(t)}, {"result", json_numbers(numbers)},
                            {"angle", std::isnan(angle) ? FJson(nullptr) : FJson(static_cast<float>(angle))}});
        } else {
            std::cout << format_float(t) << " " << join(numbers) << " " << format_float(angle) << "\n";
        }
    }
    if (a.json) std::cout << FJson{{"mode", std::string(mode_name(mode))}, {"degrees", a.degrees}, {"steps", rows}}.dump() << "\n";
    return 0;
}

// ----- plot ------------------------------------------------------------------------------------

}  // namespace

// A rotation given as one argument: "x y z w" (or commas), or "REPR:numbers" with any of
// convert's representations, e.g. "euler-ZYX:30,0,45" (with --degrees), "axis-angle:0,0,1,1.57".
Quat<double> parse_rotation_argument(const std::string& text, double unit, const std::string& option) {
    std::string repr = "quat", numbers = text;
    if (const std::size_t colon = text.find(':'); colon != std::string::npos) {
        repr = text.substr(0, colon);
        numbers = text.substr(colon + 1);
    }
    Repr r;
    try {
        r = parse_repr(repr, option);
    } catch (const InvalidInput& e) {  // a bad Euler sequence
        throw UsageError(option + ": " + e.what());
    }
    std::vector<std::string> parts;
    std::string cur;
    for (char c : numbers + " ") {
        if (c == ' ' || c == ',') {
            if (!cur.empty()) parts.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    std::vector<double> v;
    try {
        v = parse_numbers(parts);
        expect_count(v, r.count(), option + " " + repr);
    } catch (const UsageError& e) {
        throw UsageError(option + ": " + e.what());
    }
    try {
        return read_rotation(r, v, unit);
    } catch (const UsageError& e) {
        throw UsageError(option + ": " + e.what());
    } catch (const InvalidInput& e) {
        throw UsageError(option + ": " + e.what());
    }
}

namespace {

// Shortest text that reads back as the same double ("nan" where undefined).
std::string format_double(double v) {
    if (std::isnan(v)) return "nan";
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    (void)ec;
    return std::string(buf, end);
}

struct PlotArgs {
    std::string from, to, seq = "XYZ", out;
    int steps = 64;
    bool degrees = false;
};

// A curve of the plot command: y at t = i / steps; NaN where undefined (drawn as a gap).
struct Series {
    std::string name, color;
    bool dashed = false;  // drawn over another curve (lerp's angle is nlerp's)
    std::vector<double> y;
};

// One chart over t in [0, 1] (tools/svg.hpp).
std::string svg_chart(const std::string& title, const std::string& y_label, const std::vector<Series>& series) {
    Chart chart{title, "t", y_label, false, false, {}, {}};
    for (const Series& s : series) {
        ChartSeries c{s.name, s.color, {}, s.y, s.dashed, false, {}, false};
        for (std::size_t i = 0; i < s.y.size(); ++i) c.x.push_back(double(i) / double(s.y.size() - 1));
        chart.series.push_back(std::move(c));
    }
    return tools::svg_chart(chart);
}

// The notes' lessons as charts: the angle travelled from the start against t for every mode
// (slerp's and the matrix power's are straight lines), and what the raw lerps lose: the norm
// of the lerped quaternion and the determinant of the lerped matrix (the object shrinks).
int run_plot(const PlotArgs& a) {
    const double unit = a.degrees ? kDegree : 1.0;
    const Q q1 = parse_rotation_argument(a.from, unit, "--from"), q2 = parse_rotation_argument(a.to, unit, "--to");
    if (a.steps < 2 || a.steps > 100000) throw UsageError("--steps must be between 2 and 100000");
    if (a.out.empty()) throw UsageError("-o DIR: the folder to write the charts into");
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (!std::filesystem::is_directory(a.out)) throw UsageError("-o " + a.out + ": cannot create the folder");
    EulerSequence seq;
    try {
        seq = EulerSequence::parse(a.seq);
    } catch (const InvalidInput& e) {
        throw UsageError(std::string("--seq: ") + e.what());
    }
    const struct {
        InterpMode mode;
        const char* color;
    } modes[] = {{InterpMode::lerp, "#d62728"},       {InterpMode::nlerp, "#ff7f0e"},
                 {InterpMode::slerp, "#2ca02c"},      {InterpMode::matrix_lerp, "#9467bd"},
                 {InterpMode::matrix_power, "#1f77b4"}, {InterpMode::euler_lerp, "#8c564b"}};
    std::vector<Series> angles;
    std::ostringstream csv;
    csv << "t";
    for (const auto& m : modes) csv << "," << mode_name(m.mode);
    csv << ",lerp_norm,matrix_lerp_det\n";
    std::vector<std::vector<double>> columns(8);
    for (const auto& m : modes) {
        Interpolator in{m.mode, q1, q2, std::nullopt};
        if (m.mode == InterpMode::euler_lerp) {
            in.seq = seq;
            in.e1 = euler_from_quat(seq, q1).angles;
            in.e2 = euler_from_quat(seq, q2).angles;
        }
        Series s{std::string(mode_name(m.mode)) + (m.mode == InterpMode::euler_lerp ? " " + seq.name() : ""), m.color,
                 m.mode == InterpMode::lerp || m.mode == InterpMode::matrix_power, {}};
        const std::optional<Q> start = in.at(0.0).second;
        for (int i = 0; i <= a.steps; ++i) {
            const std::optional<Q> r = in.at(double(i) / a.steps).second;
            s.y.push_back(r && start ? angle_between(*start, *r) / unit : std::nan(""));
        }
        angles.push_back(std::move(s));
    }
    Series norm{"|lerp(q1, q2, t)|", "#d62728", false, {}}, det{"det((1-t) R1 + t R2)", "#9467bd", false, {}};
    for (int i = 0; i <= a.steps; ++i) {
        const double t = double(i) / a.steps;
        norm.y.push_back(quatvk::norm(lerp(q1, q2, t)));
        det.y.push_back(glm::determinant(matrix_lerp(matrix_from_quat(q1), matrix_from_quat(q2), t)));
    }
    for (int i = 0; i <= a.steps; ++i) {
        csv << format_double(double(i) / a.steps);
        for (const Series& s : angles) csv << "," << format_double(s.y[std::size_t(i)]);
        csv << "," << format_double(norm.y[std::size_t(i)]) << "," << format_double(det.y[std::size_t(i)]) << "\n";
    }
    const std::string unit_name = a.degrees ? "degrees" : "rad";
    const std::filesystem::path dir(a.out);
    write_text_file(dir / "angle.svg", svg_chart("Angle travelled from the start against t, per mode",
                                                 "angle (" + unit_name + ")", angles));
    write_text_file(dir / "norm.svg", svg_chart("What the raw lerps lose: the quaternion's norm, the matrix's determinant",
                                                "norm / determinant", {norm, det}));
    write_text_file(dir / "plot.csv", csv.str());
    std::cout << "wrote " << (dir / "angle.svg").string() << ", " << (dir / "norm.svg").string() << ", "
              << (dir / "plot.csv").string() << "\n";
    return 0;
}

// ----- tour ------------------------------------------------------------------------------------

std::string matrix_text(const M& m) {
    std::ostringstream s;
    const std::vector<double> r = rows_of(m);
    for (int i = 0; i < 3; ++i) s << "      [" << join({r[3 * i], r[3 * i + 1], r[3 * i + 2]}) << "]\n";
    return s.str();
}

void tour_check(const char* title, const M& m) {
    const RotationCheck c = check_rotation(m, 1e-9);
    std::cout << "  " << title << "\n" << matrix_text(m) << "    -> " << (c.is_rotation() ? "rotation" : "not a rotation:")
              << "\n";
    for (const RotationDefect& d : c.defects) std::cout << "       " << d.describe() << "\n";
}

std::string quat_text(const Q& q) {
    return "(w " + format_float(q.w) + ", x " + format_float(q.x) + ", y " + format_float(q.y) + ", z " +
           format_float(q.z) + ")";
}

}  // namespace

int run_tour() {
    std::cout << "quatvk tour: the examples of the lecture notes \"Animating an Object\", computed\n"
                 "(CPU reference library, double precision; angles printed in degrees)\n\n";
    const M rz90 = rotation_z(90 * kDegree);
    std::cout << "1. Are these rotation matrices?\n";
    tour_check("Rot(z, 90deg):", rz90);
    tour_check("[[1,-1,1],[1,1,-1],[1,0,1]]:", matrix_from_rows(std::array<double, 9>{1, -1, 1, 1, 1, -1, 1, 0, 1}.data()));
    tour_check("diag(-1,1,1), x -> -x:", matrix_from_rows(std::array<double, 9>{-1, 0, 0, 0, 1, 0, 0, 0, 1}.data()));
    std::cout << "  degrees of freedom: 9 numbers - 6 constraints (3 unit columns, 3 orthogonal pairs) = " << 9 - 6
              << "\n\n";

    std::cout << "2. Euler angles\n";
    const EulerSequence zyx = EulerSequence::parse("ZYX"), xyx = EulerSequence::parse("XYX");
    const M a = matrix_from_euler(zyx, V(0, 90, 0) * kDegree), b = matrix_from_euler(zyx, V(90, 90, 90) * kDegree);
    const M d = a - b;
    double diff = 0;
    for (int c = 0; c < 3; ++c) diff = std::max({diff, std::abs(d[c].x), std::abs(d[c].y), std::abs(d[c].z)});
    std::cout << "  non-unique: ZYX(0,90,0) vs ZYX(90,90,90): largest entry difference " << format_float(diff) << "\n";
    const EulerAngles<double> lock = euler_from_matrix(xyx, matrix_from_euler(xyx, V(20, 0, 30) * kDegree));
    std::cout << "  gimbal lock: XYX(20,0,30) decomposes as XYX(" << format_float(lock.angles.x / kDegree) << ","
              << format_float(lock.angles.y / kDegree) << "," << format_float(lock.angles.z / kDegree) << ")"
              << (lock.gimbal_locked ? ", gimbal locked" : "") << "\n\n";

    std::cout << "3. Angle-axis and quaternions\n";
    const V k(1, 2, 2);
    const Q qk = quat_from_axis_angle(k, 60 * kDegree);
    std::cout << "  Rot(K=(1,2,2), 60deg) = (cos 30deg, sin 30deg * K/|K|) = " << quat_text(qk) << "\n";
    const Q one(1, 0, 0, 0), i(0, 1, 0, 0), j(0, 0, 1, 0), kk(0, 0, 0, 1);
    const char* names[] = {"1", "i", "j", "k"};
    const Q units[] = {one, i, j, kk};
    std::cout << "  multiplication table (row x column):\n";
    for (int r = 1; r < 4; ++r) {
        std::cout << "    ";
        for (int c = 1; c < 4; ++c) {
            const Q p = hamilton(units[r], units[c]);
            std::string s;
            for (int n = 0; n < 4; ++n) {
                const double val = n == 0 ? p.w : p[n - 1];
                if (val != 0) s = std::string(val < 0 ? "-" : " ") + names[n];
            }
            std::cout << names[r] << "*" << names[c] << " = " << s << "   ";
        }
        std::cout << "\n";
    }
    const Q q1 = quat_from_axis_angle(V(1, 0, 0), 0.3), q2 = quat_from_axis_angle(V(0, 1, 1), 1.1),
            q3 = quat_from_axis_angle(V(1, 1, 0), -0.7);
    std::cout << "  associativity: angle between (q1 q2) q3 and q1 (q2 q3) = "
              << format_float(angle_between(hamilton(hamilton(q1, q2), q3), hamilton(q1, hamilton(q2, q3)))) << " rad\n\n";

    std::cout << "4. Interpolating rotation matrices\n";
    tour_check("0.5 I + 0.5 Rot(z,90deg) (matrix lerp; the object shrinks):", matrix_lerp(M(1.0), rz90, 0.5));
    const M half = matrix_power(M(1.0), rz90, 0.5);
    std::cout << "  matrix power I (I^-1 Rot(z,90deg))^0.5:\n"
              << matrix_text(half) << "    -> Rot(z, " << format_float(axis_angle_from_quat(quat_from_matrix(half)).angle / kDegree)
              << "deg)\n\n";

    std::cout << "5. Interpolating quaternions from identity to Rot(z, 150deg): angle travelled at t\n"
              << "     t    lerp   slerp\n";
    const Q qa(1, 0, 0, 0), qb = quat_from_axis_angle(V(0, 0, 1), 150 * kDegree);
    for (int s = 0; s <= 4; ++s) {
        const double t = s / 4.0;
        std::printf("  %5.2f  %6.2f  %6.2f\n", t, angle_between(qa, lerp(qa, qb, t)) / kDegree,
                    angle_between(qa, slerp(qa, qb, t)) / kDegree);
    }
    const Q qc = quat_from_axis_angle(V(0, 0, 1), 0.0), qd = -quat_from_axis_angle(V(0, 0, 1), 60 * kDegree);
    std::cout << "  shortest path: Q1 = identity, Q2 = -Rot(z,60deg), Q1.Q2 = " << format_float(dot(qc, qd))
              << " < 0, so slerp uses -Q2;\n    halfway = " << quat_text(canonical_sign(slerp(qc, qd, 0.5)))
              << " = Rot(z, " << format_float(angle_between(qc, slerp(qc, qd, 0.5)) / kDegree) << "deg)\n";
    return 0;
}

void add_math_commands(CLI::App& app, Action& action) {
    const char* reprs = "quat (x y z w), matrix (9, row-major), axis-angle (ux uy uz angle), rotvec (3), euler-SEQ (3)";

    auto tour = app.add_subcommand("tour", "Print the examples of the lecture notes, computed");
    tour->callback([&action] { action = [] { return run_tour(); }; });

    auto conv = std::make_shared<ConvertArgs>();
    auto c = app.add_subcommand("convert", "Convert a rotation between representations");
    c->add_option("--from", conv->from, std::string("input representation: ") + reprs)->required();
    c->add_option("--to", conv->to, "output representation (same names)")->required();
    c->add_flag("--degrees", conv->degrees, "angles in degrees (input and output)");
    c->add_flag("--json", conv->json, "print JSON");
    c->add_option("numbers", conv->numbers, "the input numbers (after --)");
    c->callback([&action, conv] { action = [conv] { return run_convert(*conv); }; });

    auto chk = std::make_shared<CheckArgs>();
    auto k = app.add_subcommand("check", "Check whether 9 numbers (row-major) are a rotation matrix");
    k->add_option("--tol", chk->tol, "tolerance for each constraint (default 1e-6)");
    k->add_flag("--json", chk->json, "print JSON");
    k->add_option("numbers", chk->numbers, "nine numbers, row-major (after --)");
    k->callback([&action, chk] { action = [chk] { return run_check(*chk); }; });

    auto pa = std::make_shared<PlotArgs>();
    auto pl = app.add_subcommand("plot", "Write SVG charts of interpolating one rotation into another: the angle "
                                         "travelled per mode, the lerped quaternion's norm and matrix's determinant");
    pl->add_option("--from", pa->from, "the start: \"x y z w\", or REPR:numbers (e.g. euler-ZYX:30,0,45)")->required();
    pl->add_option("--to", pa->to, "the end, in the same forms")->required();
    pl->add_option("--seq", pa->seq, "Euler sequence of the euler-lerp curve (default XYZ)");
    pl->add_option("--steps", pa->steps, "samples of t in [0, 1] (default 64)");
    pl->add_flag("--degrees", pa->degrees, "angles in degrees (input and charts)");
    pl->add_option("-o,--output", pa->out, "folder for angle.svg, norm.svg and plot.csv")->required();
    pl->callback([&action, pa] { action = [pa] { return run_plot(*pa); }; });

    auto ip = std::make_shared<InterpArgs>();
    auto i = app.add_subcommand("interp", "Interpolate between two quaternions (x y z w each)");
    i->add_option("--mode", ip->mode, "lerp, nlerp, slerp, matrix-lerp, matrix-power, euler-lerp")->required();
    i->add_option("--t", ip->t, "interpolation parameter (any finite number; 0..1 interpolates)");
    i->add_option("--steps", ip->steps, "print N+1 rows for t = 0..1 with the angle travelled from the start");
    i->add_option("--seq", ip->seq, "Euler sequence for euler-lerp (e.g. ZYX, zyx)");
    i->add_flag("--degrees", ip->degrees, "print the travelled angle in degrees");
    i->add_flag("--json", ip->json, "print JSON");
    i->add_option("numbers", ip->numbers, "x1 y1 z1 w1 x2 y2 z2 w2 (after --)");
    i->callback([&action, ip] { action = [ip] { return run_interp(*ip); }; });
}

}  // namespace quatvk::tools
