// anim::build: an AnimationSet validated and packed into the arrays the shaders read (layouts in
// shaders/anim_sample.glsl and shaders/shared.h), with every decision upload() used to make on the
// fly: level order, track descriptors, the grid layout, the slerp series length, pipeline features.
#include <quatvk/anim_build.hpp>

#include <glm/gtc/type_ptr.hpp>

#include "anim/compact.hpp"
#include "anim/quantize.hpp"
#include "anim/set_layout.hpp"
#include "anim/set_access.hpp"
#include "shared.h"  // shaders/shared.h

#include <quatvk/compare.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace quatvk::anim {

namespace {

constexpr std::uint32_t kNoBind = QUATVK_NO_BIND;
constexpr std::uint32_t kUniform = QUATVK_TRACK_UNIFORM;
constexpr std::size_t kGridRecordBytes = std::size_t(32) << 20;  // grid joint records, all clips

// A clip whose tracks are all LINEAR with identical key times takes anim_pose_grid.
bool is_grid_clip(const Clip& c) {
    if (c.tracks.empty()) return false;
    for (const Track& t : c.tracks)
        if (t.interpolation != Interpolation::linear || t.times != c.tracks.front().times) return false;
    return true;
}

// Terms of the slerp series (anim_sin_ratios in shaders/anim_sample.glsl) for LINEAR rotation keys
// whose half-angle cosine x (after the shader's half-angle reduction) is at least x_min: the fewest
// of the 8 whose truncation error, evaluated here in double against sin(tθ)/sin θ, stays below
// 2e-9 for every weight t (the error grows as x falls); 8 when none does (8 terms: < 1e-8 on the
// whole range). Keys 30 per second apart (the default crowd) need 2 terms: results within float
// rounding of the 8-term series at a quarter of its multiplies (measured faster: docs/speed.md).
std::uint32_t slerp_terms_for(double x_min) {
    x_min = std::clamp(x_min - 1e-6, 0.0, 1.0);  // margin for the float dot product on the device
    if (x_min >= 1.0) return 1;
    const double theta = std::acos(x_min);
    for (std::uint32_t n = 1; n < 8; ++n) {
        double worst = 0;
        for (int k = 0; k <= 64; ++k) {
            const double t = k / 64.0;
            double acc = 1;
            for (int i = static_cast<int>(n) - 1; i >= 0; --i) {
                const double u = QUATVK_SLERP_U(i + 1.0), v = QUATVK_SLERP_V(i + 1.0);  // shared.h
                acc = 1 + (u * t * t - v) * (x_min - 1) * acc;
            }
            worst = std::max(worst, std::abs(t * acc - std::sin(t * theta) / std::sin(theta)));
        }
        if (worst <= 2e-9) return n;
    }
    return 8;
}

}  // namespace

namespace {

// Whether a track's keys are quantized under `o` (see BuildOptions: the tracks that stay float).
bool quantized_track(const Track& t, const BuildOptions& o) {
    if (t.interpolation == Interpolation::cubic_spline) return false;
    const std::size_t keys = t.times.size();
    if (t.path == TrackPath::rotation) {
        if (o.rotations == RotationFormat::float32) return false;
        if (t.interpolation == Interpolation::linear)
            for (std::size_t k = 0; k + 1 < keys; ++k) {
                double d = 0;
                for (std::size_t e = 0; e < 4; ++e) d += double(t.values[4 * k + e]) * double(t.values[4 * k + 4 + e]);
                if (std::abs(d) < kHalfTurnDot) return false;
            }
        return true;
    }
    quantize::Range r;
    return o.translations_scales != VectorFormat::float32 && quantize::range_of(t.values.data(), keys, r);
}

// The packing of one set, a step per part; `out` is written in place.
struct Builder {
    BuildOptions options;
    const AnimationSet* set = nullptr;
    BuildReport* report = nullptr;
    GpuAnimationSet built;
    detail::SetArrays& out = detail::arrays(built);
    std::vector<std::uint32_t> joint_local;  // per joint record: its index in its skeleton
    std::size_t max_joints = 0;
    PipelineFeatures& f = out.features;
    double slerp_x_min = 1;  // smallest half-angle cosine between adjacent LINEAR rotation keys

