// Batch cases: every interpolation mode, compose, rotate, to-matrix and normalize at each size, on
// the GPU engine and on the CPU (the library's reference; for slerp also scalar glm::slerp and
// the vectorized loop of the shader's own kernel), with the copy shader as the device's ceiling.
#include "bench/cases.hpp"
#include "bench/cpu_peers.hpp"

#include "gpu/compute.hpp"
#include "shared.h"

#include <quatvk/compare.hpp>

#include <quatvk_bench_shaders.hpp>  // bench/shaders/bench_copy*.comp

#include <algorithm>
#include <cstring>
#include <functional>
#include <optional>
#include <random>

namespace quatvk::bench {
namespace {

// The inputs of every case, m elements each (fixed seed 1): a, b unit (normalized Gaussian
// 4-vectors, so directions are uniform), raw = unnormalized Gaussian (for normalize), t uniform
// in [0,1], p uniform in [−1,1]³. Each run reads its own slice of them.
struct Inputs {
    std::vector<glm::quat> a, b, raw;
    std::vector<float> t;
    std::vector<glm::vec3> p;
};

Inputs make_inputs(std::size_t m) {
    Inputs in;
    in.a.resize(m), in.b.resize(m), in.raw.resize(m), in.t.resize(m), in.p.resize(m);
    std::mt19937 rng(1);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> u(0.0f, 1.0f), s(-1.0f, 1.0f);
    for (std::size_t i = 0; i < m; ++i) {
        in.a[i] = glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
        in.b[i] = glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
        in.raw[i] = glm::quat(g(rng), g(rng), g(rng), g(rng));
        in.t[i] = u(rng);
        in.p[i] = {s(rng), s(rng), s(rng)};
    }
    return in;
}

// Errors are computed on at most this many elements of a row's last run (float64 is slow).
constexpr std::size_t kErrorElements = std::size_t(1) << 18;

// One row being measured: run(offset) computes the case on the slice at `offset` and returns the
// device seconds (0 for a CPU row; the host clock times the call around it unless the row
// reports its own call time through `call_seconds`); error(offset) measures the last output.
struct Row {
    Result result;
    std::function<double(std::size_t offset)> run;
    std::function<double(std::size_t offset)> error;
    bool engine_timing = false;  // call time from Engine::last_timing (else the host clock)
    Engine* engine = nullptr;
    std::vector<double> call, dispatch;
    std::size_t last_offset = 0;
};

// Runs the rows of one family interleaved (row 0, 1, …, 0, 1, …) after one warm-up each.
void measure(std::vector<Row>& rows, std::size_t n, std::size_t m, int runs, Report& report) {
    const std::size_t span = m - n + 1;
    for (Row& r : rows) r.run(0);  // warm-up: compile, allocate, touch
    for (int k = 0; k < runs; ++k) {
        const std::size_t offset = (std::size_t(k + 1) * n) % span;
        for (Row& r : rows) {
            double dev = 0;
            const double host = time_seconds([&] { dev = r.run(offset); });
            r.call.push_back(r.engine_timing ? r.engine->last_timing().call_seconds : host);
            if (dev > 0) r.dispatch.push_back(dev);
            r.last_offset = offset;
        }
    }
    for (Row& r : rows) {
        r.result.call = stats(r.call);
        r.result.dispatch = stats(r.dispatch);
        if (r.error) r.result.error = r.error(r.last_offset);
        report.results.push_back(r.result);
    }
}

// The copy shader on the engine's device: reads 36 bytes, writes 16 per element (as interpolate).
class CopyShader {
public:
    explicit CopyShader(const Device& device)
        : ctx_(*device.context()),
          pipe_(ctx_.pipeline(ctx_.shader_int64() ? QUATVK_SHADER(bench_copy64) : QUATVK_SHADER(bench_copy), {})),
          cmd_(ctx_) {
        for (int i = 0; i < 4; ++i) buf_.emplace_back(ctx_);
        const std::size_t sizes[4] = {16, 16, 4, 16};
        for (int i = 0; i < 4; ++i) {
            buf_[i].resize(kCapacity * sizes[i]);
            std::memset(buf_[i].data(), 0x3c, kCapacity * sizes[i]);
        }
    }
    // Device seconds of copying n elements, from element `offset` of its buffers on (where
    // n exceeds the buffers, they are passed over again: the rate is the same, data is not reused
    // from a cache that small).
    double run(std::size_t n, std::size_t offset) {
        cmd_.begin();
        std::size_t done = 0;
        while (done < n) {
            const std::size_t len = std::min(n - done, kCapacity);
            const std::size_t at = len < kCapacity ? offset % (kCapacity - len + 1) : 0;
            gpu::for_each_dispatch(ctx_, len, QUATVK_BATCH_LOCAL_SIZE, 0, [&](std::size_t first, std::size_t count) {
                // Whole buffers bound (one texel view each), the slice chosen by `base`.
                struct {
                    std::uint32_t base, count, flags, unused;
                    float param[4];
                } push{static_cast<std::uint32_t>(at + first), static_cast<std::uint32_t>(count), 0, 0, {0, 0, 0, 0}};
                cmd_.dispatch(pipe_,
                              gpu::Bindings()  // a, b, t as interpolate's texel reads, then out
                                  .set(0, buf_[0].texels(VK_FORMAT_R32G32B32A32_UINT, 0, kCapacity * 16))
                                  .set(1, buf_[1].texels(VK_FORMAT_R32G32B32A32_UINT, 0, kCapacity * 16))
                                  .set(2, buf_[2].texels(VK_FORMAT_R32_UINT, 0, kCapacity * 4))
                                  .set(3, buf_[3].range(0, kCapacity * 16)),
                              &push, sizeof push, gpu::group_count(count, QUATVK_BATCH_LOCAL_SIZE));
            });
            done += len;
            if (done < n) cmd_.barrier();
        }
        cmd_.download(buf_[3]);
        cmd_.run();
        return cmd_.device_seconds();
    }

private:
    static constexpr std::size_t kCapacity = std::size_t(1) << 22;  // 64 MiB per quaternion buffer
    gpu::Context& ctx_;
    gpu::ComputePipeline& pipe_;
    gpu::Commands cmd_;
    std::vector<gpu::Buffer> buf_;
};

template <class T>
std::span<const T> slice(const std::vector<T>& v, std::size_t offset, std::size_t n) {
    return std::span<const T>(v).subspan(offset, n);
}

// run_batch's families, size by size: the inputs, engines and outputs they share (the outputs
// allocated once, for the largest size); n, e and runs are the current size's.
struct BatchCases {
    Engine& engine;
    const Options& options;
    const Inputs& in;
    std::size_t m;
    int threads;
    std::optional<CopyShader>& copy;
    std::vector<glm::quat> out_gpu, out_cpu, out_glm, out_vec;
    std::vector<glm::quat> out_zc;  // the zero-copy row's, for its error
    std::vector<glm::quat> out_sb;
    Engine storage_engine;  // the shader before texel reads (EngineOptions::texel_reads)
    std::vector<glm::vec3> vout_gpu, vout_cpu;
    std::vector<Mat3x4> mout_gpu, mout_cpu;
    std::vector<NormalizeStatus> st_gpu, st_cpu;
    std::size_t n = 0, e = 0;  // elements a run; of them, those the error is measured on
    int runs = 0;

