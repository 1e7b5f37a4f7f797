// The GPU sampler (AnimationEngine) against the CPU reference (sample_cpu) on generated crowds
// and hand-made edge cases; bad input; validation-layer messages (ctest runs with
// QUATVK_VALIDATION=1 and every case expects none).
//
// Tolerances (measured on lavapipe, Mesa 22.3.6; the measured maxima are printed as "measured
// GPU vs CPU ..." lines): quatvk::check::pose_bounds, and check::long_chain_bounds for the
// 60-level chain / 1200-joint batch.
#include "anim/set_access.hpp"
#include "anim/anim_test_util.hpp"
#include "anim/quantize.hpp"
#include "device_skip.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

Diff gpu_vs_cpu(const AnimationSet& set, const std::vector<Instance>& in,
                HierarchyScheme scheme = HierarchyScheme::automatic) {
    AnimationEngine e;  // a fresh engine: no state from other cases
    e.set_scheme(scheme);
    e.upload(set);
    PoseBatch gpu;
    e.sample(in, gpu);
    return compare(gpu, sample_cpu(set, in));
}

void check_no_validation_messages() { CHECK(quatvk::validation_counts().total() == 0); }

// A set exercising every track kind: STEP/LINEAR/CUBICSPLINE, non-uniform key times, one key,
// a clip that starts at 0.3, tracks that start late, scale tracks, inverse binds.
AnimationSet mixed_set(std::size_t joints, std::uint32_t seed) {
    GeneratorOptions o;
    o.joints = joints;
    o.seed = seed;
    o.inverse_bind = true;
    AnimationSet set;
    set.skeletons.push_back(generate_skeleton(o));
    set.clips.push_back(generate_clip(set.skeletons[0], o, 0));
    std::vector<Track> tracks;
    const float h = std::sqrt(0.5f);
    for (std::size_t j = 0; j < joints; ++j) {
        const int jj = static_cast<int>(j);
        switch (j % 5) {
            case 0:
                tracks.push_back(make_track(jj, TrackPath::rotation, Interpolation::step, {0.3f, 0.7f, 1.9f},
                                            {0, 0, 0, 1, h, 0, 0, h, 0, h, 0, h}));
                break;
            case 1:
                tracks.push_back(make_track(jj, TrackPath::rotation, Interpolation::linear, {0.3f, 0.35f, 1.0f, 2.2f},
                                            {0, 0, 0, 1, 0, 0, h, h, 0, 0, 1, 0, 0, 0, 0.707f, -0.707f}));
                tracks.push_back(make_track(jj, TrackPath::scale, Interpolation::linear, {0.5f, 1.5f},
                                            {1, 1, 1, 1.5f, 0.5f, 2}));
                break;
            case 2:
                tracks.push_back(make_track(jj, TrackPath::rotation, Interpolation::cubic_spline, {0.4f, 1.2f},
                                            {0.1f, 0, 0, 0, 0, 0, 0, 1, 0, 0.5f, 0, 0,
                                             0, 0, 0.3f, 0, 0, h, 0, h, 0, 0, 0, 0}));
                tracks.push_back(make_track(jj, TrackPath::translation, Interpolation::cubic_spline, {0.4f, 1.2f, 2.0f},
                                            {0, 0, 0, 0.1f, 0, 0, 1, 0, 0, 0, 0, 0, 0.1f, 0.2f, 0, 0, 0, 0,
                                             0, 0, 0, 0, 0.1f, 0, 0, 0, 1}));
                break;
            case 3:
                tracks.push_back(make_track(jj, TrackPath::rotation, Interpolation::linear, {1.25f},
                                            {0, h, 0, h}));
                break;
            default:  // BoxAnimated's 180° turn with dot −4.5e-11, late keys
                tracks.push_back(make_track(jj, TrackPath::rotation, Interpolation::linear, {1.25f, 2.5f},
                                            {-0.0f, -0.0f, -0.0f, -1.0f, 1.0f, 0.0f, 0.0f, 4.49e-11f}));
                break;
        }
    }
    set.clips.push_back(Clip::build("mixed", std::move(tracks), joints));
    return set;
}

std::vector<Instance> times_over(std::uint32_t clips, float from, float to, std::size_t count) {
    std::vector<Instance> in;
    for (std::size_t i = 0; i < count; ++i) {
        const float t = from + (to - from) * static_cast<float>(i) / static_cast<float>(count - 1);
        in.push_back({0, static_cast<std::uint32_t>(i % clips), t, i % 3 == 0 ? WrapMode::loop : WrapMode::clamp});
    }
    return in;
}

// --- Quantized keys -------------------------------------------------------------------------------
namespace qz = quatvk::anim::quantize;

// What the quantization of one track may add, from the built set: the rotation angle (rad), the
// translation distance, the scale's relative change (per component, over its smallest value).
struct KeyError {
    double angle = 0, translation = 0, scale = 0, scale_distance = 0;
};

qz::Range range_at(const GpuAnimationSet& b, std::uint32_t w) {
    qz::Range r;
    for (int i = 0; i < 3; ++i) {
        r.min[i] = std::bit_cast<float>(detail::arrays(b).packed.at(w + std::size_t(i)));
        r.extent[i] = std::bit_cast<float>(detail::arrays(b).packed.at(w + 3 + std::size_t(i)));
    }
    return r;
}