    // Joints in their skeleton's order (translation.w = the parent, exact in a float below 2^24:
    // one load gives both), level starts by a counting sort on depth, then joints level by level.
    void add_skeleton(std::size_t s, const Skeleton& skel) {
        try {
            skel.validate();
        } catch (const InvalidInput& e) {
            throw InvalidInput("skeleton " + std::to_string(s) + ": " + e.what());
        }
        const std::size_t n = skel.joint_count();
        if (n >= (1u << 24)) throw InvalidInput("skeleton " + std::to_string(s) + ": over 2^24 joints");
        max_joints = std::max(max_joints, n);
        std::vector<std::uint32_t> depth(n);
        std::uint32_t d_max = 0;
        for (std::size_t j = 0; j < n; ++j) {
            depth[j] = skel.parents[j] < 0 ? 0 : depth[static_cast<std::size_t>(skel.parents[j])] + 1;
            d_max = std::max(d_max, depth[j] + 1);
        }
        const std::uint32_t joint0 = static_cast<std::uint32_t>(out.joints.size());
        const std::uint32_t bind0 =
            skel.inverse_bind.empty() ? kNoBind : static_cast<std::uint32_t>(out.binds.size() / 3);
        const std::uint32_t level0 = static_cast<std::uint32_t>(out.levels.size());
        std::vector<std::uint32_t> start(d_max + 1, 0);
        for (std::size_t j = 0; j < n; ++j) ++start[depth[j] + 1];
        for (std::uint32_t d = 0; d < d_max; ++d) start[d + 1] += start[d];
        out.levels.insert(out.levels.end(), start.begin(), start.end());
        auto& width = out.level_width;
        if (width.size() < d_max) width.resize(d_max, 0);
        for (std::uint32_t d = 0; d < d_max; ++d) width[d] = std::max(width[d], start[d + 1] - start[d]);
        std::vector<std::uint32_t> order(n), fill(start.begin(), start.end() - 1);
        for (std::size_t j = 0; j < n; ++j) order[fill[depth[j]]++] = static_cast<std::uint32_t>(j);
        out.levels.insert(out.levels.end(), order.begin(), order.end());
        for (std::size_t j = 0; j < n; ++j) {
            const Transform& t = skel.rest_pose[j];
            glm::vec4 q(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w);
            q /= std::sqrt(glm::dot(q, q));
            joint_local.push_back(static_cast<std::uint32_t>(j));
            out.joints.push_back({q, glm::vec4(t.translation, static_cast<float>(skel.parents[j])),
                                  glm::vec4(t.scale, 0), glm::ivec4(skel.parents[j], static_cast<int>(depth[j]), 0, 0)});
            if (bind0 != kNoBind) {
                const Mat3x4 m = to_mat3x4(skel.inverse_bind[j]);
                out.binds.insert(out.binds.end(), {m.rows[0], m.rows[1], m.rows[2]});
            }
            f.scale_used = f.scale_used || t.scale != glm::vec3(1.0f);
        }
        out.skeletons.push_back({joint0, static_cast<std::uint32_t>(n), level0, d_max});
        out.skeletons.push_back({bind0, 0, 0, 0});
        out.skeleton_summaries.push_back({static_cast<std::uint32_t>(n), bind0 != kNoBind});
        f.has_bind = f.has_bind || bind0 != kNoBind;
    }

