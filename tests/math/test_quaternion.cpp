// Quaternion algebra against GLM and double-precision references.
#include "math/math_test_support.hpp"

#include <cstring>

using namespace quatvk;
using namespace quatvk::test;

TEST_CASE("make_quat keeps GLM's x,y,z,w storage order", "[math][quat]") {
    const Quat<float> q = make_quat(1.0f, 2.0f, 3.0f, 4.0f);
    float mem[4];
    std::memcpy(mem, &q, sizeof mem);
    CHECK(mem[0] == 1.0f);
    CHECK(mem[1] == 2.0f);
    CHECK(mem[2] == 3.0f);
    CHECK(mem[3] == 4.0f);
    CHECK(q.w == 4.0f);
    const Quat<double> c = conjugate(make_quat(1.0, 2.0, 3.0, 4.0));
    CHECK((c.x == -1.0 && c.y == -2.0 && c.z == -3.0 && c.w == 4.0));
    CHECK(dot(make_quat(1.0, 2.0, 3.0, 4.0), make_quat(5.0, 6.0, 7.0, 8.0)) == 70.0);
    CHECK(norm(make_quat(1.0, 2.0, 2.0, 4.0)) == 5.0);
}

TEST_CASE("normalized and inverse: zero or non-finite input is an error, tiny and huge work", "[math][quat][errors]") {
    CHECK_THROWS_AS(normalized(make_quat(0.0, 0.0, 0.0, 0.0)), InvalidInput);
    CHECK_THROWS_AS(normalized(make_quat(0.0f, 0.0f, 0.0f, 0.0f)), InvalidInput);
    CHECK_THROWS_WITH(normalized(make_quat(0.0, 0.0, 0.0, 0.0)), Catch::Contains("zero"));
    CHECK_THROWS_WITH(normalized(make_quat(std::nan(""), 0.0, 0.0, 1.0)), Catch::Contains("not finite"));
    CHECK_THROWS_AS(normalized(make_quat(0.0f, INFINITY, 0.0f, 1.0f)), InvalidInput);
    CHECK_THROWS_AS(inverse(make_quat(0.0, 0.0, 0.0, 0.0)), InvalidInput);
    CHECK_THROWS_AS(inverse(make_quat(0.0, 0.0, std::nan(""), 0.0)), InvalidInput);
    CHECK_THROWS_AS(normalized(make_quat(0.0f, 0.0f, 1e-45f, 0.0f)), InvalidInput);  // denormal: no direction left
    // |q|² would underflow / overflow in float; the scaled norm does not.
    const Quat<float> tiny = normalized(make_quat(1e-30f, 0.0f, 0.0f, 1e-30f));
    CHECK(tiny.x == Approx(std::sqrt(0.5)).epsilon(1e-6));
    const Quat<float> huge = normalized(make_quat(0.0f, 3e30f, 4e30f, 0.0f));
    CHECK(huge.y == Approx(0.6).epsilon(1e-6));
    CHECK(huge.z == Approx(0.8).epsilon(1e-6));

    Rng rng;
    double unit = 0, inv = 0;
    for (int n = 0; n < 2000; ++n) {
        const Quat<double> q = rng.rotation() * rng.uniform(1e-3, 1e3);
        unit = std::max(unit, std::abs(norm(normalized(q)) - 1));
        const Quat<double> p = hamilton(q, inverse(q));
        inv = std::max({inv, std::abs(p.w - 1), std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    }
    check_error("| |normalized(q)| - 1 |, double, 2000 samples", unit, 5e-16);  // measured 3.3e-16
    check_error("q * inverse(q) - 1, double, |q| in [1e-3,1e3], 2000 samples", inv, 1e-15);  // measured 4.4e-16
}

TEST_CASE("rotating a point: sandwich, cross-product form, matrix and GLM agree", "[math][quat]") {
    Rng rng;
    double d_forms = 0, d_glm = 0, d_mat = 0, f_forms = 0, f_ref = 0;
    for (int n = 0; n < 5000; ++n) {
        const Quat<double> q = rng.rotation();
        const Vec3<double> p = rng.unit_vector() * rng.uniform(0, 10);
        const Vec3<double> a = rotate(q, p);
        d_forms = std::max(d_forms, max_abs_diff(rotate_sandwich(q, p), a));
        d_glm = std::max(d_glm, max_abs_diff(Vec3<double>(q * p), a));  // GLM's quat * vec3
        d_mat = std::max(d_mat, max_abs_diff(matrix_from_quat(q) * p, a));
        // float: same inputs rounded to float, compared with double on those rounded inputs.
        const Quat<float> qf = qcast<float>(q);
        const Vec3<float> pf(p);
        const Vec3<double> ref = rotate(Quat<double>(qf), Vec3<double>(pf));
        f_forms = std::max(f_forms, max_abs_diff(rotate_sandwich(qf, pf), Vec3<double>(rotate(qf, pf))));
        f_ref = std::max(f_ref, max_abs_diff(rotate(qf, pf), ref));
    }
    // Points up to length 10: errors are absolute.
    check_error("rotate vs rotate_sandwich, double, |p|<=10, 5000 samples", d_forms, 1e-14);  // measured 5.3e-15
    check_error("rotate vs glm quat*vec3, double", d_glm, 4e-15);  // measured 1.8e-15
    check_error("rotate vs matrix_from_quat*p, double", d_mat, 3e-14);  // measured 1.2e-14
    check_error("rotate vs rotate_sandwich, float", f_forms, 5e-6);  // measured 2.4e-6
    check_error("rotate float vs double reference", f_ref, 5e-6);  // measured 2.8e-6
}

TEST_CASE("angle_between: sign-blind, accurate near 0, agrees with the double reference", "[math][quat]") {
    Rng rng;
    const Quat<double> q = rng.rotation();
    CHECK(angle_between(q, -q) == 0.0);
    CHECK(angle_between(q, q * 3.0) == Approx(0).margin(1e-15));  // inputs are normalized first
    CHECK_THROWS_AS(angle_between(q, Quat<double>(0, 0, 0, 0)), InvalidInput);
    CHECK(angle_between(Quat<double>(1, 0, 0, 0), quat_from_axis_angle(Vec3<double>(0, 0, 1), kPi)) ==
          Approx(kPi).epsilon(1e-15));
    // Small angles: a vs b = a ⊗ Rot(u, θ) (rounded to double) for θ from 1e-9 to 1e-2 rad.
    // 2·acos(|a·b|) would give 0 below ~1e-8 in double and ~5e-4 in float. Reference: the angle of
    // ā ⊗ b, 2·atan2(|v|, |w|), in long double on the same rounded inputs (another formula, more bits).
    auto ref_angle = [](const Quat<double>& a, const Quat<double>& b) {
        using L = long double;
        const L aw = a.w, ax = -L(a.x), ay = -L(a.y), az = -L(a.z);  // ā
        const L w = aw * b.w - ax * b.x - ay * b.y - az * b.z;
        const L x = aw * b.x + ax * b.w + ay * b.z - az * b.y;
        const L y = aw * b.y - ax * b.z + ay * b.w + az * b.x;
        const L z = aw * b.z + ax * b.y - ay * b.x + az * b.w;
        return double(2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w)));
    };
    double abs_d = 0, abs_f = 0;
    for (int n = 0; n < 1000; ++n) {
        const Quat<double> a = rng.rotation();
        const double theta = std::pow(10.0, rng.uniform(-9, -2));
        const Quat<double> b = hamilton(a, quat_from_axis_angle(rng.unit_vector(), theta));
        const double ref = ref_angle(a, b);
        abs_d = std::max(abs_d, std::abs(angle_between(a, b) - ref));
        const Quat<float> af = qcast<float>(a), bf = qcast<float>(b);
        abs_f = std::max(abs_f, std::abs(double(angle_between(af, bf)) - ref_angle(Quat<double>(af), Quat<double>(bf))));
    }
    // Normalizing the inputs rounds each component (~1e-16), so the error is absolute too.
    check_error("angle_between vs long double (rad), double, theta in [1e-9,1e-2]", abs_d, 2e-16);  // measured 8.8e-17
    // Float normalizes in float: ~1 ulp (6e-8) per component, so the error is absolute, not relative.
    check_error("angle_between float vs long double on the same inputs (rad), small angles", abs_f, 5e-7);
    double big_f = 0;
    for (int n = 0; n < 5000; ++n) {
        const Quat<float> a = qcast<float>(rng.rotation()), b = qcast<float>(rng.rotation());
        big_f = std::max(big_f, std::abs(double(angle_between(a, b)) - angle_between(Quat<double>(a), Quat<double>(b))));
    }
    check_error("angle_between float vs double (rad), random pairs", big_f, 1e-6);  // measured 5.1e-7
}

