// The cases of `quatvk verify`: every batch operation and interpolation mode on random and hard
// inputs, large batches across the chunk and dispatch limits, crowd sampling on both paths with
// float and quantized keys, blending, local-to-model and the skin cache. Each measures the GPU
// against a reference with the bound the README states (gpu_tolerance, quatvk::check's pose and
// skin bounds, and the hard-case bounds of tests/gpu/test_interpolate.cpp), never a looser one.
#include "tools/verify.hpp"

#include "tools/batch_check.hpp"
#include "tools/blended_crowd.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/engine.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

namespace quatvk::tools::verify {

const char* feature_name(Feature f) {
    switch (f) {
        case Feature::shader_int64: return "shaderInt64";
        case Feature::lavapipe_bound: return "lavapipe";
        case Feature::wide_chunks: return "wide-chunks";
    }
    return "?";
}

std::set<Feature> device_features(const Device& device, const std::set<Feature>& pretend_absent) {
    std::set<Feature> present;
    if (device.shader_int64()) present.insert(Feature::shader_int64);
    const DeviceInfo& info = device.info();
    if (info.name.find("llvmpipe") != std::string::npos || info.driver.find("llvmpipe") != std::string::npos)
        present.insert(Feature::lavapipe_bound);
    if (info.max_storage_buffer_range >= kWideChunk * sizeof(glm::vec4)) present.insert(Feature::wide_chunks);
    for (Feature f : pretend_absent) present.erase(f);
    return present;
}

std::optional<std::string> missing_feature(const std::vector<Feature>& needs, const std::set<Feature>& present) {
    for (Feature f : needs) {
        if (present.count(f)) continue;
        if (f == Feature::shader_int64) return std::string("the device has no shaderInt64 (the 64-bit access shaders are not used)");
        if (f == Feature::wide_chunks)
            return "maxStorageBufferRange is under " + std::to_string(kWideChunk * sizeof(glm::vec4)) +
                   " bytes: no chunk can be larger than one dispatch";
        return std::string("the bound is measured on lavapipe only (the driver's acos and sin; the Vulkan spec allows 4096 ULP)");
    }
    return std::nullopt;
}

namespace {

using namespace quatvk::anim;

const glm::quat kIdentity(1, 0, 0, 0);

// ----- measures --------------------------------------------------------------------------------
Measure measure(const std::string& quantity, const std::string& unit, const CompareReport& r, double bound) {
    return {quantity, unit, r.max_error, r.p999_error, bound};
}
Measure count_measure(const std::string& quantity, std::size_t count) {
    return {quantity, "count", double(count), double(count), 0};
}
Measure errors_measure(const std::string& quantity, const std::string& unit, const std::vector<double>& e, double bound) {
    return measure(quantity, unit, compare_errors(e), bound);
}

// A batch's outcome: vs float64 within `bound`; in the random cases also vs the CPU library in
// float within twice gpu_tolerance (README); the ULP histogram against the CPU library always.
Outcome batch_outcome(const Verification& v, double bound, bool with_cpu) {
    Outcome o;
    o.elements = v.elements;
    o.measures.push_back(measure("vs float64", v.unit, v.vs_f64, bound));
    if (with_cpu) o.measures.push_back(measure("vs CPU library (float)", v.unit, v.vs_cpu, 2 * v.tolerance));
    o.ulp_histogram = v.vs_cpu.ulp_histogram;
    return o;
}

Engine& batch_engine(const CaseContext& c) {
    if (!c.batch) {
        EngineOptions o;
        o.check_inputs = true;  // as the CLI: invalid elements are counted
        c.batch = std::make_unique<Engine>(c.device, o);
    }
    return *c.batch;
}

// ----- batch inputs -----------------------------------------------------------------------------
std::size_t random_n(const CaseContext& c) { return c.quick ? 20011 : 1000003; }

// b[i] = a[i] ⊗ a rotation by up to `spread` rad about a random axis (nearly parallel inputs).
std::vector<glm::quat> nearby(const std::vector<glm::quat>& a, std::uint32_t seed, double spread) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0, spread);
    std::vector<glm::quat> out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::dvec3 axis = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
        out[i] = glm::quat(glm::dquat(a[i]) * glm::angleAxis(u(rng), axis));
    }
    return out;
}
std::vector<float> uniform_floats(std::size_t n, std::uint32_t seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<float> out(n);
    for (float& x : out) x = u(rng);
    return out;
}

Outcome interpolate_case(const CaseContext& c, GpuMode mode, Inputs in, double bound, bool with_cpu) {
    Outputs out;
    allocate(GpuOp::interpolate, in.a.size(), out);
    run_gpu(batch_engine(c), GpuOp::interpolate, mode, in, out);
    return batch_outcome(verify_batch(GpuOp::interpolate, mode, in, out), bound, with_cpu);
}

