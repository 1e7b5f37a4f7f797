// Bad input never gives a silent wrong result: interpolate, compose, rotate and to-matrix count
// (and give the documented output for) elements whose inputs are zero, NaN or infinite, in the
// same dispatch; valid elements are unchanged, bit for bit, against an engine without the check.
#include "gpu/gpu_test_support.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>

using namespace quatvk;
using namespace quatvk::test;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN(), kInf = std::numeric_limits<float>::infinity();

bool same_bits(const glm::quat& a, const glm::quat& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool is_identity(const glm::quat& q) { return q.x == 0 && q.y == 0 && q.z == 0 && q.w == 1; }

}  // namespace

TEST_CASE("invalid inputs: interpolate counts them, gives the identity, and leaves the others' bits alone",
          "[gpu][invalid]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        const std::size_t n = 1000;
        auto a = random_quats(n, 81), b = random_quats(n, 82);
        auto t = random_floats(n, 83, 0.0f, 1.0f);
        a[5].x = kNaN;                                 // NaN component
        b[17] = glm::quat(0, 0, 0, 0);                 // zero quaternion
        t[600] = kInf;                                 // infinite t
        a[999].w = -kInf;                              // infinite component
        b[700] = glm::quat(1e-39f, 0, 1e-39f, 0);      // every component below FLT_MIN: zero
        const std::vector<std::size_t> bad = {5, 17, 600, 700, 999};
        for (const std::size_t chunk : {std::size_t(0), std::size_t(256)}) {  // one chunk, and four
            EngineOptions checked, unchecked;
            checked.check_inputs = true;
            checked.max_elements_per_chunk = unchecked.max_elements_per_chunk = chunk;
            unchecked.check_inputs = false;
            Engine e(checked), plain(unchecked);
            for (GpuMode mode : {GpuMode::slerp, GpuMode::lerp, GpuMode::nlerp, GpuMode::matrix_power}) {
                INFO(gpu_mode_name(mode) << ", chunk " << chunk);
                std::vector<glm::quat> out(n), ref(n);
                e.interpolate(mode, a, b, t, out);
                plain.interpolate(mode, a, b, t, ref);
                CHECK(e.last_invalid().count == bad.size());
                CHECK(e.last_invalid().first == 5);
                for (std::size_t i = 0; i < n; ++i) {
                    const bool invalid = std::find(bad.begin(), bad.end(), i) != bad.end();
                    if (invalid) {
                        CHECK(is_identity(out[i]));
                        CHECK(is_identity(ref[i]));  // unchecked: the same documented output, uncounted
                    } else {
                        CHECK(same_bits(out[i], ref[i]));
                    }
                }
                CHECK(plain.last_invalid().count == 0);  // unchecked: not counted
            }
            // A batch whose first bad element lies in a later chunk: its index, not the chunk's.
            std::vector<glm::quat> a2 = random_quats(n, 84), b2 = random_quats(n, 85), out(n);
            a2[900].y = kNaN;
            e.interpolate(GpuMode::slerp, a2, b2, 0.25f, out);
            CHECK(e.last_invalid().count == 1);
            CHECK(e.last_invalid().first == 900);  // in the fourth chunk of 256
        }
    }
    watch.check();
}

TEST_CASE("invalid inputs: the zero-copy path counts them too, chunk by chunk", "[gpu][invalid]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        EngineOptions o;
        o.check_inputs = true;
        o.max_elements_per_chunk = 2048;  // several chunks in one submission
        Engine e(o);
        const std::size_t n = 10000;
        auto m = e.map_interpolate(n);
        const auto a = random_quats(n, 91), b = random_quats(n, 92);
        std::copy(a.begin(), a.end(), m.a.begin());
        std::copy(b.begin(), b.end(), m.b.begin());
        for (std::size_t i = 0; i < n; ++i) m.t[i] = 0.5f;
        m.b[4100] = glm::quat(0, 0, 0, 0);
        m.t[7000] = kNaN;
        e.run(quatvk::MappedInterpolateJob{GpuMode::slerp});
        CHECK(e.last_invalid().count == 2);
        CHECK(e.last_invalid().first == 4100);
        CHECK(is_identity(m.out[4100]));
        CHECK(is_identity(m.out[7000]));
        CHECK(std::abs(glm::length(m.out[4099]) - 1.0f) < 1e-6f);
    }
    watch.check();
}

