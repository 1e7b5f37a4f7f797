// Engine::interpolate, every mode, against the CPU library in float and against float64.
// Tolerances are radians of rotation angle, measured on lavapipe (Mesa 22.3.6, llvmpipe) with the
// seeds below and rounded up; gpu_tolerance() holds the vs-float64 ones (README's table).
#include "gpu/gpu_test_support.hpp"

#include <cmath>
#include <cstdio>

using namespace quatvk;
using namespace quatvk::test;

namespace {

bool verbose() { return std::getenv("QUATVK_TEST_VERBOSE") != nullptr; }

struct Result {
    CompareReport vs_cpu, vs_f64;
};

Result run(Engine& gpu, GpuMode mode, const std::vector<glm::quat>& a, const std::vector<glm::quat>& b,
           const std::vector<float>& t, std::vector<glm::quat>* out_copy = nullptr) {
    const std::size_t n = a.size();
    std::vector<glm::quat> out(n), cpu(n);
    std::vector<glm::dquat> f64(n), alt(n);
    gpu.interpolate(mode, a, b, t, out);
    cpu_interpolate(mode, a, b, t, cpu);
    reference_interpolate(mode, a, b, t, f64, alt);
    // The CPU reference also takes the shortest path by the sign of a float dot product.
    std::vector<glm::dquat> cpu64(cpu.begin(), cpu.end());
    // lerp's result is not a rotation: compared component by component (see gpu_tolerance).
    Result r = mode == GpuMode::lerp
                   ? Result{compare_components(out, std::span<const glm::dquat>(cpu64)), compare_components(out, f64)}
                   : Result{compare(out, std::span<const glm::dquat>(cpu64), alt), compare(out, f64, alt)};
    if (out_copy) *out_copy = out;
    return r;
}

void report(const char* what, GpuMode mode, const Result& r) {
    if (verbose())
        std::printf("%-28s %-12s vs f64: %s | vs cpu: %s\n", what, std::string(gpu_mode_name(mode)).c_str(),
                    r.vs_f64.summary().c_str(), r.vs_cpu.summary().c_str());
}

// Against the CPU library in float: GPU error plus the CPU's own (glm-class slerp: ~3.5e-7).
double cpu_tolerance(GpuMode mode) { return gpu_tolerance(GpuOp::interpolate, mode) + 6e-7; }

}  // namespace

TEST_CASE("interpolate: random unit pairs, every mode, t in [0,1]", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 200003;  // not a multiple of the workgroup size
        auto a = random_quats(n, 1), b = random_quats(n, 2);
        auto t = random_floats(n, 3, 0.0f, 1.0f);
        for (GpuMode mode : gpu_modes()) {
            Result r = run(*gpu, mode, a, b, t);
            report("random t in [0,1]", mode, r);
            INFO(gpu_mode_name(mode) << " vs f64 " << r.vs_f64.summary() << "; vs cpu " << r.vs_cpu.summary());
            CHECK(r.vs_f64.non_finite == 0);
            CHECK(r.vs_f64.max_error <= gpu_tolerance(GpuOp::interpolate, mode));
            CHECK(r.vs_cpu.max_error <= cpu_tolerance(mode));
            if (mode != GpuMode::lerp) CHECK(r.vs_f64.max_norm_error <= 4e-7);  // unit results
        }
    }
    watch.check();
}

TEST_CASE("interpolate: one t for the whole batch", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 4097;
        auto a = random_quats(n, 11), b = random_quats(n, 12);
        for (float t : {0.0f, 0.25f, 0.5f, 1.0f}) {
            std::vector<float> ts(n, t);
            std::vector<glm::quat> one(n), each(n);
            gpu->interpolate(GpuMode::slerp, a, b, t, one);
            gpu->interpolate(GpuMode::slerp, a, b, ts, each);
            for (std::size_t i = 0; i < n; ++i) REQUIRE(one[i] == each[i]);  // same shader path
        }
    }
    watch.check();
}

TEST_CASE("interpolate: t = 0 and t = 1 give the endpoints", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 1000;
        auto a = random_quats(n, 21), b = random_quats(n, 22);
        for (GpuMode mode : gpu_modes()) {
            for (float t : {0.0f, 1.0f}) {
                Result r = run(*gpu, mode, a, b, std::vector<float>(n, t));
                report(t == 0 ? "t = 0" : "t = 1", mode, r);
                INFO(gpu_mode_name(mode) << " t=" << t << " " << r.vs_f64.summary());
                // Only the normalization's rounding is left: ≤ 2.4e-7 measured.
                CHECK(r.vs_f64.max_error <= std::min(3e-7, gpu_tolerance(GpuOp::interpolate, mode)));
            }
        }
    }
    watch.check();
}

