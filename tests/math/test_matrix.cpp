// Rotation matrices: check_rotation, projection onto SO(3), Rodrigues, rigid transforms.
#include "math/math_test_support.hpp"

#include <glm/gtx/euler_angles.hpp>

using namespace quatvk;
using namespace quatvk::test;
using K = RotationDefect::Kind;

namespace {
bool has(const RotationCheck& c, K kind) {
    for (const auto& d : c.defects)
        if (d.kind == kind) return true;
    return false;
}
}  // namespace

TEST_CASE("check_rotation accepts rotations and names each failed property", "[math][matrix]") {
    Rng rng;
    // Worst violation of the constraints by matrix_from_quat, measured in double.
    auto violation = [](const Mat3<double>& m) {
        const Mat3<double> t = glm::transpose(m);
        double v = std::abs(glm::determinant(m) - 1);
        for (int i = 0; i < 3; ++i) {
            v = std::max({v, std::abs(glm::length(m[i]) - 1), std::abs(glm::length(t[i]) - 1)});
            for (int j = i + 1; j < 3; ++j) v = std::max({v, std::abs(glm::dot(m[i], m[j])), std::abs(glm::dot(t[i], t[j]))});
        }
        return v;
    };
    double vd = 0, vf = 0;
    for (int n = 0; n < 2000; ++n) {
        const Quat<double> q = rng.rotation();
        REQUIRE(check_rotation(matrix_from_quat(q), 4e-15).is_rotation());
        REQUIRE(check_rotation(matrix_from_quat(qcast<float>(q)), 2e-6f).is_rotation());
        vd = std::max(vd, violation(matrix_from_quat(q)));
        vf = std::max(vf, violation(Mat3<double>(matrix_from_quat(qcast<float>(q)))));
    }
    check_error("SO(3) constraint violation of matrix_from_quat, double", vd, 4e-15);  // measured 2.4e-15
    check_error("SO(3) constraint violation of matrix_from_quat, float", vf, 2e-6);  // measured 1.2e-6
    const Mat3<double> r = matrix_from_quat(rng.rotation());
    Mat3<double> m = r;
    m[1] *= 1.01;  // column 1 longer
    RotationCheck c = check_rotation(m, 1e-6);
    REQUIRE_FALSE(c.is_rotation());
    CHECK(c.defects[0].kind == K::column_not_unit);
    CHECK(c.defects[0].index == 1);
    CHECK(c.defects[0].value == Approx(1.01).epsilon(1e-12));
    CHECK(has(c, K::row_not_unit));
    CHECK(has(c, K::determinant_not_one));
    CHECK_FALSE(has(c, K::columns_not_orthogonal));  // scaling keeps columns orthogonal

    m = r;
    m[2] += 1e-3 * m[0];  // shear: column 2 no longer orthogonal to column 0
    c = check_rotation(m, 1e-6);
    bool found = false;
    for (const auto& d : c.defects)
        if (d.kind == K::columns_not_orthogonal && d.index == 0 && d.other == 2) {
            found = true;
            CHECK(d.value == Approx(1e-3).epsilon(1e-9));
            CHECK(d.describe() == "columns 0 and 2 are not orthogonal (dot 0.001, should be 0)");
        }
    CHECK(found);
    CHECK(check_rotation(m, 1e-2).is_rotation());  // within a looser tolerance it passes

    m = r;
    m[0][1] = std::nan("");
    c = check_rotation(m, 1e-6);
    REQUIRE(c.defects.size() == 1);
    CHECK(c.defects[0].kind == K::not_finite);
    CHECK(check_rotation(-r, 1e-6).defects.back().kind == K::mirror);  // −R: det −1
    CHECK_THROWS_AS(check_rotation(r, -1.0), InvalidInput);
    CHECK_THROWS_AS(check_rotation(r, std::nan("")), InvalidInput);
}

TEST_CASE("project_to_rotation finds the polar factor and reports bad inputs", "[math][matrix][errors]") {
    Rng rng;
    // Independent reference: for R0 ∈ SO(3) and S symmetric positive definite, the polar
    // factor of R0·S is exactly R0.
    double worst_d = 0, worst_f = 0, ortho_d = 0;
    for (int n = 0; n < 1000; ++n) {
        const Mat3<double> r0 = matrix_from_quat(rng.rotation());
        Mat3<double> a;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) a[c][k] = rng.uniform(-1, 1);
        const double size = std::pow(10.0, rng.uniform(-6, -0.5));
        const Mat3<double> s = Mat3<double>(1.0) + size * (a + glm::transpose(a)) / 2.0;  // SPD for size < 1/3
        const Mat3<double> m = r0 * s;
        const Mat3<double> p = project_to_rotation(m);
        worst_d = std::max(worst_d, max_abs_diff(p, r0));
        ortho_d = std::max(ortho_d, max_abs_diff(glm::transpose(p) * p, Mat3<double>(1.0)));
        worst_f = std::max(worst_f, max_abs_diff(project_to_rotation(mcast<float>(m)), project_to_rotation(Mat3<double>(mcast<float>(m)))));
    }
    check_error("project_to_rotation(R0 S) vs R0, double, 1000 samples", worst_d, 3e-15);  // measured 1.1e-15
    check_error("|PtP - I| after projection, double", ortho_d, 1e-15);  // measured 4.4e-16
    check_error("project_to_rotation float vs double on the same input", worst_f, 1.2e-7);  // measured 3.0e-8 (rounding the double result: <= 0.5 ulp)
    // A uniformly scaled rotation projects onto itself.
    const Mat3<double> r = matrix_from_quat(rng.rotation());
    CHECK(max_abs_diff(project_to_rotation(3.0 * r), r) <= 1e-15);

    Mat3<double> singular = r;
    singular[2] = singular[0] + singular[1];
    CHECK_THROWS_WITH(project_to_rotation(singular), Catch::Contains("singular"));
    CHECK_THROWS_WITH(project_to_rotation(-r), Catch::Contains("mirror"));
    CHECK_THROWS_WITH(project_to_rotation(Mat3<double>(0.0)), Catch::Contains("zero"));
    Mat3<float> bad(1.0f);
    bad[1][1] = INFINITY;
    CHECK_THROWS_AS(project_to_rotation(bad), InvalidInput);
}