// ----- invalid elements: the defined outputs, counted, the valid ones untouched ----------------
// Every 7th element made invalid in turn: a NaN, an infinity, a zero quaternion (every component
// below FLT_MIN), a non-finite t / point / translation.
Outcome invalid_case(const CaseContext& c, GpuOp op) {
    const std::size_t n = 7001;
    Inputs in = random_inputs(op, n, 71);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<bool> bad(n, false);
    for (std::size_t i = 3, k = 0; i < n; i += 7, ++k) {
        bad[i] = true;
        switch (k % 4) {
            case 0: in.a[i].y = nan; break;
            case 1: in.a[i] = glm::quat(1e-39f, 0, -1e-40f, 0); break;  // zero: below FLT_MIN
            case 2:
                if (!in.b.empty()) in.b[i].w = -inf;
                else in.a[i].x = inf;
                break;
            case 3:
                if (!in.t.empty()) in.t[i] = nan;
                else if (!in.p.empty()) in.p[i].z = inf;
                else in.a[i] = glm::quat(0, 0, 0, 0);
                break;
        }
    }
    Engine& gpu = batch_engine(c);
    Outputs out;
    allocate(op, n, out);
    std::vector<InputStatus> status(n, InputStatus::ok);
    switch (op) {
        case GpuOp::interpolate: gpu.run(InterpolateJob{GpuMode::slerp, in.a, in.b, in.t, out.q, status}); break;
        case GpuOp::compose: gpu.run(ComposeJob{in.a, in.b, out.q, status}); break;
        case GpuOp::rotate: gpu.run(RotateJob{in.a, in.p, out.p, status}); break;
        case GpuOp::to_matrix: gpu.run(ToMatrixJob{in.a, in.p, out.m, status}); break;
        case GpuOp::normalize: gpu.run(NormalizeJob{in.a, out.q, out.status}); status = out.status; break;
    }
    const Engine::InvalidElements counted = gpu.last_invalid();
    std::size_t wrong = 0, invalid = 0, first = n;
    Inputs valid_in;
    Outputs valid_out;
    for (std::size_t i = 0; i < n; ++i) {
        // The engine's own test of the inputs (input_status, the shaders' code): not_finite wins.
        InputStatus want = input_status(in.a[i]);
        auto worse = [&want](InputStatus s) {
            if (s == InputStatus::not_finite || (s == InputStatus::zero && want == InputStatus::ok)) want = s;
        };
        if (!in.b.empty()) worse(input_status(in.b[i]));
        if (!in.t.empty()) worse(input_status(glm::vec4(in.t[i], 0, 0, 0)));
        if (!in.p.empty()) worse(input_status(glm::vec4(in.p[i], 0)));
        if ((want != InputStatus::ok) != bad[i]) throw std::logic_error("verify: invalid input generator out of step");
        if (status[i] != want) ++wrong;
        if (!bad[i]) {
            valid_in.a.push_back(in.a[i]);
            if (!in.b.empty()) valid_in.b.push_back(in.b[i]);
            if (!in.t.empty()) valid_in.t.push_back(in.t[i]);
            if (!in.p.empty()) valid_in.p.push_back(in.p[i]);
            if (!out.q.empty()) valid_out.q.push_back(out.q[i]);
            if (!out.p.empty()) valid_out.p.push_back(out.p[i]);
            if (!out.m.empty()) valid_out.m.push_back(out.m[i]);
            if (!out.status.empty()) valid_out.status.push_back(out.status[i]);
            continue;
        }
        first = std::min(first, i);
        ++invalid;
        // The defined outputs: the identity quaternion, the point (0, 0, 0), the matrix [I | 0].
        if (op == GpuOp::rotate) {
            wrong += out.p[i] != glm::vec3(0);
        } else if (op == GpuOp::to_matrix) {
            Mat3x4 identity;
            for (int r = 0; r < 3; ++r) identity.rows[r] = glm::vec4(0);
            identity.rows[0].x = identity.rows[1].y = identity.rows[2].z = 1;
            wrong += std::memcmp(&out.m[i], &identity, sizeof identity) != 0;
        } else {
            wrong += out.q[i] != kIdentity;
        }
    }
    // Counted by the dispatch (normalize reports per element instead).
    if (op != GpuOp::normalize && (counted.count != invalid || (invalid && counted.first != first))) ++wrong;
    const Verification v = verify_batch(op, GpuMode::slerp, valid_in, valid_out);
    Outcome o = batch_outcome(v, v.tolerance, false);
    o.measures.insert(o.measures.begin(), count_measure("wrong outputs, statuses or counts of invalid elements", wrong));
    o.elements = n;
    return o;
}

// ----- bitwise agreement of two GPU paths -----------------------------------------------------
template <class T> std::size_t differing(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) return std::max(a.size(), b.size());
    std::size_t d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d += std::memcmp(&a[i], &b[i], sizeof(T)) != 0;
    return d;
}

// One slerp batch through two engines, `base` (nothing: the shared engine) and `other`, bit for bit
// alike, and other's results against float64 within `bound` on every `step`-th element. `check`
// sees other's timing and throws where the batch did not take the path meant.
Outcome slerp_paths_agree(const CaseContext& c, const Inputs& in, const std::optional<EngineOptions>& base,
                          const EngineOptions& other, const std::string& quantity, double bound, std::size_t step = 1,
                          const std::function<void(const BatchTiming&)>& check = {}) {
    const std::size_t n = in.a.size();
    Outputs first, second;
    allocate(GpuOp::interpolate, n, first);
    allocate(GpuOp::interpolate, n, second);
    if (base) {
        Engine gpu(c.device, *base);
        run_gpu(gpu, GpuOp::interpolate, GpuMode::slerp, in, first);
    } else {
        run_gpu(batch_engine(c), GpuOp::interpolate, GpuMode::slerp, in, first);
    }
    {
        Engine gpu(c.device, other);
        run_gpu(gpu, GpuOp::interpolate, GpuMode::slerp, in, second);
        if (check) check(gpu.last_timing());
    }
    Inputs sampled;
    Outputs sampled_out;
    for (std::size_t i = 0; i < n; i += step) {
        sampled.a.push_back(in.a[i]);
        sampled.b.push_back(in.b[i]);
        sampled.t.push_back(in.t[i]);
        sampled_out.q.push_back(second.q[i]);
    }
    Outcome o = batch_outcome(verify_batch(GpuOp::interpolate, GpuMode::slerp, sampled, sampled_out), bound, false);
    o.measures.insert(o.measures.begin(), count_measure(quantity, differing(second.q, first.q)));
    return o;  // elements: those checked against float64 (the bit-for-bit count covers all n)
}