    // One track: its keys and values, and the descriptor (first time, first value,
    // keys | flags << 24, 1 / key interval where the keys come at a constant rate).
    // A quantized track's keys (and, for a translation or scale, first its range) from word
    // packed.size(): rotation keys in smallest-three, vectors in 16 bits over the range.
    std::uint32_t add_quantized_keys(const Track& t) {
        const std::size_t keys = t.times.size();
        const std::size_t w0 = out.packed.size();
        std::size_t half = 2 * w0;
        if (t.path == TrackPath::rotation) {
            out.packed.resize(w0 + quantize::key_words(keys), 0u);
            for (std::size_t k = 0; k < keys; ++k, half += 3) {
                const float* p = t.values.data() + 4 * k;
                quantize::put_key(out.packed, half, quantize::encode_rotation(glm::vec4(p[0], p[1], p[2], p[3])));
            }
        } else {
            quantize::Range r;
            quantize::range_of(t.values.data(), keys, r);
            out.packed.resize(w0 + QUATVK_QUANT_RANGE_WORDS + quantize::key_words(keys), 0u);
            for (int i = 0; i < 3; ++i) {
                out.packed[w0 + static_cast<std::size_t>(i)] = std::bit_cast<std::uint32_t>(r.min[i]);
                out.packed[w0 + 3 + static_cast<std::size_t>(i)] = std::bit_cast<std::uint32_t>(r.extent[i]);
            }
            half += 2 * QUATVK_QUANT_RANGE_WORDS;
            for (std::size_t k = 0; k < keys; ++k, half += 3) {
                const float* p = t.values.data() + 3 * k;
                quantize::put_key(out.packed, half, quantize::encode_vector(glm::vec3(p[0], p[1], p[2]), r));
            }
        }
        return static_cast<std::uint32_t>(w0);
    }

    glm::uvec4 add_track(const std::string& clip, const Track& t) {
        const std::size_t keys = t.times.size();
        const bool cubic = t.interpolation == Interpolation::cubic_spline;
        const std::size_t comps = t.path == TrackPath::rotation ? 4 : 3;
        if (keys >= (1u << 24)) throw InvalidInput("clip '" + clip + "': a track has over 2^24 keys");
        const bool quantized = quantized_track(t, options);
        std::uint32_t flags = static_cast<std::uint32_t>(t.interpolation) | (quantized ? QUATVK_TRACK_QUANTIZED : 0u);
        f.has_step = f.has_step || t.interpolation == Interpolation::step;
        f.has_cubic = f.has_cubic || cubic;
        f.has_scale = f.has_scale || t.path == TrackPath::scale;
        f.scale_used = f.scale_used || t.path == TrackPath::scale;
        f.has_quantized = f.has_quantized || quantized;
        // The series length for the keys the shader reads: the decoded ones where quantized.
        if (t.path == TrackPath::rotation && t.interpolation == Interpolation::linear)
            for (std::size_t k = 0; k + 1 < keys; ++k) {
                glm::vec4 a = glm::make_vec4(t.values.data() + 4 * k), b = glm::make_vec4(t.values.data() + 4 * k + 4);
                if (quantized) {
                    a = quantize::decode_rotation(quantize::encode_rotation(a));
                    b = quantize::decode_rotation(quantize::encode_rotation(b));
                }
                double d = 0;
                for (glm::length_t e = 0; e < 4; ++e) d += double(a[e]) * double(b[e]);
                slerp_x_min = std::min(slerp_x_min, std::sqrt(0.5 + 0.5 * std::min(std::abs(d), 1.0)));
            }
        float inv_dt = 0;
        if (keys >= 2) {
            const double t0 = t.times.front(), t1 = t.times.back();
            const double dt = (t1 - t0) / static_cast<double>(keys - 1);
            bool uniform = dt > 0;
            for (std::size_t k = 0; k < keys && uniform; ++k)
                uniform = std::abs(t.times[k] - (t0 + dt * static_cast<double>(k))) <= 1e-3 * dt;
            if (uniform) {
                flags |= kUniform;
                inv_dt = static_cast<float>(1.0 / dt);
            } else {
                f.has_search = true;
            }
        }
        const std::uint32_t first_value =
            quantized ? add_quantized_keys(t) : static_cast<std::uint32_t>(out.values.size());
        const glm::uvec4 descriptor(static_cast<std::uint32_t>(out.times.size()), first_value,
                                    static_cast<std::uint32_t>(keys) | (flags << QUATVK_TRACK_FLAGS_SHIFT),
                                    std::bit_cast<std::uint32_t>(inv_dt));
        out.times.insert(out.times.end(), t.times.begin(), t.times.end());
        if (quantized) return descriptor;
        for (std::size_t e = 0; e < keys * (cubic ? 3 : 1); ++e) {
            const float* p = t.values.data() + e * comps;
            out.values.emplace_back(p[0], p[1], p[2], comps == 4 ? p[3] : 0.0f);
        }
        return descriptor;
    }

