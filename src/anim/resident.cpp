// ResidentSet: a built set's buffers on one device, written once, and the pipelines that sample
// it, made once per variant and shared by every engine over the set.
#include <quatvk/anim_resident.hpp>

#include "anim/engine_impl.hpp"
#include "anim/set_access.hpp"
#include "anim/set_layout.hpp"

#include <atomic>
#include <bit>

namespace quatvk::anim {

namespace {
std::atomic<std::uint64_t> next_set_id{1};
}

namespace {

using detail::ClipArray;
using detail::kClipArrays;

std::size_t element_bytes(ClipArray a) {
    switch (a) {
        case ClipArray::tracks: return sizeof(glm::uvec4);
        case ClipArray::times: return sizeof(float);
        case ClipArray::values: return sizeof(glm::vec4);
        case ClipArray::packed: return sizeof(std::uint32_t);
        case ClipArray::grid_joints: return sizeof(glm::uvec4);
    }
    return 1;
}

// The elements [lo, hi) of each clip array a run of clips refers to.
struct Extent {
    std::uint64_t lo[kClipArrays], hi[kClipArrays];
    Extent() {
        for (std::size_t a = 0; a < kClipArrays; ++a) lo[a] = ~std::uint64_t(0), hi[a] = 0;
    }
    void add(ClipArray a, std::uint64_t first, std::uint64_t count) {
        if (count == 0) return;
        const auto i = static_cast<std::size_t>(a);
        lo[i] = std::min(lo[i], first & ~std::uint64_t(1));  // even: 8-byte aligned ranges stay so
        hi[i] = std::max(hi[i], first + count);
    }
    void add(const Extent& o) {
        for (std::size_t a = 0; a < kClipArrays; ++a) lo[a] = std::min(lo[a], o.lo[a]), hi[a] = std::max(hi[a], o.hi[a]);
    }
    std::uint64_t bytes(std::size_t a) const { return hi[a] > lo[a] ? (hi[a] - lo[a]) * element_bytes(ClipArray(a)) : 0; }
    std::uint64_t base(ClipArray a) const {
        const auto i = static_cast<std::size_t>(a);
        return hi[i] > lo[i] ? lo[i] : 0;
    }
};

template <class T> std::vector<T> slice(const std::vector<T>& v, const Extent& e, ClipArray a) {
    const auto i = static_cast<std::size_t>(a);
    if (e.hi[i] <= e.lo[i]) return {};
    return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(e.lo[i]), v.begin() + static_cast<std::ptrdiff_t>(e.hi[i]));
}

using Page = ResidentSet::Impl::Page;

// The bytes one binding may cover: the device's maxStorageBufferRange, or the caller's
// max_set_buffer_bytes where smaller (then named so in the error).
struct BindingLimit {
    std::size_t bytes;
    std::string name;