// The set with every quantized track's keys replaced by their decoded values (the CPU decoder
// on the built bytes): what the GPU samples, as float keys for sample_cpu.
AnimationSet decoded_keys(const AnimationSet& set, const GpuAnimationSet& b) {
    AnimationSet out = set;
    for (std::size_t c = 0; c < out.clips.size(); ++c)
        for (Track& t : out.clips[c].tracks) {
            const glm::uvec4* d = descriptor(b, c, t.joint, t.path);
            if (!d || !quantized(*d)) continue;
            const std::size_t keys = t.times.size();
            if (t.path == TrackPath::rotation) {
                for (std::size_t k = 0; k < keys; ++k) {
                    const glm::vec4 q = qz::decode_rotation(qz::get_key(detail::arrays(b).packed, 2 * d->y + 3 * k));
                    for (int e = 0; e < 4; ++e) t.values[4 * k + std::size_t(e)] = q[e];
                }
            } else {
                const qz::Range r = range_at(b, d->y);
                for (std::size_t k = 0; k < keys; ++k) {
                    const glm::vec3 v = qz::decode_vector(qz::get_key(detail::arrays(b).packed, 2 * (d->y + 6) + 3 * k), r);
                    for (int e = 0; e < 3; ++e) t.values[3 * k + std::size_t(e)] = v[e];
                }
            }
        }
    return out;
}

// Per (clip, joint): the derived bounds of quantize.hpp (rotation 2√3·step per key, 1.5e-4 rad;
// a 16-bit component within extent/131070, ×√3 for the distance; float decoding 2^-23 of the
// values) for its quantized tracks, 0 for float ones. An interpolated value is within the larger
// of its two keys' errors (to first order: slerp and lerp move by at most the ends' errors).
std::vector<std::vector<KeyError>> key_errors(const AnimationSet& set, const GpuAnimationSet& b) {
    std::vector<std::vector<KeyError>> out(set.clips.size());
    for (std::size_t c = 0; c < set.clips.size(); ++c) {
        out[c].resize(detail::arrays(b).clips[2 * c].y);
        for (const Track& t : set.clips[c].tracks) {
            const glm::uvec4* d = descriptor(b, c, t.joint, t.path);
            if (!d || !quantized(*d)) continue;
            KeyError& e = out[c][static_cast<std::size_t>(t.joint)];
            if (t.path == TrackPath::rotation) {
                e.angle = qz::kRotationKeyErrorBound;
                continue;
            }
            const qz::Range r = range_at(b, d->y);
            const double extent = std::max({r.extent.x, r.extent.y, r.extent.z});
            const double magnitude = glm::length(glm::abs(r.min) + r.extent);
            const double distance = std::sqrt(3.0) * (extent / 131070 + magnitude * 0x1p-23);
            if (t.path == TrackPath::translation) e.translation = distance;
            else {
                e.scale_distance = distance;
                e.scale = distance / std::min({r.min.x, r.min.y, r.min.z});
            }
        }
    }
    return out;
}

// Largest singular value of a 3×3 matrix (power iteration on mᵀm: exact for rotations, converged
// to 1e-12 for the generator's scaled frames).
double spectral_norm(const glm::dmat3& m) {
    glm::dvec3 v(0.6, 0.7, 0.4);
    for (int i = 0; i < 100; ++i) v = glm::normalize(glm::transpose(m) * (m * v));
    return glm::length(m * v);
}

glm::dmat3 linear_part(const Mat3x4& m) {
    glm::dmat3 l;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) l[c][r] = m.rows[r][c];
    return l;
}
glm::dvec3 apply(const Mat3x4& m, const glm::dvec3& p) {
    glm::dvec3 out;
    for (int r = 0; r < 3; ++r) out[r] = glm::dot(glm::dvec4(m.rows[r]), glm::dvec4(p, 1.0));
    return out;
}

// ACL's error metric: the model-space distance, GPU against the float CPU reference, of points
// 3 cm from each joint along its x, y and z axes; and per joint its first-order bound from the
// key errors of the joint and its ancestors a (o_a its origin, L the model 3×3 of a's parent,
// κ = ‖L‖·‖L⁻¹‖, 1 without scale): a rotation error θ_a turns the point about o_a, ≤ κ·θ_a·|P − o_a|;
// a relative scale error σ_a stretches it, ≤ κ·σ_a·|P − o_a|; a translation error τ_a moves it
// ≤ ‖L‖·τ_a. Plus the float tolerance of the matrices (pose_bounds.matrix of their largest
// element, at least 1: the scale of check::relative_matrix_error).
struct PointError {
    double worst = 0;           // m, the largest distance
    double worst_bound = 0;     // m, the largest per-joint bound
    double worst_fraction = 0;  // the largest distance / bound (≤ 1: within)
};
PointError point_error(const AnimationSet& set, const std::vector<Instance>& in, const PoseBatch& gpu,
                       const PoseBatch& cpu, const std::vector<std::vector<KeyError>>& errors) {
    PointError r;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Skeleton& sk = set.skeletons[in[i].skeleton];
        const auto& ke = errors[in[i].clip];
        const std::size_t base = cpu.first_joint[i];
        for (std::size_t j = 0; j < sk.joint_count(); ++j) {
            const Mat3x4& mc = cpu.model[base + j];
            for (int axis = 0; axis < 3; ++axis) {
                glm::dvec3 local(0.0);
                local[axis] = 0.03;
                const glm::dvec3 p = apply(mc, local);
                const double d = glm::distance(apply(gpu.model[base + j], local), p);
                double largest = 1;
                for (const glm::vec4& row : mc.rows)
                    for (int c = 0; c < 4; ++c) largest = std::max(largest, double(std::abs(row[c])));
                double bound = pose_bounds.matrix * largest * 1.1;
                for (int a = static_cast<int>(j); a >= 0; a = sk.parents[static_cast<std::size_t>(a)]) {
                    if (static_cast<std::size_t>(a) >= ke.size()) continue;
                    const KeyError& e = ke[static_cast<std::size_t>(a)];
                    const int parent = sk.parents[static_cast<std::size_t>(a)];
                    const glm::dmat3 l = parent < 0 ? glm::dmat3(1.0) : linear_part(cpu.model[base + std::size_t(parent)]);
                    const double norm = spectral_norm(l), kappa = norm * spectral_norm(glm::inverse(l));
                    const Mat3x4& ma = cpu.model[base + static_cast<std::size_t>(a)];
                    const double reach = glm::distance(p, glm::dvec3(ma.rows[0].w, ma.rows[1].w, ma.rows[2].w));
                    bound += 1.01 * (kappa * (e.angle + e.scale) * reach + norm * e.translation);
                }
                r.worst = std::max(r.worst, d);
                r.worst_bound = std::max(r.worst_bound, bound);
                r.worst_fraction = std::max(r.worst_fraction, d / bound);
            }
        }
    }
    return r;
}

