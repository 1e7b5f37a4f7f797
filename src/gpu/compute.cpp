// Buffers, pipelines and command recording. See compute.hpp for the usage.
#include "gpu/compute.hpp"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

namespace quatvk::gpu {

// ---------------------------------------------------------------------------------------------
// Buffer
// ---------------------------------------------------------------------------------------------
namespace {

struct Allocation {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
};

Allocation allocate(Context& ctx, std::size_t bytes, VkBufferUsageFlags usage,
                    VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) {
    // Refused before Vulkan sees it: a driver may try (and fail slowly, or overcommit) where the
    // size is over what one allocation may have.
    auto refuse = [&](std::uint64_t most) {
        throw Error("GPU buffer of " + std::to_string(bytes) + " bytes (" + std::to_string(bytes >> 20) +
                    " MiB) is larger than one allocation on " + ctx.info().name + " may be (" +
                    std::to_string(most >> 20) + " MiB: maxMemoryAllocationSize and the heap): use smaller batches");
    };
    if (bytes > ctx.max_allocation_bytes()) refuse(ctx.max_allocation_bytes());
    Allocation a;
    VkBufferCreateInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    bi.size = bytes;
    bi.usage = usage;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    check(ctx.fn().vkCreateBuffer(ctx.device(), &bi, nullptr, &a.buffer), "vkCreateBuffer");
    VkMemoryRequirements req{};
    ctx.fn().vkGetBufferMemoryRequirements(ctx.device(), a.buffer, &req);
    VkMemoryAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    ai.allocationSize = req.size;
    try {
        ai.memoryTypeIndex = ctx.memory_type(req.memoryTypeBits, required, preferred);
        if (req.size > ctx.max_allocation_bytes(ai.memoryTypeIndex)) refuse(ctx.max_allocation_bytes(ai.memoryTypeIndex));
        check(ctx.fn().vkAllocateMemory(ctx.device(), &ai, nullptr, &a.memory),
              ("vkAllocateMemory of " + std::to_string(bytes) + " bytes").c_str());
        check(ctx.fn().vkBindBufferMemory(ctx.device(), a.buffer, a.memory, 0), "vkBindBufferMemory");
    } catch (...) {
        if (a.memory) ctx.fn().vkFreeMemory(ctx.device(), a.memory, nullptr);
        ctx.fn().vkDestroyBuffer(ctx.device(), a.buffer, nullptr);
        throw;
    }
    return a;
}

constexpr VkMemoryPropertyFlags kHostMemory =
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

}  // namespace

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& o) noexcept
    : ctx_(o.ctx_), buffer_(std::exchange(o.buffer_, VK_NULL_HANDLE)),
      memory_(std::exchange(o.memory_, VK_NULL_HANDLE)),
      staging_(std::exchange(o.staging_, VK_NULL_HANDLE)),
      staging_memory_(std::exchange(o.staging_memory_, VK_NULL_HANDLE)),
      mapped_(std::exchange(o.mapped_, nullptr)), size_(std::exchange(o.size_, 0)),
      borrowed_(std::exchange(o.borrowed_, false)), extra_usage_(o.extra_usage_), views_(std::exchange(o.views_, {})) {}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
        memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
        staging_ = std::exchange(o.staging_, VK_NULL_HANDLE);
        staging_memory_ = std::exchange(o.staging_memory_, VK_NULL_HANDLE);
        mapped_ = std::exchange(o.mapped_, nullptr);
        size_ = std::exchange(o.size_, 0);
        borrowed_ = std::exchange(o.borrowed_, false);
        extra_usage_ = o.extra_usage_;
        views_ = std::exchange(o.views_, {});
    }
    return *this;
}

void Buffer::release() noexcept {
    if (!ctx_) return;
    VkDevice d = ctx_->device();
    for (const View& v : views_) ctx_->fn().vkDestroyBufferView(d, v.view, nullptr);
    views_.clear();
    if (borrowed_) {  // the caller's: forgotten, never destroyed
        buffer_ = VK_NULL_HANDLE;
        size_ = 0;
        borrowed_ = false;
        return;
    }
    if (staging_) ctx_->fn().vkDestroyBuffer(d, staging_, nullptr);
    if (staging_memory_) ctx_->fn().vkFreeMemory(d, staging_memory_, nullptr);  // unmaps
    if (buffer_) ctx_->fn().vkDestroyBuffer(d, buffer_, nullptr);
    if (memory_) {
        ctx_->fn().vkFreeMemory(d, memory_, nullptr);
        ctx_->count_buffer_bytes(-std::ptrdiff_t(size_));
    }
    staging_ = buffer_ = VK_NULL_HANDLE;
    staging_memory_ = memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
    size_ = 0;
}

