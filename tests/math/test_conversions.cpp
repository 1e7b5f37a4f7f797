// Round trips of every conversion (quaternion, matrix, angle-axis, rotation vector), exp/log at the
// hard angles, composition across representations; GLM and double precision as references.
#include "math/math_test_support.hpp"

using namespace quatvk;
using namespace quatvk::test;

namespace {
constexpr int kSamples = 10000;

// A rotation whose angle is near 0 or π is where naive conversions break: mix them in.
Quat<double> hard_rotation(Rng& rng, int n) {
    switch (n % 4) {
    case 0: return quat_from_axis_angle(rng.unit_vector(), std::pow(10.0, rng.uniform(-8, -1)));
    case 1: return quat_from_axis_angle(rng.unit_vector(), kPi - std::pow(10.0, rng.uniform(-8, -1)));
    case 2: return quat_from_axis_angle(rng.unit_vector(), kPi);
    default: return rng.rotation();
    }
}
}  // namespace

TEMPLATE_TEST_CASE("quaternion -> matrix -> quaternion round trip (Shepperd)", "[math][convert]", float, double) {
    using T = TestType;
    const double tol = std::is_same_v<T, float> ? 5e-7 : 1e-15;  // component error, up to sign (measured 2.9e-7 / 6.7e-16)
    Rng rng;
    double worst = 0, worst_ref = 0;
    for (int n = 0; n < kSamples; ++n) {
        const Quat<double> qd = n % 2 ? rng.rotation() : hard_rotation(rng, n / 2);
        const Quat<T> q = qcast<T>(qd);
        const Quat<T> back = quat_from_matrix(matrix_from_quat(q));
        REQUIRE(back.w >= T(0));
        worst = std::max(worst, quat_diff(back, Quat<double>(normalized(Quat<double>(q)))));
        // Matrix in T vs the double matrix of the same input.
        worst_ref = std::max(worst_ref, max_abs_diff(matrix_from_quat(q), matrix_from_quat(Quat<double>(q))));
    }
    check_error(std::is_same_v<T, float> ? "quat->matrix->quat, float" : "quat->matrix->quat, double", worst, tol);
    check_error(std::is_same_v<T, float> ? "matrix_from_quat float vs double" : "matrix_from_quat double self", worst_ref,
                std::is_same_v<T, float> ? 1e-6 : 0.0);  // measured 6.5e-7 (float normalizes in float too)
}

TEMPLATE_TEST_CASE("matrix_from_quat and quat_from_matrix agree with glm::mat3_cast and glm::quat_cast", "[math][convert]", float,
                   double) {
    using T = TestType;
    Rng rng;
    double to_m = 0, to_q = 0;
    for (int n = 0; n < kSamples; ++n) {
        const Quat<T> q = qcast<T>(rng.rotation());
        to_m = std::max(to_m, max_abs_diff(matrix_from_quat(q), Mat3<double>(glm::mat3_cast(q))));
        const Mat3<T> m = glm::mat3_cast(q);
        // GLM's quat_cast may return −q: compare up to sign.
        to_q = std::max(to_q, quat_diff(quat_from_matrix(m), Quat<double>(glm::quat_cast(m))));
    }
    const bool f = std::is_same_v<T, float>;
    check_error(f ? "matrix_from_quat vs glm::mat3_cast, float" : "matrix_from_quat vs glm::mat3_cast, double", to_m,
                f ? 1e-6 : 3e-15);  // measured 7.2e-7 / 1.3e-15
    check_error(f ? "quat_from_matrix vs glm::quat_cast, float" : "quat_from_matrix vs glm::quat_cast, double", to_q,
                f ? 4e-7 : 1e-15);  // measured 1.8e-7 / 3.3e-16
}

TEST_CASE("quat_from_matrix is stable near 180 degrees, where the trace method fails", "[math][convert]") {
    Rng rng;
    double worst_d = 0, worst_f = 0;
    for (int n = 0; n < kSamples; ++n) {
        const Vec3<double> u = rng.unit_vector();
        const double theta = kPi - std::pow(10.0, rng.uniform(-12, -1));
        const Quat<double> q = quat_from_axis_angle(u, theta);
        worst_d = std::max(worst_d, angle_err(quat_from_matrix(axis_rotation_matrix(u, theta)), q));
        const Mat3<float> mf = mcast<float>(axis_rotation_matrix(u, theta));
        worst_f = std::max(worst_f, angle_err(quat_from_matrix(mf), quat_from_matrix(Mat3<double>(mf))));
    }
    check_error("quat_from_matrix near pi (rad), double, 10000 samples", worst_d, 2e-15);  // measured 9.4e-16
    check_error("quat_from_matrix near pi float vs double on the same matrix (rad)", worst_f, 5e-7);  // measured 2.3e-7
    CHECK_THROWS_AS(quat_from_matrix(Mat3<double>(std::nan(""))), InvalidInput);
}