// The GPU sampling of `set` built with `options` against the float CPU reference (within the
// bounds above) and against the CPU reference of the decoded keys (within the float tolerances:
// the shader decodes as the CPU decoder does). Prints what it measured.
Diff check_quantized(const char* what, const AnimationSet& set, const std::vector<Instance>& in,
                     const BuildOptions& options, bool grid) {
    const GpuAnimationSet built = build(set, options);
    AnimationEngineOptions eo;
    eo.grid_fast_path = grid;
    AnimationEngine e(eo);
    e.upload(built);
    PoseBatch gpu;
    e.sample(in, gpu);
    const PoseBatch cpu = sample_cpu(set, in);
    const auto errors = key_errors(set, built);
    KeyError worst;
    for (const auto& clip : errors)
        for (const KeyError& k : clip) {
            worst.angle = std::max(worst.angle, k.angle);
            worst.translation = std::max(worst.translation, k.translation);
            worst.scale_distance = std::max(worst.scale_distance, k.scale_distance);
        }
    const Diff d = compare(gpu, cpu);
    const PointError pe = point_error(set, in, gpu, cpu, errors);
    const Diff dd = compare(gpu, sample_cpu(decoded_keys(set, built), in));
    std::printf("measured quantized GPU vs float CPU (%s, %s path): rotation %.3g rad (bound %.3g), translation "
                "%.3g (bound %.3g), scale %.3g; points 3 cm from each joint %.3g m (largest per-joint bound %.3g m, "
                "at most %.2f of its bound); vs decoded-key CPU: rotation %.3g rad, model %.3g\n",
                what, grid ? "grid" : "general", d.angle, worst.angle + pose_bounds.angle, d.translation,
                worst.translation + pose_bounds.translation, d.scale, pe.worst, pe.worst_bound, pe.worst_fraction, dd.angle,
                dd.model);
    CHECK(d.angle <= worst.angle + pose_bounds.angle);
    CHECK(d.translation <= worst.translation + pose_bounds.translation);
    CHECK(d.scale <= worst.scale_distance + pose_bounds.translation);
    CHECK(pe.worst_fraction <= 1.0);
    check_within(dd);
    return d;
}


// A crowd with inverse binds that reaches the less common read paths: instances at the clip's
// start, past its end and before it (times 0, 2, −1), a rest scale other than 1 (joint 5) and a
// joint without a rotation track (joint 7: its rest rotation is read).
Crowd edge_case_crowd(std::size_t instances, std::uint32_t seed) {
    CrowdOptions co;
    co.instances = instances;
    co.seed = seed;
    co.character.inverse_bind = true;
    Crowd crowd = generate_crowd(co);
    crowd.instances[0].time = 0.0f;
    crowd.instances[1].time = 2.0f;
    crowd.instances[2].time = -1.0f;
    crowd.set.skeletons[0].rest_pose[5].scale = glm::vec3(1.5f, 0.5f, 2.0f);
    for (Clip& c : crowd.set.clips) {
        std::vector<Track> tracks;
        for (const Track& t : c.tracks)
            if (!(t.joint == 7 && t.path == TrackPath::rotation)) tracks.push_back(t);
        c = Clip::build(c.name, std::move(tracks), 64);
    }
    return crowd;
}
}  // namespace

TEST_CASE("GPU crowd matches the CPU reference (seed 7, 300 × 64 joints), measured", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    CrowdOptions co;
    co.instances = 300;
    co.seed = 7;
    const Crowd crowd = generate_crowd(co);
    for (HierarchyScheme s : {HierarchyScheme::serial, HierarchyScheme::levels, HierarchyScheme::dispatch_per_level}) {
        const Diff d = gpu_vs_cpu(crowd.set, crowd.instances, s);
        std::printf("measured GPU vs CPU (%s, crowd seed 7, 300 x 64): rotation %.3g rad, translation %.3g, "
                    "model %.3g\n", std::string(hierarchy_scheme_name(s)).c_str(), d.angle, d.translation, d.model);
        check_within(d);
    }
    check_no_validation_messages();
}

TEST_CASE("the three hierarchy schemes give identical results", "[anim][gpu][hierarchy]") {
    QUATVK_REQUIRE_DEVICE();
    const AnimationSet set = mixed_set(150, 3);
    const auto in = times_over(2, -0.5f, 3.0f, 40);
    AnimationEngine e;  // a fresh engine: no state from other cases
    e.upload(set);
    PoseBatch a, b, c;
    e.set_scheme(HierarchyScheme::serial);
    e.sample(in, a);
    e.set_scheme(HierarchyScheme::levels);
    e.sample(in, b);
    e.set_scheme(HierarchyScheme::dispatch_per_level);
    e.sample(in, c);
    check_bitwise_equal(a, b);
    check_bitwise_equal(a, c);
    check_no_validation_messages();
}

