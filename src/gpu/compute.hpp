// quatvk's internal Vulkan compute layer: what every GPU operation is built on.
//
//   Context          instance, device, compute queue, entry points, shared pools (context.hpp)
//   Buffer           a growable storage buffer with a host pointer
//   ComputePipeline  one compute shader (embedded SPIR-V) with N storage buffers + push constants
//   Commands         a command pool + buffer + fence + descriptor sets: record dispatches, submit,
//                    wait (or record into the caller's command buffer: begin_external)
//
// A new GPU operation is a shader plus a few lines:
//
//   // shaders/my_op.comp  (compiled at build time; quatvk_spv_my_op in <quatvk_shaders.hpp>)
//   #version 450
//   #include "quat.glsl"
//   layout(local_size_x = 64) in;
//   layout(std430, binding = MY_BINDING_IN) readonly buffer In { vec4 q[]; };    // numbers: shared.h
//   layout(std430, binding = MY_BINDING_OUT) writeonly buffer Out { vec4 r[]; };
//   layout(push_constant) uniform Push { uint base; uint count; } pc;
//   void main() { uint i = gl_GlobalInvocationID.x; if (i >= pc.count) return;
//                 r[pc.base + i] = conjugate(q[pc.base + i]); }
//
//   // C++: the context's pipeline of that shader (made on first use, kept with the device). Its
//   // bindings and push-constant size are read from the SPIR-V (shader_interface.hpp).
//   gpu::ComputePipeline& pipe = ctx.pipeline(QUATVK_SHADER(my_op));
//   gpu::Buffer in(ctx), out(ctx);      // reuse across calls; resize() grows, never shrinks
//   gpu::Commands cmd(ctx);             // reuse too: its descriptor sets are kept
//   // per call:
//   in.resize(n * 16); out.resize(n * 16);
//   std::memcpy(in.data(), src, n * 16);       // host pointer: the buffer itself when memory is
//                                               // unified, else its staging twin
//   cmd.begin();
//   cmd.upload(in);                             // staging → device (no-op on unified memory)
//   struct { std::uint32_t base, count; } push{0, n};
//   cmd.dispatch(pipe, gpu::Bindings().set(MY_BINDING_IN, in.range()).set(MY_BINDING_OUT, out.range()),
//                &push, sizeof push, gpu::group_count(n, 64));  // every binding once, or it throws
//   cmd.download(out);                          // device → host + the host-read barrier
//   cmd.run();                                  // = submit() + wait(); wait throws on device loss
//   std::memcpy(dst, out.data(), n * 16);
//
// Rules: a dispatch covers at most limits().maxComputeWorkGroupCount[0] groups and a binding at
// most maxStorageBufferRange bytes (dispatch() throws otherwise): split big work into several
// dispatches with a base offset in push constants (see for_each_dispatch) and into chunks of
// buffers. Between two dispatches where one reads what the other wrote, call barrier(). A buffer
// must not be resized or written by the host while commands using it are pending. Commands of one
// object run in order; different Commands objects may be in flight at the same time.
// Errors (device lost, out of memory, timeout) are thrown as quatvk::Error, never a hang.
#pragma once

#include "gpu/context.hpp"
#include "gpu/shader_interface.hpp"

#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

