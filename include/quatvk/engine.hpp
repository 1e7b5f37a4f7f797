// quatvk GPU batch engine: bulk rotation operations in GLSL compute shaders on Vulkan.
//
// Every operation has a twin in the CPU reference library (rotation.hpp) and is checked against
// it and against float64 by tests/gpu (compare.hpp measures the difference). Quaternions are
// glm::quat, x,y,z,w in memory, which is also the vec4 each shader reads: the engine copies the
// caller's arrays into GPU buffers (mapped in place on lavapipe and integrated GPUs), runs one
// shader per operation, and copies the results back.
//
//   quatvk::Engine gpu;                                  // picks a device, builds all pipelines
//   gpu.interpolate(quatvk::GpuMode::slerp, a, b, t, out);   // the one-call convenience
//   gpu.run(quatvk::ComposeJob{a, b, out});              // any job, blocking
//   gpu.submit(quatvk::RotateJob{q, p, out}); ...other work...; gpu.wait();   // or asynchronous
//   auto m = gpu.map_interpolate(n); /* fill m.a, m.b, m.t */ gpu.run(quatvk::MappedInterpolateJob{mode});
//                                                        // zero-copy: read m.out in place
//
// Speed on lavapipe (2 cores, N = 4e6, bench_batch): a whole slerp call is bounded by the CPU
// time of the shader (lavapipe runs it on the same two cores) plus the host copies, 52 bytes per
// element; map_interpolate removes the copies. See bench/bench_batch.cpp for the measurements.
//
// Any N from 0 up: the engine splits a batch into dispatches of at most 65535 workgroups and into
// chunks whose buffers stay within maxStorageBufferRange, and streams chunks through a fixed set of
// reused buffers, so a batch larger than device memory works. A call never creates a pipeline,
// a descriptor pool, or waits for the whole device. An Engine is used by one thread at a time.
//
// Vulkan headers are not needed to use this header (the engine is a pimpl). The engine's buffers
// as VkBuffer ranges, and recording into the caller's command buffer: quatvk/vulkan.hpp.
#pragma once

#include <quatvk/device.hpp>
#include <quatvk/job.hpp>
#include <quatvk/rotation.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace quatvk {

// ---------------------------------------------------------------------------------------------
// Interpolation modes on the GPU. Names as the CPU library and the command line spell them:
// lerp, nlerp, slerp, slerp-fast, slerp-trig, matrix-power (parse also accepts '_').
// ---------------------------------------------------------------------------------------------
// Measured worst error vs float64 on lavapipe, random unit pairs, t in [0,1] (tests/gpu):
enum class GpuMode {
    lerp,          // (1−t)·a + t·b on raw components: no shortest path, not unit length.
                   // 1.2e-7 absolute per component (an angle is meaningless where it cancels)
    nlerp,         // shortest-path lerp of the normalized inputs, normalized. 2.9e-7 rad from
                   // float64 nlerp (it is not slerp: up to 0.14 rad from it at 180°)
    slerp,         // shortest-path slerp, polynomial (Eberly 2011) after a half-angle reduction:
                   // only mul/add/sqrt, so the same error on any conformant driver. The default.
                   // 3.1e-7 rad (5.3e-7 for t in [−1,2])
    slerp_fast,    // the same polynomial without the half-angle reduction. 1.7e-5 rad
    slerp_trig,    // textbook slerp with the driver's acos and sin. 2.0e-5 rad on lavapipe
                   // (its acos is off by 1.6e-4); the Vulkan spec allows far worse elsewhere
    matrix_power   // R1·(R1⁻¹R2)^t: the rotation-matrix twin of slerp, computed with slerp's
                   // math (same results, 3.1e-7 rad from float64 matrix_power)
};
std::string_view gpu_mode_name(GpuMode mode);
GpuMode parse_gpu_mode(std::string_view name);  // throws InvalidInput listing the known names
std::span<const GpuMode> gpu_modes();
// The CPU library's mode with the same mathematics (slerp_fast/slerp_trig → slerp).
InterpMode cpu_mode(GpuMode mode);

// The operations of a batch, for tolerances and the command line.
enum class GpuOp { interpolate, compose, rotate, to_matrix, normalize };
std::string_view gpu_op_name(GpuOp op);
GpuOp parse_gpu_op(std::string_view name);  // "interpolate", "compose", "rotate", "to-matrix", "normalize"

// Documented tolerance against a float64 computation of the same float inputs, measured on
// lavapipe over random unit inputs with t in [0,1] (docs/accuracy.md): radians of rotation angle
// for quaternion results (compare()), absolute units for points (|p| ≤ √3) and matrix entries;
// for lerp the absolute component error (compare_components()). A result farther than this is a
// bug. Against the CPU library in float the allowance is twice this (the CPU has its own error).
double gpu_tolerance(GpuOp op, GpuMode mode = GpuMode::slerp);

// ---------------------------------------------------------------------------------------------
// Batch results that are not quaternions
// ---------------------------------------------------------------------------------------------
// to_matrix writes the rigid transform [R | T] as a Mat3x4 (rotation.hpp): row r = (R row r, T[r]).