    BindingLimit(const gpu::Context& ctx, const ResidentSetOptions& options) {
        const std::size_t device_limit = ctx.limits().maxStorageBufferRange;
        bytes = options.max_set_buffer_bytes ? std::min(options.max_set_buffer_bytes, device_limit) : device_limit;
        name = options.max_set_buffer_bytes && bytes < device_limit ? std::string("max_set_buffer_bytes")
                                                                    : "maxStorageBufferRange of " + ctx.info().name;
    }
    void fits(const std::string& what, std::size_t need) const {
        if (need > bytes)
            throw InvalidInput("animation set too large for the GPU: " + what + " need " + std::to_string(need) +
                               " bytes in one buffer, over the " + std::to_string(bytes) + " bytes one binding may cover (" +
                               name + ")");
    }
};

// The arrays that are not paged: each must fit one binding as a whole.
void check_whole_arrays(const detail::SetArrays& A, const BindingLimit& limit) {
    limit.fits("its joint records", A.joints.size() * sizeof(GpuJoint));
    limit.fits("its inverse bind matrices", A.binds.size() * sizeof(glm::vec4));
    limit.fits("its level lists", A.levels.size() * sizeof(std::uint32_t));
    limit.fits("its clip ranges", A.clip_summaries.size() * sizeof(glm::vec4));
    limit.fits("its morph records", A.morph.size() * sizeof(glm::uvec4));  // not paged: weights are small
    limit.fits("its morph weights", A.morph_values.size() * sizeof(float));
}

// Pages: clips in order, a page closed where the next clip would take one of its arrays past
// one binding. One page where the whole set fits (`one_page`): its arrays as they are.
// (first clip, extent) per page.
std::vector<std::pair<std::size_t, Extent>> page_cuts(const GpuAnimationSet& set, const BindingLimit& limit, bool& one_page) {
    const std::size_t clip_count = detail::arrays(set).clip_summaries.size();
    std::vector<Extent> clip_extent(clip_count);
    for (std::size_t c = 0; c < clip_count; ++c)
        detail::visit_clip_data(set, c, [&](ClipArray a, std::uint64_t first, std::uint64_t count, const std::string&) {
            clip_extent[c].add(a, first, count);
        });
    std::vector<std::pair<std::size_t, Extent>> cuts;
    Extent whole;
    for (const Extent& e : clip_extent) whole.add(e);
    one_page = true;
    for (std::size_t a = 0; a < kClipArrays; ++a) one_page = one_page && whole.bytes(a) <= limit.bytes;
    if (one_page) {
        Extent all;
        for (std::size_t a = 0; a < kClipArrays; ++a) all.lo[a] = 0, all.hi[a] = detail::array_size(set, ClipArray(a));
        cuts.push_back({0, all});
    } else {
        for (std::size_t c = 0; c < clip_count; ++c) {
            for (std::size_t a = 0; a < kClipArrays; ++a)
                limit.fits("clip " + std::to_string(c) + "'s " + detail::array_name(ClipArray(a)), clip_extent[c].bytes(a));
            Extent grown = cuts.empty() ? Extent{} : cuts.back().second;
            grown.add(clip_extent[c]);
            bool fit = !cuts.empty();
            for (std::size_t a = 0; a < kClipArrays; ++a) fit = fit && grown.bytes(a) <= limit.bytes;
            if (fit) cuts.back().second = grown;
            else cuts.push_back({c, clip_extent[c]});
        }
    }
    return cuts;
}

// Clips [c0, c1)'s records (`clips`, from 2·c0) and their track descriptors (`tracks`, the page's
// slice e) rebased to the page's arrays.
void rebase_page_records(const detail::SetArrays& A, const Extent& e, std::size_t c0, std::size_t c1,
                         std::vector<glm::uvec4>& clips, std::vector<glm::uvec4>& tracks) {
    // An offset into array a, relative to the page's slice (0 where the record reads
    // nothing there: its range is empty, and may lie before the slice).
    const auto rebase = [&](std::uint32_t x, ClipArray a) {
        const auto b = static_cast<std::uint32_t>(e.base(a));
        return x >= b ? x - b : 0u;
    };
    std::vector<bool> rebased(tracks.size(), false);
    for (std::size_t c = c0; c < c1; ++c) {
        glm::uvec4& a = clips[2 * (c - c0)];
        glm::uvec4& g = clips[2 * (c - c0) + 1];
        if (A.clip_summaries[c].compact) {  // no track table; g.x and g.z are the start and rate
            g.w = rebase(g.w, ClipArray::grid_joints);
            a.w = rebase(a.w, ClipArray::packed);
            continue;
        }
        const std::uint32_t table = a.y ? rebase(a.x, ClipArray::tracks) : 0u;
        for (std::uint32_t d = 0; d < 3 * a.y; ++d) {
            glm::uvec4& t = tracks[table + d];
            if ((t.z & QUATVK_TRACK_KEY_MASK) == 0 || rebased[table + d]) continue;
            rebased[table + d] = true;
            const bool quantized = ((t.z >> QUATVK_TRACK_FLAGS_SHIFT) & QUATVK_TRACK_QUANTIZED) != 0;
            t.x = rebase(t.x, ClipArray::times);
            t.y = rebase(t.y, quantized ? ClipArray::packed : ClipArray::values);
        }
        a.x = table;
        if (A.clip_summaries[c].grid) {
            g.x = rebase(g.x, ClipArray::times);
            g.z = rebase(g.z, ClipArray::values);
            g.w = rebase(g.w, ClipArray::grid_joints);
            a.w = rebase(a.w, ClipArray::packed);
        }
    }
    for (std::size_t k = 0; k < tracks.size(); ++k)  // another page's descriptors: never read here
        if (!rebased[k]) tracks[k].z = 0;
}

// The clip data of clips [c0, c1) into `page`: slices of the set's arrays, records rebased.
void write_page(Page& page, const detail::SetArrays& A, const Extent& e, std::size_t c0, std::size_t c1, bool one_page) {
    if (one_page) {  // the arrays as built: written straight from the set, no host copy
        write(page.clips, A.clips);
        write(page.tracks, A.tracks);
        write(page.times, A.times);
        write(page.values, A.values);
        write(page.grid_joints, A.grid_joints);
        write(page.packed, A.packed);
        return;
    }
    std::vector<glm::uvec4> clips(A.clips.begin() + static_cast<std::ptrdiff_t>(2 * c0),
                                  A.clips.begin() + static_cast<std::ptrdiff_t>(2 * c1));
    std::vector<glm::uvec4> tracks = slice(A.tracks, e, ClipArray::tracks);
    rebase_page_records(A, e, c0, c1, clips, tracks);
    write(page.clips, clips);
    write(page.tracks, tracks);
    write(page.times, slice(A.times, e, ClipArray::times));
    write(page.values, slice(A.values, e, ClipArray::values));
    write(page.grid_joints, slice(A.grid_joints, e, ClipArray::grid_joints));
    write(page.packed, slice(A.packed, e, ClipArray::packed));
}

// Per skeleton, its morph slots (joint, first weight) and their defaults in order, from its records.
void read_morph_slots(const detail::SetArrays& A, std::vector<std::vector<glm::uvec2>>& slots,
                      std::vector<std::vector<float>>& defaults) {
    slots.resize(A.skeleton_summaries.size());
    defaults.resize(A.skeleton_summaries.size());
    for (std::size_t sk = 0; !A.morph.empty() && sk < slots.size(); ++sk)
        for (std::uint32_t k = 0; k < A.morph[sk].y; ++k) {
            const glm::uvec4 slot = A.morph[A.morph[sk].x + k];  // (joint, K, first default, first weight)
            slots[sk].emplace_back(slot.x, slot.w);
            defaults[sk].insert(defaults[sk].end(), A.morph_values.begin() + slot.z, A.morph_values.begin() + slot.z + slot.y);
        }
}

// Every buffer's texel view within maxTexelBufferElements (texels of 16 bytes, Times and Packed of 4).
bool texel_views_fit(const ResidentSet::Impl& r) {
    const std::size_t max_texels = r.ctx.limits().maxTexelBufferElements;
    bool fit = std::max({r.joints.size(), r.binds.size()}) / 16 <= max_texels;
    for (const Page& g : r.pages)
        fit = fit && std::max(g.packed.size(), g.times.size()) / 4 <= max_texels &&
              std::max({g.tracks.size(), g.values.size(), g.grid_joints.size()}) / 16 <= max_texels;
    return fit;
}

}  // namespace