// lerp on non-unit inputs: its result is not normalized, so each component's error is measured
// relative to |a| + |b|, against float64; the ULP histogram against the CPU library.
Outcome lerp_non_unit_case(const CaseContext& c, const Inputs& in, double tol) {
    const GpuMode mode = GpuMode::lerp;
    Outputs out;
    allocate(GpuOp::interpolate, in.a.size(), out);
    run_gpu(batch_engine(c), GpuOp::interpolate, mode, in, out);
    std::vector<glm::dquat> f64(in.a.size());
    reference_interpolate(mode, in.a, in.b, in.t, f64);
    std::vector<double> e(in.a.size());
    for (std::size_t i = 0; i < e.size(); ++i)
        for (int k = 0; k < 4; ++k)
            e[i] = std::max(e[i], std::fabs(double(out.q[i][k]) - f64[i][k]) / (glm::length(in.a[i]) + glm::length(in.b[i])));
    Outcome o;
    o.elements = e.size();
    o.measures.push_back(errors_measure("vs float64, relative to |a| + |b|", "component", e, tol));
    std::vector<glm::quat> cpu(in.a.size());
    cpu_interpolate(mode, in.a, in.b, in.t, cpu);
    o.ulp_histogram = compare_components(out.q, std::span<const glm::quat>(cpu)).ulp_histogram;
    return o;
}

// The cases of one interpolation mode: random, endpoints, extrapolation, nearly parallel, opposite
// and half-turn pairs, non-unit inputs; `ref` names the float64 reference.
void add_interpolate_mode_cases(std::vector<Case>& cases, GpuMode mode, const std::string& ref) {
    const std::string m(gpu_mode_name(mode));
    const std::string family = "batch.interpolate." + m;
    const double tol = gpu_tolerance(GpuOp::interpolate, mode);
    const std::vector<Feature> needs =
        mode == GpuMode::slerp_trig ? std::vector<Feature>{Feature::lavapipe_bound} : std::vector<Feature>{};
    const std::string unit_note = mode == GpuMode::lerp ? " (lerp: per component)" : "";
    cases.push_back({family + ".random",
                     "random unit pairs, t in [0,1], against " + ref + " and the CPU library in float" + unit_note,
                     needs, [mode, tol](const CaseContext& c) {
                         return interpolate_case(c, mode, random_inputs(GpuOp::interpolate, random_n(c), 1), tol, true);
                     }});
    cases.push_back({family + ".endpoints", "t = 0 and t = 1 on random unit pairs give the endpoints, against " + ref +
                                                "; bound min(3e-7, the mode's)",
                     needs, [mode, tol](const CaseContext&c) {
                         Inputs in = random_inputs(GpuOp::interpolate, 2000, 21);
                         for (std::size_t i = 0; i < in.t.size(); ++i) in.t[i] = i % 2 ? 1.0f : 0.0f;
                         return interpolate_case(c, mode, in, std::min(3e-7, tol), false);
                     }});
    if (mode != GpuMode::slerp_fast) {
        // tests/gpu/test_interpolate.cpp's bounds on t in [−1, 2] (slerp-fast is not meant for it).
        const double bound = mode == GpuMode::slerp || mode == GpuMode::matrix_power ? 8e-7
                             : mode == GpuMode::slerp_trig                            ? 1e-3
                                                                                      : 5e-7;
        cases.push_back({family + ".extrapolate", "t in [-1, 2] on random unit pairs, against " + ref, needs,
                         [mode, bound](const CaseContext& c) {
                             Inputs in = random_inputs(GpuOp::interpolate, c.quick ? 10000 : 50000, 31);
                             in.t = uniform_floats(in.a.size(), 33, -1.0f, 2.0f);
                             return interpolate_case(c, mode, in, bound, false);
                         }});
    }
    cases.push_back({family + ".nearly-parallel",
                     "b within 1e-2, 1e-4, 1e-6 rad of a, and b = a, against " + ref, needs, [mode, tol](const CaseContext& c) {
                         const std::size_t k = c.quick ? 2500 : 10000;
                         Inputs in = random_inputs(GpuOp::interpolate, 4 * k, 41);
                         const double spreads[] = {1e-2, 1e-4, 1e-6, 0.0};
                         for (std::size_t s = 0; s < 4; ++s) {
                             const std::vector<glm::quat> a(in.a.begin() + std::ptrdiff_t(s * k), in.a.begin() + std::ptrdiff_t((s + 1) * k));
                             const std::vector<glm::quat> b = spreads[s] > 0 ? nearby(a, 43 + std::uint32_t(s), spreads[s]) : a;
                             std::copy(b.begin(), b.end(), in.b.begin() + std::ptrdiff_t(s * k));
                         }
                         return interpolate_case(c, mode, in, tol, false);
                     }});
    cases.push_back({family + ".opposite",
                     "b = -a (the same rotation: shortest-path modes return a, lerp (1-2t)a), against " + ref, needs,
                     [mode, tol](const CaseContext&c) {
                         Inputs in = random_inputs(GpuOp::interpolate, 5000, 51);
                         for (std::size_t i = 0; i < in.a.size(); ++i) in.b[i] = -in.a[i];
                         return interpolate_case(c, mode, in, tol, false);
                     }});
    if (mode == GpuMode::nlerp || mode == GpuMode::slerp || mode == GpuMode::matrix_power)
        cases.push_back({family + ".half-turn",
                         "rotations 180 degrees apart (a.b = 0: either arc is right), against " + ref, needs,
                         [mode, tol](const CaseContext& c) {
                             Inputs in = random_inputs(GpuOp::interpolate, 5000, 53);
                             for (std::size_t i = 0; i < in.a.size(); ++i) in.b[i] = in.a[i] * glm::quat(0.0f, 1.0f, 0.0f, 0.0f);
                             return interpolate_case(c, mode, in, tol, false);
                         }});
    cases.push_back({family + ".non-unit",
                     mode == GpuMode::lerp ? "|a| in [1e-3, 1e3], |b| in [0.5, 2]: component error relative to |a| + |b|, against " + ref
                                           : "|a| in [1e-3, 1e3], |b| in [0.5, 2] (normalized first), against " + ref,
                     needs, [mode, tol](const CaseContext& c) {
                         Inputs in = random_inputs(GpuOp::interpolate, c.quick ? 5000 : 20000, 61);
                         const auto sa = uniform_floats(in.a.size(), 63, 1e-3f, 1e3f), sb = uniform_floats(in.a.size(), 64, 0.5f, 2.0f);
                         for (std::size_t i = 0; i < in.a.size(); ++i) {
                             in.a[i] *= sa[i];
                             in.b[i] *= sb[i];
                         }
                         return mode == GpuMode::lerp ? lerp_non_unit_case(c, in, tol) : interpolate_case(c, mode, in, tol, false);
                     }});
}

