// Splitting into dispatches and chunks, streaming, sizes around the workgroup, submit/wait, and
// the staging path of discrete GPUs (forced on lavapipe).
#include "gpu/gpu_test_support.hpp"

#include <cmath>
#include <algorithm>
#include <thread>

using namespace quatvk;
using namespace quatvk::test;

namespace {
// Bit-exact comparison: splitting must not change a single result.
bool same(const std::vector<glm::quat>& x, const std::vector<glm::quat>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!(x[i] == y[i])) return false;
    return true;
}
}  // namespace

TEST_CASE("batching: N = 0, 1, 63, 64, 65, 127, 129", "[gpu][batching]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        for (std::size_t n : {0, 1, 63, 64, 65, 127, 129}) {
            auto a = random_quats(n, 501), b = random_quats(n, 502);
            auto t = random_floats(n, 503, 0.0f, 1.0f);
            // A sentinel past the end must survive: the shader's bounds check works.
            std::vector<glm::quat> out(n + 1, glm::quat(7, 7, 7, 7));
            gpu->interpolate(GpuMode::slerp, a, b, t, std::span<glm::quat>(out).first(n));
            CHECK(out[n] == glm::quat(7, 7, 7, 7));
            std::vector<glm::dquat> f64(n), alt(n);
            reference_interpolate(GpuMode::slerp, a, b, t, f64, alt);
            auto r = compare(std::span<const glm::quat>(out).first(n), f64, alt);
            INFO("n = " << n << ": " << r.summary());
            CHECK(r.max_error <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
            CHECK(r.count == n);
            CHECK(gpu->last_timing().elements == n);
        }
        // Mismatched lengths are refused.
        std::vector<glm::quat> a(3), b(4), out(3);
        CHECK_THROWS_AS(gpu->run(quatvk::ComposeJob{a, b, out}), InvalidInput);
    }
    watch.check();
}

TEST_CASE("batching: one chunk larger than one dispatch with default dispatch limits", "[gpu][batching][large]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        // 4194240 + 100 elements in one chunk: two dispatches of at most 65535 workgroups.
        const std::size_t n = 65535 * 64 + 100;
        std::vector<glm::quat> a(n), b(n), out(n);
        for (std::size_t i = 0; i < n; ++i) {
            float u = static_cast<float>(i) * 1e-6f;
            a[i] = glm::quat(std::cos(u), std::sin(u), 0, 0);
            b[i] = glm::quat(0.6f, 0, 0.8f, 0);
        }
        EngineOptions o;
        o.max_elements_per_chunk = n;
        auto gpu = make_engine(o);
        gpu->run(quatvk::ComposeJob{a, b, out});
        CHECK(gpu->last_timing().chunks == 1);
        CHECK(gpu->last_timing().dispatches == 2);
        std::vector<glm::quat> ta(a.end() - 200, a.end()), tb(b.end() - 200, b.end()), to(out.end() - 200, out.end());
        std::vector<glm::dquat> f64(200);
        reference_compose(ta, tb, f64);
        CHECK(compare(to, f64).max_error <= gpu_tolerance(GpuOp::compose));
    }
    watch.check();
}

TEST_CASE("batching: forced small dispatches and chunks give the same results", "[gpu][batching]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        const std::size_t n = 100000;
        auto a = random_quats(n, 601), b = random_quats(n, 602);
        auto t = random_floats(n, 603, 0.0f, 1.0f);
        auto p = random_points(n, 604);
        std::vector<glm::quat> whole(n), split(n);
        std::vector<glm::vec3> pw(n), ps(n);
        {
            auto gpu = make_engine();
            gpu->interpolate(GpuMode::slerp, a, b, t, whole);
            gpu->run(quatvk::RotateJob{a, p, pw});
            CHECK(gpu->last_timing().chunks == 1);
            CHECK(gpu->last_timing().dispatches == 1);
        }
        for (std::size_t in_flight : {1, 2, 3}) {
            EngineOptions o;
            o.max_elements_per_dispatch = 1000;  // rounded down to 960 = 15 groups of 64
            o.max_elements_per_chunk = 7777;     // 13 chunks, last one partial
            o.chunks_in_flight = in_flight;
            auto gpu = make_engine(o);
            gpu->interpolate(GpuMode::slerp, a, b, t, split);
            CHECK(gpu->last_timing().chunks == 13);
            // A full chunk of 7777 = 8·960 + 97 takes 9 dispatches; the last, 6676 = 6·960 + 916, 7.
            CHECK(gpu->last_timing().dispatches == 12 * 9 + 7);
            CHECK(same(whole, split));
            gpu->run(quatvk::RotateJob{a, p, ps});
            bool points_same = true;
            for (std::size_t i = 0; i < n; ++i) points_same = points_same && pw[i] == ps[i];
            CHECK(points_same);
        }
    }
    watch.check();
}