ResidentSet::Impl::Impl(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options)
    : context(device.context()),
      ctx(*context),
      skeletons(ctx), joints(ctx), binds(ctx), level_lists(ctx), clip_ranges(ctx), morph(ctx), morph_values(ctx),
      id(next_set_id++) {
    const detail::SetArrays& A = detail::arrays(set);
    // Any set, built or hand-made: every index the shaders follow stays inside its array.
    detail::check_layout(set, "ResidentSet");
    // Refused before anything is allocated.
    const BindingLimit limit(ctx, options);
    check_whole_arrays(A, limit);
    bool one_page = true;
    const std::vector<std::pair<std::size_t, Extent>> cuts = page_cuts(set, limit, one_page);
    const std::size_t clip_count = A.clip_summaries.size();
    for (std::size_t p = 0; p < cuts.size(); ++p) {
        const std::size_t c0 = cuts[p].first, c1 = p + 1 < cuts.size() ? cuts[p + 1].first : clip_count;
        Page& page = pages.emplace_back(ctx);
        page.first_clip = static_cast<std::uint32_t>(c0);
        page.clip_count = static_cast<std::uint32_t>(c1 - c0);
        for (std::size_t c = c0; c < c1; ++c) clip_page.push_back(static_cast<std::uint32_t>(p));
        write_page(page, A, cuts[p].second, c0, c1, one_page);
    }
    if (pages.empty()) {  // no clips: one empty page, so that every binding has a buffer
        Page& page = pages.emplace_back(ctx);
        for (gpu::Buffer* b : {&page.clips, &page.tracks, &page.times, &page.values, &page.grid_joints, &page.packed})
            b->resize(16);
    }
    write(skeletons, A.skeletons);
    write(joints, A.joints);
    write(binds, A.binds);
    write(level_lists, A.levels);
    write(morph, A.morph);
    write(morph_values, A.morph_values);
    has_weights = !A.morph.empty();
    read_morph_slots(A, morph_slots, morph_defaults);
    features = A.features;
    skeleton_info = A.skeleton_summaries;
    clip_info = A.clip_summaries;
    level_width = A.level_width;
    any_bind = A.features.has_bind;
    std::vector<glm::vec4> ranges;
    for (const ClipInfo& c : clip_info)
        ranges.emplace_back(c.start, c.end, std::bit_cast<float>(static_cast<std::uint32_t>(c.min_joints)), 0.0f);
    write(clip_ranges, ranges);
    for (const SkeletonInfo& sk : skeleton_info) max_joints = std::max<std::size_t>(max_joints, sk.joints);
    // Texel reads where the device has them and every view stays within maxTexelBufferElements.
    texel_reads = options.texel_reads && ctx.texel_reads() && texel_views_fit(*this);
    if (texel_reads) {  // made now, so that dispatches on several threads only look them up
        for (std::size_t page = 0; page < pages.size(); ++page)
            for (std::uint32_t binding = 0; binding < QUATVK_ANIM_BINDINGS; ++binding)
                if (kAnimTexelBindings >> binding & 1u) {
                    const gpu::Buffer& b = *resident_buffer(binding, page);
                    b.view(anim_texel_format(binding), 0, b.size());
                }
    }
    gpu::Commands cmd(ctx);
    cmd.begin();
    for (gpu::Buffer* buffer : {&skeletons, &joints, &binds, &level_lists, &clip_ranges, &morph, &morph_values})
        cmd.upload(*buffer);
    for (Page& g : pages)
        for (gpu::Buffer* buffer : {&g.clips, &g.tracks, &g.times, &g.values, &g.grid_joints, &g.packed}) cmd.upload(*buffer);
    cmd.run();
}