TEST_CASE("interpolate: t outside [0,1] extrapolates", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 50000;
        auto a = random_quats(n, 31), b = random_quats(n, 32);
        auto t = random_floats(n, 33, -1.0f, 2.0f);
        // Measured on [−1,2]: lerp 3.6e-7, nlerp 3.2e-7, slerp 5.3e-7 (Chebyshev steps, then the
        // polynomial; the error grows with |t|), slerp-trig 5.7e-4 (sin of angles beyond π/2
        // with lavapipe's acos error amplified). slerp-fast is not meant for extrapolation.
        struct Case {
            GpuMode mode;
            double tol;
        } cases[] = {{GpuMode::lerp, 5e-7},  {GpuMode::nlerp, 5e-7},      {GpuMode::slerp, 8e-7},
                     {GpuMode::matrix_power, 8e-7}, {GpuMode::slerp_trig, 1e-3}};
        for (const Case& c : cases) {
            Result r = run(*gpu, c.mode, a, b, t);
            report("t in [-1,2]", c.mode, r);
            INFO(gpu_mode_name(c.mode) << " " << r.vs_f64.summary());
            CHECK(r.vs_f64.max_error <= c.tol);
        }
    }
    watch.check();
}

TEST_CASE("interpolate: nearly parallel and identical inputs", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 20000;
        auto a = random_quats(n, 41);
        auto t = random_floats(n, 42, 0.0f, 1.0f);
        for (double spread : {1e-2, 1e-4, 1e-6, 0.0}) {
            auto b = spread > 0 ? nearby(a, 43, spread) : a;
            for (GpuMode mode : gpu_modes()) {
                Result r = run(*gpu, mode, a, b, t);
                report(spread > 0 ? "nearly parallel" : "identical", mode, r);
                INFO(gpu_mode_name(mode) << " spread " << spread << " " << r.vs_f64.summary());
                CHECK(r.vs_f64.non_finite == 0);
                CHECK(r.vs_f64.max_error <= gpu_tolerance(GpuOp::interpolate, mode));
            }
        }
    }
    watch.check();
}

TEST_CASE("interpolate: opposite quaternions and rotations 180 degrees apart", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 5000;
        auto a = random_quats(n, 51);
        auto t = random_floats(n, 52, 0.0f, 1.0f);

        // b = −a (dot = −1): the same rotation. The shortest-path modes flip b to a, so the result
        // is a for every t. lerp (no shortest path) gives (1−2t)·a: the zero quaternion at t = ½.
        std::vector<glm::quat> b(n);
        for (std::size_t i = 0; i < n; ++i) b[i] = -a[i];
        for (GpuMode mode : gpu_modes()) {
            if (mode == GpuMode::lerp) continue;  // below
            Result r = run(*gpu, mode, a, b, t);
            report("b = -a (dot = -1)", mode, r);
            INFO(gpu_mode_name(mode) << " " << r.vs_f64.summary());
            CHECK(r.vs_f64.max_error <= gpu_tolerance(GpuOp::interpolate, mode));
        }
        // lerp: (1−2t)·a, whose direction is meaningless near t = ½: compared by components.
        {
            Result r = run(*gpu, GpuMode::lerp, a, b, t);
            report("b = -a (dot = -1)", GpuMode::lerp, r);
            CHECK(r.vs_f64.max_error <= gpu_tolerance(GpuOp::interpolate, GpuMode::lerp));
        }
        std::vector<glm::quat> half(n);
        gpu->interpolate(GpuMode::lerp, a, b, 0.5f, half);
        for (const auto& q : half) REQUIRE(glm::length(q) <= 1e-7f);

        // Rotations 180° apart (dot = 0): both arcs are equally short. At dot exactly 0 the engine
        // (like the CPU library) keeps b; for |dot| ≲ 1e-7 rounding decides, and either arc is
        // right: compare() accepts the nearer of the two (reference_interpolate's alternative).
        std::vector<glm::quat> c(n);
        for (std::size_t i = 0; i < n; ++i) c[i] = a[i] * glm::quat(0.0f, 1.0f, 0.0f, 0.0f);  // a ⊗ (180° about x)
        for (GpuMode mode : {GpuMode::nlerp, GpuMode::slerp, GpuMode::matrix_power}) {
            Result r = run(*gpu, mode, a, c, t);
            report("180 degrees apart", mode, r);
            INFO(gpu_mode_name(mode) << " " << r.vs_f64.summary());
            CHECK(r.vs_f64.max_error <= gpu_tolerance(GpuOp::interpolate, mode));
        }
    }
    watch.check();
}

