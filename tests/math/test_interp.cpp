// Interpolation modes against glm::slerp, double-precision references and each other.
#include "math/math_test_support.hpp"

using namespace quatvk;
using namespace quatvk::test;

TEST_CASE("mode names are shared and parse back, unknown modes list the known ones", "[math][interp][errors]") {
    for (InterpMode m : {InterpMode::lerp, InterpMode::nlerp, InterpMode::slerp, InterpMode::matrix_lerp, InterpMode::matrix_power,
                         InterpMode::euler_lerp})
        CHECK(parse_mode(mode_name(m)) == m);
    CHECK(mode_name(InterpMode::matrix_power) == "matrix-power");
    CHECK(parse_mode("matrix_lerp") == InterpMode::matrix_lerp);
    CHECK_THROWS_WITH(parse_mode("squad"), Catch::Contains("unknown interpolation mode 'squad'") && Catch::Contains("slerp"));
    CHECK_THROWS_AS(parse_mode(""), InvalidInput);
}

TEMPLATE_TEST_CASE("slerp agrees with glm::slerp and with the double reference", "[math][interp]", float, double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    double vs_glm = 0, vs_double = 0, speed = 0, unit = 0;
    for (int n = 0; n < 10000; ++n) {
        const Quat<T> a = qcast<T>(rng.rotation()), b = qcast<T>(rng.rotation());
        const T t = T(rng.uniform(0, 1));
        const Quat<T> s = slerp(a, b, t);
        // glm::slerp takes the shortest path too; below ~5e-4 rad (float) it lerps, so only
        // compare where the two are apart.
        if (angle_between(a, b) > T(1e-2)) vs_glm = std::max(vs_glm, angle_err(s, Quat<double>(glm::slerp(a, b, t))));
        const Quat<double> ref = slerp(Quat<double>(a), Quat<double>(b), double(t));
        vs_double = std::max(vs_double, angle_err(s, ref));
        // constant angular speed: angle(a, s(t)) = t·angle(a, b)
        speed = std::max(speed, std::abs(angle_between(Quat<double>(a), ref) - double(t) * angle_between(Quat<double>(a), Quat<double>(b))));
        unit = std::max(unit, std::abs(double(norm(s)) - 1));
    }
    check_error(f ? "slerp vs glm::slerp, float (rad)" : "slerp vs glm::slerp, double (rad)", vs_glm, f ? 1e-6 : 2e-15);  // measured 4.1e-7 / 9.4e-16
    check_error(f ? "slerp float vs double on the same inputs (rad)" : "slerp double vs itself", vs_double, f ? 8e-7 : 0.0);  // measured 3.5e-7
    check_error("slerp (double) angle travelled vs t*angle (rad)", speed, 3e-15);  // measured 1.3e-15
    check_error(f ? "| |slerp| - 1 |, float" : "| |slerp| - 1 |, double", unit, f ? 2.4e-7 : 4.5e-16);  // measured 1.8e-7 / 3.3e-16 (3 and 1.5 ulp)
}

TEMPLATE_TEST_CASE("slerp: endpoints, near-parallel fallback, nearly opposite inputs, extrapolation", "[math][interp]", float, double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    double ends = 0, tiny = 0, far = 0, extra = 0;
    for (int n = 0; n < 2000; ++n) {
        const Quat<double> ad = rng.rotation();
        const Quat<T> a = qcast<T>(ad), b = qcast<T>(rng.rotation());
        ends = std::max({ends, angle_err(slerp(a, b, T(0)), Quat<double>(a)), angle_err(slerp(a, b, T(1)), Quat<double>(b))});
        // Nearly parallel: θ from 1e-12 to 1e-3 (the nlerp fallback and just above it).
        const double theta = std::pow(10.0, rng.uniform(-12, -3));
        const Quat<T> c = qcast<T>(hamilton(ad, quat_from_axis_angle(rng.unit_vector(), theta)));
        const Quat<T> h = slerp(a, c, T(0.5));
        REQUIRE(is_finite(h));
        tiny = std::max(tiny, angle_err(h, slerp(Quat<double>(a), Quat<double>(c), 0.5)));
        // Nearly opposite as 4-vectors (−a·small): the same rotation nearby, reached the short way.
        const Quat<T> d = -c;
        far = std::max(far, angle_err(slerp(a, d, T(0.5)), slerp(Quat<double>(a), Quat<double>(c), 0.5)));
        // Extrapolation: t = −0.5 and 1.5 travel 0.5 and 1.5 times the angle.
        const double full = angle_between(Quat<double>(a), Quat<double>(b));
        if (full < 1.0) {
            extra = std::max(extra, std::abs(angle_between(Quat<double>(a), Quat<double>(slerp(a, b, T(1.5)))) - 1.5 * full));
            extra = std::max(extra, std::abs(angle_between(Quat<double>(a), Quat<double>(slerp(a, b, T(-0.5)))) - 0.5 * full));
        }
    }
    check_error(f ? "slerp endpoints, float (rad)" : "slerp endpoints, double (rad)", ends, f ? 2e-7 : 2e-15);  // measured 7.9e-8 / 7.1e-16
    check_error(f ? "slerp near-parallel vs double, float (rad)" : "slerp near-parallel, double (rad)", tiny, f ? 3e-7 : 0.0);  // measured 1.4e-7 / 0
    check_error(f ? "slerp nearly-opposite 4-vectors, float (rad)" : "slerp nearly-opposite 4-vectors, double (rad)", far,
                f ? 3e-7 : 0.0);  // measured 1.4e-7 / 0 (−c is flipped back to c exactly)
    check_error(f ? "slerp extrapolation, float (rad)" : "slerp extrapolation, double (rad)", extra, f ? 4e-7 : 2e-15);  // measured 1.9e-7 / 6.7e-16
    CHECK_THROWS_AS(slerp(Quat<T>(T(0), T(0), T(0), T(0)), Quat<T>(T(1), T(0), T(0), T(0)), T(0.5)), InvalidInput);
    CHECK_THROWS_AS(slerp(Quat<T>(T(1), T(0), T(0), T(0)), Quat<T>(T(1), T(0), T(0), T(0)), T(NAN)), InvalidInput);
    CHECK_THROWS_AS(nlerp(Quat<T>(T(1), T(0), T(0), T(0)), Quat<T>(T(NAN), T(0), T(0), T(0)), T(0.5)), InvalidInput);
}