TEST_CASE("GPU: STEP, LINEAR, CUBICSPLINE, late and single keys, scale, skinning match the CPU", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    const AnimationSet set = mixed_set(64, 5);
    const auto in = times_over(2, -1.0f, 3.5f, 181);
    for (HierarchyScheme s : {HierarchyScheme::serial, HierarchyScheme::levels, HierarchyScheme::dispatch_per_level}) {
        const Diff d = gpu_vs_cpu(set, in, s);
        std::printf("measured GPU vs CPU (%s, mixed STEP/LINEAR/CUBICSPLINE set, 64 joints): rotation %.3g rad, "
                    "translation %.3g, scale %.3g, model %.3g, skinning %.3g\n",
                    std::string(hierarchy_scheme_name(s)).c_str(), d.angle, d.translation, d.scale, d.model, d.skinning);
        check_within(d);
    }
    check_no_validation_messages();
}

TEST_CASE("GPU: BoxAnimated's dot of −4.5e-11 turns the same way as the CPU", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    AnimationSet set;
    set.skeletons.push_back(chain_skeleton(1));
    set.clips.push_back(Clip::build("box180", {make_track(0, TrackPath::rotation, Interpolation::linear, {1.25f, 2.5f},
                                                          {-0.0f, -0.0f, -0.0f, -1.0f, 1.0f, 0.0f, 0.0f, 4.49e-11f})}, 1));
    std::vector<Instance> in{{0, 0, 1.875f, WrapMode::clamp}};
    AnimationEngine e;
    e.upload(set);
    PoseBatch p;
    e.sample(in, p);
    const glm::quat q = p.local[0].rotation;
    CHECK(q.x * q.w > 0.0f);  // +90° about x
    const float h = std::sqrt(0.5f);
    CHECK(angle_between(q, quat_xyzw(h, 0, 0, h)) < pose_bounds.angle);
}

TEST_CASE("GPU hierarchy: 60-level chain, 1200-joint skeleton, several roots and skeletons in one batch",
          "[anim][gpu][hierarchy]") {
    QUATVK_REQUIRE_DEVICE();
    GeneratorOptions o;
    AnimationSet set;
    o.joints = 60;
    o.inverse_bind = true;
    Skeleton chain = generate_skeleton(o);
    for (std::size_t j = 0; j < 60; ++j) chain.parents[j] = static_cast<int>(j) - 1;
    set.skeletons.push_back(chain);
    o.joints = 1200;
    o.inverse_bind = false;
    set.skeletons.push_back(generate_skeleton(o));
    Skeleton roots;  // 0 ← 1, 2 ← 3 ← 4, 5
    roots.parents = {-1, 0, -1, 2, 3, -1};
    roots.rest_pose.resize(6);
    for (std::size_t j = 0; j < 6; ++j) roots.rest_pose[j].translation = {0.1f * float(j), 1, 0};
    set.skeletons.push_back(roots);
    o.joints = 1200;
    set.clips.push_back(generate_clip(set.skeletons[1], o, 9));  // joints 0..1199
    o.joints = 60;
    set.clips.push_back(generate_clip(set.skeletons[0], o, 4));
    o.joints = 6;
    set.clips.push_back(generate_clip(roots, o, 2));
    std::vector<Instance> in;
    for (std::uint32_t i = 0; i < 30; ++i) {
        const std::uint32_t s = i % 3;
        const std::uint32_t c = s == 1 ? 0 : (s == 0 ? 1 : 2);
        in.push_back({s, c, 0.137f * float(i), i % 2 ? WrapMode::loop : WrapMode::clamp});
    }
    for (HierarchyScheme s : {HierarchyScheme::serial, HierarchyScheme::levels, HierarchyScheme::dispatch_per_level}) {
        const Diff d = gpu_vs_cpu(set, in, s);
        std::printf("measured GPU vs CPU (%s, chain 60 / wide 1200 / roots): rotation %.3g rad, model %.3g, "
                    "skinning %.3g\n", std::string(hierarchy_scheme_name(s)).c_str(), d.angle, d.model, d.skinning);
        check_within(d, quatvk::check::long_chain_bounds);
    }
    check_no_validation_messages();
}

TEST_CASE("GPU sampler rejects bad input and keeps working", "[anim][gpu][validation]") {
    QUATVK_REQUIRE_DEVICE();
    CrowdOptions co;
    co.instances = 4;
    const Crowd crowd = generate_crowd(co);
    AnimationEngine e;  // a fresh engine: no state from other cases
    e.upload(crowd.set);
    std::vector<Instance> in = crowd.instances;
    // An empty batch (nobody on screen) is no error: an empty pose, nothing submitted.
    const PoseView& none = e.sample(std::span<const Instance>());
    CHECK(none.first_joint.empty());
    CHECK(none.model.empty());
    CHECK(none.local.empty());
    in[2].clip = 99;
    CHECK_THROWS_WITH(e.sample(in), Contains("instance 2: clip 99 out of range"));
    in[2] = crowd.instances[2];
    in[1].skeleton = 1;
    CHECK_THROWS_WITH(e.sample(in), Contains("instance 1: skeleton 1 out of range"));
    in[1] = crowd.instances[1];
    in[3].time = NAN;
    CHECK_THROWS_WITH(e.sample(in), Contains("instance 3: time is NaN"));
    in[3].time = INFINITY;
    in[3].wrap = WrapMode::loop;
    CHECK_THROWS_AS(e.sample(in), quatvk::InvalidInput);
    in[3].wrap = WrapMode::clamp;  // clamped: fine
    PoseBatch p;
    CHECK_NOTHROW(e.sample(in, p));
    CHECK(p.model.size() == 4 * 64);
    // A clip for more joints than the skeleton has.
    AnimationSet bad = crowd.set;
    bad.skeletons.push_back(chain_skeleton(3));
    e.upload(bad);
    std::vector<Instance> one{{1, 0, 0.5f, WrapMode::clamp}};
    CHECK_THROWS_WITH(e.sample(one), Contains("animates joint 63 but skeleton 1 has 3 joints"));
    // An invalid skeleton is refused at upload.
    bad.skeletons[1].parents[1] = 2;
    CHECK_THROWS_WITH(e.upload(bad), Contains("skeleton 1") && Contains("joint 1"));
    check_no_validation_messages();
}