// slerp's own cases: a constant t, the mapped job, the 64-bit access shaders, large batches across
// chunks and the dispatch limit, forced small chunks, and invalid inputs.
void add_slerp_cases(std::vector<Case>& cases, const std::string& ref) {
    const double slerp_tol = gpu_tolerance(GpuOp::interpolate, GpuMode::slerp);
    cases.push_back({"batch.interpolate.slerp.constant-t", "one t (0.25) for the whole batch, passed as a constant, against " + ref, {},
                     [slerp_tol](const CaseContext& c) {
                         Inputs in = random_inputs(GpuOp::interpolate, 4097, 11);
                         Outputs out;
                         allocate(GpuOp::interpolate, in.a.size(), out);
                         batch_engine(c).interpolate(GpuMode::slerp, in.a, in.b, 0.25f, out.q);
                         std::fill(in.t.begin(), in.t.end(), 0.25f);
                         return batch_outcome(verify_batch(GpuOp::interpolate, GpuMode::slerp, in, out), slerp_tol, false);
                     }});
    cases.push_back({"batch.interpolate.slerp.mapped", "zero-copy map_interpolate (MappedInterpolateJob): bit for bit InterpolateJob's results, and against " + ref, {},
                     [slerp_tol](const CaseContext& c) {
                         Engine& gpu = batch_engine(c);
                         Inputs in = random_inputs(GpuOp::interpolate, c.quick ? 20011 : 100003, 81);
                         Outputs out;
                         allocate(GpuOp::interpolate, in.a.size(), out);
                         run_gpu(gpu, GpuOp::interpolate, GpuMode::slerp, in, out);
                         Engine::MappedInterpolate m = gpu.map_interpolate(in.a.size());
                         std::copy(in.a.begin(), in.a.end(), m.a.begin());
                         std::copy(in.b.begin(), in.b.end(), m.b.begin());
                         std::copy(in.t.begin(), in.t.end(), m.t.begin());
                         gpu.run(MappedInterpolateJob{GpuMode::slerp});
                         Outputs mapped;
                         mapped.q.assign(m.out.begin(), m.out.end());
                         Outcome o = batch_outcome(verify_batch(GpuOp::interpolate, GpuMode::slerp, in, mapped), slerp_tol, false);
                         o.measures.insert(o.measures.begin(), count_measure("elements unlike InterpolateJob's", differing(mapped.q, out.q)));
                         return o;
                     }});
    cases.push_back({"batch.interpolate.slerp.int64-access",
                     "the 64-bit buffer-access shaders (shaderInt64) against the 32-bit ones, storage-buffer reads, t in [0, 1] "
                     "and in [-1, 2]: bit for bit, and against " + ref + " (bound 8e-7: extrapolation)",
                     {Feature::shader_int64}, [](const CaseContext& c) {
                         Inputs in = random_inputs(GpuOp::interpolate, random_n(c), 91);
                         in.t = uniform_floats(in.a.size(), 92, -1.0f, 2.0f);  // the extrapolating pipeline too
                         const std::vector<float> inside = uniform_floats(in.a.size() / 2, 93, 0.0f, 1.0f);
                         std::copy(inside.begin(), inside.end(), in.t.begin());
                         EngineOptions narrow, wide;
                         narrow.int64_access = false;
                         narrow.texel_reads = wide.texel_reads = false;
                         return slerp_paths_agree(c, in, narrow, wide, "elements unlike the 32-bit shaders'", 8e-7);
                     }});
    cases.push_back({"batch.interpolate.slerp.large",
                     "full: 5,000,000 pairs (10 chunks of 2^19), quick: 2^19 + 4099 (two chunks), against " + ref +
                     " (every k-th element above 2^22) and the CPU library", {},
                     [slerp_tol](const CaseContext& c) {
                         const std::size_t n = c.quick ? (std::size_t(1) << 19) + 4099 : 5000000;
                         const Inputs in = random_inputs(GpuOp::interpolate, n, 101);
                         Outputs out;
                         allocate(GpuOp::interpolate, n, out);
                         Engine& gpu = batch_engine(c);
                         run_gpu(gpu, GpuOp::interpolate, GpuMode::slerp, in, out);
                         if (gpu.last_timing().chunks < 2) throw std::runtime_error("the batch did not cross a chunk boundary");
                         return batch_outcome(verify_batch(GpuOp::interpolate, GpuMode::slerp, in, out), slerp_tol, true);
                     }});
    cases.push_back({"batch.interpolate.slerp.dispatch-limit",
                     "65535 x 64 + 100 pairs in one chunk, so two dispatches (past the 65535-workgroup limit): bit for bit the "
                     "default chunks' results, and against " + ref + " (every 2nd element; quick: every 64th)", {Feature::wide_chunks},
                     [slerp_tol](const CaseContext& c) {
                         EngineOptions one_chunk;
                         one_chunk.max_elements_per_chunk = kWideChunk;
                         return slerp_paths_agree(c, random_inputs(GpuOp::interpolate, kWideChunk, 102), std::nullopt, one_chunk,
                                                  "elements unlike the default chunks'", slerp_tol, c.quick ? 64 : 2,
                                                  [](const BatchTiming& t) {
                                                      if (t.chunks != 1 || t.dispatches < 2)
                                                          throw std::runtime_error("expected one chunk of two dispatches, got " +
                                                                                   std::to_string(t.chunks) + " chunks and " +
                                                                                   std::to_string(t.dispatches) + " dispatches");
                                                  });
                     }});
    cases.push_back({"batch.interpolate.slerp.small-chunks",
                     "forced limits (dispatches of 1000 elements, chunks of 4096, one set in flight): bit for bit the default "
                     "engine's results, and against " + ref, {},
                     [slerp_tol](const CaseContext& c) {
                         EngineOptions small;
                         small.max_elements_per_dispatch = 1000;
                         small.max_elements_per_chunk = 4096;
                         small.chunks_in_flight = 1;
                         return slerp_paths_agree(c, random_inputs(GpuOp::interpolate, 20011, 111), std::nullopt, small,
                                                  "elements unlike the default limits'", slerp_tol, 1, [](const BatchTiming& t) {
                                                      if (t.chunks < 5) throw std::runtime_error("the forced chunk limit was not used");
                                                  });
                     }});
    cases.push_back({"batch.interpolate.invalid",
                     "slerp with NaN, infinite and zero quaternions and NaN t: the identity, InputStatus and last_invalid() as "
                     "documented; the other elements against " + ref, {},
                     [](const CaseContext& c) { return invalid_case(c, GpuOp::interpolate); }});
}