std::size_t ResidentSet::Impl::device_bytes() const {
    std::size_t bytes = 0;
    for (const gpu::Buffer* b : {&skeletons, &joints, &binds, &level_lists, &clip_ranges, &morph, &morph_values})
        bytes += b->size();
    for (const Page& g : pages)
        for (const gpu::Buffer* b : {&g.clips, &g.tracks, &g.times, &g.values, &g.grid_joints, &g.packed})
            bytes += b->size();
    return bytes;
}

gpu::ComputePipeline& ResidentSet::Impl::grid_pipeline(bool hierarchy, bool write_local, bool int64_access,
                                                       bool write_skin) const {
    // 64-bit buffer accesses where the device has shaderInt64 (anim_pose_grid64; same results).
    const PipelineFeatures& f = features;
    const GridVariant gv{write_local, f.has_bind && write_skin, f.scale_used, ctx.shader_int64() && int64_access,
                         f.slerp_terms, hierarchy, f.quantized_rotations, f.quantized_vectors, f.has_compact,
                         f.has_float_grid || !f.has_compact, texel_reads};
    static const gpu::ShaderBuilds builds{QUATVK_SHADER(anim_pose_grid), QUATVK_SHADER(anim_pose_grid64),
                                          QUATVK_SHADER(anim_pose_grid_texel), QUATVK_SHADER(anim_pose_grid_texel64)};
    return ctx.pipeline(builds.pick(gv.texel, gv.int64), gv.specialization());
}

gpu::ComputePipeline& ResidentSet::Impl::serial_pipeline(bool hierarchy, bool write_local, bool write_skin) const {
    const PipelineFeatures& f = features;
    const SerialVariant sv{write_local, f.has_bind && write_skin, f.has_step, f.has_cubic, f.has_search, f.has_scale,
                           f.slerp_terms, hierarchy, f.has_quantized, f.has_compact, texel_reads};
    static const gpu::ShaderBuilds builds{QUATVK_SHADER(anim_pose_serial), {}, QUATVK_SHADER(anim_pose_serial_texel), {}};
    return ctx.pipeline(builds.pick(sv.texel, false), sv.specialization());
}

ResidentSet::ResidentSet(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options)
    : impl_(std::make_shared<Impl>(device, set, options)) {}
ResidentSet::ResidentSet(const Device& device, const AnimationSet& set, const ResidentSetOptions& options)
    : ResidentSet(device, build(set), options) {}
ResidentSet::ResidentSet(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::size_t ResidentSet::device_bytes() const { return impl_->device_bytes(); }
std::size_t ResidentSet::skeleton_count() const { return impl_->skeleton_info.size(); }
std::size_t ResidentSet::clip_count() const { return impl_->clip_info.size(); }
std::size_t ResidentSet::pages() const { return impl_->pages.size(); }
Device ResidentSet::device() const { return Device(impl_->context); }

}  // namespace quatvk::anim
