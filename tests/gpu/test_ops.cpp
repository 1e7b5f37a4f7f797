// compose, rotate, to_matrix and normalize against the CPU library in float and float64.
// Tolerances measured on lavapipe (Mesa 22.3.6) with the seeds below, rounded up.
#include "gpu/gpu_test_support.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

using namespace quatvk;
using namespace quatvk::test;

namespace {
bool verbose() { return std::getenv("QUATVK_TEST_VERBOSE") != nullptr; }
void report(const char* what, const CompareReport& f64, const CompareReport& cpu) {
    if (verbose()) std::printf("%-28s vs f64: %s | vs cpu: %s\n", what, f64.summary().c_str(), cpu.summary().c_str());
}
}  // namespace

TEST_CASE("compose: a[i] ⊗ b[i] and a constant on either side", "[gpu][compose]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 100001;
        auto a = random_quats(n, 101), b = random_quats(n, 102);
        std::vector<glm::quat> out(n), cpu(n);
        std::vector<glm::dquat> f64(n);

        gpu->run(quatvk::ComposeJob{a, b, out});
        cpu_compose(a, b, cpu);
        reference_compose(a, b, f64);
        auto r64 = compare(out, f64), rc = compare(out, std::span<const glm::quat>(cpu));
        report("compose a⊗b", r64, rc);
        INFO(r64.summary());
        CHECK(r64.max_error <= gpu_tolerance(GpuOp::compose));
        CHECK(rc.max_error <= 2 * gpu_tolerance(GpuOp::compose));
        CHECK(r64.max_norm_error <= 5e-7);

        const glm::quat c = glm::normalize(glm::quat(0.3f, -0.5f, 0.7f, 0.1f));
        std::vector<glm::quat> cs(n, c);
        gpu->run(quatvk::ComposeJob{c, b, out});  // c ⊗ b[i]
        reference_compose(cs, b, f64);
        auto left = compare(out, f64);
        report("compose c⊗b", left, left);
        CHECK(left.max_error <= gpu_tolerance(GpuOp::compose));
        gpu->run(quatvk::ComposeJob{a, c, out});  // a[i] ⊗ c
        reference_compose(a, cs, f64);
        auto right = compare(out, f64);
        report("compose a⊗c", right, right);
        CHECK(right.max_error <= gpu_tolerance(GpuOp::compose));
        // Order matters: c ⊗ b is not b ⊗ c.
        gpu->run(quatvk::ComposeJob{c, b, out});
        reference_compose(b, cs, f64);
        CHECK(compare(out, f64).max_error > 1e-2);

        // Non-unit inputs: the product of the raw components (no normalization), |a⊗b| = |a||b|.
        auto s = random_floats(n, 103, 0.1f, 10.0f);
        for (std::size_t i = 0; i < n; ++i) a[i] *= s[i];
        gpu->run(quatvk::ComposeJob{a, b, out});
        reference_compose(a, b, f64);
        for (std::size_t i = 0; i < n; ++i) REQUIRE(std::fabs(glm::length(out[i]) - s[i]) <= 6e-7 * s[i]);
        CHECK(compare(out, f64).max_error <= gpu_tolerance(GpuOp::compose));
    }
    watch.check();
}

TEST_CASE("rotate: points by unit quaternions", "[gpu][rotate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 100003;
        auto q = random_quats(n, 201);
        auto p = random_points(n, 202, 1.0f);  // |p| ≤ √3
        std::vector<glm::vec3> out(n), cpu(n);
        std::vector<glm::dvec3> f64(n);
        gpu->run(quatvk::RotateJob{q, p, out});
        cpu_rotate(q, p, cpu);
        reference_rotate(q, p, f64);  // the sandwich q⊗(0,p)⊗q̄ in double
        auto r64 = compare(out, f64), rc = compare(out, std::span<const glm::vec3>(cpu));
        report("rotate", r64, rc);
        INFO(r64.summary());
        CHECK(r64.max_error <= gpu_tolerance(GpuOp::rotate));
        CHECK(rc.max_error <= 2 * gpu_tolerance(GpuOp::rotate));
        // Length is kept.
        for (std::size_t i = 0; i < n; ++i) REQUIRE(std::fabs(glm::length(out[i]) - glm::length(p[i])) <= 1e-6f);
    }
    watch.check();
}