TEST_CASE("interpolate: non-unit inputs", "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto gpu = make_engine();
        const std::size_t n = 20000;
        auto a = random_quats(n, 61), b = random_quats(n, 62);
        auto scale_a = random_floats(n, 63, 1e-3f, 1e3f), scale_b = random_floats(n, 64, 0.5f, 2.0f);
        for (std::size_t i = 0; i < n; ++i) {
            a[i] *= scale_a[i];
            b[i] *= scale_b[i];
        }
        auto t = random_floats(n, 65, 0.0f, 1.0f);
        // slerp, nlerp and matrix-power normalize their inputs (as the CPU library does); lerp
        // works on the raw components, so its error scales with |a| + |b|.
        for (GpuMode mode : gpu_modes()) {
            Result r = run(*gpu, mode, a, b, t);
            report("non-unit inputs", mode, r);
            INFO(gpu_mode_name(mode) << " " << r.vs_f64.summary());
            if (mode != GpuMode::lerp) CHECK(r.vs_f64.max_error <= gpu_tolerance(GpuOp::interpolate, mode));
        }
        std::vector<glm::quat> out(n);
        std::vector<glm::dquat> f64(n);
        gpu->interpolate(GpuMode::lerp, a, b, t, out);
        reference_interpolate(GpuMode::lerp, a, b, t, f64);
        double worst = 0;  // component error relative to |a| + |b|
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c)
                worst = std::max(worst, std::fabs(double(out[i][c]) - f64[i][c]) /
                                            (glm::length(a[i]) + glm::length(b[i])));
        CHECK(worst <= gpu_tolerance(GpuOp::interpolate, GpuMode::lerp));
    }
    watch.check();
}

TEST_CASE("interpolate: every read path (texel or storage buffers, 64- or 32-bit accesses) agrees bit for bit",
          "[gpu][interpolate]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        // Variant 0 (32-bit storage-buffer reads and writes) is the plain shader; the others must
        // give the very same bits, copying and zero-copy, across chunk boundaries (small chunks:
        // several texel views per mapped buffer, at chunk offsets).
        std::vector<std::unique_ptr<Engine>> engines;
        for (int k = 0; k < 4; ++k) {
            EngineOptions o;
            o.texel_reads = k >= 2;
            o.int64_access = k % 2 == 1;
            o.max_elements_per_chunk = 8192;
            engines.push_back(make_engine(o));
        }
        const std::size_t n = 30001;
        auto a = random_quats(n, 91), b = random_quats(n, 92);
        auto same_bits = [&](const std::vector<glm::quat>& x, const std::vector<glm::quat>& y) {
            return std::memcmp(x.data(), y.data(), n * sizeof x[0]) == 0;
        };
        for (auto range : {std::pair{0.0f, 1.0f}, std::pair{-1.0f, 2.0f}}) {
            auto t = random_floats(n, 93, range.first, range.second);
            for (GpuMode mode : gpu_modes()) {
                std::vector<glm::quat> x(n), y(n);
                engines[0]->interpolate(mode, a, b, t, x);
                for (int k = 1; k < 4; ++k) {
                    engines[std::size_t(k)]->interpolate(mode, a, b, t, y);
                    INFO(gpu_mode_name(mode) << ", t in [" << range.first << ", " << range.second << "], variant " << k);
                    CHECK(same_bits(x, y));
                }
                for (int k = 0; k < 4; ++k) {
                    Engine& e = *engines[std::size_t(k)];
                    Engine::MappedInterpolate m = e.map_interpolate(n);
                    std::copy(a.begin(), a.end(), m.a.begin());
                    std::copy(b.begin(), b.end(), m.b.begin());
                    std::copy(t.begin(), t.end(), m.t.begin());
                    e.run(quatvk::MappedInterpolateJob{mode});
                    std::copy(m.out.begin(), m.out.end(), y.begin());
                    INFO(gpu_mode_name(mode) << ", zero-copy, variant " << k);
                    CHECK(same_bits(x, y));
                }
            }
        }
        std::vector<glm::quat> x(n), y(n);
        engines[0]->interpolate(GpuMode::slerp, a, b, 0.3f, x);  // one t: texel engines bind a placeholder
        for (int k = 1; k < 4; ++k) {
            engines[std::size_t(k)]->interpolate(GpuMode::slerp, a, b, 0.3f, y);
            CHECK(same_bits(x, y));
        }
    }
    watch.check();
}
