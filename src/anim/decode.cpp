// anim::decode: a built set read back as the AnimationSet the shaders sample (anim_build.hpp), the
// CPU reference of sets that were only ever built or loaded (quatvk crowd --set FILE --verify).
#include <quatvk/anim_build.hpp>

#include <glm/gtc/type_ptr.hpp>

#include "anim/compact.hpp"
#include "anim/quantize.hpp"
#include "anim/set_access.hpp"
#include "anim/set_layout.hpp"
#include "shared.h"  // shaders/shared.h

namespace quatvk::anim {

namespace {

glm::mat4 to_mat4(const glm::vec4* rows) {
    glm::mat4 m(1.0f);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) m[c][r] = rows[r][c];
    return m;
}

}  // namespace

AnimationSet decode(const GpuAnimationSet& built) {
    detail::check_layout(built, "decode");
    const detail::SetArrays& A = detail::arrays(built);
    AnimationSet out;
    const std::size_t S = A.skeleton_summaries.size();
    for (std::size_t s = 0; s < S; ++s) {
        const glm::uvec4 a = A.skeletons[2 * s], b = A.skeletons[2 * s + 1];
        Skeleton sk;
        for (std::uint32_t j = 0; j < a.y; ++j) {
            const GpuJoint& g = A.joints[a.x + j];
            sk.parents.push_back(g.info.x);
            Transform t;
            t.rotation = glm::quat(g.rotation.w, g.rotation.x, g.rotation.y, g.rotation.z);
            t.translation = glm::vec3(g.translation);
            t.scale = glm::vec3(g.scale);
            sk.rest_pose.push_back(t);
            if (b.x != QUATVK_NO_BIND) sk.inverse_bind.push_back(to_mat4(&A.binds[3 * (std::size_t(b.x) + j)]));
        }
        if (!A.morph.empty())
            for (std::uint32_t k = 0; k < A.morph[s].y; ++k) {
                const glm::uvec4 slot = A.morph[A.morph[s].x + k];
                sk.morph_slots.push_back({static_cast<int>(slot.x), std::vector<float>(A.morph_values.begin() + slot.z,
                                                                                        A.morph_values.begin() + slot.z + slot.y)});
            }
        out.skeletons.push_back(std::move(sk));
    }
    for (std::size_t c = 0; c < A.clip_summaries.size(); ++c) {
        const auto& summary = A.clip_summaries[c];
        const glm::uvec4 a = A.clips[2 * c], g = A.clips[2 * c + 1];
        Clip clip;
        if (summary.compact) {
            std::vector<std::uint32_t> paths;
            const compact::View v = detail::compact_view(built, c, paths);
            clip = compact::to_clip(v, std::bit_cast<float>(g.x), std::bit_cast<float>(g.z), summary.end);
        } else {
            for (std::uint32_t d = 0; d < 3 * a.y; ++d) {
                const glm::uvec4 t = A.tracks[a.x + d];
                const std::uint32_t keys = t.z & QUATVK_TRACK_KEY_MASK, flags = t.z >> QUATVK_TRACK_FLAGS_SHIFT;
                if (keys == 0) continue;
                Track tr;
                tr.joint = static_cast<int>(d / 3);
                tr.path = static_cast<TrackPath>(d % 3);
                tr.interpolation = static_cast<Interpolation>(flags & QUATVK_TRACK_INTERPOLATION_MASK);
                tr.times.assign(A.times.begin() + t.x, A.times.begin() + t.x + keys);
                const bool rotation = tr.path == TrackPath::rotation;
                if (flags & QUATVK_TRACK_QUANTIZED) {
                    std::size_t half = 2 * std::size_t(t.y);
                    quantize::Range r;
                    if (!rotation) {
                        r.min = glm::make_vec3(reinterpret_cast<const float*>(&A.packed[t.y]));
                        r.extent = glm::make_vec3(reinterpret_cast<const float*>(&A.packed[t.y + 3]));
                        half += 2 * QUATVK_QUANT_RANGE_WORDS;
                    }
                    for (std::uint32_t k = 0; k < keys; ++k, half += 3) {
                        const std::uint64_t bits = quantize::get_key(A.packed, half);
                        if (rotation) {
                            const glm::vec4 q = quantize::decode_rotation(bits);
                            tr.values.insert(tr.values.end(), {q.x, q.y, q.z, q.w});
                        } else {
                            const glm::vec3 v = quantize::decode_vector(bits, r);
                            tr.values.insert(tr.values.end(), {v.x, v.y, v.z});
                        }
                    }
                } else {
                    const std::size_t elements = keys * (tr.interpolation == Interpolation::cubic_spline ? 3 : 1);
                    for (std::size_t e = 0; e < elements; ++e) {
                        const glm::vec4 v = A.values[t.y + e];
                        tr.values.insert(tr.values.end(), {v.x, v.y, v.z});
                        if (rotation) tr.values.push_back(v.w);
                    }
                }
                clip.tracks.push_back(std::move(tr));
            }
        }
        if (!A.morph.empty()) {
            const glm::uvec4 r = A.morph[S + c];
            for (std::uint32_t k = 0; k < r.y; ++k) {
                const glm::uvec4 t = A.morph[r.x + k];
                WeightTrack w;
                w.joint = static_cast<int>(t.x);
                w.targets = t.y & 0xffffu;
                w.interpolation = static_cast<Interpolation>(t.y >> 16);
                const std::size_t per_key = w.targets * (w.interpolation == Interpolation::cubic_spline ? 3 : 1);
                w.times.assign(A.morph_values.begin() + t.w, A.morph_values.begin() + t.w + t.z);
                w.values.assign(A.morph_values.begin() + t.w + t.z, A.morph_values.begin() + t.w + t.z + t.z * per_key);
                clip.weight_tracks.push_back(std::move(w));
            }
        }
        clip.start_time = summary.start;  // the built clip's range (a compact clip's resampled keys lie in it)
        clip.end_time = summary.end;
        out.clips.push_back(std::move(clip));
    }
    return out;
}

}  // namespace quatvk::anim