TEST_CASE("to_matrix: quaternions (and translations) to 3x4 rigid matrices", "[gpu][to_matrix]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 100003;
        auto q = random_quats(n, 301);
        auto tr = random_points(n, 302, 100.0f);
        std::vector<Mat3x4> out(n), cpu(n);
        std::vector<Mat3x4d> f64(n);

        gpu->run(quatvk::ToMatrixJob{q, {}, out});
        cpu_to_matrix(q, {}, cpu);
        reference_to_matrix(q, {}, f64);
        auto r64 = compare(out, f64), rc = compare(out, std::span<const Mat3x4>(cpu));
        report("to-matrix (T = 0)", r64, rc);
        INFO(r64.summary());
        CHECK(r64.max_error <= gpu_tolerance(GpuOp::to_matrix));
        CHECK(rc.max_error <= 2 * gpu_tolerance(GpuOp::to_matrix));  // CPU's own error: 9.5e-7 worst
        for (std::size_t i = 0; i < n; ++i)
            for (int r = 0; r < 3; ++r) REQUIRE(out[i].rows[r].w == 0.0f);

        gpu->run(quatvk::ToMatrixJob{q, tr, out});
        reference_to_matrix(q, tr, f64);
        auto rt = compare(out, f64);
        report("to-matrix (with T)", rt, rt);
        CHECK(rt.max_error <= gpu_tolerance(GpuOp::to_matrix));
        for (std::size_t i = 0; i < n; ++i)
            for (int r = 0; r < 3; ++r) REQUIRE(out[i].rows[r].w == tr[i][r]);  // copied exactly

        // Non-unit quaternions are normalized first: same matrices.
        std::vector<glm::quat> scaled(q);
        for (auto& s : scaled) s *= 7.5f;
        gpu->run(quatvk::ToMatrixJob{scaled, {}, out});
        reference_to_matrix(q, {}, f64);
        CHECK(compare(out, f64).max_error <= gpu_tolerance(GpuOp::to_matrix));
    }
    watch.check();
}

TEST_CASE("normalize: unit results and a flag for zero, NaN and Inf", "[gpu][normalize]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 100003;
        auto q = random_quats(n, 401);
        auto s = random_floats(n, 402, -30.0f, 30.0f);
        for (std::size_t i = 0; i < n; ++i) q[i] *= std::pow(10.0f, s[i]);  // 1e-30 .. 1e30
        const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
        const float tiny = std::numeric_limits<float>::min();
        // Hard cases at fixed places.
        q[0] = glm::quat(0, 0, 0, 0);
        q[1] = glm::quat(nan, 0, 0, 0);
        q[2] = glm::quat(1, inf, 0, 0);
        q[3] = glm::quat(0, 0, -inf, 0);
        q[4] = glm::quat(0, tiny / 4, 0, 0);              // subnormal: zero (below FLT_MIN)
        q[5] = glm::quat(0, 0, tiny * 2, 0);              // smallest normals still normalize
        q[6] = glm::quat(3e38f, 3e38f, -3e38f, 3e38f);    // |q|² would overflow: scaled first
        q[7] = glm::quat(-0.0f, 0.0f, -0.0f, 0.0f);

        std::vector<glm::quat> out(n);
        std::vector<NormalizeStatus> status(n), ref_status(n);
        std::vector<glm::dquat> f64(n);
        gpu->run(quatvk::NormalizeJob{q, out, status});
        reference_normalize(q, f64, ref_status);
        CHECK(status[0] == NormalizeStatus::zero);
        CHECK(status[1] == NormalizeStatus::not_finite);
        CHECK(status[2] == NormalizeStatus::not_finite);
        CHECK(status[3] == NormalizeStatus::not_finite);
        CHECK(status[4] == NormalizeStatus::zero);
        CHECK(status[5] == NormalizeStatus::ok);
        CHECK(status[6] == NormalizeStatus::ok);
        CHECK(status[7] == NormalizeStatus::zero);
        for (int i : {0, 1, 2, 3, 4, 7}) CHECK(out[i] == glm::quat(1, 0, 0, 0));  // identity, not NaN
        std::size_t mismatched = 0;
        for (std::size_t i = 0; i < n; ++i) mismatched += status[i] != ref_status[i];
        CHECK(mismatched == 0);
        auto r64 = compare(out, f64);
        report("normalize", r64, r64);
        INFO(r64.summary());
        CHECK(r64.max_error <= gpu_tolerance(GpuOp::normalize));
        CHECK(r64.max_norm_error <= 2.5e-7);
    }
    watch.check();
}