namespace quatvk::gpu {

// An embedded shader (from <quatvk_shaders.hpp>): its name, for messages, and its SPIR-V words.
struct Shader {
    const char* name = nullptr;
    std::span<const std::uint32_t> code;
    bool empty() const { return code.empty(); }
};
#define QUATVK_SHADER(name) ::quatvk::gpu::Shader{#name, {quatvk_spv_##name, quatvk_spv_##name##_words}}

// Shader variants, the one way: what changes a shader's declarations (texel-buffer reads, 64-bit
// accesses) is a wrapper .comp per build, picked here by this table; everything else a set or
// option decides is a specialization constant (Specialization). Those two cannot be
// specialization constants: a binding's descriptor type is fixed in the module, and a module
// declaring the Int64 capability cannot be loaded on a device without shaderInt64.
struct ShaderBuilds {
    Shader plain, wide, texel, texel_wide;  // wide: 64-bit buffer accesses
    const Shader& pick(bool texel_reads, bool wide_access) const {
        const Shader* table[2][2] = {{&plain, &wide}, {&texel, &texel_wide}};
        const Shader& code = *table[texel_reads][wide_access];
        return code.empty() ? (texel_reads ? texel : plain) : code;  // no 64-bit build: the 32-bit one
    }
};

// Specialization constants of a pipeline: constant_id i = values[i] (32-bit each), i < count.
// Fixed size, so that looking a pipeline up allocates nothing.
struct Specialization {
    static constexpr std::uint32_t kMax = 16;
    std::array<std::uint32_t, kMax> values{};
    std::uint32_t count = 0;
    Specialization& set(std::uint32_t id, std::uint32_t value);  // throws for id ≥ kMax
    auto operator<=>(const Specialization&) const = default;
};

// Workgroups needed for n invocations of `local_size` each.
inline std::uint32_t group_count(std::size_t n, std::uint32_t local_size) {
    return static_cast<std::uint32_t>((n + local_size - 1) / local_size);
}

class Buffer {
public:
    explicit Buffer(Context& ctx) : ctx_(&ctx) {}
    // With usages beyond storage, texel and transfer (the skin cache's vertex buffers:
    // VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, so that a renderer draws them directly).
    Buffer(Context& ctx, VkBufferUsageFlags extra_usage) : ctx_(&ctx), extra_usage_(extra_usage) {}
    // A Buffer over the caller's VkBuffer of at least `size` bytes, bound like quatvk's own but
    // never destroyed, resized or mapped here (vulkan.hpp's GPU-driven input).
    static Buffer borrow(Context& ctx, VkBuffer buffer, std::size_t size) {
        Buffer b(ctx);
        b.buffer_ = buffer;
        b.size_ = size;
        b.borrowed_ = true;
        return b;
    }
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    // Makes room for at least `bytes` (rounded up to 256; at least 256). Contents are lost when it
    // grows. Must not be called while commands using the buffer are pending.
    void resize(std::size_t bytes);
    std::size_t size() const { return size_; }
    // Host pointer to the contents (mapped; coherent). On a staging buffer the device copy is
    // updated by Commands::upload and read back by Commands::download.
    void* data() const { return mapped_; }
    template <class T> T* as() const { return static_cast<T*>(mapped_); }
    bool staged() const { return staging_ != VK_NULL_HANDLE; }
    VkBuffer handle() const { return buffer_; }

    // What a dispatch binds: bytes [offset, offset + bytes) of the buffer, as a storage buffer,
    // or, with a texel format, as a uniform texel buffer (the pipeline says which, per binding).
    struct Range {
        const Buffer* buffer;
        std::size_t offset;
        std::size_t bytes;
        VkFormat texel_format = VK_FORMAT_UNDEFINED;
    };
    Range range() const { return {this, 0, size_}; }
    Range range(std::size_t offset, std::size_t bytes) const { return {this, offset, bytes}; }
    Range texels(VkFormat format, std::size_t offset, std::size_t bytes) const { return {this, offset, bytes, format}; }

    // The buffer view of a texel range, made on first use and kept until the buffer is resized
    // or destroyed (one per distinct range: bind whole buffers or fixed chunks, not ranges that
    // change every call).
    VkBufferView view(VkFormat format, std::size_t offset, std::size_t bytes) const;

private:
    friend class Commands;
    void release() noexcept;
    struct View {
        VkFormat format;
        std::size_t offset, bytes;
        VkBufferView view;
    };
    Context* ctx_;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkBuffer staging_ = VK_NULL_HANDLE;
    VkDeviceMemory staging_memory_ = VK_NULL_HANDLE;
    void* mapped_ = nullptr;
    std::size_t size_ = 0;
    bool borrowed_ = false;  // the caller's VkBuffer (borrow): release() only forgets it
    VkBufferUsageFlags extra_usage_ = 0;
    mutable std::vector<View> views_;
};

// One compute shader with its specialization: the descriptor-set layout and push range come from
// the module (reflect()). Made by Context::pipeline, which keeps one per (shader, specialization).
class ComputePipeline {
public:
    ComputePipeline(Context& ctx, const Shader& shader, const Specialization& specialization = {});
    ~ComputePipeline();
    ComputePipeline(const ComputePipeline&) = delete;
    ComputePipeline& operator=(const ComputePipeline&) = delete;