    // A grid clip's dense values (key by key, one block of `table` joints per animated path) and
    // its records, one per joint of every skeleton: rest translation bits and
    // (parent + 1) | animated paths << 24, so the grid shader reads one record per joint.
    // Float blocks go to values, quantized ones (the set's formats) to packed from word
    // `packed0`: first six range words per joint of each quantized translation / scale block,
    // then the 48-bit keys; each array holds only its own blocks, in path order.
    glm::uvec4 add_grid(const Clip& clip, std::uint32_t table, std::uint32_t present, std::uint32_t first_time,
                        std::uint32_t& packed0) {
        const std::uint32_t qmask = (f.quantized_rotations ? 1u : 0u) | (f.quantized_vectors ? 6u : 0u);
        const std::uint32_t fpresent = present & ~qmask, qpresent = present & qmask;
        const std::uint32_t blocks = static_cast<std::uint32_t>(std::popcount(fpresent));
        const std::uint32_t qblocks = static_cast<std::uint32_t>(std::popcount(qpresent));
        const std::uint32_t ranges = static_cast<std::uint32_t>(std::popcount(qpresent & 6u));
        const std::size_t keys = clip.tracks.front().times.size();
        const std::uint32_t gj0 = static_cast<std::uint32_t>(out.grid_joints.size());
        std::vector<std::uint32_t> paths(table, 0);
        const std::size_t v0 = out.values.size();
        out.values.resize(v0 + keys * blocks * table, glm::vec4(0));
        if (out.packed.size() % 2) out.packed.push_back(0u);  // ranges 8-byte aligned: 64-bit loads (anim_grid.glsl)
        packed0 = static_cast<std::uint32_t>(out.packed.size());
        const std::size_t range_words = std::size_t(QUATVK_QUANT_RANGE_WORDS) * ranges * table;
        if (qblocks > 0) out.packed.resize(packed0 + range_words + quantize::key_words(keys * qblocks * table), 0u);
        const std::size_t half0 = 2 * (packed0 + range_words);
        for (const Track& t : clip.tracks) {
            const std::uint32_t path = static_cast<std::uint32_t>(t.path);
            const std::size_t j = static_cast<std::size_t>(t.joint);
            paths[j] |= 1u << path;
            const std::size_t comps = t.path == TrackPath::rotation ? 4 : 3;
            if ((qmask >> path) & 1u) {
                const std::uint32_t block = static_cast<std::uint32_t>(std::popcount(qpresent & ((1u << path) - 1u)));
                quantize::Range r;
                if (t.path != TrackPath::rotation) {
                    quantize::range_of(t.values.data(), keys, r);
                    const std::size_t w = packed0 + QUATVK_QUANT_RANGE_WORDS * ((block - (qpresent & 1u)) * table + j);
                    for (int i = 0; i < 3; ++i) {
                        out.packed[w + static_cast<std::size_t>(i)] = std::bit_cast<std::uint32_t>(r.min[i]);
                        out.packed[w + 3 + static_cast<std::size_t>(i)] = std::bit_cast<std::uint32_t>(r.extent[i]);
                    }
                }
                for (std::size_t k = 0; k < keys; ++k) {
                    const float* p = t.values.data() + k * comps;
                    const std::uint64_t bits = t.path == TrackPath::rotation
                                                   ? quantize::encode_rotation(glm::make_vec4(p))
                                                   : quantize::encode_vector(glm::make_vec3(p), r);
                    quantize::put_key(out.packed, half0 + 3 * ((k * qblocks + block) * table + j), bits);
                }
                continue;
            }
            const std::uint32_t block = static_cast<std::uint32_t>(std::popcount(fpresent & ((1u << path) - 1u)));
            for (std::size_t k = 0; k < keys; ++k) {
                const float* p = t.values.data() + k * comps;
                out.values[v0 + (k * blocks + block) * table + j] = glm::vec4(p[0], p[1], p[2], comps == 4 ? p[3] : 0.0f);
            }
        }
        for (std::size_t J = 0; J < out.joints.size(); ++J) {
            const std::uint32_t j = joint_local[J];
            const std::uint32_t g = j < table ? paths[j] : 0u;
            const GpuJoint& jt = out.joints[J];
            out.grid_joints.push_back(glm::uvec4(std::bit_cast<std::uint32_t>(jt.translation.x),
                                                 std::bit_cast<std::uint32_t>(jt.translation.y),
                                                 std::bit_cast<std::uint32_t>(jt.translation.z),
                                                 static_cast<std::uint32_t>(jt.info.x + 1) | (g << QUATVK_TRACK_FLAGS_SHIFT)));
        }
        return glm::uvec4(first_time, static_cast<std::uint32_t>(keys), static_cast<std::uint32_t>(v0), gj0);
    }