TEST_CASE("batching: chunks with t outside [0,1] take the extrapolating pipeline, same results", "[gpu][batching]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        const std::size_t n = 30000;
        auto a = random_quats(n, 661), b = random_quats(n, 662);
        auto t = random_floats(n, 663, 0.0f, 1.0f);
        std::vector<glm::quat> unit(n), mixed(n);
        auto gpu = make_engine();
        gpu->interpolate(GpuMode::slerp, a, b, t, unit);  // every t in [0,1]: the lean pipeline
        auto t2 = t;
        t2[n - 1] = 1.5f;  // one chunk, so the whole batch takes the extrapolating pipeline
        gpu->interpolate(GpuMode::slerp, a, b, t2, mixed);
        for (std::size_t i = 0; i + 1 < n; ++i) REQUIRE(unit[i] == mixed[i]);
        std::vector<glm::dquat> f64(1), alt(1);
        reference_interpolate(GpuMode::slerp, std::span(a).last(1), std::span(b).last(1), std::span(t2).last(1),
                              f64, alt);
        CHECK(compare(std::span<const glm::quat>(mixed).last(1), f64, alt).max_error <= 8e-7);
    }
    watch.check();
}

TEST_CASE("batching: thousands of dispatches in one chunk reuse one descriptor set", "[gpu][batching]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        const std::size_t n = 200000;
        auto a = random_quats(n, 651), b = random_quats(n, 652);
        std::vector<glm::quat> whole(n), split(n);
        {
            auto gpu = make_engine();
            gpu->run(quatvk::ComposeJob{a, b, whole});
        }
        EngineOptions o;
        o.max_elements_per_dispatch = 64;  // one workgroup per dispatch
        o.max_elements_per_chunk = 100000;
        auto gpu = make_engine(o);
        gpu->run(quatvk::ComposeJob{a, b, split});
        CHECK(gpu->last_timing().dispatches == 2 * 1563);  // more than the pool's 1024 sets
        CHECK(same(whole, split));
    }
    watch.check();
}

TEST_CASE("batching: more than one dispatch's worth with default limits (5M pairs)", "[gpu][batching][large]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        // 65535 groups × 64 = 4194240 elements per dispatch; 2^19 per chunk by default.
        const std::size_t n = 5000000;
        std::vector<glm::quat> a(n), b(n), out(n);
        // Cheap structured input: a walks around z, b around x; check a sample against float64.
        for (std::size_t i = 0; i < n; ++i) {
            float u = static_cast<float>(i) * 1e-6f;
            a[i] = glm::quat(std::cos(u), 0, 0, std::sin(u));
            b[i] = glm::quat(std::cos(2 * u + 0.3f), std::sin(2 * u + 0.3f), 0, 0);
        }
        auto gpu = make_engine();
        gpu->interpolate(GpuMode::slerp, a, b, 0.375f, out);
        BatchTiming timing = gpu->last_timing();
        CHECK(timing.elements == n);
        CHECK(timing.chunks == 10);  // ⌈5e6 / 2^19⌉
        CHECK(timing.dispatches == 10);
        std::vector<glm::quat> sa, sb, so;
        for (std::size_t i = 0; i < n; i += 997) {
            sa.push_back(a[i]);
            sb.push_back(b[i]);
            so.push_back(out[i]);
        }
        sa.push_back(a[n - 1]);
        sb.push_back(b[n - 1]);
        so.push_back(out[n - 1]);
        std::vector<glm::dquat> f64(sa.size()), alt(sa.size());
        reference_interpolate(GpuMode::slerp, sa, sb, std::vector<float>(sa.size(), 0.375f), f64, alt);
        auto r = compare(so, f64, alt);
        INFO(r.summary());
        CHECK(r.max_error <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
    }
    watch.check();
}