TEST_CASE("invalid inputs: compose, rotate and to-matrix count them, and constant operands are refused up front",
          "[gpu][invalid]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        EngineOptions o;
        o.check_inputs = true;
        Engine e(o);
        const std::size_t n = 300;
        auto a = random_quats(n, 95), b = random_quats(n, 96);
        auto p = random_points(n, 97);
        a[10].z = kInf;
        b[20] = glm::quat(0, 0, 0, 0);
        p[30].y = kNaN;
        std::vector<glm::quat> q(n);
        e.run(quatvk::ComposeJob{a, b, q});
        CHECK(e.last_invalid().count == 2);
        CHECK(e.last_invalid().first == 10);
        CHECK(is_identity(q[10]));
        CHECK(is_identity(q[20]));
        std::vector<glm::vec3> r(n);
        e.run(quatvk::RotateJob{a, p, r});
        CHECK(e.last_invalid().count == 2);  // a[10], p[30]
        CHECK(e.last_invalid().first == 10);
        CHECK(r[30] == glm::vec3(0.0f));
        std::vector<Mat3x4> m(n);
        e.run(quatvk::ToMatrixJob{b, p, m});
        CHECK(e.last_invalid().count == 2);  // b[20], p[30] as a translation
        CHECK(e.last_invalid().first == 20);
        CHECK(m[20].rows[0] == glm::vec4(1, 0, 0, 0));
        CHECK(m[20].rows[1] == glm::vec4(0, 1, 0, 0));
        e.run(quatvk::ComposeJob{random_quats(n, 98), random_quats(n, 99), q});
        CHECK(e.last_invalid().count == 0);  // reset per batch
        CHECK_THROWS_AS(e.run(quatvk::ComposeJob{glm::quat(0, 0, 0, 0), b, q}), InvalidInput);
        CHECK_THROWS_AS(e.run(quatvk::ComposeJob{a, glm::quat(kNaN, 0, 0, 0), q}), InvalidInput);
        CHECK_THROWS_AS(e.interpolate(GpuMode::slerp, a, b, kNaN, q), InvalidInput);
        std::vector<glm::quat> good = random_quats(n, 100), out(n);
        e.interpolate(GpuMode::slerp, good, good, 0.5f, out);  // the engine still works
        CHECK(e.last_invalid().count == 0);
    }
    watch.check();
}

TEST_CASE("invalid inputs: without the check (the default) every op still gives the documented outputs, uncounted",
          "[gpu][invalid]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        Engine e;  // EngineOptions::check_inputs is off by default
        const std::size_t n = 300;
        auto a = random_quats(n, 91), b = random_quats(n, 92);
        a[3] = glm::quat(0, 0, 0, 0);
        b[4].y = kNaN;
        std::vector<glm::vec3> p = random_points(n, 93);
        p[5].x = kInf;
        std::vector<glm::quat> q(n);
        e.run(quatvk::ComposeJob{a, b, q});
        CHECK(is_identity(q[3]));
        CHECK(is_identity(q[4]));
        CHECK(e.last_invalid().count == 0);
        std::vector<glm::vec3> r(n);
        e.run(quatvk::RotateJob{a, p, r});
        CHECK(r[3] == glm::vec3(0));
        CHECK(r[5] == glm::vec3(0));
        std::vector<Mat3x4> m(n);
        e.run(quatvk::ToMatrixJob{a, p, m});
        for (const std::size_t i : {std::size_t(3), std::size_t(5)})
            for (int row = 0; row < 3; ++row) CHECK(m[i].rows[row] == Mat3x4{}.rows[row]);  // [I | 0]
        for (std::size_t i = 0; i < n; ++i)
            for (int row = 0; row < 3; ++row) CHECK(std::isfinite(m[i].rows[row].x));
    }
    watch.check();
}