    VkPipeline handle() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    const char* name() const { return name_; }
    const ShaderInterface& interface() const { return interface_; }
    std::uint32_t bindings() const { return interface_.bindings; }              // bit i: binding i
    std::uint32_t texel_bindings() const { return interface_.texel_bindings; }  // of those, texel buffers
    std::uint32_t push_constant_bytes() const { return interface_.push_constant_bytes; }
    VkDescriptorSetLayout set_layout() const { return set_layout_; }

private:
    Context& ctx_;
    const char* name_;
    ShaderInterface interface_;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;  // the context's, shared
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
};

// The pipelines of a context, one per (shader, specialization), made on first use and destroyed
// with the device: the one cache every job and engine looks its pipelines up in. Thread-safe.
class PipelineCache {
public:
    explicit PipelineCache(Context& ctx) : ctx_(ctx) {}
    ComputePipeline& get(const Shader& shader, const Specialization& specialization);
    void clear();  // before the device goes

private:
    struct Key {
        const std::uint32_t* code;
        Specialization specialization;
        auto operator<=>(const Key&) const = default;
    };
    Context& ctx_;
    std::mutex mutex_;
    std::map<Key, std::unique_ptr<ComputePipeline>> pipelines_;
};

// What a dispatch binds, by binding number (the names in shaders/shared.h): each binding the
// shader uses exactly once (one it declares but never reads may be bound too, and is ignored). A
// binding set twice, one the shader does not declare or a used one left out is refused by
// Commands::dispatch before anything is recorded, naming the shader and the binding.
class Bindings {
public:
    Bindings& set(std::uint32_t binding, const Buffer::Range& range) {
        const std::uint32_t bit = binding < ShaderInterface::kMaxBindings ? 1u << binding : 0u;
        if (bit == 0 || (bound_ & bit)) twice_ |= bit ? bit : 1u << 31;
        else ranges_[binding] = range;
        bound_ |= bit;
        return *this;
    }
    std::uint32_t bound() const { return bound_; }
    std::uint32_t twice() const { return twice_; }  // bound more than once (bit 31 also: out of range)
    const Buffer::Range& operator[](std::uint32_t binding) const { return ranges_[binding]; }

private:
    std::array<Buffer::Range, ShaderInterface::kMaxBindings> ranges_{};
    std::uint32_t bound_ = 0, twice_ = 0;
};

class Commands {
public:
    explicit Commands(Context& ctx);
    ~Commands();  // waits for pending work first
    Commands(const Commands&) = delete;
    Commands& operator=(const Commands&) = delete;