TEST_CASE("batching: submit, other work, wait", "[gpu][batching]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 300000;
        auto a = random_quats(n, 701), b = random_quats(n, 702);
        std::vector<glm::quat> async_out(n), blocking(n), second(n);
        gpu->submit(quatvk::ComposeJob{a, b, async_out});
        CHECK(gpu->pending());
        std::vector<glm::quat> cpu(n);
        cpu_compose(a, b, cpu);  // the caller's own work while the GPU runs
        gpu->wait();
        CHECK_FALSE(gpu->pending());
        gpu->run(quatvk::ComposeJob{a, b, blocking});
        CHECK(same(async_out, blocking));
        // A second submit finishes the first one first.
        gpu->submit(quatvk::ComposeJob{b, a, async_out});
        gpu->submit(quatvk::ComposeJob{a, b, second});
        gpu->wait();
        std::vector<glm::quat> ba(n);
        gpu->run(quatvk::ComposeJob{b, a, ba});
        CHECK(same(async_out, ba));
        CHECK(same(second, blocking));
        gpu->wait();  // nothing pending: no-op
        // ready() polls: false while chunks run, true once finished (outputs then written).
        std::fill(second.begin(), second.end(), glm::quat(7, 7, 7, 7));
        gpu->submit(quatvk::RotateJob{});  // an empty job finishes at once
        CHECK(gpu->ready());
        gpu->submit(quatvk::ComposeJob{a, b, second});
        while (!gpu->ready()) std::this_thread::yield();
        CHECK_FALSE(gpu->pending());
        CHECK(same(second, blocking));
    }
    watch.check();
}

TEST_CASE("batching: a job's validate() names the job and the argument, and run refuses it before any work",
          "[gpu][batching]") {
    const std::vector<glm::quat> q(4), q3(3);
    std::vector<glm::quat> out(4);
    std::vector<glm::vec3> p(4), p3(3);
    std::vector<quatvk::InputStatus> status(2);
    using Catch::Matchers::Contains;
    // No device needed: validate() is the host's check.
    CHECK((quatvk::InterpolateJob{quatvk::GpuMode::slerp, q, q, 0.5f, out}.validate()));
    CHECK_THAT((quatvk::InterpolateJob{quatvk::GpuMode::slerp, q, q3, 0.5f, out}.validate().message),
               Contains("InterpolateJob: b has 3 elements, expected 4"));
    CHECK_THAT((quatvk::InterpolateJob{quatvk::GpuMode::slerp, q, q, std::nanf(""), out}.validate().message),
               Contains("InterpolateJob: the constant t is not finite"));
    const std::vector<float> t3(3);
    CHECK_THAT((quatvk::InterpolateJob{quatvk::GpuMode::lerp, q, q, t3, out}.validate().message),
               Contains("t has 3 elements, expected 4"));
    CHECK_THAT((quatvk::ComposeJob{glm::quat(1, 0, 0, 0), glm::quat(1, 0, 0, 0), out}.validate().message),
               Contains("ComposeJob: both operands are constants"));
    CHECK_THAT((quatvk::ComposeJob{glm::quat(0, 0, 0, 0), q, out}.validate().message),
               Contains("the constant left operand is zero"));
    CHECK((quatvk::ComposeJob{q, glm::quat(1, 0, 0, 0), out}.validate()));
    CHECK_THAT((quatvk::ComposeJob{q, q, out, status}.validate().message),
               Contains("ComposeJob: status has 2 elements, expected 4 (or none)"));
    std::vector<glm::vec3> vout(4);
    CHECK_THAT((quatvk::RotateJob{q, p3, vout}.validate().message), Contains("RotateJob: p has 3 elements"));
    std::vector<quatvk::Mat3x4> m(4);
    CHECK((quatvk::ToMatrixJob{q, {}, m}.validate()));
    CHECK_THAT((quatvk::ToMatrixJob{q, p3, m}.validate().message), Contains("translation has 3 elements"));
    std::vector<quatvk::NormalizeStatus> ns(3);
    CHECK_THAT((quatvk::NormalizeJob{q, out, ns}.validate().message), Contains("NormalizeJob: status has 3"));
    QUATVK_REQUIRE_DEVICE();
    auto gpu = make_engine();
    CHECK_THROWS_WITH((gpu->run(quatvk::RotateJob{q, p3, vout})), Contains("GPU batch: RotateJob: p has 3 elements"));
    CHECK_FALSE(gpu->pending());
}