TEST_CASE("GPU sampler: sampling before upload is an error, the validation layer stays silent after destruction",
          "[anim][gpu][validation]") {
    QUATVK_REQUIRE_DEVICE();
    {
        AnimationEngine e;
        std::vector<Instance> in{{0, 0, 0, WrapMode::clamp}};
        CHECK_THROWS_WITH(e.sample(in), Contains("upload"));
        CrowdOptions co;
        co.instances = 17;
        const Crowd crowd = generate_crowd(co);
        e.upload(crowd.set);
        for (int k = 0; k < 3; ++k) e.sample(crowd.instances);
        co.instances = 100;  // growing outputs
        const Crowd more = generate_crowd(co);
        PoseBatch p;
        e.sample(more.instances, p);
        CHECK(p.model.size() == 100 * 64);
    }
    check_no_validation_messages();
}

TEST_CASE("GPU grid-clip fast path gives the same results as the general path", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    CrowdOptions co;
    co.instances = 100;
    co.seed = 11;
    co.character.inverse_bind = true;
    Crowd crowd = generate_crowd(co);
    // Edge times: on keys, at the ends, outside.
    crowd.instances[0].time = 0.0f;
    crowd.instances[1].time = 2.0f;
    crowd.instances[2].time = 1.0f / 3.0f;
    crowd.instances[3].time = -7.0f;
    crowd.instances[4].time = 9.0f;
    AnimationEngineOptions general;
    general.grid_fast_path = false;
    AnimationEngine slow(general);
    AnimationEngine fast;
    slow.upload(crowd.set);
    fast.upload(crowd.set);
    PoseBatch a, b;
    fast.sample(crowd.instances, a);
    slow.sample(crowd.instances, b);
    check_bitwise_equal(a, b);
    check_within(compare(a, sample_cpu(crowd.set, crowd.instances)));
    check_no_validation_messages();
}

TEST_CASE("GPU grid-clip fast path: the 32-bit and the 64-bit (shaderInt64) shaders agree bitwise", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    const Crowd crowd = edge_case_crowd(100, 12);
    AnimationEngineOptions o;  // write_local on
    AnimationEngine wide(o);
    o.int64_access = false;
    AnimationEngine narrow(o);
    narrow.upload(crowd.set);
    wide.upload(crowd.set);
    PoseBatch a, b;
    wide.sample(crowd.instances, a);
    narrow.sample(crowd.instances, b);
    check_bitwise_equal(a, b);
    check_within(compare(a, sample_cpu(crowd.set, crowd.instances)));
    // Quantized keys, full TRS (the 64-bit shader reads the translation and scale ranges in
    // 64-bit words): the same bits.
    CrowdOptions co;
    co.instances = 100;
    co.seed = 12;
    co.character.inverse_bind = true;
    co.character.motion = JointMotion::full_trs;
    const Crowd trs = generate_crowd(co);
    const GpuAnimationSet q = build(trs.set, {RotationFormat::smallest_three_48, VectorFormat::range_16, {}});
    REQUIRE(detail::arrays(q).clip_summaries[0].grid);
    wide.upload(q);
    narrow.upload(q);
    wide.sample(trs.instances, a);
    narrow.sample(trs.instances, b);
    check_bitwise_equal(a, b);
    check_no_validation_messages();
}