TEST_CASE("nlerp is unit length, on the shortest path, and close to slerp", "[math][interp]") {
    Rng rng;
    double unit = 0, mid = 0, bound = 0;
    for (int n = 0; n < 5000; ++n) {
        const Quat<double> a = rng.rotation(), b = rng.rotation();
        const double t = rng.uniform(0, 1);
        const Quat<double> q = nlerp(a, b, t);
        unit = std::max(unit, std::abs(norm(q) - 1));
        mid = std::max(mid, angle_between(nlerp(a, b, 0.5), slerp(a, b, 0.5)));  // same at the midpoint
        // Worked bound: nlerp's angle error is below 2Ω − 2·atan(tan Ω ·...) ≤ 0.14 rad for arcs Ω ≤ π/2 (rotation ≤ π).
        bound = std::max(bound, angle_between(q, slerp(a, b, t)));
    }
    check_error("| |nlerp| - 1 |, double", unit, 4.5e-16);  // measured 3.3e-16
    check_error("nlerp vs slerp at t=0.5 (rad), double", mid, 2e-15);  // measured 7.7e-16
    CHECK(bound < 0.15);
}

TEST_CASE("lerp is raw: no normalization, no shortest path", "[math][interp]") {
    const Quat<double> a = quat_from_axis_angle(Vec3<double>(0, 1, 0), 1.0);
    const Quat<double> l = lerp(a, -a, 0.5);
    CHECK((l.w == 0.0 && l.x == 0.0 && l.y == 0.0 && l.z == 0.0));  // q and −q cancel
    const Quat<double> b = quat_from_axis_angle(Vec3<double>(1, 0, 0), 2.0);
    const Quat<double> m = lerp(a, b, 0.25);
    for (int i = 0; i < 4; ++i) CHECK(m[i] == Approx(0.75 * a[i] + 0.25 * b[i]).margin(1e-16));
    CHECK(norm(m) < 1.0);
}

TEST_CASE("matrix_power is the matrix twin of slerp, matrix_lerp shrinks", "[math][interp]") {
    Rng rng;
    double twin = 0, ends = 0, shrink_max = 0;
    for (int n = 0; n < 3000; ++n) {
        const Quat<double> a = rng.rotation(), b = rng.rotation();
        const double t = rng.uniform(-0.5, 1.5);
        const Mat3<double> ra = matrix_from_quat(a), rb = matrix_from_quat(b);
        twin = std::max(twin, angle_err(quat_from_matrix(matrix_power(ra, rb, t)), slerp(a, b, t)));
        ends = std::max({ends, max_abs_diff(matrix_power(ra, rb, 0.0), ra), max_abs_diff(matrix_power(ra, rb, 1.0), rb)});
        // Lerped matrices of distinct rotations have det < 1 in between: the object shrinks.
        const double det = glm::determinant(matrix_lerp(ra, rb, 0.5));
        shrink_max = std::max(shrink_max, det);
    }
    check_error("matrix_power vs slerp (rad), double, t in [-0.5,1.5]", twin, 5e-15);  // measured 2.1e-15
    check_error("matrix_power endpoints, double", ends, 4e-15);  // measured 1.8e-15
    CHECK(shrink_max < 1.0);
    // Stable next to θ = π: half of Rot(z, π − 1e-9) is Rot(z, (π − 1e-9)/2).
    const Mat3<double> p = matrix_power(Mat3<double>(1.0), rotation_z(kPi - 1e-9), 0.5);
    CHECK(max_abs_diff(p, rotation_z((kPi - 1e-9) / 2)) <= 1e-15);
    const Mat3<float> pf = matrix_power(Mat3<float>(1.0f), rotation_z(float(kPi) - 1e-6f), 0.5f);
    CHECK(max_abs_diff(pf, rotation_z((kPi - 1e-6) / 2)) <= 2e-7);
    Mat3<double> bad(1.0);
    bad[0][0] = 2.0;
    CHECK_THROWS_WITH(matrix_power(bad, Mat3<double>(1.0), 0.5), Catch::Contains("rotation matrices"));
    CHECK_THROWS_AS(matrix_lerp(Mat3<double>(std::nan("")), Mat3<double>(1.0), 0.5), InvalidInput);
}

TEST_CASE("euler_lerp is component-wise and not the same as slerp", "[math][interp]") {
    const Vec3<double> e1(0.1, 0.2, 0.3), e2(1.1, -0.8, 2.3);
    const Vec3<double> h = euler_lerp(e1, e2, 0.5);
    CHECK(h.x == Approx(0.6));
    CHECK(h.y == Approx(-0.3));
    CHECK(h.z == Approx(1.3));
    const EulerSequence s = EulerSequence::parse("ZYX");
    const Quat<double> q = quat_from_euler(s, h);
    CHECK(angle_between(q, slerp(quat_from_euler(s, e1), quat_from_euler(s, e2), 0.5)) > 0.05);
    CHECK_THROWS_AS(euler_lerp(e1, e2, std::nan("")), InvalidInput);
}