// compose, rotate, to-matrix and normalize: random and invalid inputs; compose with a constant.
void add_op_cases(std::vector<Case>& cases) {
    struct OpInfo {
        GpuOp op;
        const char* what;
    };
    for (const OpInfo& x : {OpInfo{GpuOp::compose, "Hamilton product of random unit pairs"},
                            OpInfo{GpuOp::rotate, "random unit rotations of points in [-1,1]^3 (error: distance)"},
                            OpInfo{GpuOp::to_matrix, "[R | T] of random unit rotations, T in [-10,10]^3 (error: largest element)"},
                            OpInfo{GpuOp::normalize, "random quaternions of length 10^[-3,3]"}}) {
        const GpuOp op = x.op;
        const std::string name = "batch." + std::string(gpu_op_name(op));
        const double tol = gpu_tolerance(op);
        cases.push_back({name + ".random", std::string(x.what) + ", against float64 (reference_*) and the CPU library in float", {},
                         [op, tol](const CaseContext& c) {
                             const Inputs in = random_inputs(op, random_n(c), 2);
                             Outputs out;
                             allocate(op, in.a.size(), out);
                             run_gpu(batch_engine(c), op, GpuMode::slerp, in, out);
                             return batch_outcome(verify_batch(op, GpuMode::slerp, in, out), tol, true);
                         }});
        cases.push_back({name + ".invalid",
                         "NaN, infinite and zero inputs: the defined output (identity, (0,0,0), [I | 0]), InputStatus and the "
                         "count as documented; the other elements against float64",
                         {}, [op](const CaseContext& c) { return invalid_case(c, op); }});
    }
    const double compose_tol = gpu_tolerance(GpuOp::compose);
    cases.push_back({"batch.compose.constant", "a constant left operand (Operand) times random unit quaternions, against float64", {},
                     [compose_tol](const CaseContext& c) {
                         Inputs in = random_inputs(GpuOp::compose, 4097, 3);
                         const glm::quat left = in.a[0];
                         std::fill(in.a.begin(), in.a.end(), left);
                         Outputs out;
                         allocate(GpuOp::compose, in.a.size(), out);
                         batch_engine(c).run(ComposeJob{left, in.b, out.q});
                         return batch_outcome(verify_batch(GpuOp::compose, GpuMode::slerp, in, out), compose_tol, false);
                     }});
}

void add_batch_cases(std::vector<Case>& cases) {
    const std::string ref = "float64 (reference_interpolate, the CPU library in double)";
    for (GpuMode mode : gpu_modes()) add_interpolate_mode_cases(cases, mode, ref);
    add_slerp_cases(cases, ref);
    add_op_cases(cases);
}