    // A clip: re-checked as Clip::build does against the largest skeleton (it may have been
    // edited after its build), its track table, and the grid layout where it qualifies.
    // A compact clip (CompressOptions) where it is within the bound, measured against the
    // original curve at every sample and halfway between; false: the clip keeps float keys.
    bool add_compact(const Clip& checked, std::uint32_t table, ClipBuildReport& rep) {
        const Skeleton* skeleton = nullptr;
        for (const Skeleton& s : set->skeletons)
            if (!skeleton && s.joint_count() >= std::max<std::uint32_t>(table, 1)) skeleton = &s;
        if (!skeleton) {
            rep.note = "no skeleton has its joints";
            return false;
        }
        if (checked.tracks.empty()) {
            rep.note = "no tracks";
            return false;
        }
        compact::Encoded enc = compact::encode(*skeleton, checked, table, options.compress);
        rep = enc.report;
        if (enc.words.empty()) return false;
        const compact::View view{enc.words, enc.paths, enc.samples};
        const Clip decoded = compact::to_clip(view, enc.start, enc.step, checked.end_time);
        // The measurement: every sample and the midpoints, the original curve against the decoded.
        std::vector<Instance> at;
        for (std::uint32_t k = 0; k < enc.samples; ++k) {
            const float t0 = compact::sample_time(enc.start, enc.step, k);
            at.push_back({0, 0, t0, WrapMode::clamp});
            if (k + 1 < enc.samples)
                at.push_back({0, 0, static_cast<float>(0.5 * (double(t0) + double(compact::sample_time(enc.start, enc.step, k + 1)))),
                              WrapMode::clamp});
        }
        const PoseBatch a = sample_cpu(AnimationSet{{*skeleton}, {checked}}, at);
        const PoseBatch b = sample_cpu(AnimationSet{{*skeleton}, {decoded}}, at);
        const VirtualVertexReport e = VirtualVertexMetric(skeleton->parents, options.compress.shell).compare(a.local, b.local);
        rep.max_error = e.max_error;
        rep.p99_error = e.p99_error;
        if (!(e.max_error <= options.compress.error)) {
            char buf[200];
            std::snprintf(buf, sizeof buf, "compact error %.3g over the bound %.3g (between samples at %.4g Hz)", e.max_error,
                          options.compress.error, rep.rate);
            rep.note = buf;
            rep.compact = false;
            return false;
        }
        for (const Track& t : decoded.tracks) {
            f.has_scale = f.has_scale || t.path == TrackPath::scale;
            f.scale_used = f.scale_used || t.path == TrackPath::scale;
            if (t.path == TrackPath::rotation)  // the series length for the decoded keys
                for (std::size_t k = 0; k + 1 < t.times.size(); ++k) {
                    double d = 0;
                    for (std::size_t c = 0; c < 4; ++c) d += double(t.values[4 * k + c]) * double(t.values[4 * k + 4 + c]);
                    slerp_x_min = std::min(slerp_x_min, std::sqrt(0.5 + 0.5 * std::min(std::abs(d), 1.0)));
                }
        }
        std::uint32_t present = 0;
        for (const std::uint32_t p : enc.paths) present |= p & 7u;
        if (out.packed.size() % 2) out.packed.push_back(0u);
        const std::uint32_t P = static_cast<std::uint32_t>(out.packed.size());
        out.packed.insert(out.packed.end(), enc.words.begin(), enc.words.end());
        const std::uint32_t gj0 = static_cast<std::uint32_t>(out.grid_joints.size());
        for (std::size_t J = 0; J < out.joints.size(); ++J) {
            const std::uint32_t j = joint_local[J];
            const GpuJoint& jt = out.joints[J];
            out.grid_joints.push_back(glm::uvec4(std::bit_cast<std::uint32_t>(jt.translation.x),
                                                 std::bit_cast<std::uint32_t>(jt.translation.y),
                                                 std::bit_cast<std::uint32_t>(jt.translation.z),
                                                 static_cast<std::uint32_t>(jt.info.x + 1) |
                                                     ((j < table ? enc.paths[j] : 0u) << QUATVK_TRACK_FLAGS_SHIFT)));
        }
        out.clips.push_back({0u, table, present | QUATVK_CLIP_COMPACT, P});
        out.clips.push_back({std::bit_cast<std::uint32_t>(enc.start), enc.samples, std::bit_cast<std::uint32_t>(enc.step), gj0});
        out.clip_summaries.push_back({checked.start_time, checked.end_time, table, true, true});
        f.has_compact = true;
        return true;
    }