    static EngineOptions storage_options() {
        EngineOptions o;
        o.texel_reads = false;
        return o;
    }
    BatchCases(Engine& eng, const Options& opt, const Inputs& inputs, std::size_t m_, std::size_t max_n,
               std::optional<CopyShader>& copy_shader)
        : engine(eng), options(opt), in(inputs), m(m_), threads(cpu_threads()), copy(copy_shader), out_gpu(max_n),
          out_cpu(max_n), out_glm(max_n), out_vec(max_n), out_zc(std::min(max_n, kErrorElements)), out_sb(max_n),
          storage_engine(eng.shared_device(), storage_options()), vout_gpu(max_n), vout_cpu(max_n), mout_gpu(max_n),
          mout_cpu(max_n), st_gpu(max_n), st_cpu(max_n) {}

    Row make(std::string family, std::string device, double bytes, int thr) const {
        Row r;
        // lerp's result is not a rotation (components compared), points are lengths.
        r.result.error_unit = family == "interpolate/lerp" || family == "to-matrix" ? "component"
                              : family == "rotate"                                  ? "length"
                                                                                    : "rad";
        r.result.family = std::move(family);
        r.result.device = std::move(device);
        r.result.n = n;
        r.result.bytes_per_item = bytes;
        r.result.threads = thr;
        return r;
    }
    Row gpu_row(Row r) {
        r.engine_timing = true;
        r.engine = &engine;
        return r;
    }