TEST_CASE("GPU sampling: texel-buffer and storage-buffer reads agree bitwise (grid and general paths)", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    // The default crowd, then with inverse binds (and a rest scale other than 1, a joint without a
    // rotation track: the scale, rest and skinning reads), then with quantized keys (full TRS:
    // the key words and the ranges): texel reads give the same bits as storage-buffer reads, with
    // 64- and 32-bit accesses, with and without the local output, fused and as a SampleJob, and
    // on the general path (grid_fast_path off: anim_pose_serial). (Where the device has no texel
    // reads both engines take the storage-buffer path.)
    const Crowd plain = generate_crowd(CrowdOptions{});
    const Crowd bound = edge_case_crowd(200, 5);
    CrowdOptions co;
    co.instances = 200;
    co.seed = 5;
    co.character.inverse_bind = true;
    co.character.motion = JointMotion::full_trs;
    const Crowd trs = generate_crowd(co);
    const GpuAnimationSet quantized = build(trs.set, {RotationFormat::smallest_three_48, VectorFormat::range_16, {}});
    REQUIRE(detail::arrays(quantized).clip_summaries[0].grid);
    const GpuAnimationSet sets[] = {build(plain.set), build(bound.set), quantized};
    const std::vector<Instance>* instances[] = {&plain.instances, &bound.instances, &trs.instances};
    struct Path {
        bool grid, int64, write_local;
    };
    for (const Path path : {Path{true, true, true}, Path{true, true, false}, Path{true, false, true},
                            Path{true, false, false}, Path{false, true, true}, Path{false, true, false}}) {
        const bool write_local = path.write_local;
        CAPTURE(path.grid, path.int64, write_local);
        AnimationEngineOptions o;
        o.grid_fast_path = path.grid;  // false: the general path (anim_pose_serial)
        o.int64_access = path.int64;
        o.write_local = write_local;
        AnimationEngine texel(o);
        o.texel_reads = false;
        AnimationEngine ssbo(texel.shared_device(), o);
        for (int k = 0; k < 3; ++k) {
            CAPTURE(k);
            texel.upload(sets[k]);
            ssbo.upload(sets[k]);
            PoseBatch a, b;
            texel.sample(*instances[k], a);
            ssbo.sample(*instances[k], b);
            check_bitwise_equal(a, b);
            REQUIRE(std::memcmp(a.model.data(), b.model.data(), a.model.size() * sizeof(Mat3x4)) == 0);
            REQUIRE(std::memcmp(a.skinning.data(), b.skinning.data(), a.skinning.size() * sizeof(Mat3x4)) == 0);
            if (write_local) continue;
            // The sample stage alone (SampleJob: the sampling shader without the hierarchy).
            std::vector<std::vector<Transform>> local(2);
            for (int e = 0; e < 2; ++e) {
                AnimationEngine& engine = e == 0 ? texel : ssbo;
                LocalPoses pose = engine.make_local_poses(*instances[k]);
                Frame frame(engine);
                frame.begin();
                REQUIRE(frame.add(SampleJob{*instances[k], &pose}));
                frame.run();
                local[e].assign(pose.transforms().begin(), pose.transforms().end());
            }
            REQUIRE(local[0].size() == local[1].size());
            REQUIRE(std::memcmp(local[0].data(), local[1].data(), local[0].size() * sizeof(Transform)) == 0);
        }
    }
    check_no_validation_messages();
}

TEST_CASE("GPU grid-clip fast path with several skeletons: clips shared across skeletons of other sizes", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    GeneratorOptions a, b;
    a.joints = 64;
    b.joints = 40;
    b.shape = TreeShape::random;
    b.seed = 3;
    b.keys_per_second = 10;
    AnimationSet set;
    set.skeletons = {generate_skeleton(a), generate_skeleton(b)};
    set.clips = {generate_clip(set.skeletons[0], a, 1), generate_clip(set.skeletons[1], b, 2)};
    std::vector<Instance> in;
    for (int i = 0; i < 90; ++i) {
        const int kind = i % 3;  // (skeleton 0, clip 0), (skeleton 0, clip 1), (skeleton 1, clip 1)
        in.push_back({kind == 2 ? 1u : 0u, kind == 0 ? 0u : 1u, -0.5f + 0.037f * float(i),
                      i % 2 ? WrapMode::loop : WrapMode::clamp});
    }
    AnimationEngineOptions general;
    general.grid_fast_path = false;
    AnimationEngine slow(general), fast;
    slow.upload(set);
    fast.upload(set);
    PoseBatch p, q;
    fast.sample(in, p);
    slow.sample(in, q);
    REQUIRE(p.model.size() == q.model.size());
    for (std::size_t j = 0; j < p.model.size(); ++j) {
        CHECK(matrix_difference(p.model[j], q.model[j]) == 0.0);
        CHECK(angle_between(p.local[j].rotation, q.local[j].rotation) == 0.0);
        CHECK(p.local[j].translation == q.local[j].translation);
    }
    check_within(compare(p, sample_cpu(set, in)));
    check_no_validation_messages();
}

TEST_CASE("GPU slerp series shortened for close keys stays within tolerance at every key rate", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    // The engine takes 1–8 terms of the slerp series by the largest angle between adjacent keys:
    // 2 at 30 keys/s, more at lower rates (wider angles), 8 for arbitrary keys (mixed_set).
    for (float rate : {0.7f, 1.5f, 3.0f, 6.0f, 12.0f, 30.0f, 120.0f}) {
        CrowdOptions co;
        co.instances = 60;
        co.character.keys_per_second = rate;
        co.seed = 5;
        const Crowd crowd = generate_crowd(co);
        for (const bool grid : {true, false}) {
            AnimationEngineOptions o;
            o.grid_fast_path = grid;
            AnimationEngine e(o);
            e.upload(crowd.set);
            PoseBatch p;
            e.sample(crowd.instances, p);
            INFO("keys per second " << rate << (grid ? " grid" : " general"));
            check_within(compare(p, sample_cpu(crowd.set, crowd.instances)));
        }
    }
    check_no_validation_messages();
}

TEST_CASE("GPU sampler through staging buffers (the discrete-GPU path) matches the CPU", "[anim][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    AnimationEngineOptions o;
    o.context.force_staging = true;
    AnimationEngine staged(o);
    const AnimationSet set = mixed_set(40, 8);
    const auto in = times_over(2, -0.5f, 3.0f, 50);
    staged.upload(set);
    PoseBatch p;
    staged.sample(in, p);
    check_within(compare(p, sample_cpu(set, in)));
    CrowdOptions co;
    co.instances = 30;
    const Crowd crowd = generate_crowd(co);
    staged.upload(crowd.set);
    staged.sample(crowd.instances, p);
    check_within(compare(p, sample_cpu(crowd.set, crowd.instances)));
    check_no_validation_messages();
}