    void add_clip(const Clip& clip) {
        const Clip checked = Clip::build(clip.name, clip.tracks, std::max<std::size_t>(max_joints, 1), clip.weight_tracks);
        std::uint32_t table = 0;
        for (const Track& t : checked.tracks) table = std::max(table, static_cast<std::uint32_t>(t.joint) + 1);
        if (options.compress.enabled) {
            ClipBuildReport rep;
            const bool compact = add_compact(checked, table, rep);
            rep.compact = compact;
            if (report) report->clips.push_back(rep);
            if (compact) return;
        }
        const std::uint32_t first_track = static_cast<std::uint32_t>(out.tracks.size());
        out.tracks.resize(out.tracks.size() + 3u * table, glm::uvec4(0));
        for (const Track& t : checked.tracks)
            out.tracks[first_track + 3u * static_cast<std::uint32_t>(t.joint) + static_cast<std::uint32_t>(t.path)] =
                add_track(clip.name, t);
        // The grid path while its joint records stay small (else the general path, same results),
        // and where every track has its path's format in this set (a track that stays float in a
        // quantized set: the general path, which reads the format per track).
        bool grid = is_grid_clip(checked) &&
                    (out.grid_joints.size() + out.joints.size()) * sizeof(glm::uvec4) <= kGridRecordBytes;
        for (const Track& t : checked.tracks)
            grid = grid && quantized_track(t, options) == (t.path == TrackPath::rotation ? f.quantized_rotations
                                                                                        : f.quantized_vectors);
        glm::uvec4 grid_record(0);
        std::uint32_t present = 0, packed0 = 0;
        if (grid) {
            for (const Track& t : checked.tracks) present |= 1u << static_cast<std::uint32_t>(t.path);
            const Track& first = checked.tracks.front();
            const std::uint32_t shared_times =  // the shared key times: the first track's copy
                out.tracks[first_track + 3u * static_cast<std::uint32_t>(first.joint) + static_cast<std::uint32_t>(first.path)].x;
            grid_record = add_grid(checked, table, present, shared_times, packed0);
        }
        out.clips.push_back({first_track, table, present, packed0});
        out.clips.push_back(grid_record);
        out.clip_summaries.push_back({checked.start_time, checked.end_time, table, grid});
        f.has_float_grid = f.has_float_grid || grid;
    }

