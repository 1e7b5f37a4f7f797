// Euler angles: all 24 conventions (12 sequences × intrinsic/extrinsic), against GLM's
// eulerAngle*** (intrinsic) and rotations about the fixed axes applied one after another (extrinsic).
#include "math/math_test_support.hpp"

#include <glm/gtx/euler_angles.hpp>
#include <glm/gtx/rotate_vector.hpp>

#include <functional>
#include <map>
#include <set>

using namespace quatvk;
using namespace quatvk::test;

namespace {

Vec3<double> axis_of(int a) {
    Vec3<double> e(0.0);
    e[a] = 1.0;
    return e;
}

// GLM's own Euler matrices: eulerAngleXYZ(a,b,c) = Rx(a)·Ry(b)·Rz(c), i.e. our intrinsic "XYZ".
const std::map<std::string, std::function<glm::dmat4(double, double, double)>>& glm_euler() {
    static const std::map<std::string, std::function<glm::dmat4(double, double, double)>> m = {
        {"XYZ", [](double a, double b, double c) { return glm::eulerAngleXYZ(a, b, c); }},
        {"XZY", [](double a, double b, double c) { return glm::eulerAngleXZY(a, b, c); }},
        {"YXZ", [](double a, double b, double c) { return glm::eulerAngleYXZ(a, b, c); }},
        {"YZX", [](double a, double b, double c) { return glm::eulerAngleYZX(a, b, c); }},
        {"ZXY", [](double a, double b, double c) { return glm::eulerAngleZXY(a, b, c); }},
        {"ZYX", [](double a, double b, double c) { return glm::eulerAngleZYX(a, b, c); }},
        {"XYX", [](double a, double b, double c) { return glm::eulerAngleXYX(a, b, c); }},
        {"XZX", [](double a, double b, double c) { return glm::eulerAngleXZX(a, b, c); }},
        {"YXY", [](double a, double b, double c) { return glm::eulerAngleYXY(a, b, c); }},
        {"YZY", [](double a, double b, double c) { return glm::eulerAngleYZY(a, b, c); }},
        {"ZXZ", [](double a, double b, double c) { return glm::eulerAngleZXZ(a, b, c); }},
        {"ZYZ", [](double a, double b, double c) { return glm::eulerAngleZYZ(a, b, c); }},
    };
    return m;
}

// Independent reference for any convention, from the definitions: intrinsic = GLM's matrix;
// extrinsic = rotate the basis vectors about the fixed axes a0, a1, a2 in turn (glm::rotate on
// vectors), which gives the columns of the matrix.
Mat3<double> reference(const EulerSequence& s, const Vec3<double>& ang) {
    if (s.intrinsic) return Mat3<double>(glm_euler().at(s.name())(ang.x, ang.y, ang.z));
    Mat3<double> m;
    for (int c = 0; c < 3; ++c) {
        glm::dvec3 v = axis_of(c);
        for (int n = 0; n < 3; ++n) v = glm::rotate(v, ang[n], axis_of(s.axes[n]));
        m[c] = v;
    }
    return m;
}

// Random angles in the canonical ranges of the convention.
Vec3<double> canonical_angles(Rng& rng, const EulerSequence& s) {
    const double mid = s.is_proper() ? rng.uniform(0, kPi) : rng.uniform(-kPi / 2, kPi / 2);
    return {rng.uniform(-kPi, kPi), mid, rng.uniform(-kPi, kPi)};
}

// Distance from the singular middle angle (cos b for Tait–Bryan, sin b for proper).
double lock_distance(const EulerSequence& s, double mid) { return s.is_proper() ? std::abs(std::sin(mid)) : std::abs(std::cos(mid)); }

double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

}  // namespace

