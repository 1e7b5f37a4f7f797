// Rotations as the math commands read and print them (rotation_io.hpp), and
// parse_rotation_argument (commands.hpp).
#include "tools/rotation_io.hpp"

#include <cstdio>

namespace quatvk::tools {

namespace rotation_io {

std::size_t Repr::count() const {
    switch (kind) {
    case Kind::quat: return 4;
    case Kind::matrix: return 9;
    case Kind::axis_angle: return 4;
    case Kind::rotvec: return 3;
    case Kind::euler: return 3;
    }
    return 0;
}

Repr parse_repr(const std::string& text, const std::string& option) {
    if (text == "quat") return {Repr::Kind::quat, {}};
    if (text == "matrix") return {Repr::Kind::matrix, {}};
    if (text == "axis-angle") return {Repr::Kind::axis_angle, {}};
    if (text == "rotvec") return {Repr::Kind::rotvec, {}};
    if (text.rfind("euler-", 0) == 0) return {Repr::Kind::euler, EulerSequence::parse(text.substr(6))};
    throw UsageError(option + ": unknown representation '" + text +
                     "' (known: quat, matrix, axis-angle, rotvec, euler-SEQ such as euler-ZYX or euler-zyx)");
}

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

std::pair<std::vector<double>, std::optional<Q>> Interpolator::at(double t) const {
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

std::pair<std::vector<double>, std::optional<Q>> Interpolator::quat_result(const Q& q) {
    const Q c = canonical_sign(q);
    std::optional<Q> rot;
    if (norm(q) > 0) rot = q;
    return {{c.x, c.y, c.z, c.w}, rot};
}

}  // namespace rotation_io

using namespace rotation_io;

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

}  // namespace quatvk::tools