    // The morph records (GpuAnimationSet::Arrays::morph), after the skeletons and clips. A weight
    // track whose K differs from a skeleton's slot of the same joint is refused: the shader samples
    // K weights into the slot without a check.
    void add_morph(const AnimationSet& set) {
        bool any = false;
        for (const Skeleton& s : set.skeletons) any = any || !s.morph_slots.empty();
        if (!any) return;  // no weights output: weight tracks are not uploaded
        auto index = [](const std::vector<glm::uvec4>& v) { return static_cast<std::uint32_t>(v.size()); };
        auto at = [](const std::vector<float>& v) { return static_cast<std::uint32_t>(v.size()); };
        std::vector<glm::uvec4>& M = out.morph;
        std::vector<float>& V = out.morph_values;
        const std::size_t S = set.skeletons.size();
        M.assign(S + set.clips.size(), glm::uvec4(0));
        for (std::size_t s = 0; s < S; ++s) {
            const Skeleton& sk = set.skeletons[s];
            M[s] = glm::uvec4(index(M), static_cast<std::uint32_t>(sk.morph_slots.size()),
                              static_cast<std::uint32_t>(sk.weight_count()), 0);
            std::uint32_t offset = 0;
            for (const Skeleton::MorphSlot& slot : sk.morph_slots) {
                const auto k = static_cast<std::uint32_t>(slot.defaults.size());
                M.push_back({static_cast<std::uint32_t>(slot.joint), k, at(V), offset});
                V.insert(V.end(), slot.defaults.begin(), slot.defaults.end());
                offset += k;
            }
            out.skeleton_summaries[s].weights = offset;
        }
        for (std::size_t c = 0; c < set.clips.size(); ++c) {
            const Clip& clip = set.clips[c];
            M[S + c] = glm::uvec4(index(M), static_cast<std::uint32_t>(clip.weight_tracks.size()), 0, 0);
            for (std::size_t i = 0; i < clip.weight_tracks.size(); ++i) {
                const WeightTrack& t = clip.weight_tracks[i];
                for (std::size_t s = 0; s < S; ++s)
                    for (const Skeleton::MorphSlot& slot : set.skeletons[s].morph_slots)
                        if (slot.joint == t.joint && slot.defaults.size() != t.targets)
                            throw InvalidInput("clip '" + clip.name + "': weight track " + std::to_string(i) + " (joint " +
                                               std::to_string(t.joint) + ") has " + std::to_string(t.targets) +
                                               " weights a key, skeleton " + std::to_string(s) + "'s morph slot of the joint " +
                                               std::to_string(slot.defaults.size()));
                if (t.targets > 0xffffu) throw InvalidInput("clip '" + clip.name + "': weight track " + std::to_string(i) + " has over 65535 targets");
                M.push_back({static_cast<std::uint32_t>(t.joint), t.targets | static_cast<std::uint32_t>(t.interpolation) << 16,
                             static_cast<std::uint32_t>(t.times.size()), at(V)});
                V.insert(V.end(), t.times.begin(), t.times.end());
                V.insert(V.end(), t.values.begin(), t.values.end());
            }
        }
    }
};

}  // namespace

GpuAnimationSet build(const AnimationSet& set, const BuildOptions& options, BuildReport* report) {
    const CompressOptions& c = options.compress;
    if (c.enabled) {
        if (!(std::isfinite(c.error) && c.error > 0))
            throw InvalidInput("compression error bound must be finite and > 0 (got " + std::to_string(c.error) + ")");
        if (!(std::isfinite(c.shell) && c.shell > 0))
            throw InvalidInput("compression shell distance must be finite and > 0 (got " + std::to_string(c.shell) + ")");
        if (!(std::isfinite(c.rate) && c.rate > 0 && c.rate <= 10000))
            throw InvalidInput("compression resampling rate must be in (0, 10000] Hz (got " + std::to_string(c.rate) + ")");
    }
    if (report) report->clips.clear();
    Builder b;
    b.options = options;
    b.set = &set;
    b.report = report;
    b.f.quantized_rotations = options.rotations != RotationFormat::float32;
    b.f.quantized_vectors = options.translations_scales != VectorFormat::float32;
    for (std::size_t s = 0; s < set.skeletons.size(); ++s) b.add_skeleton(s, set.skeletons[s]);
    for (const Clip& clip : set.clips) b.add_clip(clip);
    b.add_morph(set);
    b.f.slerp_terms = slerp_terms_for(b.slerp_x_min);
    if (report)
        for (std::size_t i = 0; i < report->clips.size(); ++i) report->clips[i].bytes = b.built.clip_bytes(i);
    return std::move(b.built);
}