TEST_CASE("Rodrigues and basis rotations agree with GLM and with quaternions", "[math][matrix]") {
    Rng rng;
    double d_glm = 0, d_quat = 0, f_ref = 0;
    for (int n = 0; n < 3000; ++n) {
        const Vec3<double> axis = rng.unit_vector() * rng.uniform(0.1, 5);
        const double angle = rng.uniform(-4, 4);
        const Mat3<double> r = axis_rotation_matrix(axis, angle);
        d_glm = std::max(d_glm, max_abs_diff(r, Mat3<double>(glm::rotate(glm::dmat4(1.0), angle, axis))));
        d_quat = std::max(d_quat, max_abs_diff(r, matrix_from_quat(quat_from_axis_angle(axis, angle))));
        const Vec3<float> af(axis);
        const float anf = float(angle);
        f_ref = std::max(f_ref, max_abs_diff(axis_rotation_matrix(af, anf), axis_rotation_matrix(Vec3<double>(af), double(anf))));
    }
    check_error("Rodrigues vs glm::rotate, double", d_glm, 3e-15);  // measured 1.3e-15
    check_error("Rodrigues vs matrix_from_quat(quat_from_axis_angle), double", d_quat, 3e-15);  // measured 1.2e-15
    check_error("Rodrigues float vs double", f_ref, 1e-6);  // measured 5.0e-7
    for (double a : {-2.0, 0.3, 1.0, 3.0}) {
        CHECK(max_abs_diff(rotation_x(a), Mat3<double>(glm::eulerAngleX(a))) <= 1e-16);
        CHECK(max_abs_diff(rotation_y(a), Mat3<double>(glm::eulerAngleY(a))) <= 1e-16);
        CHECK(max_abs_diff(rotation_z(a), Mat3<double>(glm::eulerAngleZ(a))) <= 1e-16);
    }
    CHECK_THROWS_AS(axis_rotation_matrix(Vec3<double>(0.0), 1.0), InvalidInput);
    CHECK_THROWS_WITH(axis_rotation_matrix(Vec3<double>(0.0), 1.0), Catch::Contains("axis is zero"));
    CHECK_THROWS_AS(axis_rotation_matrix(Vec3<double>(1, 0, 0), std::nan("")), InvalidInput);
}

TEST_CASE("rigid transforms: compose, inverse, apply, to_mat4", "[math][matrix]") {
    Rng rng;
    double comp = 0, inv = 0, mat4 = 0;
    for (int n = 0; n < 2000; ++n) {
        RigidTransform<double> a{matrix_from_quat(rng.rotation()), rng.unit_vector() * 5.0};
        RigidTransform<double> b{matrix_from_quat(rng.rotation()), rng.unit_vector() * 5.0};
        const Vec3<double> p = rng.unit_vector() * 3.0;
        comp = std::max(comp, max_abs_diff(apply(compose(a, b), p), apply(a, apply(b, p))));
        inv = std::max(inv, max_abs_diff(apply(inverse(a), apply(a, p)), p));
        // [R T; 0 1] against GLM's 4×4 product and inverse.
        const glm::dmat4 m = to_mat4(a) * to_mat4(b);
        mat4 = std::max(mat4, max_abs_diff(Vec3<double>(m * glm::dvec4(p, 1.0)), apply(compose(a, b), p)));
        mat4 = std::max(mat4, max_abs_diff(Vec3<double>(glm::inverse(to_mat4(a)) * glm::dvec4(p, 1.0)), apply(inverse(a), p)));
    }
    check_error("compose vs apply twice (|T|<=5, |p|<=3), double", comp, 8e-15);  // measured 3.6e-15
    check_error("inverse(a)(a(p)) vs p, double", inv, 1.2e-14);  // measured 5.8e-15
    check_error("to_mat4 with glm mat4 product/inverse, double", mat4, 3e-14);  // measured 1.4e-14
    const Mat4<double> m = to_mat4(RigidTransform<double>{rotation_z(0.5), Vec3<double>(1, 2, 3)});
    CHECK(m[3][0] == 1.0);
    CHECK(m[3][1] == 2.0);
    CHECK(m[3][2] == 3.0);
    CHECK(m[3][3] == 1.0);
    CHECK((m[0][3] == 0.0 && m[1][3] == 0.0 && m[2][3] == 0.0));
}