TEMPLATE_TEST_CASE("angle-axis round trips and glm::angleAxis / glm::angle / glm::axis", "[math][convert]", float, double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    double q_rt = 0, ang = 0, ax = 0, glm_err = 0;
    for (int n = 0; n < kSamples; ++n) {
        const Vec3<T> u(rng.unit_vector());
        const T theta = T(rng.uniform(1e-2, kPi - 1e-2));  // away from 0 and π the axis is well defined
        const Quat<T> q = quat_from_axis_angle(u, theta);
        const AxisAngle<T> a = axis_angle_from_quat(q);
        ang = std::max(ang, std::abs(double(a.angle) - double(theta)));
        ax = std::max(ax, max_abs_diff(a.axis, Vec3<double>(u)));
        const Quat<double> r = qcast<double>(rng.rotation());
        const AxisAngle<T> b = axis_angle_from_quat(qcast<T>(r));
        q_rt = std::max(q_rt, angle_err(quat_from_axis_angle(b.axis, b.angle), Quat<double>(qcast<T>(r))));
        glm_err = std::max(glm_err, quat_diff(q, Quat<double>(glm::angleAxis(theta, u))));
    }
    check_error(f ? "axis-angle angle recovered, float (rad)" : "axis-angle angle recovered, double (rad)", ang, f ? 5e-7 : 1e-15);  // measured 2.4e-7 / 4.4e-16
    check_error(f ? "axis-angle axis recovered, float" : "axis-angle axis recovered, double", ax, f ? 4e-7 : 1e-15);  // measured 1.2e-7 / 3.3e-16
    check_error(f ? "quat->axis-angle->quat, float (rad)" : "quat->axis-angle->quat, double (rad)", q_rt, f ? 6e-7 : 2e-15);  // measured 2.7e-7 / 8.3e-16
    check_error(f ? "quat_from_axis_angle vs glm::angleAxis, float" : "quat_from_axis_angle vs glm::angleAxis, double", glm_err,
                f ? 2.5e-7 : 1e-15);  // measured 1.2e-7 / 3.3e-16
    const AxisAngle<T> id = axis_angle_from_quat(Quat<T>(T(1), T(0), T(0), T(0)));
    CHECK(id.angle == T(0));
    CHECK(id.axis == Vec3<T>(T(1), T(0), T(0)));
    const AxisAngle<T> neg = axis_angle_from_quat(-quat_from_axis_angle(Vec3<T>(T(0), T(1), T(0)), T(0.5)));
    CHECK(neg.angle == Approx(0.5).epsilon(1e-6));  // −q: same rotation, angle still in [0, π]
    CHECK(neg.axis.y == Approx(1.0).epsilon(1e-6));
    CHECK_THROWS_AS(quat_from_axis_angle(Vec3<T>(T(0)), T(1)), InvalidInput);
    CHECK_THROWS_AS(axis_angle_from_quat(Quat<T>(T(0), T(0), T(0), T(0))), InvalidInput);
}