// ----- animation ------------------------------------------------------------------------------
// The metrics and bounds are quatvk::check's (quatvk/compare.hpp), as the tests hold the GPU to.
double rotation_angle(const glm::quat& a, const glm::quat& b) {
    return quatvk::angle_between(glm::dquat(a), glm::dquat(b));  // the project's metric, in double
}
glm::dvec3 position(const Mat3x4& m) { return {m.rows[0].w, m.rows[1].w, m.rows[2].w}; }

Crowd verify_crowd(std::uint32_t seed, std::size_t instances) {
    CrowdOptions co;
    co.instances = instances;
    co.seed = seed;
    co.character.inverse_bind = true;  // skinning matrices too
    return generate_crowd(co);
}

// GPU sample() of a crowd against sample_cpu with the pose tolerances; quantized keys add the
// derived bounds of crowd --verify (positions and matrices then relative to the crowd's extent).
// Compact keys: against the CPU reference of what the set holds (anim::decode), float bounds.
Outcome crowd_case(const CaseContext& c, bool grid, bool quantized, bool compact = false) {
    const Crowd crowd = verify_crowd(7, c.quick ? 100 : 300);
    AnimationEngineOptions eo;
    eo.grid_fast_path = grid;
    eo.write_local = true;
    AnimationEngine gpu(c.device, eo);
    BuildOptions formats;
    if (quantized) formats = {RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    formats.compress.enabled = compact;
    const GpuAnimationSet built = build(crowd.set, formats);
    gpu.upload(built);
    PoseBatch got;
    gpu.sample(crowd.instances, got);
    const PoseBatch want = sample_cpu(compact ? decode(built) : crowd.set, crowd.instances);
    const std::size_t n = want.local.size();
    if (got.local.size() != n || got.model.size() != n) throw std::runtime_error("GPU pose of another size");
    std::vector<double> angle(n), translation(n), model(n), skinning(n);
    const double extent = check::crowd_extent(want.model);
    for (std::size_t j = 0; j < n; ++j) {
        angle[j] = rotation_angle(got.local[j].rotation, want.local[j].rotation);
        translation[j] = std::max(double(glm::distance(got.local[j].translation, want.local[j].translation)),
                                  double(glm::distance(got.local[j].scale, want.local[j].scale)));
        if (quantized) {
            translation[j] = std::max(translation[j], glm::distance(position(got.model[j]), position(want.model[j]))) / extent;
            model[j] = check::matrix_difference(got.model[j], want.model[j]) / extent;
            skinning[j] = check::matrix_difference(got.skinning[j], want.skinning[j]) / extent;
        } else {
            model[j] = check::relative_matrix_error(got.model[j], want.model[j]);
            skinning[j] = check::relative_matrix_error(got.skinning[j], want.skinning[j]);
        }
    }
    Outcome o;
    o.elements = n;
    if (!quantized) {
        const check::PoseBounds& b = check::pose_bounds;
        o.measures.push_back(errors_measure("local rotation", "rad", angle, b.angle));
        o.measures.push_back(errors_measure("local translation and scale", "distance", translation, b.translation));
        o.measures.push_back(errors_measure("model matrix element", "relative", model, b.matrix));
        o.measures.push_back(errors_measure("skinning matrix element", "relative", skinning, b.matrix));
    } else {
        const check::PoseBounds b = check::quantized_bounds(crowd.set.skeletons[0].depth());
        o.measures.push_back(errors_measure("local rotation", "rad", angle, b.angle));
        o.measures.push_back(errors_measure("joint position, local translation and scale", "x extent", translation, b.translation));
        o.measures.push_back(errors_measure("model matrix element", "x extent", model, b.matrix));
        o.measures.push_back(errors_measure("skinning matrix element", "x extent", skinning, b.matrix));
    }
    return o;
}

Outcome crowd_int64_case(const CaseContext& c) {
    const Crowd crowd = verify_crowd(8, c.quick ? 100 : 300);
    PoseBatch poses[2];
    for (int wide = 0; wide < 2; ++wide) {
        AnimationEngineOptions eo;
        eo.int64_access = wide == 1;
        eo.texel_reads = false;
        AnimationEngine gpu(c.device, eo);
        gpu.upload(crowd.set);
        gpu.sample(crowd.instances, poses[wide]);
    }
    Outcome o;
    o.elements = poses[0].model.size();
    o.measures.push_back(count_measure("model matrices unlike the 32-bit shader's", differing(poses[1].model, poses[0].model)));
    std::size_t local = poses[1].local.size() == poses[0].local.size() ? 0 : poses[0].local.size();
    for (std::size_t j = 0; j < std::min(poses[0].local.size(), poses[1].local.size()); ++j) {
        const Transform &a = poses[0].local[j], &b = poses[1].local[j];
        local += !(a.rotation == b.rotation && a.translation == b.translation && a.scale == b.scale);
    }
    o.measures.push_back(count_measure("local transforms unlike the 32-bit shader's", local));
    return o;
}

// The blended crowd of `crowd --blend` (BlendedCrowd): 3 layers, the first with a joint mask, a
// masked additive layer, an instance whose layers weigh 0 (the rest-pose fallback), then the
// hierarchy; against sample_cpu + blend_cpu + the CPU hierarchy, with crowd --verify's bounds.
Outcome blend_case(const CaseContext& c) {
    CrowdOptions co;
    co.instances = c.quick ? 50 : 200;
    co.clips = 4;
    co.seed = 77;
    const Crowd crowd = generate_crowd(co);
    AnimationEngine e(c.device);
    e.upload(crowd.set);
    BlendedCrowdOptions bo;
    bo.layers = 3;
    bo.additive = true;
    bo.seed = 77;
    bo.masks = true;
    bo.rest_fallback = true;
    BlendedCrowd blended(e, crowd, bo);
    blended.run(crowd);
    const PoseBatch got = blended.gpu_result(), want = blended.cpu_reference(crowd);
    const std::size_t n = want.local.size();
    const double extent = check::crowd_extent(want.model);
    std::vector<double> angle(n), translation(n), model(n);
    for (std::size_t j = 0; j < n; ++j) {
        angle[j] = rotation_angle(got.local[j].rotation, want.local[j].rotation);
        translation[j] = std::max({double(glm::distance(got.local[j].translation, want.local[j].translation)),
                                   double(glm::distance(got.local[j].scale, want.local[j].scale)),
                                   glm::distance(position(got.model[j]), position(want.model[j]))}) / extent;
        model[j] = check::matrix_difference(got.model[j], want.model[j]) / extent;
    }
    Outcome o;
    o.elements = n;
    o.measures.push_back(errors_measure("blended local rotation", "rad", angle, check::pose_bounds.angle));
    o.measures.push_back(errors_measure("blended translation, scale and joint position", "x extent", translation,
                                        check::crowd_bounds.translation));
    o.measures.push_back(errors_measure("model matrix element", "x extent", model, check::crowd_bounds.matrix));
    return o;
}

// LocalToModelJob over sampled local transforms with a root matrix per instance, against the
// hierarchy on the CPU (multiply) of the same local transforms.
Outcome local_to_model_case(const CaseContext& c) {
    const Crowd crowd = verify_crowd(9, c.quick ? 100 : 300);
    AnimationEngine e(c.device);
    e.upload(crowd.set);
    LocalPoses local = e.make_local_poses(crowd.instances);
    ModelPoses model = e.make_model_poses(crowd.instances);
    std::vector<Mat3x4> roots(crowd.instances.size());
    std::mt19937 rng(9);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> u(-10, 10);
    for (Mat3x4& r : roots)
        r = to_mat3x4(Transform{glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng))), glm::vec3(u(rng), u(rng), u(rng))});
    Frame frame(e);
    frame.begin();
    for (const JobResult& r : {frame.add(SampleJob{crowd.instances, &local}), frame.add(LocalToModelJob{&local, roots, &model})})
        if (!r) throw std::runtime_error(r.message);
    frame.run();
    std::vector<Mat3x4> want(local.joints());
    cpu_local_to_model(crowd.set, crowd.instances, local.first_joint(), local.transforms(), roots, want);
    std::vector<double> err(want.size());
    for (std::size_t j = 0; j < want.size(); ++j) err[j] = check::relative_matrix_error(model.matrices()[j], want[j]);
    Outcome o;
    o.elements = err.size();
    o.measures.push_back(errors_measure("model matrix element", "relative", err, check::pose_bounds.matrix));
    return o;
}