    void begin();  // starts recording (waits for this object's previous submission first)
    // Records into the caller's command buffer instead (already begun; the caller submits it):
    // no timestamps, no submit; starts with an execution barrier after what was recorded before.
    // The caller must have waited for the previous use of these descriptor sets and buffers.
    void begin_external(VkCommandBuffer cmd);
    void end_external();
    void upload(const Buffer& buffer);    // staging → device, then a barrier before compute reads
    // Throws quatvk::Error (naming the shader and binding) for bindings that are not each of the
    // pipeline's exactly once, push bytes that are not its push block's size, a range outside its
    // buffer or over the device's limits, and groups over maxComputeWorkGroupCount.
    void dispatch(const ComputePipeline& pipeline, const Bindings& bindings,
                  const void* push, std::size_t push_bytes, std::uint32_t groups_x,
                  std::uint32_t groups_y = 1, std::uint32_t groups_z = 1);
    void barrier();                       // compute writes → later compute reads/writes
    // The caller's compute-shader and transfer writes recorded before → compute reads (inputs a
    // renderer wrote on the GPU, vulkan.hpp's GPU-driven input).
    void barrier_after_caller_writes();
    void download(const Buffer& buffer);  // compute writes → host reads (+ copy when staged)
    // Semaphores of the caller's frame for submit(): wait before, signal after (timeline
    // semaphores where a value is non-zero, binary ones otherwise): quatvk/vulkan.hpp's.
    using Semaphores = vulkan::SubmitSync;
    void submit(const Semaphores& sync);  // ends recording and submits (with the fence)
    void submit();
    // Waits for the fence: throws on device loss (the context is then lost()) and on timeout
    // (Context::wait_timeout_seconds; the submission stays pending, so begin() and the destructor
    // wait for it again).
    void wait();
    // Whether the last submission has finished (then as wait()), without waiting; never throws.
    bool poll() noexcept;
    void run() { submit(); wait(); }
    bool pending() const { return pending_; }

    // Device seconds between begin() and the end of the last recorded command of the last
    // completed submission (timestamp queries), 0 when the queue has no timestamps.
    double device_seconds() const { return device_seconds_; }

private:
    void start_recording();
    void check_dispatch(const ComputePipeline& pipeline, const Bindings& bindings, std::size_t push_bytes,
                        std::uint32_t gx, std::uint32_t gy, std::uint32_t gz) const;
    bool same_as_bound(const ComputePipeline& pipeline, const Bindings& bindings) const;
    VkDescriptorSet next_set(VkDescriptorSetLayout layout);
    void write_set(VkDescriptorSet set, const ComputePipeline& pipeline, const Bindings& bindings);
    void read_timestamps();
    Context& ctx_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;  // our own
    VkCommandBuffer rec_ = VK_NULL_HANDLE;  // what is being recorded: cmd_ or the caller's
    bool external_ = false;
    VkFence fence_ = VK_NULL_HANDLE;
    VkQueryPool queries_ = VK_NULL_HANDLE;
    // Descriptor sets kept between recordings, per set layout: the k-th dispatch with a layout
    // in a recording uses sets_[that layout's index][k].
    std::vector<VkDescriptorSetLayout> set_layouts_;
    std::vector<std::vector<VkDescriptorSet>> sets_;
    std::vector<std::size_t> sets_used_;
    // What the last dispatch bound: a dispatch with the same pipeline and buffer ranges (the
    // pieces of one split dispatch) reuses the set and only pushes new constants.
    const ComputePipeline* bound_pipeline_ = nullptr;
    std::array<Buffer::Range, ShaderInterface::kMaxBindings> bound_ranges_{};
    std::array<VkBuffer, ShaderInterface::kMaxBindings> bound_handles_{};
    // Scratch for descriptor writes, kept so a dispatch allocates nothing once warm.
    std::vector<VkDescriptorBufferInfo> infos_;
    std::vector<VkBufferView> views_;
    std::vector<VkWriteDescriptorSet> writes_;
    bool recording_ = false;
    bool pending_ = false;
    double device_seconds_ = 0;
};

// The most invocations one dispatch of `local_size` covers: max_per_dispatch (0: no own limit)
// and the device's group limit × local_size, rounded down to a multiple of local_size.
std::size_t dispatch_limit(const Context& ctx, std::uint32_t local_size, std::size_t max_per_dispatch);

// Calls fn(first, count) for consecutive ranges covering [0, n), each at most dispatch_limit.
// A template, not a std::function: a warm call of the engines allocates nothing.
template <class Fn>
void for_each_dispatch(const Context& ctx, std::size_t n, std::uint32_t local_size, std::size_t max_per_dispatch,
                       Fn&& fn) {
    const std::size_t limit = dispatch_limit(ctx, local_size, max_per_dispatch);
    for (std::size_t first = 0; first < n; first += limit) fn(first, limit < n - first ? limit : n - first);
}

}  // namespace quatvk::gpu
