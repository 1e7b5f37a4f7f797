// `quatvk tour`: the examples of the lecture notes "Animating an Object", computed on the CPU
// library in double precision.
#include "tools/commands.hpp"
#include "tools/rotation_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace quatvk::tools {

namespace {

using namespace rotation_io;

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

void add_tour_command(CLI::App& app, Action& action) {
    auto tour = app.add_subcommand("tour", "Print the examples of the lecture notes, computed");
    tour->callback([&action] { action = [] { return run_tour(); }; });
}

}  // namespace quatvk::tools