    // --- interpolate, one mode.
    void interpolate(GpuMode mode, Report& report) {
        const std::string family = "interpolate/" + std::string(gpu_mode_name(mode));
        if (options.progress) options.progress(family + ", N = " + std::to_string(n));
        std::vector<Row> rows;
        Row g = gpu_row(make(family, "gpu", 52, 0));
        g.run = [this, mode](std::size_t off) {
            engine.interpolate(mode, slice(in.a, off, n), slice(in.b, off, n), slice(in.t, off, n),
                               std::span(out_gpu).first(n));
            return engine.last_timing().dispatch_seconds;
        };
        g.error = interpolate_error(mode, out_gpu);
        g.result.tolerance = gpu_tolerance(GpuOp::interpolate, mode);
        rows.push_back(std::move(g));
        Row c = make(family, "cpu reference", 52, 1);
        c.run = [this, mode](std::size_t off) {
            cpu_interpolate(mode, slice(in.a, off, n), slice(in.b, off, n), slice(in.t, off, n),
                            std::span(out_cpu).first(n));
            return 0.0;
        };
        c.error = interpolate_error(mode, out_cpu);
        rows.push_back(std::move(c));
        if (mode == GpuMode::slerp) add_slerp_peers(family, rows);
        measure(rows, n, m, runs, report);
    }
    std::function<double(std::size_t)> interpolate_error(GpuMode mode, std::vector<glm::quat>& out) const {
        const bool raw = mode == GpuMode::lerp;  // not a rotation: compare components
        return [this, mode, raw, &out](std::size_t off) {
            std::vector<glm::dquat> ref(e), alt(e);
            reference_interpolate(mode, slice(in.a, off, e), slice(in.b, off, e), slice(in.t, off, e), ref, alt);
            const std::span<const glm::quat> got(out.data(), e);
            return raw ? compare_components(got, ref).max_error : compare(got, ref, alt).max_error;
        };
    }
    // slerp's other rows: zero-copy, storage-buffer reads, glm::slerp, vectorized, the copy shader.
    void add_slerp_peers(const std::string& family, std::vector<Row>& rows) {
        const double tolerance = gpu_tolerance(GpuOp::interpolate, GpuMode::slerp);
        // The zero-copy path: the inputs are already in the engine's mapped buffers, put
        // there untimed just before, as a producer would (so at small N they may be in cache).
        Engine::MappedInterpolate mapped = engine.map_interpolate(n);
        Row z = gpu_row(make(family, "gpu zero-copy", 52, 0));
        z.run = [this, mapped](std::size_t off) {
            std::copy_n(in.a.begin() + std::ptrdiff_t(off), n, mapped.a.begin());
            std::copy_n(in.b.begin() + std::ptrdiff_t(off), n, mapped.b.begin());
            std::copy_n(in.t.begin() + std::ptrdiff_t(off), n, mapped.t.begin());
            engine.run(quatvk::MappedInterpolateJob{GpuMode::slerp});
            std::copy_n(mapped.out.begin(), e, out_zc.begin());  // for the error, untimed
            return engine.last_timing().dispatch_seconds;
        };
        z.error = interpolate_error(GpuMode::slerp, out_zc);
        z.result.tolerance = tolerance;
        rows.push_back(std::move(z));
        // The shader before texel reads, on an engine of its own (EngineOptions::texel_reads).
        Row sb = gpu_row(make(family, "gpu storage-buffer reads", 52, 0));
        sb.engine = &storage_engine;
        sb.run = [this](std::size_t off) {
            storage_engine.interpolate(GpuMode::slerp, slice(in.a, off, n), slice(in.b, off, n), slice(in.t, off, n),
                                       std::span(out_sb).first(n));
            return storage_engine.last_timing().dispatch_seconds;
        };
        sb.error = interpolate_error(GpuMode::slerp, out_sb);
        sb.result.tolerance = tolerance;
        rows.push_back(std::move(sb));
        Row s = make(family, "cpu glm::slerp", 52, 1);
        s.run = [this](std::size_t off) {
            for (std::size_t i = 0; i < n; ++i) out_glm[i] = glm::slerp(in.a[off + i], in.b[off + i], in.t[off + i]);
            return 0.0;
        };
        s.error = interpolate_error(GpuMode::slerp, out_glm);
        rows.push_back(std::move(s));
        Row v = make(family, "cpu vectorized", 52, threads);
        v.run = [this](std::size_t off) {
            slerp_vectorized(slice(in.a, off, n), slice(in.b, off, n), slice(in.t, off, n), std::span(out_vec).first(n),
                             threads);
            return 0.0;
        };
        v.error = interpolate_error(GpuMode::slerp, out_vec);
        rows.push_back(std::move(v));
        if (copy) {
            Row k = make(family, "gpu copy shader", 52, 0);
            k.run = [this](std::size_t off) { return copy->run(n, off); };
            k.result.note = "moves interpolate's bytes, no arithmetic: the device's ceiling";
            rows.push_back(std::move(k));
        }
    }