TEST_CASE("exp/log map: accurate as theta -> 0 and near pi", "[math][convert]") {
    Rng rng;
    double small_rel = 0, small_q = 0, pi_abs = 0, rt_f = 0;
    for (int n = 0; n < kSamples; ++n) {
        const Vec3<double> u = rng.unit_vector();
        // θ from 1e-300 to 1e-1: exp against the direct (cos θ/2, sin θ/2 · u), log back to θ·u.
        const double theta = std::pow(10.0, rng.uniform(-300, -1));
        const Quat<double> q = quat_from_rotvec(u * theta);
        const Quat<double> ref(std::cos(theta / 2), std::sin(theta / 2) * u.x, std::sin(theta / 2) * u.y,
                               std::sin(theta / 2) * u.z);
        for (int i = 0; i < 3; ++i) small_q = std::max(small_q, std::abs(q[i] - ref[i]) / (theta / 2));
        small_rel = std::max(small_rel, max_abs_diff(rotvec_from_quat(q), u * theta) / theta);
        // Near π: θ = π − δ, δ down to 1e-12; the log must keep θ to absolute rounding.
        const double big = kPi - std::pow(10.0, rng.uniform(-12, -1));
        const Vec3<double> back = rotvec_from_quat(quat_from_rotvec(u * big));
        pi_abs = std::max(pi_abs, std::abs(std::sqrt(glm::dot(back, back)) - big));
        // float round trip vs double on the same input (any angle in [0, π)).
        const Vec3<float> rf(u * rng.uniform(0, kPi - 1e-3));
        rt_f = std::max(rt_f, max_abs_diff(rotvec_from_quat(quat_from_rotvec(rf)), Vec3<double>(rf)));
    }
    check_error("exp relative error of vector part, theta in [1e-300,0.1]", small_q, 5e-16);  // measured 2.2e-16
    check_error("log(exp(A)) relative error, theta in [1e-300,0.1]", small_rel, 8e-16);  // measured 3.5e-16
    check_error("log(exp(A)) |theta| near pi, absolute (rad)", pi_abs, 3e-15);  // measured 1.3e-15
    check_error("rotvec float round trip (rad)", rt_f, 1e-6);  // measured 4.8e-7
    CHECK(rotvec_from_quat(Quat<double>(1, 0, 0, 0)) == Vec3<double>(0.0));
    const Quat<double> id = quat_from_rotvec(Vec3<double>(0.0));
    CHECK((id.w == 1.0 && id.x == 0.0 && id.y == 0.0 && id.z == 0.0));
    // Exactly π about z: either sign of the axis is the same rotation.
    const Vec3<double> half = rotvec_from_quat(quat_from_axis_angle(Vec3<double>(0, 0, 1), kPi));
    CHECK(std::abs(half.z) == Approx(kPi).epsilon(1e-15));
    CHECK_THROWS_AS(quat_from_rotvec(Vec3<double>(0, std::nan(""), 0)), InvalidInput);
    CHECK_THROWS_AS(rotvec_from_quat(Quat<float>(0, 0, 0, 0)), InvalidInput);
}

TEMPLATE_TEST_CASE("composition agrees across representations", "[math][convert]", float, double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    const EulerSequence zyx = EulerSequence::parse("ZYX");
    double quat_mat = 0, aa = 0, rv = 0, eul = 0;
    for (int n = 0; n < 5000; ++n) {
        const Quat<T> q1 = qcast<T>(rng.rotation()), q2 = qcast<T>(rng.rotation());
        const Quat<double> ref = hamilton(Quat<double>(q1), Quat<double>(q2));  // double reference
        // matrices
        quat_mat = std::max(quat_mat, angle_err(quat_from_matrix(matrix_from_quat(q1) * matrix_from_quat(q2)), ref));
        // angle-axis: Rodrigues product
        const AxisAngle<T> a1 = axis_angle_from_quat(q1), a2 = axis_angle_from_quat(q2);
        aa = std::max(aa, angle_err(quat_from_matrix(axis_rotation_matrix(a1.axis, a1.angle) * axis_rotation_matrix(a2.axis, a2.angle)), ref));
        // rotation vectors: exp(A1) ⊗ exp(A2)
        rv = std::max(rv, angle_err(hamilton(quat_from_rotvec(rotvec_from_quat(q1)), quat_from_rotvec(rotvec_from_quat(q2))), ref));
        // Euler: the product of the two Euler matrices, decomposed again
        const Mat3<T> m = matrix_from_euler(zyx, euler_from_quat(zyx, q1).angles) * matrix_from_euler(zyx, euler_from_quat(zyx, q2).angles);
        eul = std::max(eul, angle_err(quat_from_euler(zyx, euler_from_matrix(zyx, m).angles), ref));
    }
    check_error(f ? "compose via matrices vs quaternions, float (rad)" : "compose via matrices vs quaternions, double (rad)", quat_mat,
                f ? 2e-6 : 4e-15);  // measured 8.8e-7 / 1.9e-15
    check_error(f ? "compose via Rodrigues, float (rad)" : "compose via Rodrigues, double (rad)", aa, f ? 1.2e-6 : 3e-15);  // measured 5.2e-7 / 1.1e-15
    check_error(f ? "compose via rotvec exp, float (rad)" : "compose via rotvec exp, double (rad)", rv, f ? 1.6e-6 : 3e-15);  // measured 8.2e-7 / 1.4e-15
    check_error(f ? "compose via ZYX Euler, float (rad)" : "compose via ZYX Euler, double (rad)", eul, f ? 1.5e-6 : 3e-15);  // measured 7.0e-7 / 1.3e-15
}