TEST_CASE("canonical_sign gives w >= 0 and the same rotation", "[math][quat]") {
    const Quat<double> q(-0.5, 0.5, -0.5, 0.5);
    const Quat<double> c = canonical_sign(q);
    CHECK(c.w == 0.5);
    CHECK(c.x == -0.5);
    CHECK(canonical_sign(Quat<double>(0.0, -1.0, 0.0, 0.0)).x == 1.0);  // half turn: first nonzero > 0
    CHECK(canonical_sign(Quat<double>(0.0, 0.0, -1.0, 0.0)).y == 1.0);
    CHECK(angle_between(q, c) == 0.0);
}

TEST_CASE("angle_between_directions: by hand, accurate near 0 and near pi, bad input refused", "[math][quat]") {
    using glm::dvec3;
    CHECK(quatvk::angle_between_directions(dvec3(1, 0, 0), dvec3(0, 2, 0)) == Approx(std::acos(0.0)).margin(1e-15));  // lengths ignored
    CHECK(quatvk::angle_between_directions(dvec3(1, 0, 0), dvec3(-3, 0, 0)) == Approx(4 * std::atan(1.0)).margin(1e-15));
    CHECK(quatvk::angle_between_directions(dvec3(0, 0, 5), dvec3(0, 0, 5)) == 0.0);
    // 1e-9 rad apart: acos of the dot would give 0 (cos 1e-9 rounds to 1) or 2.1e-8.
    const double e = 1e-9;
    CHECK(quatvk::angle_between_directions(dvec3(1, 0, 0), dvec3(std::cos(e), std::sin(e), 0)) == Approx(e).epsilon(1e-6));
    CHECK(quatvk::angle_between_directions(dvec3(1, 0, 0), dvec3(-std::cos(e), std::sin(e), 0)) ==
          Approx(4 * std::atan(1.0) - e).epsilon(1e-15));
    CHECK(quatvk::angle_between_directions(glm::vec3(0, 1, 0), glm::vec3(1, 1, 0)) == Approx(std::atan(1.0)).epsilon(1e-6));
    CHECK_THROWS_AS(quatvk::angle_between_directions(dvec3(0), dvec3(1, 0, 0)), quatvk::InvalidInput);
    CHECK_THROWS_AS(quatvk::angle_between_directions(dvec3(1, 0, 0), dvec3(NAN, 0, 0)), quatvk::InvalidInput);
    CHECK_THROWS_AS(quatvk::angle_between_directions(dvec3(INFINITY, 0, 0), dvec3(1, 0, 0)), quatvk::InvalidInput);
}