    // --- compose.
    void compose(Report& report) {
        std::vector<Row> rows;
        auto err = [this](std::vector<glm::quat>& out) {
            return [this, &out](std::size_t off) {
                std::vector<glm::dquat> ref(e);
                reference_compose(slice(in.a, off, e), slice(in.b, off, e), ref);
                return compare(std::span<const glm::quat>(out.data(), e), ref).max_error;
            };
        };
        Row g = gpu_row(make("compose", "gpu", 48, 0));
        g.run = [this](std::size_t off) {
            engine.run(quatvk::ComposeJob{slice(in.a, off, n), slice(in.b, off, n), std::span(out_gpu).first(n)});
            return engine.last_timing().dispatch_seconds;
        };
        g.error = err(out_gpu);
        g.result.tolerance = gpu_tolerance(GpuOp::compose);
        rows.push_back(std::move(g));
        Row c = make("compose", "cpu reference", 48, 1);
        c.run = [this](std::size_t off) {
            cpu_compose(slice(in.a, off, n), slice(in.b, off, n), std::span(out_cpu).first(n));
            return 0.0;
        };
        c.error = err(out_cpu);
        rows.push_back(std::move(c));
        measure(rows, n, m, runs, report);
    }
    // --- rotate points.
    void rotate(Report& report) {
        std::vector<Row> rows;
        auto err = [this](std::vector<glm::vec3>& out) {
            return [this, &out](std::size_t off) {
                std::vector<glm::dvec3> ref(e);
                reference_rotate(slice(in.a, off, e), slice(in.p, off, e), ref);
                return compare(std::span<const glm::vec3>(out.data(), e), ref).max_error;
            };
        };
        Row g = gpu_row(make("rotate", "gpu", 40, 0));
        g.run = [this](std::size_t off) {
            engine.run(quatvk::RotateJob{slice(in.a, off, n), slice(in.p, off, n), std::span(vout_gpu).first(n)});
            return engine.last_timing().dispatch_seconds;
        };
        g.error = err(vout_gpu);
        g.result.tolerance = gpu_tolerance(GpuOp::rotate);
        rows.push_back(std::move(g));
        Row c = make("rotate", "cpu reference", 40, 1);
        c.run = [this](std::size_t off) {
            cpu_rotate(slice(in.a, off, n), slice(in.p, off, n), std::span(vout_cpu).first(n));
            return 0.0;
        };
        c.error = err(vout_cpu);
        rows.push_back(std::move(c));
        measure(rows, n, m, runs, report);
    }
    // --- quaternion → matrix (rotation only: no translation input).
    void to_matrix(Report& report) {
        std::vector<Row> rows;
        auto err = [this](std::vector<Mat3x4>& out) {
            return [this, &out](std::size_t off) {
                std::vector<Mat3x4d> ref(e);
                reference_to_matrix(slice(in.a, off, e), {}, ref);
                return compare(std::span<const Mat3x4>(out.data(), e), ref).max_error;
            };
        };
        Row g = gpu_row(make("to-matrix", "gpu", 64, 0));
        g.run = [this](std::size_t off) {
            engine.run(quatvk::ToMatrixJob{slice(in.a, off, n), {}, std::span(mout_gpu).first(n)});
            return engine.last_timing().dispatch_seconds;
        };
        g.error = err(mout_gpu);
        g.result.tolerance = gpu_tolerance(GpuOp::to_matrix);
        rows.push_back(std::move(g));
        Row c = make("to-matrix", "cpu reference", 64, 1);
        c.run = [this](std::size_t off) {
            cpu_to_matrix(slice(in.a, off, n), {}, std::span(mout_cpu).first(n));
            return 0.0;
        };
        c.error = err(mout_cpu);
        rows.push_back(std::move(c));
        measure(rows, n, m, runs, report);
    }
    // --- normalize (raw Gaussian quaternions), with the per-element status.
    void normalize(Report& report) {
        std::vector<Row> rows;
        auto err = [this](std::vector<glm::quat>& out) {
            return [this, &out](std::size_t off) {
                std::vector<glm::dquat> ref(e);
                std::vector<NormalizeStatus> st(e);
                reference_normalize(slice(in.raw, off, e), ref, st);
                return compare(std::span<const glm::quat>(out.data(), e), ref).max_error;
            };
        };
        Row g = gpu_row(make("normalize", "gpu", 33, 0));
        g.run = [this](std::size_t off) {
            engine.run(quatvk::NormalizeJob{slice(in.raw, off, n), std::span(out_gpu).first(n), std::span(st_gpu).first(n)});
            return engine.last_timing().dispatch_seconds;
        };
        g.error = err(out_gpu);
        g.result.tolerance = gpu_tolerance(GpuOp::normalize);
        rows.push_back(std::move(g));
        Row c = make("normalize", "cpu reference", 33, 1);
        c.run = [this](std::size_t off) {
            cpu_normalize(slice(in.raw, off, n), std::span(out_cpu).first(n), std::span(st_cpu).first(n));
            return 0.0;
        };
        c.error = err(out_cpu);
        rows.push_back(std::move(c));
        measure(rows, n, m, runs, report);
    }
};

}  // namespace

void run_batch(Engine& engine, const Options& options, Report& report) {
    const std::vector<std::size_t> sizes =
        !options.sizes.empty() ? options.sizes
        : options.quick        ? std::vector<std::size_t>{1000, 100000, 4000000}
                               : std::vector<std::size_t>{1000, 10000, 100000, 1000000, 4000000, 16000000};
    const std::size_t max_n = *std::max_element(sizes.begin(), sizes.end());
    // Inputs of ≥ 2^21 elements (≥ 96 MiB over a, b, t, raw, p): slices of small cases are cold.
    const std::size_t m = std::max(max_n, std::size_t(1) << 21);
    if (options.progress) options.progress("batch: generating " + std::to_string(m) + " random inputs (seed 1)");
    const Inputs in = make_inputs(m);
    const int base_runs = options.runs > 0 ? options.runs : options.quick ? 5 : 7;
    // The copy shader reads as the engine's default shader does: through texel buffers.
    std::optional<CopyShader> copy;
    if (engine.shared_device().context()->texel_reads()) copy.emplace(engine.shared_device());
    BatchCases cases(engine, options, in, m, max_n, copy);

    // Modes: quick runs slerp (the targets') and nlerp; the full run every mode.
    std::vector<GpuMode> modes;
    for (GpuMode mode : gpu_modes())
        if (!options.quick || mode == GpuMode::slerp || mode == GpuMode::nlerp) modes.push_back(mode);

    for (std::size_t n : sizes) {
        cases.n = n;
        cases.runs = runs_for(n, base_runs);
        cases.e = std::min(n, kErrorElements);
        for (GpuMode mode : modes) cases.interpolate(mode, report);
        if (options.progress) options.progress("compose, rotate, to-matrix, normalize, N = " + std::to_string(n));
        cases.compose(report);
        cases.rotate(report);
        cases.to_matrix(report);
        cases.normalize(report);
    }
}

}  // namespace quatvk::bench