bool GpuAnimationSet::operator==(const GpuAnimationSet& other) const {
    auto same = [](const auto& a, const auto& b) {
        return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
    };
    const Arrays& o = other.a_;
    return same(a_.skeletons, o.skeletons) && same(a_.joints, o.joints) && same(a_.binds, o.binds) &&
           same(a_.levels, o.levels) && same(a_.clips, o.clips) && same(a_.tracks, o.tracks) &&
           same(a_.times, o.times) && same(a_.values, o.values) && same(a_.grid_joints, o.grid_joints) &&
           same(a_.packed, o.packed) && same(a_.morph, o.morph) && same(a_.morph_values, o.morph_values) &&
           a_.skeleton_summaries == o.skeleton_summaries &&
           a_.clip_summaries == o.clip_summaries && a_.level_width == o.level_width && a_.features == o.features;
}

std::uint32_t GpuAnimationSet::skeleton_depth(std::size_t skeleton) const {
    if (skeleton >= skeleton_count())
        throw InvalidInput("skeleton " + std::to_string(skeleton) + " out of range (" + std::to_string(skeleton_count()) +
                           " skeletons)");
    return a_.skeletons[2 * skeleton].w;
}

bool GpuAnimationSet::animates(std::size_t clip, std::uint32_t joint, TrackPath path) const {
    if (clip >= clip_count())
        throw InvalidInput("clip " + std::to_string(clip) + " out of range (" + std::to_string(clip_count()) + " clips)");
    const glm::uvec4 table = a_.clips[2 * clip];  // (first descriptor, joints in the table)
    if (joint >= table.y) return false;
    if (a_.clip_summaries[clip].compact) {  // the paths in the grid records (a track stripped as rest: no)
        std::size_t first = 0;
        for (const SkeletonSummary& s : a_.skeleton_summaries) {
            if (joint < s.joints) {
                const std::uint32_t g = a_.grid_joints[a_.clips[2 * clip + 1].w + first + joint].w >> QUATVK_TRACK_FLAGS_SHIFT;
                return (g >> static_cast<std::uint32_t>(path)) & 1u;
            }
            first += s.joints;
        }
        return false;
    }
    return (a_.tracks[table.x + 3 * joint + static_cast<std::uint32_t>(path)].z & QUATVK_TRACK_KEY_MASK) != 0;
}

std::size_t GpuAnimationSet::bytes() const {
    auto b = [](const auto& v) { return v.size() * sizeof(v[0]); };
    return b(a_.skeletons) + b(a_.joints) + b(a_.binds) + b(a_.levels) + b(a_.clips) + b(a_.tracks) + b(a_.times) +
           b(a_.values) + b(a_.grid_joints) + b(a_.packed) + b(a_.morph) + b(a_.morph_values);
}

std::size_t GpuAnimationSet::clip_bytes(std::size_t clip) const {
    if (clip >= clip_count())
        throw InvalidInput("clip " + std::to_string(clip) + " out of range (" + std::to_string(clip_count()) + " clips)");
    std::size_t bytes = 2 * sizeof(glm::uvec4);
    const std::size_t sizes[detail::kClipArrays] = {sizeof(glm::uvec4), sizeof(float), sizeof(glm::vec4),
                                                    sizeof(std::uint32_t), sizeof(glm::uvec4)};
    detail::visit_clip_data(*this, clip, [&](detail::ClipArray a, std::uint64_t, std::uint64_t count, const std::string& what) {
        if (a == detail::ClipArray::times && what == "grid record") return;  // the first track's times, counted there
        bytes += static_cast<std::size_t>(count) * sizes[static_cast<std::size_t>(a)];
    });
    return bytes;
}

std::size_t GpuAnimationSet::key_bytes() const {
    return a_.values.size() * sizeof(glm::vec4) + a_.packed.size() * sizeof(std::uint32_t);
}

}  // namespace quatvk::anim