TEST_CASE("GPU sampler splits a batch whose outputs exceed one binding into chunks, same results", "[anim][gpu][chunks]") {
    QUATVK_REQUIRE_DEVICE();
    // 100 instances × 64 joints with at most 1000 joints per binding: 7 chunks of 15 instances
    // (the last one 10), so every chunk boundary falls inside the batch. Each scheme, grid and
    // general path, is compared bitwise with the unsplit engine and within tolerance with the CPU.
    CrowdOptions co;
    co.instances = 100;
    co.seed = 21;
    co.character.inverse_bind = true;
    const Crowd crowd = generate_crowd(co);
    const PoseBatch cpu = sample_cpu(crowd.set, crowd.instances);
    for (const HierarchyScheme scheme : {HierarchyScheme::serial, HierarchyScheme::levels,
                                         HierarchyScheme::dispatch_per_level}) {
        for (const bool grid : {true, false}) {
            INFO("scheme " << hierarchy_scheme_name(scheme) << ", grid fast path " << grid);
            AnimationEngineOptions whole_o, split_o;
            whole_o.scheme = split_o.scheme = scheme;
            whole_o.grid_fast_path = split_o.grid_fast_path = grid;
            split_o.max_joints_per_binding = 1000;
            AnimationEngine whole(whole_o), split(split_o);
            whole.upload(crowd.set);
            split.upload(crowd.set);
            PoseBatch a, b;
            whole.sample(crowd.instances, a);
            split.sample(crowd.instances, b);
            CHECK(split.last_timing().dispatches > whole.last_timing().dispatches);
            REQUIRE(a.model.size() == b.model.size());
            double diff = 0;
            for (std::size_t j = 0; j < a.model.size(); ++j) {
                diff = std::max(diff, matrix_difference(a.model[j], b.model[j]));
                diff = std::max(diff, matrix_difference(a.skinning[j], b.skinning[j]));
                diff = std::max(diff, double(angle_between(a.local[j].rotation, b.local[j].rotation)));
            }
            CHECK(diff == 0.0);
            check_within(compare(b, cpu));
        }
    }
    check_no_validation_messages();
}