void Buffer::resize(std::size_t bytes) {
    if (borrowed_) throw Error("gpu::Buffer::resize on a borrowed buffer (the caller's)");
    bytes = std::max<std::size_t>(256, (bytes + 255) & ~std::size_t(255));
    if (bytes <= size_) return;
    release();
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | extra_usage_;
    if (ctx_->unified_memory()) {
        Allocation a = allocate(*ctx_, bytes, usage, kHostMemory, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        buffer_ = a.buffer;
        memory_ = a.memory;
        size_ = bytes;
        ctx_->count_buffer_bytes(std::ptrdiff_t(bytes));
        check(ctx_->fn().vkMapMemory(ctx_->device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
    } else {
        Allocation a = allocate(*ctx_, bytes, usage, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
        buffer_ = a.buffer;
        memory_ = a.memory;
        size_ = bytes;
        ctx_->count_buffer_bytes(std::ptrdiff_t(bytes));
        Allocation s = allocate(*ctx_, bytes,
                                VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                kHostMemory, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        staging_ = s.buffer;
        staging_memory_ = s.memory;
        check(ctx_->fn().vkMapMemory(ctx_->device(), staging_memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
    }
}

VkBufferView Buffer::view(VkFormat format, std::size_t offset, std::size_t bytes) const {
    for (const View& v : views_)
        if (v.format == format && v.offset == offset && v.bytes == bytes) return v.view;
    VkBufferViewCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
    ci.buffer = buffer_;
    ci.format = format;
    ci.offset = offset;
    ci.range = bytes;
    VkBufferView v = VK_NULL_HANDLE;
    check(ctx_->fn().vkCreateBufferView(ctx_->device(), &ci, nullptr, &v), "vkCreateBufferView");
    views_.push_back({format, offset, bytes, v});
    return v;
}

// ---------------------------------------------------------------------------------------------
// ComputePipeline
// ---------------------------------------------------------------------------------------------
Specialization& Specialization::set(std::uint32_t id, std::uint32_t value) {
    if (id >= kMax) throw Error("gpu::Specialization: constant_id " + std::to_string(id) + " is past " + std::to_string(kMax));
    values[id] = value;
    count = std::max(count, id + 1);
    return *this;
}

ComputePipeline::ComputePipeline(Context& ctx, const Shader& shader, const Specialization& specialization)
    : ctx_(ctx), name_(shader.name), interface_(reflect(shader.code, shader.name)) {
    const std::span<const std::uint32_t> code = shader.code;
    ctx.count_pipeline();
    VkDevice d = ctx.device();
    set_layout_ = ctx.set_layout(interface_.bindings, interface_.texel_bindings);
    VkDescriptorSetLayout set_layout = set_layout_;
    VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, interface_.push_constant_bytes};
    VkPipelineLayoutCreateInfo li{};
    li.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    li.setLayoutCount = 1;
    li.pSetLayouts = &set_layout;
    li.pushConstantRangeCount = interface_.push_constant_bytes ? 1 : 0;
    li.pPushConstantRanges = &push;
    check(ctx.fn().vkCreatePipelineLayout(d, &li, nullptr, &layout_), "vkCreatePipelineLayout");

    VkShaderModule module = VK_NULL_HANDLE;
    VkShaderModuleCreateInfo mi{};
    mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    mi.codeSize = code.size() * sizeof(std::uint32_t);
    mi.pCode = code.data();
    VkResult r = ctx.fn().vkCreateShaderModule(d, &mi, nullptr, &module);
    if (r != VK_SUCCESS) {
        ctx.fn().vkDestroyPipelineLayout(d, layout_, nullptr);
        check(r, "vkCreateShaderModule");
    }
    std::vector<VkSpecializationMapEntry> entries(specialization.count);
    for (std::uint32_t i = 0; i < entries.size(); ++i)
        entries[i] = {i, static_cast<std::uint32_t>(i * sizeof(std::uint32_t)), sizeof(std::uint32_t)};
    VkSpecializationInfo si{};
    si.mapEntryCount = static_cast<std::uint32_t>(entries.size());
    si.pMapEntries = entries.data();
    si.dataSize = specialization.count * sizeof(std::uint32_t);
    si.pData = specialization.values.data();

    VkComputePipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = entries.empty() ? nullptr : &si;
    ci.layout = layout_;
    r = ctx.fn().vkCreateComputePipelines(d, ctx.pipeline_cache(), 1, &ci, nullptr, &pipeline_);
    ctx.fn().vkDestroyShaderModule(d, module, nullptr);
    if (r != VK_SUCCESS) {
        ctx.fn().vkDestroyPipelineLayout(d, layout_, nullptr);
        check(r, "vkCreateComputePipelines");
    }
}

ComputePipeline::~ComputePipeline() {
    ctx_.fn().vkDestroyPipeline(ctx_.device(), pipeline_, nullptr);
    ctx_.fn().vkDestroyPipelineLayout(ctx_.device(), layout_, nullptr);
}

ComputePipeline& PipelineCache::get(const Shader& shader, const Specialization& specialization) {
    std::lock_guard lock(mutex_);
    std::unique_ptr<ComputePipeline>& p = pipelines_[Key{shader.code.data(), specialization}];
    if (!p) p = std::make_unique<ComputePipeline>(ctx_, shader, specialization);
    return *p;
}

void PipelineCache::clear() {
    std::lock_guard lock(mutex_);
    pipelines_.clear();
}

ComputePipeline& Context::pipeline(const Shader& shader, const Specialization& specialization) {
    return pipelines_->get(shader, specialization);
}

// ---------------------------------------------------------------------------------------------
// Commands
// ---------------------------------------------------------------------------------------------
Commands::Commands(Context& ctx) : ctx_(ctx) {
    const Functions& fn = ctx.fn();
    // A pool per Commands: command pools are externally synchronized, and engines sharing a
    // device may record on different threads.
    VkCommandPoolCreateInfo pi{};
    pi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = ctx.queue_family();
    check(fn.vkCreateCommandPool(ctx.device(), &pi, nullptr, &pool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkResult r = fn.vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_);
    if (r == VK_SUCCESS) {
        VkFenceCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        r = fn.vkCreateFence(ctx.device(), &fi, nullptr, &fence_);
    }
    if (r != VK_SUCCESS) {
        fn.vkDestroyCommandPool(ctx.device(), pool_, nullptr);  // frees cmd_
        check(r, "vkAllocateCommandBuffers / vkCreateFence");
    }
    if (ctx.timestamp_period_s() > 0) {
        VkQueryPoolCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
        qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qi.queryCount = 2;
        if (fn.vkCreateQueryPool(ctx.device(), &qi, nullptr, &queries_) != VK_SUCCESS) queries_ = VK_NULL_HANDLE;
    }
}

Commands::~Commands() {
    const Functions& fn = ctx_.fn();
    if (pending_) {
        // Never leave the destructor with work in flight on objects about to be destroyed.
        fn.vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, ctx_.wait_timeout_ns());
    }
    VkDevice d = ctx_.device();
    {
        std::lock_guard lock(ctx_.descriptor_mutex());
        for (const auto& sets : sets_)
            if (!sets.empty())
                fn.vkFreeDescriptorSets(d, ctx_.descriptor_pool(), static_cast<std::uint32_t>(sets.size()), sets.data());
    }
    if (queries_) fn.vkDestroyQueryPool(d, queries_, nullptr);
    fn.vkDestroyFence(d, fence_, nullptr);
    fn.vkDestroyCommandPool(d, pool_, nullptr);  // frees cmd_
}

void Commands::start_recording() {
    std::fill(sets_used_.begin(), sets_used_.end(), 0);
    bound_pipeline_ = nullptr;
    recording_ = true;
}

void Commands::begin() {
    ctx_.check_not_lost("GPU call");
    if (pending_) wait();
    const Functions& fn = ctx_.fn();
    check(fn.vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(fn.vkBeginCommandBuffer(cmd_, &bi), "vkBeginCommandBuffer");
    rec_ = cmd_;
    external_ = false;
    start_recording();
    if (queries_) {
        fn.vkCmdResetQueryPool(rec_, queries_, 0, 2);
        fn.vkCmdWriteTimestamp(rec_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
    }
}

void Commands::begin_external(VkCommandBuffer cmd) {
    if (cmd == VK_NULL_HANDLE) throw InvalidInput("record: the command buffer is VK_NULL_HANDLE");
    if (pending_) wait();
    rec_ = cmd;
    external_ = true;
    start_recording();
    // After everything the caller recorded before (reads of these buffers included: write after
    // read needs only an execution dependency).
    ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                                   VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0,
                                   nullptr, 0, nullptr, 0, nullptr);
}

void Commands::end_external() {
    if (!recording_ || !external_) throw Error("gpu::Commands::end_external without begin_external()");
    recording_ = false;
    external_ = false;
    rec_ = VK_NULL_HANDLE;
}

void Commands::upload(const Buffer& b) {
    if (!recording_) throw Error("gpu::Commands::upload outside begin()/submit()");
    if (!b.staged()) return;
    VkBufferCopy region{0, 0, b.size()};
    ctx_.fn().vkCmdCopyBuffer(rec_, b.staging_, b.buffer_, 1, &region);
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0,
                         1, &mb, 0, nullptr, 0, nullptr);
}

void Commands::check_dispatch(const ComputePipeline& pipeline, const Bindings& bindings, std::size_t push_bytes,
                              std::uint32_t gx, std::uint32_t gy, std::uint32_t gz) const {
    // Messages are made only when thrown: a warm dispatch allocates nothing.
    auto shader = [&] { return std::string("gpu::Commands::dispatch of ") + pipeline.name() + ": "; };
    if (!recording_) throw Error(shader() + "outside begin()/submit()");
    const ShaderInterface& in = pipeline.interface();
    auto names = [&](std::uint32_t mask) {
        std::string list;
        for (std::uint32_t i = 0; i < ShaderInterface::kMaxBindings; ++i)
            if (mask >> i & 1u) list += (list.empty() ? "" : ", ") + std::to_string(i) + (in.names[i].empty() ? "" : " (" + in.names[i] + ")");
        return list;
    };
    if (bindings.twice()) throw Error(shader() + "binding " + names(bindings.twice()) + " bound twice or out of range");
    if (const std::uint32_t missing = pipeline.bindings() & ~bindings.bound())
        throw Error(shader() + "binding " + names(missing) + " not bound");
    if (const std::uint32_t extra = bindings.bound() & ~in.declared)
        throw Error(shader() + "binding " + names(extra) + " bound, but the shader has no such binding");
    if (push_bytes != pipeline.push_constant_bytes())
        throw Error(shader() + "the shader's push constants are " + std::to_string(pipeline.push_constant_bytes()) +
                    " bytes, the dispatch gave " + std::to_string(push_bytes));
    const auto& lim = ctx_.limits();
    if (gx > lim.maxComputeWorkGroupCount[0] || gy > lim.maxComputeWorkGroupCount[1] ||
        gz > lim.maxComputeWorkGroupCount[2])
        throw Error(shader() + std::to_string(gx) + "×" + std::to_string(gy) + "×" + std::to_string(gz) +
                    " workgroups is over the device limit (split the dispatch)");
}

// Same pipeline and the same buffer ranges as the last dispatch (the pieces of one split dispatch).
bool Commands::same_as_bound(const ComputePipeline& pipeline, const Bindings& bindings) const {
    if (bound_pipeline_ != &pipeline) return false;
    for (std::uint32_t i = 0; i < ShaderInterface::kMaxBindings; ++i) {
        if (!(pipeline.bindings() >> i & 1u)) continue;
        const Buffer::Range& r = bindings[i];
        const Buffer::Range& b = bound_ranges_[i];
        if (r.buffer != b.buffer || r.offset != b.offset || r.bytes != b.bytes || r.texel_format != b.texel_format ||
            !r.buffer || r.buffer->handle() != bound_handles_[i])
            return false;
    }
    return true;
}

// The next descriptor set of this layout in this recording (sets are kept between recordings).
VkDescriptorSet Commands::next_set(VkDescriptorSetLayout layout) {
    std::size_t slot = 0;
    while (slot < set_layouts_.size() && set_layouts_[slot] != layout) ++slot;
    if (slot == set_layouts_.size()) {
        set_layouts_.push_back(layout);
        sets_.emplace_back();
        sets_used_.push_back(0);
    }
    auto& sets = sets_[slot];
    if (sets_used_[slot] == sets.size()) {
        VkDescriptorSetAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        ai.descriptorPool = ctx_.descriptor_pool();
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &layout;
        VkDescriptorSet set = VK_NULL_HANDLE;
        {
            std::lock_guard lock(ctx_.descriptor_mutex());
            check(ctx_.fn().vkAllocateDescriptorSets(ctx_.device(), &ai, &set), "vkAllocateDescriptorSets");
        }
        sets.push_back(set);
    }
    return sets[sets_used_[slot]++];
}

void Commands::write_set(VkDescriptorSet set, const ComputePipeline& pipeline, const Bindings& bindings) {
    const auto& lim = ctx_.limits();
    // reserve() before the loop: writes point into infos and views, which must not reallocate.
    infos_.clear();
    views_.clear();
    writes_.clear();
    infos_.reserve(ShaderInterface::kMaxBindings);
    views_.reserve(ShaderInterface::kMaxBindings);
    writes_.reserve(ShaderInterface::kMaxBindings);
    for (std::uint32_t i = 0; i < ShaderInterface::kMaxBindings; ++i) {
        if (!(pipeline.bindings() >> i & 1u)) continue;
        const Buffer::Range& r = bindings[i];
        auto at = [&] {  // made only when thrown
            return std::string("gpu::Commands::dispatch of ") + pipeline.name() + ": binding " + std::to_string(i) +
                   " (" + pipeline.interface().names[i] + ")";
        };
        if (!r.buffer || r.buffer->handle() == VK_NULL_HANDLE) throw Error(at() + " has no buffer (resize it first)");
        const bool texel = (pipeline.texel_bindings() >> i) & 1;
        if (texel != (r.texel_format != VK_FORMAT_UNDEFINED))
            throw Error(at() + (texel ? " is" : " is not") + " a texel buffer in the shader; bind it with Buffer::" +
                        (texel ? "texels" : "range"));
        if (r.offset + r.bytes > r.buffer->size()) throw Error(at() + ": the range is outside its buffer");
        VkWriteDescriptorSet w{};
        w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        w.dstSet = set;
        w.dstBinding = i;
        w.descriptorCount = 1;
        if (texel) {
            const std::size_t texel_bytes = r.texel_format == VK_FORMAT_R32_UINT ? 4 : 16;
            if (r.bytes / texel_bytes > lim.maxTexelBufferElements || r.offset % lim.minTexelBufferOffsetAlignment ||
                r.bytes % texel_bytes)
                throw Error(at() + " covers " + std::to_string(r.bytes / texel_bytes) + " texels at offset " +
                            std::to_string(r.offset) + " (maxTexelBufferElements " +
                            std::to_string(lim.maxTexelBufferElements) + ", alignment " +
                            std::to_string(lim.minTexelBufferOffsetAlignment) + ")");
            views_.push_back(r.buffer->view(r.texel_format, r.offset, r.bytes));
            w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
            w.pTexelBufferView = &views_.back();
        } else {
            if (r.bytes > lim.maxStorageBufferRange)
                throw Error(at() + " covers " + std::to_string(r.bytes) + " bytes, over maxStorageBufferRange " +
                            std::to_string(lim.maxStorageBufferRange) + " (split the work into chunks)");
            if (r.offset % lim.minStorageBufferOffsetAlignment) throw Error(at() + ": the range is misaligned");
            infos_.push_back({r.buffer->handle(), r.offset, r.bytes});
            w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w.pBufferInfo = &infos_.back();
        }
        writes_.push_back(w);
    }
    ctx_.fn().vkUpdateDescriptorSets(ctx_.device(), static_cast<std::uint32_t>(writes_.size()), writes_.data(), 0, nullptr);
}

void Commands::dispatch(const ComputePipeline& pipeline, const Bindings& bindings, const void* push,
                        std::size_t push_bytes, std::uint32_t gx, std::uint32_t gy, std::uint32_t gz) {
    check_dispatch(pipeline, bindings, push_bytes, gx, gy, gz);
    if (gx == 0 || gy == 0 || gz == 0) return;
    if (!same_as_bound(pipeline, bindings)) {
        const VkDescriptorSet set = next_set(pipeline.set_layout());
        write_set(set, pipeline, bindings);
        ctx_.fn().vkCmdBindPipeline(rec_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
        ctx_.fn().vkCmdBindDescriptorSets(rec_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1, &set, 0, nullptr);
        bound_pipeline_ = &pipeline;
        for (std::uint32_t i = 0; i < ShaderInterface::kMaxBindings; ++i) {
            bound_ranges_[i] = bindings[i];
            bound_handles_[i] = bindings[i].buffer ? bindings[i].buffer->handle() : VK_NULL_HANDLE;
        }
    }
    if (push_bytes)
        ctx_.fn().vkCmdPushConstants(rec_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                                     static_cast<std::uint32_t>(push_bytes), push);
    ctx_.fn().vkCmdDispatch(rec_, gx, gy, gz);
}

void Commands::barrier() {
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         0, 1, &mb, 0, nullptr, 0, nullptr);
}

void Commands::barrier_after_caller_writes() {
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;  // and write after write
    ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void Commands::download(const Buffer& b) {
    if (!recording_) throw Error("gpu::Commands::download outside begin()/submit()");
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    if (b.staged()) {
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                             1, &mb, 0, nullptr, 0, nullptr);
        VkBufferCopy region{0, 0, b.size()};
        ctx_.fn().vkCmdCopyBuffer(rec_, b.buffer_, b.staging_, 1, &region);
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0,
                             nullptr, 0, nullptr);
    } else {
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        ctx_.fn().vkCmdPipelineBarrier(rec_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                             &mb, 0, nullptr, 0, nullptr);
    }
}

void Commands::submit() { submit(Semaphores{}); }

void Commands::submit(const Semaphores& sync) {
    if (!recording_ || external_) throw Error("gpu::Commands::submit without begin()");
    if (queries_) ctx_.fn().vkCmdWriteTimestamp(rec_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 1);
    recording_ = false;
    check(ctx_.fn().vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
    check(ctx_.fn().vkResetFences(ctx_.device(), 1, &fence_), "vkResetFences");
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd_;
    // Semaphores of the caller's frame: binary, or timeline where a value is given.
    VkTimelineSemaphoreSubmitInfo ti{};
    ti.sType = VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO;
    if (sync.wait) {
        si.waitSemaphoreCount = 1;
        si.pWaitSemaphores = &sync.wait;
        si.pWaitDstStageMask = &sync.wait_stage;
        ti.waitSemaphoreValueCount = 1;
        ti.pWaitSemaphoreValues = &sync.wait_value;
    }
    if (sync.signal) {
        si.signalSemaphoreCount = 1;
        si.pSignalSemaphores = &sync.signal;
        ti.signalSemaphoreValueCount = 1;
        ti.pSignalSemaphoreValues = &sync.signal_value;
    }
    if ((sync.wait && sync.wait_value) || (sync.signal && sync.signal_value)) si.pNext = &ti;
    std::lock_guard lock(ctx_.queue_mutex());
    ctx_.check_device(ctx_.fn().vkQueueSubmit(ctx_.queue(), 1, &si, fence_), "vkQueueSubmit");
    pending_ = true;
}

void Commands::wait() {
    if (!pending_) return;
    VkResult r = ctx_.fn().vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, ctx_.wait_timeout_ns());
    if (r == VK_TIMEOUT) {
        // The work may still be running and using its buffers: keep pending_, so the next begin()
        // and the destructor wait for it again rather than reuse or free memory under it.
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%g", ctx_.wait_timeout_seconds());
        throw Error(std::string("Vulkan device ") + ctx_.info().name + " did not finish a submission within " + seconds +
                    " s (wait_timeout_seconds): a hung device, or other work ahead of quatvk's on its queue; "
                    "the next call waits for it again");
    }
    pending_ = false;
    ctx_.check_device(r, "vkWaitForFences");
    read_timestamps();
}

bool Commands::poll() noexcept {
    if (!pending_) return true;
    if (ctx_.fn().vkGetFenceStatus(ctx_.device(), fence_) != VK_SUCCESS) return false;
    pending_ = false;
    read_timestamps();
    return true;
}

void Commands::read_timestamps() {
    device_seconds_ = 0;
    if (queries_) {
        std::uint64_t ts[2] = {0, 0};
        if (ctx_.fn().vkGetQueryPoolResults(ctx_.device(), queries_, 0, 2, sizeof ts, ts, sizeof(std::uint64_t),
                                  VK_QUERY_RESULT_64_BIT) == VK_SUCCESS && ts[1] >= ts[0])
            device_seconds_ = static_cast<double>(ts[1] - ts[0]) * ctx_.timestamp_period_s();
    }
}

std::size_t dispatch_limit(const Context& ctx, std::uint32_t local_size, std::size_t max_per_dispatch) {
    std::size_t limit = static_cast<std::size_t>(ctx.limits().maxComputeWorkGroupCount[0]) * local_size;
    if (max_per_dispatch) limit = std::min(limit, max_per_dispatch);
    return std::max<std::size_t>(local_size, limit / local_size * local_size);
}

}  // namespace quatvk::gpu