// Per-element state of a batch's inputs: normalize's status, and what interpolate, compose,
// rotate and to_matrix report where asked (their optional `status` span).
enum class InputStatus : std::uint8_t {
    ok = 0,
    zero = 1,        // a quaternion input has every component below FLT_MIN (1.2e-38) in magnitude
    not_finite = 2   // an input (quaternion, t, point or translation) has a NaN or infinite component
};
using NormalizeStatus = InputStatus;

// The batch engine's test of one input, the shaders' own (shaders/input_check.h): a quaternion
// is zero when every component is below FLT_MIN in magnitude, not_finite when one is NaN or
// infinite; a vector (t, a point or a translation; pad unused components with 0) is ok or
// not_finite.
InputStatus input_status(const glm::quat& q);
InputStatus input_status(const glm::vec4& v);

// ---------------------------------------------------------------------------------------------
// Batch jobs: plain structs, checked by validate() and run by an Engine (run, or submit + wait)
// ---------------------------------------------------------------------------------------------
// Every job takes equal-length spans and writes out[i] for every i. Invalid inputs (zero or
// non-finite quaternions, non-finite t, points or translations) give each job's documented output;
// with EngineOptions::check_inputs they are counted in the same dispatch (last_invalid()). Where a
// `status` span (n elements) is given, status[i] says which elements they were (not_finite wins
// over zero), and last_invalid() counts them: with the check, all ok when the dispatch counted
// none, else set on the host from the first invalid index on; without it, set on the host for
// every element. The host uses the shaders' own test (input_status above), once the batch is done.

// An operand: one value per element (a span, or anything a span is made from), or one value for
// every element (a constant, passed to the shader instead of streamed).
template <class T> class Operand {
public:
    Operand() = default;
    Operand(const T& constant) : constant_(constant), is_constant_(true) {}
    template <class Range>
        requires std::is_convertible_v<Range&&, std::span<const T>>
    Operand(Range&& values) : values_(std::forward<Range>(values)) {}

    bool is_constant() const { return is_constant_; }
    const T& constant() const { return constant_; }        // when is_constant()
    std::span<const T> values() const { return values_; }  // when not

private:
    std::span<const T> values_;
    T constant_{};
    bool is_constant_ = false;
};

// out[i] = mode(a[i], b[i], t[i]); slerp/nlerp/matrix_power normalize a and b first and take the
// shortest path (b → −b when a·b < 0). Any t works; outside [0,1] they extrapolate. b = −a is the
// same rotation: the result is a. An element whose a or b is zero (every component below
// FLT_MIN) or non-finite, or whose t is not finite, gets the identity (counted, see above; the
// CPU library throws). A constant t that is not finite is refused.
struct InterpolateJob {
    GpuMode mode = GpuMode::slerp;
    std::span<const glm::quat> a, b;
    Operand<float> t;
    std::span<glm::quat> out;
    std::span<InputStatus> status = {};
    JobResult validate() const;
};
// out[i] = left[i] ⊗ right[i] (Hamilton product, as quatvk::hamilton); no normalization. Either
// operand (not both) may be a constant. Zero or non-finite operands: the identity, counted as
// above (a constant one is refused).
struct ComposeJob {
    Operand<glm::quat> left, right;
    std::span<glm::quat> out;
    std::span<InputStatus> status = {};
    JobResult validate() const;
};
// out[i] = rotate(q[i], p[i]) for unit q (as quatvk::rotate: p + 2w(v×p) + 2v×(v×p)). A zero or
// non-finite q, or a non-finite p: (0, 0, 0), counted as above.
struct RotateJob {
    std::span<const glm::quat> q;
    std::span<const glm::vec3> p;
    std::span<glm::vec3> out;
    std::span<InputStatus> status = {};
    JobResult validate() const;
};
// out[i] = [R(q[i]) | T[i]] with q normalized first (as quatvk::matrix_from_quat); an empty
// translation span means T = 0. A zero or non-finite q or translation: [I | 0], counted as above.
struct ToMatrixJob {
    std::span<const glm::quat> q;
    std::span<const glm::vec3> translation;
    std::span<Mat3x4> out;
    std::span<InputStatus> status = {};
    JobResult validate() const;
};
// out[i] = q[i]/|q[i]| and status[i] = ok, or identity and zero/not_finite (status required).
struct NormalizeJob {
    std::span<const glm::quat> q;
    std::span<glm::quat> out;
    std::span<NormalizeStatus> status;
    JobResult validate() const;
};
// interpolate over the engine's own mapped buffers (Engine::map_interpolate): no copy in or out
// where memory is unified. Same shaders and results as InterpolateJob.
struct MappedInterpolateJob {
    GpuMode mode = GpuMode::slerp;
    JobResult validate() const { return {}; }
};
using BatchJob = std::variant<InterpolateJob, ComposeJob, RotateJob, ToMatrixJob, NormalizeJob, MappedInterpolateJob>;