TEST_CASE("GPU quantized keys: the default crowd (seed 7, 1000 × 64) within the derived bounds of the float CPU reference",
          "[anim][gpu][quantize]") {
    QUATVK_REQUIRE_DEVICE();
    // Bounds (quantize.hpp, derived): a local rotation within 2√3·step + float = 1.51e-4 rad of
    // the float key's slerp; a local translation within √3·extent/131070 of the track's; a point
    // 3 cm from a joint within Σ over its ancestors of θ·(distance to the ancestor) (+ the
    // translation term), computed per joint by point_error. Grid and general path alike, and
    // against the decoded keys within the float tolerances of the other tests.
    const Crowd crowd = generate_crowd(CrowdOptions{});
    const BuildOptions rotations{RotationFormat::smallest_three_48, VectorFormat::float32, {}};
    const BuildOptions all{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    for (const bool grid : {true, false}) {
        const Diff r = check_quantized("default crowd, rotations quantized", crowd.set, crowd.instances, rotations, grid);
        CHECK(r.angle >= 0.2 * qz::kRotationKeyErrorBound);  // the keys really are quantized
        CHECK(r.translation == 0.0);                        // the root's translation stays float
        const Diff v = check_quantized("default crowd, all quantized", crowd.set, crowd.instances, all, grid);
        CHECK(v.translation > 0.0);
    }
    // The grid path really runs on quantized grid clips, and gives the general path's bits.
    const GpuAnimationSet built = build(crowd.set, all);
    CHECK(detail::arrays(built).clip_summaries[0].grid);
    AnimationEngineOptions general;
    general.grid_fast_path = false;
    AnimationEngine fast, slow(general);
    fast.upload(built);
    slow.upload(built);
    PoseBatch a, b;
    fast.sample(crowd.instances, a);
    slow.sample(crowd.instances, b);
    check_bitwise_equal(a, b);
    check_no_validation_messages();
}

TEST_CASE("GPU quantized keys: STEP, CUBICSPLINE and a half turn stay exact where they must, all schemes",
          "[anim][gpu][quantize]") {
    QUATVK_REQUIRE_DEVICE();
    // mixed_set: CUBICSPLINE tracks keep float keys (tangents), BoxAnimated's 180° turn (dot
    // −4.5e-11 < kHalfTurnDot) keeps float keys so that it turns the same way; STEP, LINEAR with
    // searched key times, single keys and scale tracks are quantized.
    const AnimationSet set = mixed_set(64, 5);
    const auto in = times_over(2, -1.0f, 3.5f, 181);
    const BuildOptions all{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    const GpuAnimationSet built = build(set, all);
    CHECK_FALSE(detail::arrays(built).clip_summaries[1].grid);
    for (const Track& t : set.clips[1].tracks) {
        const glm::uvec4* d = descriptor(built, 1, t.joint, t.path);
        REQUIRE(d);
        const bool half_turn = t.joint % 5 == 4;
        INFO("joint " << t.joint << " " << path_name(t.path));
        CHECK(quantized(*d) == (t.interpolation != Interpolation::cubic_spline && !half_turn));
    }
    for (HierarchyScheme scheme : {HierarchyScheme::serial, HierarchyScheme::levels, HierarchyScheme::dispatch_per_level}) {
        AnimationEngine e;
        e.set_scheme(scheme);
        e.upload(built);
        PoseBatch gpu;
        e.sample(in, gpu);
        const Diff d = compare(gpu, sample_cpu(decoded_keys(set, built), in));
        std::printf("measured quantized GPU vs decoded-key CPU (%s, mixed set): rotation %.3g rad, translation %.3g, "
                    "scale %.3g, model %.3g\n", std::string(hierarchy_scheme_name(scheme)).c_str(), d.angle,
                    d.translation, d.scale, d.model);
        check_within(d);
    }
    check_no_validation_messages();
}

TEST_CASE("GPU full-TRS crowd matches the CPU reference (seed 7, 300 × 64), float keys and quantized",
          "[anim][gpu][generator]") {
    QUATVK_REQUIRE_DEVICE();
    CrowdOptions co;
    co.instances = 300;
    co.character.motion = JointMotion::full_trs;
    co.character.inverse_bind = true;
    const Crowd crowd = generate_crowd(co);
    REQUIRE(build(crowd.set).clips()[0].grid);
    for (HierarchyScheme s : {HierarchyScheme::serial, HierarchyScheme::levels, HierarchyScheme::dispatch_per_level}) {
        const Diff d = gpu_vs_cpu(crowd.set, crowd.instances, s);
        std::printf("measured GPU vs CPU (%s, full-TRS crowd seed 7, 300 x 64): rotation %.3g rad, translation %.3g, "
                    "scale %.3g, model %.3g, skinning %.3g\n", std::string(hierarchy_scheme_name(s)).c_str(), d.angle,
                    d.translation, d.scale, d.model, d.skinning);
        check_within(d);
        CHECK(d.scale >= 0.0);
    }
    // The tracks are really sampled: local translations and scales differ from the rest pose.
    AnimationEngine e;
    e.upload(crowd.set);
    PoseBatch p;
    e.sample(crowd.instances, p);
    double scale_moved = 0, translation_moved = 0;
    for (std::size_t j = 0; j < 64; ++j) {
        scale_moved = std::max(scale_moved, double(glm::distance(p.local[j].scale, glm::vec3(1.0f))));
        translation_moved = std::max(translation_moved, double(glm::distance(
            p.local[j].translation, crowd.set.skeletons[0].rest_pose[j].translation)));
    }
    CHECK(scale_moved > 0.01);
    CHECK(translation_moved > 0.001);
    const BuildOptions all{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    for (const bool grid : {true, false}) check_quantized("full-TRS crowd, all quantized", crowd.set, crowd.instances, all, grid);
    check_no_validation_messages();
}

TEST_CASE("GPU sampler: a set over one binding is split by clips into pages and samples bit for bit as the whole set",
          "[anim][gpu][validation][faults][pages]") {
    QUATVK_REQUIRE_DEVICE();
    {
        // Eight clips; the limit (AnimationEngineOptions::max_set_buffer_bytes, as
        // maxStorageBufferRange would be with a set over 128 MiB) admits a quarter of the key
        // values: the set is cut into pages of at most two clips.
        CrowdOptions co;
        co.instances = 40;
        co.clips = 8;
        const Crowd big = generate_crowd(co);
        const BuildOptions quantized{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
        for (const BuildOptions& bo : {BuildOptions{}, quantized}) {
            const GpuAnimationSet built = build(big.set, bo);
            const std::size_t values = std::max<std::size_t>(detail::arrays(built).values.size() * sizeof(glm::vec4),
                                                             detail::arrays(built).packed.size() * sizeof(std::uint32_t));
            for (const bool grid : {true, false})
                for (const HierarchyScheme scheme : {HierarchyScheme::serial, HierarchyScheme::levels}) {
                    INFO((bo == quantized ? "quantized" : "float") << " keys, " << (grid ? "grid" : "general") << " path, "
                                                                   << hierarchy_scheme_name(scheme));
                    AnimationEngineOptions whole_options;
                    whole_options.grid_fast_path = grid;
                    whole_options.scheme = scheme;
                    AnimationEngine whole(whole_options);
                    whole.upload(built);
                    REQUIRE(whole.resident_set().pages() == 1);
                    AnimationEngineOptions paged_options = whole_options;
                    paged_options.max_set_buffer_bytes = values / 4 + 64;
                    AnimationEngine paged(whole.shared_device(), paged_options);
                    paged.upload(built);
                    CHECK(paged.resident_set().pages() >= 4);
                    CHECK(paged.resident_set().clip_count() == 8);
                    PoseBatch a, b;
                    whole.sample(big.instances, a);
                    paged.sample(big.instances, b);
                    REQUIRE(a.model.size() == b.model.size());
                    CHECK(std::memcmp(a.model.data(), b.model.data(), a.model.size() * sizeof(Mat3x4)) == 0);
                    CHECK(std::memcmp(a.local.data(), b.local.data(), a.local.size() * sizeof(Transform)) == 0);
                    if (bo == BuildOptions{}) check_within(compare(b, sample_cpu(big.set, big.instances)));
                }
        }
        // One clip over the limit cannot be split: refused naming the clip and the limit, and
        // the set uploaded before stays in use.
        const GpuAnimationSet built = build(big.set);
        AnimationEngineOptions o;
        co.clips = 1;
        co.character.duration = 0.1f;
        const Crowd tiny = generate_crowd(co);
        const std::size_t tiny_values = build(tiny.set).key_bytes();
        const std::size_t clip_values = detail::arrays(built).values.size() * sizeof(glm::vec4) / 8;  // eight clips alike
        REQUIRE(clip_values > 2 * tiny_values);
        o.max_set_buffer_bytes = 2 * tiny_values;  // the tiny set fits, one clip of the big one not
        AnimationEngine e(o);
        e.upload(tiny.set);
        PoseBatch before;
        e.sample(tiny.instances, before);
        CHECK_THROWS_WITH(e.upload(built), Contains("animation set too large for the GPU: clip 0's key values need") &&
                                               Contains("max_set_buffer_bytes"));
        PoseBatch after;
        e.sample(tiny.instances, after);
        REQUIRE(after.model.size() == before.model.size());
        CHECK(std::memcmp(after.model.data(), before.model.data(), after.model.size() * sizeof(Mat3x4)) == 0);
    }
    check_no_validation_messages();
}
