// The layout contract of a built set (set_layout.hpp): the ranges each clip's records refer to,
// as the shaders read them (shaders/anim_sample.glsl, anim_grid.glsl), and the whole check.
#include "anim/set_layout.hpp"

#include "anim/compact.hpp"
#include "anim/quantize.hpp"  // key_words
#include "anim/set_access.hpp"
#include "shared.h"           // shaders/shared.h: the track descriptor bits

#include <bit>
#include <cmath>

namespace quatvk::anim::detail {

std::size_t array_size(const GpuAnimationSet& set, ClipArray a) {
    const SetArrays& A = arrays(set);
    switch (a) {
        case ClipArray::tracks: return A.tracks.size();
        case ClipArray::times: return A.times.size();
        case ClipArray::values: return A.values.size();
        case ClipArray::packed: return A.packed.size();
        case ClipArray::grid_joints: return A.grid_joints.size();
    }
    return 0;
}

const char* array_name(ClipArray a) {
    switch (a) {
        case ClipArray::tracks: return "track records";
        case ClipArray::times: return "key times";
        case ClipArray::values: return "key values";
        case ClipArray::packed: return "quantized keys";
        case ClipArray::grid_joints: return "grid joint records";
    }
    return "?";
}

compact::View compact_view(const GpuAnimationSet& set, std::size_t c, std::vector<std::uint32_t>& paths) {
    const SetArrays& A = arrays(set);
    const glm::uvec4 a = A.clips[2 * c], g = A.clips[2 * c + 1];
    paths.assign(a.y, 0u);
    // The paths are the same in every skeleton's records; the first skeleton with the joint has it.
    std::size_t first = 0;
    for (const auto& s : A.skeleton_summaries) {
        for (std::uint32_t j = 0; j < a.y && j < s.joints; ++j)
            if (g.w + first + j < A.grid_joints.size()) paths[j] = A.grid_joints[g.w + first + j].w >> QUATVK_TRACK_FLAGS_SHIFT;
        if (s.joints >= a.y) break;
        first += s.joints;
    }
    const std::size_t p = std::min<std::size_t>(a.w, A.packed.size());
    return {std::span<const std::uint32_t>(A.packed).subspan(p), paths, g.y};
}

std::uint64_t compact_words(const GpuAnimationSet& set, std::size_t c) {
    std::vector<std::uint32_t> paths;
    const compact::View v = compact_view(set, c, paths);
    compact::check(v, "compact clip");
    return compact::word_count(v);
}

void visit_clip_data(const GpuAnimationSet& set, std::size_t c, const ClipDataVisitor& visit) {
    const SetArrays& A = arrays(set);
    const glm::uvec4 a = A.clips[2 * c], g = A.clips[2 * c + 1];
    if (A.clip_summaries[c].compact) {  // its words (check_layout checks them with compact::check)
        const std::uint64_t words = a.w <= A.packed.size() ? compact_words(set, c) : 0;
        visit(ClipArray::packed, a.w, words, "compact keys");
        visit(ClipArray::grid_joints, g.w, A.joints.size(), "grid record");
        return;
    }
    visit(ClipArray::tracks, a.x, 3ull * a.y, "track table");
    for (std::uint32_t d = 0; d < 3 * a.y; ++d) {
        const glm::uvec4 t = A.tracks[a.x + d];
        const std::uint32_t keys = t.z & QUATVK_TRACK_KEY_MASK, flags = t.z >> QUATVK_TRACK_FLAGS_SHIFT;
        if (keys == 0) continue;  // no track: the rest value
        const std::string what = "track " + std::to_string(d) + " keys";
        visit(ClipArray::times, t.x, keys, what);
        if (flags & QUATVK_TRACK_QUANTIZED)  // its keys (and a vector's range first) in packed
            visit(ClipArray::packed, t.y, (d % 3 == 0 ? 0 : QUATVK_QUANT_RANGE_WORDS) + quantize::key_words(keys), what);
        else  // one vec4 per key, three per CUBICSPLINE key
            visit(ClipArray::values, t.y,
                  std::uint64_t(keys) * ((flags & QUATVK_TRACK_INTERPOLATION_MASK) == QUATVK_INTERPOLATION_CUBIC ? 3 : 1),
                  what);
    }
    if (!A.clip_summaries[c].grid) return;
    // The blocks as the grid shader reads them for the set's formats (anim_grid.glsl).
    const std::uint32_t qmask = (A.features.quantized_rotations ? 1u : 0u) | (A.features.quantized_vectors ? 6u : 0u);
    const std::uint64_t blocks = static_cast<std::uint64_t>(std::popcount(a.z & ~qmask));
    const std::uint64_t qblocks = static_cast<std::uint64_t>(std::popcount(a.z & qmask));
    const std::uint64_t ranges = static_cast<std::uint64_t>(std::popcount(a.z & qmask & 6u));
    visit(ClipArray::times, g.x, g.y, "grid record");
    visit(ClipArray::values, g.z, g.y * blocks * a.y, "grid record");
    if (qblocks > 0)
        visit(ClipArray::packed, a.w, QUATVK_QUANT_RANGE_WORDS * ranges * a.y + quantize::key_words(g.y * qblocks * a.y),
              "grid record");
    visit(ClipArray::grid_joints, g.w, A.joints.size(), "grid record");
}

namespace {

// [first, first + count) inside an array of `size` elements (without overflow).
bool within(std::uint64_t first, std::uint64_t count, std::uint64_t size) { return first <= size && count <= size - first; }

// The morph records as anim_weights.comp follows them (anim_build.hpp Arrays::morph).
template <class Bad> void check_morph_layout(const GpuAnimationSet& set, const Bad& bad) {
    const SetArrays& A = arrays(set);
    const std::size_t S = A.skeleton_summaries.size(), C = A.clip_summaries.size();
    const std::uint64_t values = A.morph_values.size();
    if (A.morph.empty()) {
        if (!A.morph_values.empty()) bad("morph values without records");
        for (const auto& s : A.skeleton_summaries)
            if (s.weights) bad("morph weights without records");
        return;
    }
    if (A.morph.size() < S + C) bad("morph records");
    for (std::size_t s = 0; s < S; ++s) {
        const glm::uvec4 r = A.morph[s];
        if (r.x < S + C || !within(r.x, r.y, A.morph.size()) || r.z != A.skeleton_summaries[s].weights)
            bad("skeleton " + std::to_string(s) + " morph record");
        std::uint64_t next = 0;  // slots follow one another in an instance's weights
        for (std::uint32_t k = 0; k < r.y; ++k) {
            const glm::uvec4 slot = A.morph[r.x + k];
            if (slot.y == 0 || slot.w != next || !within(slot.z, slot.y, values))
                bad("skeleton " + std::to_string(s) + " morph slot " + std::to_string(k));
            next += slot.y;
        }
        if (next != r.z) bad("skeleton " + std::to_string(s) + " morph weights");
    }
    for (std::size_t c = 0; c < C; ++c) {
        const glm::uvec4 r = A.morph[S + c];
        if (r.x < S + C || !within(r.x, r.y, A.morph.size())) bad("clip " + std::to_string(c) + " morph record");
        for (std::uint32_t k = 0; k < r.y; ++k) {
            const glm::uvec4 t = A.morph[r.x + k];
            const std::uint64_t targets = t.y & 0xffffu, interp = t.y >> 16;
            const std::uint64_t per_key = targets * (interp == QUATVK_INTERPOLATION_CUBIC ? 3 : 1);
            if (targets == 0 || interp > QUATVK_INTERPOLATION_CUBIC || t.z == 0 || !within(t.w, t.z * (1 + per_key), values))
                bad("clip " + std::to_string(c) + " weight track " + std::to_string(k));
        }
    }
}

// The skeleton records, their level lists, inverse binds and joints' parents.
template <class Bad> void check_skeleton_layout(const GpuAnimationSet& set, const Bad& bad) {
    const SetArrays& A = arrays(set);
    std::size_t joints = 0;
    for (const auto& s : A.skeleton_summaries) joints += s.joints;
    if (joints != A.joints.size() || A.features.slerp_terms < 1 || A.features.slerp_terms > 8)
        bad("joint counts or features out of range");
    std::uint64_t joint0 = 0;
    for (std::size_t s = 0; s < A.skeleton_summaries.size(); ++s) {
        const glm::uvec4 a = A.skeletons[2 * s], b = A.skeletons[2 * s + 1];
        const std::uint32_t n = A.skeleton_summaries[s].joints;
        if (a.x != joint0 || a.y != n) bad("skeleton " + std::to_string(s) + " joint range");
        if (!within(a.z, std::uint64_t(a.w) + 1 + n, A.levels.size()) || a.w > n || A.level_width.size() < a.w)
            bad("skeleton " + std::to_string(s) + " levels");
        for (std::uint32_t k = 0; k <= a.w; ++k)
            if (A.levels[a.z + k] > n) bad("skeleton " + std::to_string(s) + " level starts");
        for (std::uint32_t k = 0; k < n; ++k)
            if (A.levels[a.z + a.w + 1 + k] >= n) bad("skeleton " + std::to_string(s) + " level order");
        const bool has_bind = b.x != QUATVK_NO_BIND;
        if (has_bind != A.skeleton_summaries[s].has_bind || (has_bind && !within(3ull * b.x, 3ull * n, A.binds.size())))
            bad("skeleton " + std::to_string(s) + " inverse binds");
        for (std::uint32_t k = 0; k < n; ++k) {
            const GpuJoint& j = A.joints[joint0 + k];
            const float parent = j.translation.w;
            if (!(parent >= -1.0f && parent < float(k)) || float(j.info.x) != parent)
                bad("skeleton " + std::to_string(s) + " joint " + std::to_string(k) + " parent");
        }
        joint0 += n;
    }
}

// Every range clip c's records refer to inside its array (visit_clip_data).
template <class Bad> void check_clip_data(const GpuAnimationSet& set, std::size_t c, const std::string& clip, const Bad& bad) {
    visit_clip_data(set, c, [&](ClipArray array, std::uint64_t first, std::uint64_t count, const std::string& what) {
        if (!within(first, count, array_size(set, array))) bad(clip + what);
    });
}

// A compact clip: its record, its words (compact::check) and its grid joint records' paths.
template <class Bad>
void check_compact_clip_layout(const GpuAnimationSet& set, std::size_t c, const std::string& who, const Bad& bad) {
    const SetArrays& A = arrays(set);
    const glm::uvec4 a = A.clips[2 * c], g = A.clips[2 * c + 1];
    const auto& summary = A.clip_summaries[c];
    const std::string clip = "clip " + std::to_string(c) + " ";
    const bool ok = summary.grid && (a.z & QUATVK_CLIP_COMPACT) && !(a.z & ~15u) && a.x == 0 && a.y == summary.min_joints &&
                    a.w % 2 == 0 && a.w <= A.packed.size() && A.features.has_compact &&
                    std::isfinite(std::bit_cast<float>(g.x)) && std::isfinite(std::bit_cast<float>(g.z)) &&
                    (g.y == 1 || std::bit_cast<float>(g.z) > 0) && std::bit_cast<float>(g.z) >= 0 && within(g.w, A.joints.size(), A.grid_joints.size());
    if (!ok) bad(clip + "compact record");
    std::vector<std::uint32_t> paths;
    const compact::View v = compact_view(set, c, paths);
    compact::check(v, who + ": clip " + std::to_string(c));  // counts, offsets, bits and ranges inside the words
    std::size_t k = 0;
    for (const auto& sk : A.skeleton_summaries)
        for (std::uint32_t local = 0; local < sk.joints; ++local, ++k) {
            const std::uint32_t w = A.grid_joints[g.w + k].w;
            const std::uint32_t p = w >> QUATVK_TRACK_FLAGS_SHIFT;
            if ((w & QUATVK_TRACK_KEY_MASK) > local || (local >= a.y ? p != 0 : p != paths[local]) || (p & 7u & ~a.z))
                bad(clip + "grid joint " + std::to_string(k));
        }
    check_clip_data(set, c, clip, bad);
}

// A clip of float or quantized keys: its track table, its descriptors' bits, its data and, for a
// grid clip, its grid record and grid joint records.
template <class Bad> void check_clip_layout(const GpuAnimationSet& set, std::size_t c, const Bad& bad) {
    const SetArrays& A = arrays(set);
    const glm::uvec4 a = A.clips[2 * c], g = A.clips[2 * c + 1];
    const auto& summary = A.clip_summaries[c];
    const std::string clip = "clip " + std::to_string(c) + " ";
    if (a.y != summary.min_joints || !within(a.x, 3ull * a.y, A.tracks.size()) || (a.z & ~7u))
        bad(clip + "track table");
    // Bits no shader reads as meant: an unknown interpolation; a quantized track that is
    // CUBICSPLINE, or in a set whose shaders are compiled without the decoder (features).
    for (std::uint32_t d = 0; d < 3 * a.y; ++d) {
        const glm::uvec4 t = A.tracks[a.x + d];
        const std::uint32_t flags = t.z >> QUATVK_TRACK_FLAGS_SHIFT;
        if ((t.z & QUATVK_TRACK_KEY_MASK) == 0) continue;
        const std::uint32_t interp = flags & QUATVK_TRACK_INTERPOLATION_MASK;
        const bool quantized = (flags & QUATVK_TRACK_QUANTIZED) != 0;
        if (interp > QUATVK_INTERPOLATION_CUBIC ||
            (quantized && (interp == QUATVK_INTERPOLATION_CUBIC || !A.features.has_quantized)))
            bad(clip + "track " + std::to_string(d) + " keys");
    }
    check_clip_data(set, c, clip, bad);
    if (!summary.grid) return;
    const std::uint32_t qmask = (A.features.quantized_rotations ? 1u : 0u) | (A.features.quantized_vectors ? 6u : 0u);
    if (g.y == 0 || (std::popcount(a.z & qmask & 6u) && (a.w % 2))) bad(clip + "grid record");
    std::size_t k = 0;  // records follow the joints, skeleton after skeleton
    for (const auto& sk : A.skeleton_summaries)
        for (std::uint32_t local = 0; local < sk.joints; ++local, ++k) {
            const std::uint32_t w = A.grid_joints[g.w + k].w;
            if ((w & QUATVK_TRACK_KEY_MASK) > local)  // parent + 1 ≤ local
                bad(clip + "grid joint " + std::to_string(k) + " parent");
            // The paths it reads: the clip's, and none past the table (block indices stay inside).
            const std::uint32_t paths = w >> QUATVK_TRACK_FLAGS_SHIFT;
            if ((paths & ~a.z) || (local >= a.y && paths))
                bad(clip + "grid joint " + std::to_string(k) + " paths");
        }
}

}  // namespace

void check_layout(const GpuAnimationSet& set, const std::string& who) {
    const SetArrays& A = arrays(set);
    auto bad = [&](const std::string& what) { throw InvalidInput(who + ": corrupt: " + what); };
    if (A.skeletons.size() != 2 * A.skeleton_summaries.size() || A.clips.size() != 2 * A.clip_summaries.size())
        bad("skeleton or clip records do not match their summaries");
    check_skeleton_layout(set, bad);
    check_morph_layout(set, bad);
    bool any_compact = false, any_float_grid = false;  // the grid shader's variant depends on them
    for (const auto& c : A.clip_summaries) {
        any_compact = any_compact || c.compact;
        any_float_grid = any_float_grid || (c.grid && !c.compact);
    }
    if (any_compact != A.features.has_compact || any_float_grid != A.features.has_float_grid)
        bad("compact features do not match the clips");
    for (std::size_t c = 0; c < A.clip_summaries.size(); ++c) {
        if (A.clip_summaries[c].compact) check_compact_clip_layout(set, c, who, bad);
        else check_clip_layout(set, c, bad);
    }
}

}  // namespace quatvk::anim::detail