// ---------------------------------------------------------------------------------------------
// The engine
// ---------------------------------------------------------------------------------------------
struct EngineOptions {
    ContextOptions context;  // for an engine that makes its own device (ignored with a Device)
    // Splitting limits; 0 = what the device allows. Tests set them small to exercise splitting
    // and streaming without gigabytes.
    std::size_t max_elements_per_dispatch = 0;  // default: 65535 workgroups × 64
    std::size_t max_elements_per_chunk = 0;     // elements per buffer set; default: 2^19, and
                                                // never more than maxStorageBufferRange allows
    std::size_t chunks_in_flight = 2;           // buffer sets used round-robin (≥ 1)
    // interpolate: shaders with 64-bit buffer accesses where the device has shaderInt64 (same
    // results; faster on lavapipe, where each access costs per component). false: 32-bit ones.
    bool int64_access = true;
    // interpolate: inputs read through uniform texel buffers where the device supports them
    // (same bits, same results; on lavapipe a texel fetch gathers the lanes where a storage-buffer
    // read loops over them). Chunks then stay within maxTexelBufferElements. false: storage buffers.
    bool texel_reads = true;
    // interpolate, compose, rotate and to-matrix check every element's inputs in the same dispatch
    // and count the invalid ones (last_invalid()). Off by default: on lavapipe the count's atomics
    // measured over the 5 % of a call a default may cost (docs/speed.md). The quatvk CLI always turns it on. Off, an invalid element's output is
    // still the documented one (identity, (0,0,0), [I | 0]) but nothing counts it, unless the
    // call is given a status span (then the host tests every element).
    bool check_inputs = false;
};

// Time of the last completed batch.
struct BatchTiming {
    std::size_t elements = 0;
    double call_seconds = 0;      // run/submit start to the end of wait(), host clock: copies included
    double dispatch_seconds = 0;  // sum of device timestamps around the dispatches
    std::size_t chunks = 0;
    std::size_t dispatches = 0;
};

class Engine {
public:
    explicit Engine(const EngineOptions& options = {});  // on a device of its own
    explicit Engine(const Device& device, const EngineOptions& options = {});  // on a shared one
    ~Engine();
    Engine(Engine&&) noexcept;
    Engine& operator=(Engine&&) noexcept;

    const DeviceInfo& device() const;
    Device shared_device() const;  // the device it runs on (a handle: shares ownership)
    // Vulkan reported the device lost (Device::lost()): every call now throws; make a new Device.
    // A call that merely timed out (ContextOptions::wait_timeout_seconds) leaves this false.
    bool device_lost() const;
    bool validation_enabled() const;
    bool unified_memory() const;  // buffers written in place (no staging)

    // Runs a batch job (below) to the end: validate(), then the inputs streamed through the
    // engine's chunk buffers (chunks_in_flight sets in flight), the outputs written. Throws
    // InvalidInput with validate()'s message. A job started by submit() is finished first.
    void run(const BatchJob& job);
    // Starts it and returns once all of it is submitted (a batch of more than chunks_in_flight
    // chunks waits for the first chunks to free their buffers); the spans must stay valid and
    // untouched until wait(), which finishes it (outputs and status written). A new submit or
    // run first finishes the job before it.
    void submit(const BatchJob& job);
    void wait();   // no-op when nothing is pending; rethrows a device error of the batch
    bool ready();  // after submit(): whether it has finished (then as wait()), without waiting
    bool pending() const;

    // The one-call convenience kept for the command line, the README and tests:
    // run(InterpolateJob{mode, a, b, t, out, status}).
    void interpolate(GpuMode mode, std::span<const glm::quat> a, std::span<const glm::quat> b,
                     Operand<float> t, std::span<glm::quat> out, std::span<InputStatus> status = {});

    // Zero-copy interpolation: the engine's own buffers for n pairs, mapped, which the caller
    // fills in place (a, b, t) and reads in place (out) — no copy in or out where memory is
    // unified (lavapipe, integrated GPUs); on a discrete GPU the spans are staging memory and the
    // engine copies on the device. map_interpolate first finishes any pending batch; the spans
    // stay valid until the next map_interpolate() or the engine's end (contents are kept while n
    // does not grow), and must not be touched between submit(MappedInterpolateJob) and wait().
    // The buffers are one allocation each (16·n bytes for a, b, out): n is bounded by device
    // memory (quatvk::Error when it does not fit).
    struct MappedInterpolate {
        std::span<glm::quat> a, b;
        std::span<float> t;
        std::span<glm::quat> out;
    };
    // run(MappedInterpolateJob{mode}) or submit(...) then interpolates them in place.
    MappedInterpolate map_interpolate(std::size_t n);

    BatchTiming last_timing() const;

    // Elements of the last finished batch whose inputs were zero, NaN or infinite (see each
    // operation): how many, and the first (smallest) index. Not reported for work recorded into
    // the caller's command buffer (quatvk/vulkan.hpp). normalize reports per element instead.
    struct InvalidElements {
        std::size_t count = 0;
        std::size_t first = 0;  // meaningful when count > 0
    };
    InvalidElements last_invalid() const;

    struct Impl;

private:
    friend struct ::quatvk::detail::ImplAccess;
    std::unique_ptr<Impl> impl_;
};

}  // namespace quatvk