TEST_CASE("EulerSequence: the 24 conventions parse and print back, bad sequences are named", "[math][euler][errors]") {
    const std::vector<EulerSequence> all = EulerSequence::all();
    REQUIRE(all.size() == 24);
    std::set<std::string> names;
    for (const EulerSequence& s : all) {
        names.insert(s.name());
        const EulerSequence p = EulerSequence::parse(s.name());
        CHECK(p.axes == s.axes);
        CHECK(p.intrinsic == s.intrinsic);
        CHECK(p.is_proper() == (s.axes[0] == s.axes[2]));
    }
    CHECK(names.size() == 24);
    CHECK(EulerSequence::parse("zyx").intrinsic == false);
    CHECK(EulerSequence::parse("ZYX").axes == std::array<int, 3>{2, 1, 0});
    CHECK_THROWS_WITH(EulerSequence::parse("XXY"), Catch::Contains("'XXY'") && Catch::Contains("repeats axis X"));
    CHECK_THROWS_WITH(EulerSequence::parse("XYY"), Catch::Contains("repeats axis Y"));
    CHECK_THROWS_WITH(EulerSequence::parse("XyZ"), Catch::Contains("mixes upper case"));
    CHECK_THROWS_WITH(EulerSequence::parse("XY"), Catch::Contains("three letters"));
    CHECK_THROWS_WITH(EulerSequence::parse("XYZX"), Catch::Contains("three letters"));
    CHECK_THROWS_WITH(EulerSequence::parse(""), Catch::Contains("three letters"));
    CHECK_THROWS_WITH(EulerSequence::parse("XWZ"), Catch::Contains("'W' is not an axis"));
    CHECK_THROWS_AS(EulerSequence::parse("xxx"), InvalidInput);
}

TEMPLATE_TEST_CASE("Euler -> matrix and quaternion agree with the reference for all 24 conventions", "[math][euler]", float, double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    for (const EulerSequence& s : EulerSequence::all()) {
        double m_err = 0, q_err = 0;
        for (int n = 0; n < 500; ++n) {
            const Vec3<T> a(Vec3<double>(rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4)));
            const Mat3<double> ref = reference(s, Vec3<double>(a));
            m_err = std::max(m_err, max_abs_diff(matrix_from_euler(s, a), ref));
            q_err = std::max(q_err, max_abs_diff(matrix_from_quat(quat_from_euler(s, a)), ref));
        }
        INFO("convention " << s.name());
        check_error(("matrix_from_euler vs GLM/fixed-axis reference " + s.name() + (f ? " float" : " double")).c_str(), m_err,
                    f ? 4e-7 : 1e-15);
        check_error(("quat_from_euler vs reference " + s.name() + (f ? " float" : " double")).c_str(), q_err, f ? 1.5e-6 : 3e-15);
    }
}

TEMPLATE_TEST_CASE("Euler round trips for all 24 conventions over random rotations", "[math][euler]", float, double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    // Tolerances: matrix entries / radians, measured worst case over the 24 conventions with
    // ~2x headroom (measured: float 7.5e-7 / 6.2e-7 / 3.3e-7, double 1.3e-15 / 1.2e-15 / 4.4e-16).
    const double tol_matrix = f ? 1.5e-6 : 3e-15;
    const double tol_quat = f ? 1.2e-6 : 3e-15;
    const double tol_angles = f ? 1e-6 : 2e-15;  // angles only where |cos b| (|sin b|) > 1e-2
    for (const EulerSequence& s : EulerSequence::all()) {
        double m_rt = 0, q_rt = 0, ang = 0;
        for (int n = 0; n < 2000; ++n) {
            // rotation → Euler → rotation
            const Quat<T> q = qcast<T>(rng.rotation());
            const Mat3<T> m = matrix_from_quat(q);
            const EulerAngles<T> e = euler_from_matrix(s, m);
            REQUIRE(e.angles.x > T(-kPi) - T(1e-6));
            m_rt = std::max(m_rt, max_abs_diff(matrix_from_euler(s, e.angles), Mat3<double>(m)));
            q_rt = std::max(q_rt, angle_err(quat_from_euler(s, euler_from_quat(s, q).angles), Quat<double>(q)));
            // Euler → rotation → the same Euler angles (canonical range, away from the lock)
            const Vec3<double> a = canonical_angles(rng, s);
            if (lock_distance(s, a.y) > 1e-2) {
                const EulerAngles<T> back = euler_from_matrix(s, matrix_from_euler(s, Vec3<T>(a)));
                CHECK_FALSE(back.gimbal_locked);
                for (int i = 0; i < 3; ++i) ang = std::max(ang, angle_diff(double(back.angles[i]), double(T(a[i]))));
            }
        }
        INFO("convention " << s.name());
        const std::string tag = s.name() + (f ? " float" : " double");
        check_error(("matrix->euler->matrix " + tag).c_str(), m_rt, tol_matrix);
        check_error(("quat->euler->quat (rad) " + tag).c_str(), q_rt, tol_quat);
        check_error(("euler->matrix->euler angles (rad) " + tag).c_str(), ang, tol_angles);
    }
}