// ----- the skin cache -----------------------------------------------------------------------------

// The candy wrapper (generate_twist_cylinder) with three morph targets: target 0 moves positions,
// normals and tangents, target 1 positions only, target 2 positions and normals.
TwistCylinder morphed_twist() {
    TwistCylinder t = generate_twist_cylinder();
    const std::size_t n = t.mesh.vertex_count();
    for (std::size_t k = 0; k < 3; ++k) {
        MorphTarget target;
        for (std::size_t v = 0; v < n; ++v) {
            const float s = float(v) * 0.37f + float(k);
            target.positions.push_back(0.05f * glm::vec3(std::sin(s), std::cos(1.3f * s), std::sin(0.7f * s)));
            if (k != 1) target.normals.push_back(0.3f * glm::vec3(std::cos(s), std::sin(2.1f * s), std::cos(0.4f * s)));
            if (k == 0) target.tangents.push_back(0.3f * glm::vec3(std::sin(1.7f * s), std::cos(s), std::sin(s)));
        }
        t.mesh.targets.push_back(std::move(target));
    }
    t.mesh.default_weights = {0.3f, 0.6f, 0.1f};
    return t;
}

// SkinMeshJob vs skin_cpu on the same skinning matrices (sample_cpu's, at twist angles from 0 to
// 170°) and per-instance morph weights in [-0.5, 1.5]; `skinned` false: morph only.
Outcome skin_case(const CaseContext& c, SkinningMethod method, bool skinned) {
    TwistCylinder twist = morphed_twist();
    if (!skinned) {
        twist.mesh.skinned = false;
        twist.mesh.joints.clear();
        twist.mesh.weights.clear();
    }
    const AnimationSet set{{twist.skeleton}, {twist.clip}};
    const std::size_t instances = c.quick ? 8 : 32;
    std::vector<Instance> layout(instances);
    for (std::size_t i = 0; i < instances; ++i)
        layout[i] = Instance{0, 0, 2.0f * float(i) / float(instances - 1), WrapMode::clamp};
    const PoseBatch pose = sample_cpu(set, layout);
    AnimationEngine e(c.device);
    e.upload(set);
    const ResidentMesh resident = e.upload_mesh(twist.mesh);
    ModelPoses skinning = e.make_model_poses(layout);
    if (skinning.matrices().size() != pose.skinning.size()) throw std::runtime_error("pose layouts differ");
    std::copy(pose.skinning.begin(), pose.skinning.end(), skinning.matrices().begin());
    const std::size_t targets = twist.mesh.targets.size(), n = twist.mesh.vertex_count();
    std::vector<float> weights(instances * targets);
    for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = -0.5f + 2.0f * float((i * 7919) % 1000) / 999.0f;
    SkinnedVertices out = e.make_skinned_vertices(n * instances);
    Frame frame(e);
    frame.begin();
    const JobResult r = frame.add(SkinMeshJob{&resident, skinned ? &skinning : nullptr, 0, instances, weights, method, &out});
    if (!r) throw std::runtime_error(r.message);
    frame.run();
    std::vector<double> positions, directions;
    std::size_t fallbacks = 0, wrong_w = 0;
    for (std::size_t i = 0; i < instances; ++i) {
        std::vector<SkinnedVertex> want(n);
        const auto m = std::span<const Mat3x4>(pose.skinning).subspan(pose.first_joint[i], twist.skeleton.joint_count());
        fallbacks += skin_cpu(twist.mesh, m, std::span<const float>(weights).subspan(i * targets, targets), method, want).rigid_fallbacks;
        const double extent = check::vertex_extent(want);
        for (std::size_t v = 0; v < n; ++v) {
            const SkinnedVertex& g = out.vertices()[i * n + v];
            positions.push_back(glm::distance(glm::dvec3(g.position), glm::dvec3(want[v].position)) / extent);
            directions.push_back(std::max(check::direction_error(glm::dvec3(g.normal), glm::dvec3(want[v].normal)),
                                          check::direction_error(glm::dvec3(g.tangent), glm::dvec3(want[v].tangent))));
            wrong_w += g.position.w != 1.0f || g.normal.w != 0.0f || g.tangent.w != want[v].tangent.w;
        }
    }
    Outcome o;
    o.elements = positions.size();
    o.measures.push_back(errors_measure("position, relative to the extent", "relative", positions, check::skin_bounds.position));
    o.measures.push_back(errors_measure("normal and tangent direction", "rad", directions, check::skin_bounds.direction));
    const std::size_t gpu_fallbacks = out.rigid_fallbacks();
    o.measures.push_back(count_measure("w components unlike skin_cpu's, and rigid-fallback count difference",
                                       wrong_w + (gpu_fallbacks > fallbacks ? gpu_fallbacks - fallbacks : fallbacks - gpu_fallbacks)));
    return o;
}