TEST_CASE("batching: staging path (device-local buffers + copies) as on a discrete GPU", "[gpu][batching]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        const std::size_t n = 70001;
        auto a = random_quats(n, 801), b = random_quats(n, 802);
        auto t = random_floats(n, 803, 0.0f, 1.0f);
        std::vector<glm::quat> direct(n), staged(n);
        std::vector<glm::quat> nd(n), ns(n);
        std::vector<NormalizeStatus> sd(n), ss(n);
        {
            auto gpu = make_engine();
            CHECK(gpu->unified_memory());  // lavapipe: mapped in place
            gpu->interpolate(GpuMode::slerp, a, b, t, direct);
            gpu->run(quatvk::NormalizeJob{a, nd, sd});
        }
        EngineOptions o;
        o.context.force_staging = true;
        o.max_elements_per_chunk = 30000;
        auto gpu = make_engine(o);
        CHECK_FALSE(gpu->unified_memory());
        gpu->interpolate(GpuMode::slerp, a, b, t, staged);
        gpu->run(quatvk::NormalizeJob{a, ns, ss});
        CHECK(same(direct, staged));
        CHECK(same(nd, ns));
        CHECK(sd == ss);
    }
    watch.check();
}

TEST_CASE("batching: zero-copy map_interpolate gives the results of interpolate, bit for bit", "[gpu][batching][mapped]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    for (bool staging : {false, true}) {
        EngineOptions o;
        o.context.force_staging = staging;  // the discrete-GPU path: staging spans, device copies
        o.max_elements_per_chunk = 5000;    // bindings of 4096 elements (multiples of 1024)
        o.max_elements_per_dispatch = 1024;
        auto gpu = make_engine(o);
        for (std::size_t n : {0, 1, 65, 4096, 20001}) {
            auto a = random_quats(n, 771), b = random_quats(n, 772);
            auto t = random_floats(n, 773, 0.0f, 1.0f);
            if (n > 10000) t[10000] = -0.25f;  // one binding range takes the extrapolating pipeline
            for (GpuMode mode : {GpuMode::slerp, GpuMode::nlerp, GpuMode::lerp}) {
                std::vector<glm::quat> expect(n);
                gpu->interpolate(mode, a, b, t, expect);
                Engine::MappedInterpolate m = gpu->map_interpolate(n);
                REQUIRE(m.a.size() == n);
                REQUIRE(m.out.size() == n);
                std::copy(a.begin(), a.end(), m.a.begin());
                std::copy(b.begin(), b.end(), m.b.begin());
                std::copy(t.begin(), t.end(), m.t.begin());
                gpu->submit(quatvk::MappedInterpolateJob{mode});
                CHECK(gpu->pending());
                gpu->wait();
                CHECK(gpu->last_timing().elements == n);
                INFO("n = " << n << ", " << gpu_mode_name(mode) << (staging ? ", staging" : ""));
                CHECK(same(std::vector<glm::quat>(m.out.begin(), m.out.end()), expect));
                // Inputs stay in place: a second call over the same spans gives the same out.
                std::fill(m.out.begin(), m.out.end(), glm::quat(7, 7, 7, 7));
                gpu->run(quatvk::MappedInterpolateJob{mode});
                CHECK(same(std::vector<glm::quat>(m.out.begin(), m.out.end()), expect));
            }
        }
        // A copy-path batch after a mapped one, and the reverse, on the same engine.
        const std::size_t n = 3000;
        auto a = random_quats(n, 781), b = random_quats(n, 782);
        auto t = random_floats(n, 783, 0.0f, 1.0f);
        std::vector<glm::quat> expect(n), got(n);
        gpu->interpolate(GpuMode::slerp, a, b, t, expect);
        Engine::MappedInterpolate m = gpu->map_interpolate(n);
        std::copy(a.begin(), a.end(), m.a.begin());
        std::copy(b.begin(), b.end(), m.b.begin());
        std::copy(t.begin(), t.end(), m.t.begin());
        gpu->submit(quatvk::MappedInterpolateJob{GpuMode::slerp});
        gpu->interpolate(GpuMode::slerp, a, b, t, got);  // waits for the mapped batch first
        CHECK(same(got, expect));
        CHECK(same(std::vector<glm::quat>(m.out.begin(), m.out.end()), expect));
    }
    watch.check();
}