TEST_CASE("Euler extraction recovers GLM's angles (GLM builds the matrix)", "[math][euler]") {
    Rng rng;
    for (const auto& [name, make] : glm_euler()) {
        const EulerSequence s = EulerSequence::parse(name);
        double worst = 0;
        for (int n = 0; n < 1000; ++n) {
            const Vec3<double> a = canonical_angles(rng, s);
            if (lock_distance(s, a.y) < 1e-2) continue;
            const EulerAngles<double> e = euler_from_matrix(s, Mat3<double>(make(a.x, a.y, a.z)));
            for (int i = 0; i < 3; ++i) worst = std::max(worst, angle_diff(e.angles[i], a[i]));
        }
        check_error(("euler_from_matrix on glm::eulerAngle" + name + " (rad)").c_str(), worst, 2e-15);  // measured 4.4e-16
    }
}

TEMPLATE_TEST_CASE("gimbal lock in all 24 conventions: third angle 0, flag set, still a valid decomposition", "[math][euler]", float,
                   double) {
    using T = TestType;
    const bool f = std::is_same_v<T, float>;
    Rng rng;
    for (const EulerSequence& s : EulerSequence::all()) {
        const std::vector<double> mids = s.is_proper() ? std::vector<double>{0.0, kPi} : std::vector<double>{kPi / 2, -kPi / 2};
        double worst = 0;
        for (double mid : mids)
            for (int n = 0; n < 200; ++n) {
                const Vec3<T> a(Vec3<double>(rng.uniform(-kPi, kPi), mid, rng.uniform(-kPi, kPi)));
                const Mat3<T> m = matrix_from_euler(s, a);
                const EulerAngles<T> e = euler_from_matrix(s, m);
                REQUIRE(e.gimbal_locked);
                REQUIRE(e.angles.z == T(0));
                worst = std::max(worst, max_abs_diff(matrix_from_euler(s, e.angles), Mat3<double>(m)));
                const EulerAngles<T> eq = euler_from_quat(s, quat_from_euler(s, a));
                REQUIRE(eq.gimbal_locked);
                REQUIRE(eq.angles.z == T(0));
            }
        check_error(("gimbal-locked decomposition reproduces the matrix " + s.name() + (f ? " float" : " double")).c_str(), worst,
                    f ? 5e-7 : 1e-15);  // measured 2.4e-7 / 2.8e-16
    }
    // Just outside lock_tol the lock is not reported.
    const EulerSequence xyz = EulerSequence::parse("XYZ");
    CHECK_FALSE(euler_from_matrix(xyz, matrix_from_euler(xyz, Vec3<double>(0.3, kPi / 2 - 1e-4, 0.2))).gimbal_locked);
    CHECK(euler_from_matrix(xyz, matrix_from_euler(xyz, Vec3<double>(0.3, kPi / 2 - 1e-4, 0.2)), 1e-3).gimbal_locked);
}

TEST_CASE("Euler functions reject bad input", "[math][euler][errors]") {
    const EulerSequence s = EulerSequence::parse("ZYX");
    CHECK_THROWS_AS(matrix_from_euler(s, Vec3<double>(0, std::nan(""), 0)), InvalidInput);
    CHECK_THROWS_AS(quat_from_euler(s, Vec3<float>(INFINITY, 0, 0)), InvalidInput);
    CHECK_THROWS_AS(euler_from_matrix(s, Mat3<double>(std::nan(""))), InvalidInput);
    CHECK_THROWS_AS(euler_from_matrix(s, Mat3<double>(1.0), -1.0), InvalidInput);
    CHECK_THROWS_AS(euler_from_quat(s, Quat<double>(0, 0, 0, 0)), InvalidInput);
}