void add_anim_cases(std::vector<Case>& cases) {
    const std::string crowd = "the default crowd (seed 7; quick 100, full 300 instances x 64 joints, inverse binds, random times "
                              "before, in and after the clips, clamped and looping) by sample(), against sample_cpu (the float "
                              "CPU reference, itself within 3.5e-7 rad of float64)";
    for (bool grid : {true, false})
        for (bool quantized : {false, true})
            cases.push_back({std::string("anim.crowd.") + (grid ? "grid" : "general") + (quantized ? ".quantized" : ".float"),
                             std::string(grid ? "grid path" : "general path (grid_fast_path off)") +
                                 (quantized ? ", 48-bit rotation and 16-bit translation/scale keys (bounds: the float ones plus "
                                              "the quantization bounds of src/anim/quantize.hpp), "
                                            : ", float keys, ") +
                                 crowd,
                             {}, [grid, quantized](const CaseContext& c) { return crowd_case(c, grid, quantized); }});
    for (bool grid : {true, false})
        cases.push_back({std::string("anim.crowd.") + (grid ? "grid" : "general") + ".compact",
                         std::string(grid ? "grid path" : "general path (grid_fast_path off)") +
                             ", compact keys (BuildOptions::compress, 0.01 cm at 3 cm), the default crowd (seed 7; quick 100, full "
                             "300 instances x 64 joints, inverse binds, random times), against sample_cpu of anim::decode (what "
                             "the set holds) with the float bounds",
                         {}, [grid](const CaseContext& c) { return crowd_case(c, grid, false, true); }});
    cases.push_back({"anim.crowd.grid.int64-access",
                     "grid path with the 64-bit buffer-access shader (shaderInt64) against the 32-bit one, storage-buffer reads: bit for bit",
                     {Feature::shader_int64}, crowd_int64_case});
    cases.push_back({"anim.blend.masks-additive",
                     "sample, BlendJob and local-to-model on a crowd (seed 77; quick 50, full 200 instances): 3 layers (the first "
                     "with a joint mask), a masked additive layer, an instance whose layers weigh 0 (rest-pose fallback), against "
                     "sample_cpu + blend_cpu + the CPU hierarchy",
                     {}, blend_case});
    cases.push_back({"anim.local-to-model", "LocalToModelJob with a root matrix per instance over sampled local transforms, "
                                            "against the CPU hierarchy (multiply) of the same transforms",
                     {}, local_to_model_case});
    const std::string skin = "the candy wrapper (generate_twist_cylinder, twist 0 to 170 degrees) with 3 morph targets, per-instance "
                             "weights in [-0.5, 1.5], SkinMeshJob against skin_cpu on the same matrices";
    cases.push_back({"anim.skin.lbs", "linear blend skinning: " + skin, {},
                     [](const CaseContext& c) { return skin_case(c, SkinningMethod::lbs, true); }});
    cases.push_back({"anim.skin.dqs", "dual-quaternion skinning: " + skin, {},
                     [](const CaseContext& c) { return skin_case(c, SkinningMethod::dqs, true); }});
    cases.push_back({"anim.skin.morph", "morph targets only (the mesh unskinned): " + skin, {},
                     [](const CaseContext& c) { return skin_case(c, SkinningMethod::lbs, false); }});
}

}  // namespace

const std::vector<Case>& all_cases() {
    static const std::vector<Case> cases = [] {
        std::vector<Case> v;
        add_batch_cases(v);
        add_anim_cases(v);
        return v;
    }();
    return cases;
}

}  // namespace quatvk::tools::verify