TEST_CASE("invalid inputs: the status span flags each invalid element, not_finite over zero, for every op",
          "[gpu][invalid]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        using S = InputStatus;
        const std::size_t n = 700;
        // Both ways the status is made: from the device's count (check_inputs, the host tests from
        // the first invalid index on) and without it (the host tests every element).
        const bool check = GENERATE(true, false);
        INFO("check_inputs " << check);
        EngineOptions o;
        o.check_inputs = check;
        o.max_elements_per_chunk = 256;  // three chunks: the flags of later chunks at their own index
        Engine e(o);
        auto a = random_quats(n, 91), b = random_quats(n, 92);
        auto t = random_floats(n, 93, 0.0f, 1.0f);
        auto p = random_points(n, 94);
        // By hand: which element is what, and what each op must say of it.
        a[3] = glm::quat(0, 0, 0, 0);          // zero a
        b[3].z = kNaN;                         // and a NaN b: not_finite wins
        b[300] = glm::quat(0, 1e-39f, 0, 0);   // zero b (every component below FLT_MIN)
        t[450] = -kInf;                        // infinite t: interpolate only
        p[600].y = kNaN;                       // NaN point: rotate (and to-matrix's translation)
        a[699].w = kInf;                       // infinite a
        std::map<std::size_t, S> want_interp{{3, S::not_finite}, {300, S::zero}, {450, S::not_finite}, {699, S::not_finite}};
        std::map<std::size_t, S> want_compose{{3, S::not_finite}, {300, S::zero}, {699, S::not_finite}};
        std::map<std::size_t, S> want_a_only{{3, S::zero}, {699, S::not_finite}};
        std::map<std::size_t, S> want_rotate{{3, S::zero}, {600, S::not_finite}, {699, S::not_finite}};
        auto check_status = [&](const char* what, const std::vector<S>& got, const std::map<std::size_t, S>& want) {
            INFO(what);
            CHECK(e.last_invalid().count == want.size());
            CHECK(e.last_invalid().first == want.begin()->first);
            std::size_t wrong = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const auto it = want.find(i);
                wrong += got[i] != (it == want.end() ? S::ok : it->second);
            }
            CHECK(wrong == 0);
        };
        std::vector<S> status(n, S(7));
        std::vector<glm::quat> out(n);
        std::vector<glm::vec3> out3(n);
        std::vector<Mat3x4> outm(n);
        e.interpolate(GpuMode::slerp, a, b, t, out, status);
        check_status("interpolate", status, want_interp);
        e.interpolate(GpuMode::nlerp, a, b, 0.5f, out, status);
        check_status("interpolate, constant t", status, want_compose);
        e.run(quatvk::ComposeJob{a, b, out, status});
        check_status("compose", status, want_compose);
        e.run(quatvk::ComposeJob{a, glm::quat(1, 0, 0, 0), out, status});
        check_status("compose, constant right", status, want_a_only);
        e.run(quatvk::RotateJob{a, p, out3, status});
        check_status("rotate", status, want_rotate);
        e.run(quatvk::ToMatrixJob{a, p, outm, status});
        check_status("to-matrix with translations", status, want_rotate);
        e.run(quatvk::ToMatrixJob{a, {}, outm, status});
        check_status("to-matrix", status, want_a_only);
        // Asynchronous: the span is written by wait().
        std::vector<S> later(n, S(7));
        e.submit(quatvk::ComposeJob{glm::quat(1, 0, 0, 0), b, out, later});
        e.wait();
        check_status("submit(ComposeJob), constant left", later, {{3, S::not_finite}, {300, S::zero}});
        // All valid: every element ok.
        auto good = random_quats(n, 95);
        e.run(quatvk::ComposeJob{good, good, out, status});
        CHECK(e.last_invalid().count == 0);
        CHECK(std::count(status.begin(), status.end(), S::ok) == static_cast<long>(n));
        // A status span of the wrong length is refused before anything runs.
        std::vector<S> short_status(n - 1);
        CHECK_THROWS_WITH(e.run(quatvk::ComposeJob{good, good, out, short_status}),
                          Catch::Matchers::Contains("status has 699 elements, expected 700"));
    }
    watch.check();
}
