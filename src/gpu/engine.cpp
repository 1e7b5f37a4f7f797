// The GPU batch engine: one pipeline per operation (and per interpolation mode), created when the
// engine is; each batch is cut into chunks that stream round-robin through `chunks_in_flight`
// sets of reused buffers, and each chunk into dispatches of at most 65535 workgroups.
#include <quatvk/engine.hpp>

#include "gpu/batch_recording.hpp"
#include "gpu/compute.hpp"
#include "gpu/impl_access.hpp"

#include <quatvk_shaders.hpp>

#include "shared.h"  // shaders/shared.h: what C++ and the shaders agree on

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace quatvk {

namespace {

constexpr std::uint32_t kLocalSize = QUATVK_BATCH_LOCAL_SIZE;
// 2^19 elements per buffer set: measured as fast as 2^18..2^21 on lavapipe (bench_batch,
// within noise), 27 MiB per set for interpolate, so two sets in flight stay small.
constexpr std::size_t kDefaultChunk = std::size_t(1) << 19;
constexpr std::array<GpuMode, 6> kModes = {GpuMode::lerp,       GpuMode::nlerp,      GpuMode::slerp,
                                           GpuMode::slerp_fast, GpuMode::slerp_trig, GpuMode::matrix_power};

using Push = shader::BatchPush;
// The mode numbers the shaders specialize on are GpuMode's values.
static_assert(static_cast<std::uint32_t>(GpuMode::lerp) == QUATVK_MODE_LERP &&
              static_cast<std::uint32_t>(GpuMode::nlerp) == QUATVK_MODE_NLERP &&
              static_cast<std::uint32_t>(GpuMode::slerp) == QUATVK_MODE_SLERP &&
              static_cast<std::uint32_t>(GpuMode::slerp_fast) == QUATVK_MODE_SLERP_FAST &&
              static_cast<std::uint32_t>(GpuMode::slerp_trig) == QUATVK_MODE_SLERP_TRIG &&
              static_cast<std::uint32_t>(GpuMode::matrix_power) == QUATVK_MODE_MATRIX_POWER);
static_assert(static_cast<std::uint32_t>(NormalizeStatus::ok) == QUATVK_STATUS_OK &&
              static_cast<std::uint32_t>(NormalizeStatus::zero) == QUATVK_STATUS_ZERO &&
              static_cast<std::uint32_t>(NormalizeStatus::not_finite) == QUATVK_STATUS_NOT_FINITE);

// Specialization constants of interpolate.glsl for a mode, with or without extrapolation code.
gpu::Specialization interpolate_specialization(GpuMode mode, bool extrapolate, bool check) {
    return gpu::Specialization{}
        .set(QUATVK_SPEC_MODE, static_cast<std::uint32_t>(mode))
        .set(QUATVK_SPEC_EXTRAPOLATE, extrapolate ? 1u : 0u)
        .set(QUATVK_SPEC_CHECK_INPUTS, check ? 1u : 0u);
}
// The other checked shaders have CHECK_INPUTS alone (ids 0 and 1 are not theirs: ignored).
gpu::Specialization check_specialization(bool check) {
    return gpu::Specialization{}.set(QUATVK_SPEC_CHECK_INPUTS, check ? 1u : 0u);
}

// The invalid-element counter a chunk's dispatches share: (count, first index in the chunk).
constexpr std::size_t kCounterBytes = 256;  // one per chunk, at offsets any device can bind
constexpr std::size_t kDeviceChunks = 64;   // chunks one record_batch call records (2^27+ elements)
void reset_counter(void* at) {
    auto* c = static_cast<std::uint32_t*>(at);
    c[0] = 0;
    c[1] = 0xFFFFFFFFu;
}


// One binding of a job: where its elements come from (input) or go to (output).
struct Stream {
    enum class Kind { input, output, unused } kind = Kind::unused;
    std::size_t gpu_stride = 16;  // bytes per element in the GPU buffer
    std::function<void(void* gpu, std::size_t first, std::size_t count)> pack;          // input
    std::function<void(const void* gpu, std::size_t first, std::size_t count)> unpack;  // output
};

template <class T> Stream input_copy(std::span<const T> src) {
    Stream s;
    s.kind = Stream::Kind::input;
    s.gpu_stride = sizeof(T);
    s.pack = [src](void* gpu, std::size_t first, std::size_t count) {
        std::memcpy(gpu, src.data() + first, count * sizeof(T));
    };
    return s;
}
template <class T> Stream output_copy(std::span<T> dst) {
    Stream s;
    s.kind = Stream::Kind::output;
    s.gpu_stride = sizeof(T);
    s.unpack = [dst](const void* gpu, std::size_t first, std::size_t count) {
        std::memcpy(dst.data() + first, gpu, count * sizeof(T));
    };
    return s;
}
Stream input_vec3(std::span<const glm::vec3> src) {  // vec3 → vec4 for 16-byte loads
    Stream s;
    s.kind = Stream::Kind::input;
    s.gpu_stride = 16;
    s.pack = [src](void* gpu, std::size_t first, std::size_t count) {
        auto* d = static_cast<float*>(gpu);
        const glm::vec3* p = src.data() + first;
        for (std::size_t i = 0; i < count; ++i) {
            d[4 * i + 0] = p[i].x;
            d[4 * i + 1] = p[i].y;
            d[4 * i + 2] = p[i].z;
            d[4 * i + 3] = 0.0f;
        }
    };
    return s;
}
Stream output_vec3(std::span<glm::vec3> dst) {
    Stream s;
    s.kind = Stream::Kind::output;
    s.gpu_stride = 16;
    s.unpack = [dst](const void* gpu, std::size_t first, std::size_t count) {
        const auto* g = static_cast<const float*>(gpu);
        glm::vec3* p = dst.data() + first;
        for (std::size_t i = 0; i < count; ++i) p[i] = glm::vec3(g[4 * i], g[4 * i + 1], g[4 * i + 2]);
    };
    return s;
}
Stream output_status(std::span<NormalizeStatus> dst) {
    Stream s;
    s.kind = Stream::Kind::output;
    s.gpu_stride = 4;
    s.unpack = [dst](const void* gpu, std::size_t first, std::size_t count) {
        const auto* g = static_cast<const std::uint32_t*>(gpu);
        NormalizeStatus* p = dst.data() + first;
        for (std::size_t i = 0; i < count; ++i) p[i] = static_cast<NormalizeStatus>(g[i]);
    };
    return s;
}
Stream unused() { return Stream{}; }

// The texel format of an input stream: a quaternion (16 bytes) or a float (4), read as raw bits.
VkFormat texel_format(std::size_t stride) { return stride == 4 ? VK_FORMAT_R32_UINT : VK_FORMAT_R32G32B32A32_UINT; }

// A job's streams, at most four (interpolate: a, b, t, out), kept inline: building a job
// allocates nothing (the std::functions' captures are one span, within their small buffer).
class Streams {
public:
    Streams() = default;
    Streams(std::initializer_list<Stream> list) {
        if (list.size() > items_.size()) throw Error("GPU engine: a job with more than four streams");
        for (const Stream& s : list) items_[count_++] = s;
    }
    std::size_t size() const { return count_; }
    const Stream& operator[](std::size_t i) const { return items_[i]; }
    const Stream* begin() const { return items_.data(); }
    const Stream* end() const { return items_.data() + count_; }

private:
    std::array<Stream, 4> items_;
    std::size_t count_ = 0;
};


// The shaders' input test (shaders/input_check.h), compiled here with GLM's vector functions.
namespace input_check {
using glm::abs, glm::all, glm::any, glm::floatBitsToUint, glm::greaterThanEqual, glm::notEqual, glm::uvec4, glm::vec4;
#include "input_check.h"
}  // namespace input_check

// An element's status from its inputs': not_finite over zero over ok.
InputStatus worst(InputStatus a, InputStatus b) { return std::max(a, b); }

// A constant operand is checked once on the host (per element it would mark every element).
}  // namespace

// ---------------------------------------------------------------------------------------------
// Names
// ---------------------------------------------------------------------------------------------
std::string_view gpu_mode_name(GpuMode mode) {
    switch (mode) {
        case GpuMode::lerp: return "lerp";
        case GpuMode::nlerp: return "nlerp";
        case GpuMode::slerp: return "slerp";
        case GpuMode::slerp_fast: return "slerp-fast";
        case GpuMode::slerp_trig: return "slerp-trig";
        case GpuMode::matrix_power: return "matrix-power";
    }
    return "?";
}

GpuMode parse_gpu_mode(std::string_view name) {
    std::string dashed(name);
    for (char& c : dashed)
        if (c == '_') c = '-';  // accept the enum spelling (matrix_power) too
    std::string known;
    for (GpuMode m : kModes) {
        if (gpu_mode_name(m) == dashed) return m;
        known += (known.empty() ? "" : ", ") + std::string(gpu_mode_name(m));
    }
    throw InvalidInput("unknown GPU interpolation mode '" + std::string(name) + "' (known: " + known + ")");
}

std::span<const GpuMode> gpu_modes() { return kModes; }

InterpMode cpu_mode(GpuMode mode) {
    switch (mode) {
        case GpuMode::lerp: return InterpMode::lerp;
        case GpuMode::nlerp: return InterpMode::nlerp;
        case GpuMode::matrix_power: return InterpMode::matrix_power;
        default: return InterpMode::slerp;
    }
}

std::string_view gpu_op_name(GpuOp op) {
    switch (op) {
        case GpuOp::interpolate: return "interpolate";
        case GpuOp::compose: return "compose";
        case GpuOp::rotate: return "rotate";
        case GpuOp::to_matrix: return "to-matrix";
        case GpuOp::normalize: return "normalize";
    }
    return "?";
}

GpuOp parse_gpu_op(std::string_view name) {
    for (GpuOp op : {GpuOp::interpolate, GpuOp::compose, GpuOp::rotate, GpuOp::to_matrix, GpuOp::normalize})
        if (gpu_op_name(op) == name) return op;
    throw InvalidInput("unknown batch operation '" + std::string(name) +
                       "' (known: interpolate, compose, rotate, to-matrix, normalize)");
}

double gpu_tolerance(GpuOp op, GpuMode mode) {
    // The measured maxima against float64 over random unit inputs with t in [0,1] (tests/gpu,
    // seeds there; `quatvk batch --verify`; docs/accuracy.md), rounded up with margin.
    switch (op) {
        case GpuOp::interpolate:
            switch (mode) {
                case GpuMode::lerp: return 2.4e-7;  // absolute component error (compare_components)
                case GpuMode::nlerp: return 5e-7;
                case GpuMode::slerp: return 5e-7;
                case GpuMode::slerp_fast: return 3e-5;
                case GpuMode::slerp_trig: return 5e-5;  // lavapipe's acos; other drivers may differ
                case GpuMode::matrix_power: return 5e-7;
            }
            return 5e-7;
        case GpuOp::compose: return 5e-7;
        case GpuOp::rotate: return 1e-6;
        case GpuOp::to_matrix: return 1e-6;
        case GpuOp::normalize: return 3e-7;
    }
    return 5e-7;
}

// ---------------------------------------------------------------------------------------------
// Engine
// ---------------------------------------------------------------------------------------------
struct Engine::Impl {
    struct Job {
        const gpu::ComputePipeline* pipeline = nullptr;
        // A faster pipeline for chunks where unit_interval(first, count) says every t is in [0,1].
        const gpu::ComputePipeline* pipeline_unit_t = nullptr;
        std::function<bool(std::size_t first, std::size_t count)> unit_interval;
        Streams streams;
        bool counted = true;  // the shader has the invalid-element counter (all but normalize)
        // Where the caller asked for per-element status: the span, and the test of element i's
        // inputs (run on the host from the first invalid element on, only when some were counted).
        std::span<InputStatus> status;
        std::function<InputStatus(std::size_t)> classify;
        Push push{};
        std::size_t n = 0;
    };
    struct Slot {
        explicit Slot(gpu::Context& c) : counter(c) {}
        gpu::Buffer counter;  // kCounterBytes: this chunk's invalid elements
        std::vector<gpu::Buffer> buffers;
        std::unique_ptr<gpu::Commands> commands;
        std::size_t first = 0, count = 0;
    };

    EngineOptions options;
    std::shared_ptr<gpu::Context> context;  // shared with other engines on the same Device
    gpu::Context& ctx;
    // The device's cached pipelines (gpu::Context::pipeline), looked up once here.
    std::vector<gpu::ComputePipeline*> interpolate;         // index = GpuMode
    std::vector<gpu::ComputePipeline*> interpolate_unit_t;  // t known in [0,1]
    gpu::ComputePipeline *compose = nullptr, *rotate = nullptr, *to_matrix = nullptr, *normalize = nullptr;
    gpu::Buffer placeholder;  // bound where a shader has a binding it does not read
    std::vector<Slot> slots;
    // Slot indices, oldest first; at most slots.size() (reserved): a vector, since a deque's
    // push_back/pop_front cycle allocates a node every 64 calls.
    std::vector<std::size_t> in_flight;
    std::vector<gpu::Buffer::Range> ranges_scratch;  // launch()'s bindings, kept: no allocation per call
    bool texels = false;  // interpolate reads a, b, t through texel buffers
    std::size_t next_slot = 0;
    Job job;
    bool pending = false;
    std::chrono::steady_clock::time_point started;
    BatchTiming timing, last;
    Engine::InvalidElements invalid, last_invalid;  // of the batch running, and of the last one
    gpu::Buffer mapped_counters;                    // the zero-copy path: one counter per chunk
    std::vector<std::size_t> mapped_firsts;         // first element of each of its chunks
    // Zero-copy interpolation (map_interpolate): buffers a, b, t, out of `mapped_n` elements.
    std::vector<gpu::Buffer> mapped;
    std::unique_ptr<gpu::Commands> mapped_commands;
    std::unique_ptr<gpu::Commands> external_commands;  // recording into the caller's buffers
    // Batch jobs on the caller's buffers (vulkan.hpp record_batch): storage-buffer pipelines without
    // the input count (nothing reads it back), made on first use, and one counter slot per chunk.
    gpu::Buffer device_counters;
    std::vector<gpu::Buffer> borrowed;  // the caller's buffers of the job being recorded
    std::size_t mapped_n = 0;
    bool mapped_in_flight = false;

    Impl(const Device& device, const EngineOptions& o)
        : options(o), context(device.context()), ctx(*context), placeholder(ctx), mapped_counters(ctx),
          device_counters(ctx) {
        // 64-bit buffer accesses where the device allows them (same bits, fewer accesses), and
        // texel-buffer reads where it has them (see EngineOptions::texel_reads).
        const bool wide = o.int64_access && ctx.shader_int64();
        texels = o.texel_reads && ctx.texel_reads();
        static const gpu::ShaderBuilds builds{QUATVK_SHADER(interpolate), QUATVK_SHADER(interpolate64),
                                              QUATVK_SHADER(interpolate_texel), QUATVK_SHADER(interpolate_texel64)};
        const gpu::Shader& interp = builds.pick(texels, wide);
        for (GpuMode m : kModes) interpolate.push_back(&ctx.pipeline(interp, interpolate_specialization(m, true, o.check_inputs)));
        for (GpuMode m : kModes)
            interpolate_unit_t.push_back(&ctx.pipeline(interp, interpolate_specialization(m, false, o.check_inputs)));
        compose = &ctx.pipeline(QUATVK_SHADER(compose), check_specialization(o.check_inputs));
        rotate = &ctx.pipeline(QUATVK_SHADER(rotate), check_specialization(o.check_inputs));
        to_matrix = &ctx.pipeline(QUATVK_SHADER(to_matrix), check_specialization(o.check_inputs));
        normalize = &ctx.pipeline(QUATVK_SHADER(normalize), {});
        placeholder.resize(256);
        for (int b = 0; b < 4; ++b) mapped.emplace_back(ctx);
        mapped_commands = std::make_unique<gpu::Commands>(ctx);
        std::size_t count = std::max<std::size_t>(1, options.chunks_in_flight);
        for (std::size_t i = 0; i < count; ++i) {
            Slot s(ctx);
            s.commands = std::make_unique<gpu::Commands>(ctx);
            slots.push_back(std::move(s));
        }
        in_flight.reserve(count);
    }

    ~Impl() {
        // Never destroy buffers under running work; errors cannot be reported from here.
        for (auto& s : slots) {
            try {
                s.commands->wait();
            } catch (...) {
            }
        }
        try {
            mapped_commands->wait();
        } catch (...) {
        }
    }

    Engine::MappedInterpolate map_interpolate(std::size_t n) {
        finish();
        mapped_commands->wait();  // after a timed-out batch: its work may still use the buffers
        mapped_n = 0;             // a resize that throws leaves nothing mapped
        const std::size_t strides[4] = {16, 16, 4, 16};
        for (int b = 0; b < 4; ++b) mapped[b].resize(std::max<std::size_t>(1, n) * strides[b]);
        mapped_n = n;
        return {{mapped[0].as<glm::quat>(), n}, {mapped[1].as<glm::quat>(), n},
                {mapped[2].as<float>(), n}, {mapped[3].as<glm::quat>(), n}};
    }

    // One command buffer over the mapped buffers: bindings of at most maxStorageBufferRange
    // (offsets a multiple of 1024 elements, so 4 KiB for t: aligned on any device), each split
    // into dispatches; per binding range the lean pipeline where every t is in [0,1].
    void submit_mapped(GpuMode mode) {
        finish();
        started = std::chrono::steady_clock::now();
        timing = BatchTiming{};
        invalid = {};
        timing.elements = mapped_n;
        pending = true;
        if (mapped_n == 0) return;
        try {
            gpu::Commands& cmd = *mapped_commands;
            cmd.begin();
            record_mapped(cmd, mode);
            cmd.download(mapped_counters);
            cmd.download(mapped[3]);
            cmd.submit();
            mapped_in_flight = true;
        } catch (...) {
            abandon();
            throw;
        }
    }

    // The same work into the caller's command buffer; out stays on the device.
    void record_mapped_external(VkCommandBuffer external, GpuMode mode) {
        finish();
        if (mapped_n == 0) return;
        if (!external_commands) external_commands = std::make_unique<gpu::Commands>(ctx);
        external_commands->begin_external(external);
        try {
            record_mapped(*external_commands, mode);
        } catch (...) {
            external_commands->end_external();
            throw;
        }
        external_commands->end_external();
    }

    void record_mapped(gpu::Commands& cmd, GpuMode mode) {
        const std::size_t n = mapped_n;
        std::size_t chunk = ctx.limits().maxStorageBufferRange / 16;
        if (texels) chunk = std::min<std::size_t>(chunk, ctx.limits().maxTexelBufferElements);
        if (options.max_elements_per_chunk) chunk = std::min(chunk, options.max_elements_per_chunk);
        chunk = std::max<std::size_t>(1024, chunk / 1024 * 1024);
        const float* t = mapped[2].as<float>();
        for (int b = 0; b < 3; ++b) cmd.upload(mapped[b]);
        // One invalid-element counter per chunk (their indices are relative to the chunk).
        mapped_firsts.clear();
        for (std::size_t first = 0; first < n; first += chunk) mapped_firsts.push_back(first);
        mapped_counters.resize(mapped_firsts.size() * kCounterBytes);
        for (std::size_t c = 0; c < mapped_firsts.size(); ++c)
            reset_counter(static_cast<char*>(mapped_counters.data()) + c * kCounterBytes);
        cmd.upload(mapped_counters);
        for (std::size_t first = 0; first < n; first += chunk) {
            const std::size_t count = std::min(chunk, n - first);
            bool inside = true;  // NaN is not inside
            for (std::size_t i = first; i < first + count; ++i) inside &= (t[i] >= 0.0f) & (t[i] <= 1.0f);
            const gpu::ComputePipeline& pipeline =
                *(inside ? interpolate_unit_t : interpolate).at(static_cast<std::size_t>(mode));
            std::vector<gpu::Buffer::Range>& ranges = ranges_scratch;
            ranges.clear();
            for (int b = 0; b < 3; ++b) {
                const std::size_t stride = b == 2 ? 4 : 16;
                // Texel views from the chunk's start over a whole chunk (or to the buffer's end):
                // the same few views for every call on these buffers.
                ranges.push_back(texels ? mapped[b].texels(texel_format(stride), first * stride,
                                                           std::min(chunk * stride, mapped[b].size() - first * stride))
                                        : mapped[b].range(first * stride, count * stride));
            }
            ranges.push_back(mapped[3].range(first * 16, count * 16));
            ranges.push_back(mapped_counters.range(first / chunk * kCounterBytes, 8));
            gpu::for_each_dispatch(ctx, count, kLocalSize, options.max_elements_per_dispatch,
                                   [&](std::size_t base, std::size_t m) {
                                       Push p{};
                                       p.flags = QUATVK_FLAG_T_PER_ELEMENT;
                                       p.base = static_cast<std::uint32_t>(base);
                                       p.count = static_cast<std::uint32_t>(m);
                                       dispatch(cmd, pipeline, ranges, p, gpu::group_count(m, kLocalSize));
                                       ++timing.dispatches;
                                   });
            ++timing.chunks;
        }
    }

    std::size_t chunk_elements(const Job& j) const {
        std::size_t stride = 0;
        for (const auto& s : j.streams)
            if (s.kind != Stream::Kind::unused) stride = std::max(stride, s.gpu_stride);
        std::size_t chunk = options.max_elements_per_chunk ? options.max_elements_per_chunk : kDefaultChunk;
        chunk = std::min<std::size_t>(chunk, ctx.limits().maxStorageBufferRange / stride);
        if (j.pipeline && j.pipeline->texel_bindings())
            chunk = std::min<std::size_t>(chunk, ctx.limits().maxTexelBufferElements);
        return std::max<std::size_t>(1, chunk);
    }

    void start(Job&& j) {
        finish();
        job = std::move(j);
        started = std::chrono::steady_clock::now();
        timing = BatchTiming{};
        invalid = {};
        timing.elements = job.n;
        pending = true;
        try {
            const std::size_t chunk = chunk_elements(job);
            for (std::size_t first = 0; first < job.n; first += chunk) {
                std::size_t count = std::min(chunk, job.n - first);
                if (in_flight.size() == slots.size()) complete_oldest();
                launch(first, count);
            }
        } catch (...) {
            abandon();
            throw;
        }
    }

    void count_invalid(const void* counter, std::size_t first) {
        const auto* c = static_cast<const std::uint32_t*>(counter);
        if (c[0] == 0) return;
        invalid.first = invalid.count == 0 ? first + c[1] : std::min(invalid.first, first + c[1]);
        invalid.count += c[0];
    }

    void launch(std::size_t first, std::size_t count) {
        const std::size_t index = next_slot;
        next_slot = (next_slot + 1) % slots.size();
        Slot& slot = slots[index];
        slot.first = first;
        slot.count = count;
        while (slot.buffers.size() < job.streams.size()) slot.buffers.emplace_back(ctx);
        gpu::Commands& cmd = *slot.commands;
        const gpu::ComputePipeline* pipeline = job.pipeline;
        if (job.pipeline_unit_t && job.unit_interval && job.unit_interval(first, count)) pipeline = job.pipeline_unit_t;
        cmd.begin();
        std::vector<gpu::Buffer::Range>& ranges = ranges_scratch;
        ranges.clear();
        for (std::size_t b = 0; b < job.streams.size(); ++b) {
            const Stream& s = job.streams[b];
            const bool texel = (pipeline->texel_bindings() >> b) & 1;
            if (s.kind == Stream::Kind::unused) {
                ranges.push_back(texel ? placeholder.texels(VK_FORMAT_R32_UINT, 0, placeholder.size()) : placeholder.range());
                continue;
            }
            gpu::Buffer& buf = slot.buffers[b];
            buf.resize(count * s.gpu_stride);
            if (s.kind == Stream::Kind::input) {
                s.pack(buf.data(), first, count);
                cmd.upload(buf);
            }
            // A texel binding views the whole buffer: one view per buffer, whatever the count.
            ranges.push_back(texel ? buf.texels(texel_format(s.gpu_stride), 0,
                                                std::min(buf.size(), std::size_t(ctx.limits().maxTexelBufferElements) *
                                                                         s.gpu_stride))
                                   : buf.range(0, count * s.gpu_stride));
        }
        if (job.counted) {
            slot.counter.resize(kCounterBytes);
            reset_counter(slot.counter.data());
            cmd.upload(slot.counter);
            ranges.push_back(slot.counter.range(0, 8));
        }
        gpu::for_each_dispatch(ctx, count, kLocalSize, options.max_elements_per_dispatch,
                               [&](std::size_t base, std::size_t n) {
                                   Push p = job.push;
                                   p.base = static_cast<std::uint32_t>(base);
                                   p.count = static_cast<std::uint32_t>(n);
                                   dispatch(cmd, *pipeline, ranges, p, gpu::group_count(n, kLocalSize));
                                   ++timing.dispatches;
                               });
        for (std::size_t b = 0; b < job.streams.size(); ++b)
            if (job.streams[b].kind == Stream::Kind::output) cmd.download(slot.buffers[b]);
        if (job.counted) cmd.download(slot.counter);
        cmd.submit();
        in_flight.push_back(index);
        ++timing.chunks;
    }

    // A batch shader's streams are its bindings in order (stream i at binding i: the inputs, the
    // output, then the invalid-element counter, QUATVK_BATCH_BINDING_INVALID / _NORMALIZE_STATUS).
    void dispatch(gpu::Commands& cmd, const gpu::ComputePipeline& pipeline,
                  const std::vector<gpu::Buffer::Range>& r, const Push& p, std::uint32_t groups) {
        gpu::Bindings b;
        for (std::uint32_t i = 0; i < r.size(); ++i) b.set(i, r[i]);
        cmd.dispatch(pipeline, b, &p, sizeof p, groups);
    }

    void complete_oldest() {
        std::size_t index = in_flight.front();
        Slot& slot = slots[index];
        slot.commands->wait();
        in_flight.erase(in_flight.begin());
        timing.dispatch_seconds += slot.commands->device_seconds();
        for (std::size_t b = 0; b < job.streams.size(); ++b)
            if (job.streams[b].kind == Stream::Kind::output)
                job.streams[b].unpack(slot.buffers[b].data(), slot.first, slot.count);
        if (job.counted) count_invalid(slot.counter.data(), slot.first);
    }

    void finish() {
        if (!pending) return;
        try {
            while (!in_flight.empty()) complete_oldest();
            if (mapped_in_flight) {
                mapped_in_flight = false;
                mapped_commands->wait();
                timing.dispatch_seconds += mapped_commands->device_seconds();
                for (std::size_t c = 0; c < mapped_firsts.size(); ++c)
                    count_invalid(static_cast<const char*>(mapped_counters.data()) + c * kCounterBytes, mapped_firsts[c]);
            }
        } catch (...) {
            abandon();
            throw;
        }
        pending = false;
        if (!job.status.empty()) {
            std::fill(job.status.begin(), job.status.end(), InputStatus::ok);
            if (!options.check_inputs) {  // nothing counted on the device: the host tests them all
                invalid = {};
                for (std::size_t i = 0; i < job.n; ++i) {
                    job.status[i] = job.classify(i);
                    if (job.status[i] != InputStatus::ok && invalid.count++ == 0) invalid.first = i;
                }
            } else if (invalid.count) {
                for (std::size_t i = invalid.first; i < job.n; ++i) job.status[i] = job.classify(i);
            }
        }
        timing.call_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        last = timing;
        last_invalid = invalid;
        job = Job{};
    }

    // After an error: forget the batch, so the engine stays usable (or destructible) afterwards.
    // Nothing waits here: a submission that has not finished (a timeout) stays pending in its
    // Commands, whose begin() and destructor wait for it before its buffers are touched again.
    // Where the caller gave a status span (none: nothing to do): its length checked against the
    // job's, and the test of element i's inputs that finish() runs (a template: no std::function
    // is made, and nothing allocated, for a call without a status span).
    template <class Classify>
    static void want_status(Job& j, std::span<InputStatus> status, Classify classify) {
        if (status.empty()) return;
        if (status.size() != j.n)
            throw InvalidInput("GPU batch: status has " + std::to_string(status.size()) + " elements, expected " +
                               std::to_string(j.n) + " (or none)");
        j.status = status;
        j.classify = std::move(classify);
    }

    // Whether every submission of the pending batch has finished (none waited for).
    bool all_done() noexcept {
        for (std::size_t index : in_flight)
            if (!slots[index].commands->poll()) return false;
        return !mapped_in_flight || mapped_commands->poll();
    }

    // Storage-buffer pipelines without the input count (record_batch: nothing reads it back).
    gpu::ComputePipeline& device_pipeline(GpuOp op, GpuMode mode) {
        const bool wide = options.int64_access && ctx.shader_int64();
        static const gpu::ShaderBuilds builds{QUATVK_SHADER(interpolate), QUATVK_SHADER(interpolate64), {}, {}};
        switch (op) {
            case GpuOp::interpolate: return ctx.pipeline(builds.pick(false, wide), interpolate_specialization(mode, true, false));
            case GpuOp::compose: return ctx.pipeline(QUATVK_SHADER(compose), check_specialization(false));
            case GpuOp::rotate: return ctx.pipeline(QUATVK_SHADER(rotate), check_specialization(false));
            case GpuOp::to_matrix: return ctx.pipeline(QUATVK_SHADER(to_matrix), check_specialization(false));
            case GpuOp::normalize: break;
        }
        return ctx.pipeline(QUATVK_SHADER(normalize), {});
    }
    void record_device(VkCommandBuffer caller, const detail::DeviceBatch& job);

    Job make(const InterpolateJob& job);
    Job make(const ComposeJob& job);
    Job make(const RotateJob& job);
    Job make(const ToMatrixJob& job);
    Job make(const NormalizeJob& job);

    void abandon() noexcept {
        for (std::size_t index : in_flight) slots[index].commands->poll();
        in_flight.clear();
        if (mapped_in_flight) {
            mapped_commands->poll();
            mapped_in_flight = false;
        }
        pending = false;
        job = Job{};
    }
};

InputStatus input_status(const glm::quat& q) {
    const glm::vec4 v(q.x, q.y, q.z, q.w);
    if (!input_check::finite4(v)) return InputStatus::not_finite;
    return input_check::nonzero4(v) ? InputStatus::ok : InputStatus::zero;
}
InputStatus input_status(const glm::vec4& v) {
    return input_check::finite4(v) ? InputStatus::ok : InputStatus::not_finite;
}

Engine::Engine(const EngineOptions& options) : Engine(Device(options.context), options) {}
Engine::Engine(const Device& device, const EngineOptions& options) : impl_(std::make_unique<Impl>(device, options)) {}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

const DeviceInfo& Engine::device() const { return impl_->ctx.info(); }
Device Engine::shared_device() const { return Device(impl_->context); }
bool Engine::device_lost() const { return impl_->context->lost(); }
bool Engine::validation_enabled() const { return impl_->ctx.validation_enabled(); }
bool Engine::unified_memory() const { return impl_->ctx.unified_memory(); }
bool Engine::pending() const { return impl_->pending; }
BatchTiming Engine::last_timing() const { return impl_->last; }
Engine::InvalidElements Engine::last_invalid() const { return impl_->last_invalid; }
void Engine::wait() { impl_->finish(); }
Engine::MappedInterpolate Engine::map_interpolate(std::size_t n) { return impl_->map_interpolate(n); }

// ---- Batch jobs: validate() and the engine's Job of each ------------------------------------
namespace {

JobResult refuse(const char* job, const std::string& why) { return JobResult::failure(std::string(job) + ": " + why); }

// "" when `got` is n, else what is wrong with argument `what`.
std::string size_problem(std::size_t got, std::size_t n, const char* what) {
    if (got == n) return {};
    return std::string(what) + " has " + std::to_string(got) + " elements, expected " + std::to_string(n);
}

template <class... Sizes> JobResult check_sizes(const char* job, std::size_t n, Sizes... named) {
    std::string why;
    ((why.empty() ? void(why = size_problem(named.first, n, named.second)) : void()), ...);
    return why.empty() ? JobResult{} : refuse(job, why);
}
std::pair<std::size_t, const char*> arg(std::size_t size, const char* what) { return {size, what}; }

JobResult check_status(const char* job, std::span<const InputStatus> status, std::size_t n) {
    if (status.empty() || status.size() == n) return {};
    return refuse(job, "status has " + std::to_string(status.size()) + " elements, expected " + std::to_string(n) +
                           " (or none)");
}

JobResult check_constant(const char* job, const glm::quat& q, const char* side) {
    if (input_status(q) == InputStatus::ok) return {};
    return refuse(job, std::string("the constant ") + side + " operand is " +
                           (input_status(q) == InputStatus::zero ? "zero" : "not finite"));
}

}  // namespace

JobResult InterpolateJob::validate() const {
    const std::size_t n = a.size();
    if (t.is_constant() && !std::isfinite(t.constant())) return refuse("InterpolateJob", "the constant t is not finite");
    if (JobResult r = check_sizes("InterpolateJob", n, arg(b.size(), "b"),
                                  arg(t.is_constant() ? n : t.values().size(), "t"), arg(out.size(), "out"));
        !r)
        return r;
    return check_status("InterpolateJob", status, n);
}

JobResult ComposeJob::validate() const {
    if (left.is_constant() && right.is_constant())
        return refuse("ComposeJob", "both operands are constants (one quaternion: use quatvk::hamilton)");
    if (left.is_constant())
        if (JobResult r = check_constant("ComposeJob", left.constant(), "left"); !r) return r;
    if (right.is_constant())
        if (JobResult r = check_constant("ComposeJob", right.constant(), "right"); !r) return r;
    const std::size_t n = left.is_constant() ? right.values().size() : left.values().size();
    if (JobResult r = check_sizes("ComposeJob", n, arg(right.is_constant() ? n : right.values().size(), "right"),
                                  arg(out.size(), "out"));
        !r)
        return r;
    return check_status("ComposeJob", status, n);
}

JobResult RotateJob::validate() const {
    if (JobResult r = check_sizes("RotateJob", q.size(), arg(p.size(), "p"), arg(out.size(), "out")); !r) return r;
    return check_status("RotateJob", status, q.size());
}

JobResult ToMatrixJob::validate() const {
    const std::size_t n = q.size();
    if (JobResult r = check_sizes("ToMatrixJob", n, arg(translation.empty() ? n : translation.size(), "translation"),
                                  arg(out.size(), "out"));
        !r)
        return r;
    return check_status("ToMatrixJob", status, n);
}

JobResult NormalizeJob::validate() const {
    return check_sizes("NormalizeJob", q.size(), arg(out.size(), "out"), arg(status.size(), "status"));
}

// The engine's Job (pipelines, streams, push constants, the host's per-element test) of each.
Engine::Impl::Job Engine::Impl::make(const InterpolateJob& in) {
    Job j;
    const auto mode = static_cast<std::size_t>(in.mode);
    j.pipeline = interpolate.at(mode);
    j.pipeline_unit_t = interpolate_unit_t.at(mode);
    j.n = in.a.size();
    const auto a = in.a, b = in.b;
    if (in.t.is_constant()) {
        const float t = in.t.constant();
        j.streams = {input_copy(a), input_copy(b), unused(), output_copy(in.out)};
        j.push.param.x = t;
        j.unit_interval = [t](std::size_t, std::size_t) { return t >= 0.0f && t <= 1.0f; };
        want_status(j, in.status, [a, b](std::size_t i) { return worst(input_status(a[i]), input_status(b[i])); });
        return j;
    }
    const auto t = in.t.values();
    j.streams = {input_copy(a), input_copy(b), input_copy(t), output_copy(in.out)};
    j.push.flags = QUATVK_FLAG_T_PER_ELEMENT;
    j.unit_interval = [t](std::size_t first, std::size_t count) {
        bool inside = true;  // NaN is not inside
        for (std::size_t i = first; i < first + count; ++i) inside &= (t[i] >= 0.0f) & (t[i] <= 1.0f);
        return inside;
    };
    want_status(j, in.status, [a, b, t](std::size_t i) {
        return worst(worst(input_status(a[i]), input_status(b[i])), input_status(glm::vec4(t[i])));
    });
    return j;
}

Engine::Impl::Job Engine::Impl::make(const ComposeJob& in) {
    Job j;
    j.pipeline = compose;
    const auto quat_param = [](const glm::quat& q) { return glm::vec4(q.x, q.y, q.z, q.w); };
    const auto a = in.left.values(), b = in.right.values();
    if (in.left.is_constant()) {
        j.streams = {unused(), input_copy(b), output_copy(in.out)};
        j.push.flags = QUATVK_FLAG_CONSTANT_LEFT;
        j.push.param = quat_param(in.left.constant());
        j.n = b.size();
        want_status(j, in.status, [b](std::size_t i) { return input_status(b[i]); });
    } else if (in.right.is_constant()) {
        j.streams = {input_copy(a), unused(), output_copy(in.out)};
        j.push.flags = QUATVK_FLAG_CONSTANT_RIGHT;
        j.push.param = quat_param(in.right.constant());
        j.n = a.size();
        want_status(j, in.status, [a](std::size_t i) { return input_status(a[i]); });
    } else {
        j.streams = {input_copy(a), input_copy(b), output_copy(in.out)};
        j.n = a.size();
        want_status(j, in.status, [a, b](std::size_t i) { return worst(input_status(a[i]), input_status(b[i])); });
    }
    return j;
}

Engine::Impl::Job Engine::Impl::make(const RotateJob& in) {
    Job j;
    j.pipeline = rotate;
    j.streams = {input_copy(in.q), input_vec3(in.p), output_vec3(in.out)};
    j.n = in.q.size();
    const auto q = in.q;
    const auto p = in.p;
    want_status(j, in.status, [q, p](std::size_t i) {
        return worst(input_status(q[i]), input_status(glm::vec4(p[i], 0.0f)));
    });
    return j;
}

Engine::Impl::Job Engine::Impl::make(const ToMatrixJob& in) {
    Job j;
    j.pipeline = to_matrix;
    const auto q = in.q;
    const auto translation = in.translation;
    j.streams = {input_copy(q), translation.empty() ? unused() : input_vec3(translation), output_copy(in.out)};
    j.push.flags = translation.empty() ? 0u : QUATVK_FLAG_TRANSLATION;
    j.n = q.size();
    want_status(j, in.status, [q, translation](std::size_t i) {
        const InputStatus s = input_status(q[i]);
        return translation.empty() ? s : worst(s, input_status(glm::vec4(translation[i], 0.0f)));
    });
    return j;
}

Engine::Impl::Job Engine::Impl::make(const NormalizeJob& in) {
    Job j;
    j.pipeline = normalize;
    j.streams = {input_copy(in.q), output_copy(in.out), output_status(in.status)};
    j.counted = false;  // normalize reports per element (status) instead
    j.n = in.q.size();
    return j;
}

void Engine::submit(const BatchJob& job) {
    std::visit(
        [this](const auto& j) {
            if (JobResult r = j.validate(); !r) throw InvalidInput("GPU batch: " + r.message);
            if constexpr (std::is_same_v<std::decay_t<decltype(j)>, MappedInterpolateJob>)
                impl_->submit_mapped(j.mode);
            else
                impl_->start(impl_->make(j));
        },
        job);
}

void Engine::run(const BatchJob& job) {
    submit(job);
    wait();
}

bool Engine::ready() {
    if (impl_->pending && !impl_->all_done()) return false;
    wait();
    return true;
}

void Engine::interpolate(GpuMode mode, std::span<const glm::quat> a, std::span<const glm::quat> b, Operand<float> t,
                         std::span<glm::quat> out, std::span<InputStatus> status) {
    run(InterpolateJob{mode, a, b, t, out, status});
}

namespace detail {

MappedBatch mapped_batch(const Engine& engine) {
    const Engine::Impl& impl = ImplAccess::of(engine);
    if (impl.mapped_n == 0) return {};
    return {impl.mapped[0].handle(), impl.mapped[1].handle(), impl.mapped[2].handle(), impl.mapped[3].handle(),
            impl.mapped_n};
}

void record_mapped(Engine& engine, VkCommandBuffer cmd, GpuMode mode) {
    ImplAccess::of(engine).record_mapped_external(cmd, mode);
}

void record_device_batch(Engine& engine, VkCommandBuffer cmd, const DeviceBatch& job) {
    ImplAccess::of(engine).record_device(cmd, job);
}

}  // namespace detail

void Engine::Impl::record_device(VkCommandBuffer caller, const detail::DeviceBatch& job) {
    // Per operation: its bindings in order (the operand, its stride in bytes), as make() binds them.
    struct Operand {
        const detail::DeviceRange* range;
        std::size_t stride;
        const char* name;
        bool optional;
    };
    std::array<Operand, 4> all{};  // a fixed array: nothing allocated per call for the bindings
    std::size_t count = 0;
    switch (job.op) {
        case GpuOp::interpolate: all = {{{&job.a, 16, "a", false}, {&job.b, 16, "b", false}, {&job.t, 4, "t", false}, {&job.out, 16, "out", false}}}; count = 4; break;
        case GpuOp::compose: all = {{{&job.a, 16, "a", false}, {&job.b, 16, "b", false}, {&job.out, 16, "out", false}}}; count = 3; break;
        case GpuOp::rotate: all = {{{&job.a, 16, "a (q)", false}, {&job.b, 16, "b (points)", false}, {&job.out, 16, "out", false}}}; count = 3; break;
        case GpuOp::to_matrix: all = {{{&job.a, 16, "a (q)", false}, {&job.b, 16, "b (translations)", true}, {&job.out, 48, "out", false}}}; count = 3; break;
        case GpuOp::normalize: all = {{{&job.a, 16, "a", false}, {&job.out, 16, "out", false}, {&job.status, 4, "status", false}}}; count = 3; break;
    }
    const std::span<const Operand> ops(all.data(), count);
    const std::string who = std::string("record_batch (") + std::string(gpu_op_name(job.op)) + "): ";
    const auto& lim = ctx.limits();
    for (const Operand& o : ops) {
        if (o.optional && o.range->buffer == VK_NULL_HANDLE) continue;
        if (job.n == 0) break;
        if (o.range->buffer == VK_NULL_HANDLE) throw InvalidInput(who + o.name + " is VK_NULL_HANDLE");
        if (o.range->range / o.stride < job.n)
            throw InvalidInput(who + o.name + " has " + std::to_string(o.range->range) + " bytes, less than " +
                               std::to_string(job.n) + " elements of " + std::to_string(o.stride));
        if (o.range->offset % lim.minStorageBufferOffsetAlignment)
            throw InvalidInput(who + o.name + "'s offset is not a multiple of minStorageBufferOffsetAlignment (" +
                               std::to_string(lim.minStorageBufferOffsetAlignment) + ")");
    }
    finish();
    if (job.n == 0) return;
    gpu::ComputePipeline& pipeline = device_pipeline(job.op, job.mode);
    // Chunks within one binding (the widest operand's), at offsets any device can bind.
    std::size_t chunk = lim.maxStorageBufferRange / 48;
    if (options.max_elements_per_chunk) chunk = std::min(chunk, options.max_elements_per_chunk);
    chunk = std::max<std::size_t>(1024, chunk / 1024 * 1024);
    const std::size_t chunks = (job.n + chunk - 1) / chunk;
    // Each chunk its own counter slot (no write after write between its dispatches), in a buffer
    // made once: never resized while recorded work that binds it may be waiting to run.
    if (chunks > kDeviceChunks)
        throw InvalidInput(who + std::to_string(job.n) + " elements are " + std::to_string(chunks) +
                           " chunks of at most " + std::to_string(chunk) + ", over the " +
                           std::to_string(kDeviceChunks) + " one call records: split the job");
    if (device_counters.size() == 0) device_counters.resize(kDeviceChunks * kCounterBytes);
    borrowed.clear();
    for (const Operand& o : ops)
        borrowed.push_back(o.range->buffer ? gpu::Buffer::borrow(ctx, o.range->buffer, o.range->offset + o.range->range)
                                           : gpu::Buffer(ctx));
    if (!external_commands) external_commands = std::make_unique<gpu::Commands>(ctx);
    gpu::Commands& cmd = *external_commands;
    cmd.begin_external(caller);
    try {
        cmd.barrier_after_caller_writes();
        for (std::size_t c = 0; c < chunks; ++c) {
            const std::size_t first = c * chunk, count = std::min(chunk, job.n - first);
            std::vector<gpu::Buffer::Range>& ranges = ranges_scratch;
            ranges.clear();
            for (std::size_t k = 0; k < ops.size(); ++k) {
                const Operand& o = ops[k];
                ranges.push_back(o.range->buffer ? borrowed[k].range(o.range->offset + first * o.stride, count * o.stride)
                                                 : placeholder.range());
            }
            if (job.op != GpuOp::normalize) ranges.push_back(device_counters.range(c * kCounterBytes, 8));
            Push push{};
            if (job.op == GpuOp::interpolate) push.flags = QUATVK_FLAG_T_PER_ELEMENT;
            if (job.op == GpuOp::to_matrix && job.b.buffer) push.flags = QUATVK_FLAG_TRANSLATION;
            gpu::for_each_dispatch(ctx, count, kLocalSize, options.max_elements_per_dispatch,
                                   [&](std::size_t base, std::size_t m) {
                                       Push p = push;
                                       p.base = static_cast<std::uint32_t>(base);
                                       p.count = static_cast<std::uint32_t>(m);
                                       dispatch(cmd, pipeline, ranges, p, gpu::group_count(m, kLocalSize));
                                   });
        }
    } catch (...) {
        cmd.end_external();
        throw;
    }
    cmd.end_external();
}

}  // namespace quatvk
