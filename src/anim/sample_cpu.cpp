// The CPU reference sampler: glTF 2.0 animation semantics, one instance after another, on the
// project's CPU library (rotation.hpp: slerp, matrix_from_quat), in float. It does not mirror the
// shader's order of operations: the GPU's slerp series and the CPU's sin-based slerp are
// independent computations, compared within the tolerances of docs/accuracy.md.
#include <quatvk/animation.hpp>

#include "anim/instance_check.hpp"

#include <algorithm>
#include <cmath>

namespace quatvk::anim {

namespace {

glm::vec4 load4(const float* p) { return {p[0], p[1], p[2], p[3]}; }
glm::vec4 load3(const float* p) { return {p[0], p[1], p[2], 0.0f}; }

// quatvk::slerp on (x,y,z,w) vec4s: the shortest path chosen by the sign of the dot product
// alone, no |dot| < ε special case (BoxAnimated's 180° turn has dot = −4.5e-11 and must keep
// its direction). Keys are unit (Clip::build normalizes them).
glm::vec4 slerp_shortest(const glm::vec4& a, const glm::vec4& b, float u) {
    const glm::quat r = quatvk::slerp(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), u);
    return {r.x, r.y, r.z, r.w};
}

glm::vec4 normalize_or_identity(const glm::vec4& q) {
    const float n2 = glm::dot(q, q);
    if (!(n2 > 1e-30f)) return {0, 0, 0, 1};
    return q / std::sqrt(n2);
}

// Value of one track at clip time t: a vec4 (rotation x,y,z,w or translation/scale x,y,z,0).
glm::vec4 sample_track(const Track& tr, float t) {
    const bool rot = tr.path == TrackPath::rotation;
    const std::size_t comps = rot ? 4 : 3;
    const bool cubic = tr.interpolation == Interpolation::cubic_spline;
    const std::size_t stride = cubic ? 3 * comps : comps;  // floats per key
    const std::size_t value_at = cubic ? comps : 0;         // the value inside a CUBICSPLINE triple
    auto element = [&](std::size_t k, std::size_t e) {
        const float* p = tr.values.data() + k * stride + e * comps;
        return rot ? load4(p) : load3(p);
    };
    const std::size_t n = tr.times.size();
    // Hold the first / last key outside the track's own key range.
    if (n == 1 || t <= tr.times.front()) return element(0, value_at / comps);
    if (t >= tr.times.back()) return element(n - 1, value_at / comps);
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(tr.times.begin(), tr.times.end(), t) - tr.times.begin()) - 1;
    const float t0 = tr.times[k], t1 = tr.times[k + 1];
    const float dt = t1 - t0;
    const float u = (t - t0) / dt;
    switch (tr.interpolation) {
        case Interpolation::step: return element(k, 0);
        case Interpolation::linear: {
            const glm::vec4 a = element(k, 0), b = element(k + 1, 0);
            if (rot) return normalize_or_identity(slerp_shortest(a, b, u));
            return a + (b - a) * u;
        }
        case Interpolation::cubic_spline: {
            const float u2 = u * u, u3 = u2 * u;
            const float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
            const float h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            const glm::vec4 v0 = element(k, 1), b0 = element(k, 2);      // value, out-tangent of k
            const glm::vec4 a1 = element(k + 1, 0), v1 = element(k + 1, 1);  // in-tangent, value of k+1
            const glm::vec4 p = h00 * v0 + (h10 * dt) * b0 + h01 * v1 + (h11 * dt) * a1;
            return rot ? normalize_or_identity(p) : p;
        }
    }
    return element(k, 0);
}

// Weight w of a weight track at clip time t: as sample_track does a translation component.
float sample_weight(const WeightTrack& tr, float t, std::size_t w) {
    const std::size_t K = tr.targets;
    const bool cubic = tr.interpolation == Interpolation::cubic_spline;
    const std::size_t stride = cubic ? 3 * K : K;  // floats per key
    const std::size_t value_at = cubic ? K : 0;
    auto at = [&](std::size_t k, std::size_t part) { return tr.values[k * stride + part + w]; };
    const std::size_t n = tr.times.size();
    if (n == 1 || t <= tr.times.front()) return at(0, value_at);
    if (t >= tr.times.back()) return at(n - 1, value_at);
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(tr.times.begin(), tr.times.end(), t) - tr.times.begin()) - 1;
    const float dt = tr.times[k + 1] - tr.times[k];
    const float u = (t - tr.times[k]) / dt;
    switch (tr.interpolation) {
        case Interpolation::step: return at(k, 0);
        case Interpolation::linear: return at(k, 0) + (at(k + 1, 0) - at(k, 0)) * u;
        case Interpolation::cubic_spline: {
            const float u2 = u * u, u3 = u2 * u;
            const float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
            const float h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            return h00 * at(k, K) + (h10 * dt) * at(k, 2 * K) + h01 * at(k + 1, K) + (h11 * dt) * at(k + 1, 0);
        }
    }
    return at(k, 0);
}

}  // namespace

PoseBatch sample_cpu(const AnimationSet& set, std::span<const Instance> instances) {
    PoseBatch out;
    out.first_joint.resize(instances.size());
    std::vector<char> checked(set.skeletons.size(), 0);
    std::vector<float> times(instances.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const Instance& in = instances[i];
        detail::check_instance_indices(i, in, set.skeletons.size(), set.clips.size());
        if (!checked[in.skeleton]) {
            set.skeletons[in.skeleton].validate();
            checked[in.skeleton] = 1;
        }
        const Clip& clip = set.clips[in.clip];
        times[i] = detail::instance_time(i, in, clip.start_time, clip.end_time);
        const std::size_t joints = set.skeletons[in.skeleton].joint_count();
        int animated = 0;  // largest animated joint + 1
        for (const Track& tr : clip.tracks) {
            if (tr.joint < 0) throw InvalidInput(detail::instance_prefix(i) + "clip " + std::to_string(in.clip) + " animates joint " + std::to_string(tr.joint));
            animated = std::max(animated, tr.joint + 1);
        }
        detail::check_instance_joints(i, in, static_cast<std::size_t>(animated), joints);
        out.first_joint[i] = static_cast<std::uint32_t>(total);
        total += joints;
    }
    out.first_weight.resize(instances.size());
    std::size_t weights = 0;
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const Skeleton& sk = set.skeletons[instances[i].skeleton];
        for (const WeightTrack& tr : set.clips[instances[i].clip].weight_tracks)
            for (const Skeleton::MorphSlot& slot : sk.morph_slots)
                if (slot.joint == tr.joint && slot.defaults.size() != tr.targets)
                    throw InvalidInput(detail::instance_prefix(i) + "clip " + std::to_string(instances[i].clip) +
                                       "'s weight track of joint " + std::to_string(tr.joint) + " has " +
                                       std::to_string(tr.targets) + " weights a key, the skeleton's slot " +
                                       std::to_string(slot.defaults.size()));
        out.first_weight[i] = static_cast<std::uint32_t>(weights);
        weights += sk.weight_count();
    }
    out.weights.resize(weights);
    out.local.resize(total);
    out.model.resize(total);
    out.skinning.resize(total);

    std::vector<const Track*> track_of;  // joint * 3 + path → track, or null: keep the rest value
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const Instance& in = instances[i];
        const Skeleton& sk = set.skeletons[in.skeleton];
        const Clip& clip = set.clips[in.clip];
        const std::size_t n = sk.joint_count();
        track_of.assign(n * 3, nullptr);
        for (const Track& tr : clip.tracks)
            track_of[static_cast<std::size_t>(tr.joint) * 3 + static_cast<std::size_t>(tr.path)] = &tr;
        const float t = times[i];
        const std::size_t base = out.first_joint[i];
        for (std::size_t j = 0; j < n; ++j) {
            Transform local = sk.rest_pose[j];
            {
                const glm::quat& r = local.rotation;
                const glm::vec4 q = normalize_or_identity({r.x, r.y, r.z, r.w});
                local.rotation = glm::quat(q.w, q.x, q.y, q.z);
            }
            if (const Track* tr = track_of[j * 3 + 0]) {
                const glm::vec4 q = sample_track(*tr, t);
                local.rotation = glm::quat(q.w, q.x, q.y, q.z);
            }
            if (const Track* tr = track_of[j * 3 + 1]) local.translation = glm::vec3(sample_track(*tr, t));
            if (const Track* tr = track_of[j * 3 + 2]) local.scale = glm::vec3(sample_track(*tr, t));
            out.local[base + j] = local;
            const Mat3x4 m = to_mat3x4(local);
            const int p = sk.parents[j];
            out.model[base + j] = p < 0 ? m : multiply(out.model[base + static_cast<std::size_t>(p)], m);
            out.skinning[base + j] =
                sk.inverse_bind.empty() ? out.model[base + j]
                                        : multiply(out.model[base + j], to_mat3x4(sk.inverse_bind[j]));
        }
        float* w = out.weights.data() + out.first_weight[i];
        for (const Skeleton::MorphSlot& slot : sk.morph_slots) {
            const WeightTrack* tr = nullptr;
            for (const WeightTrack& c : clip.weight_tracks)
                if (c.joint == slot.joint) tr = &c;
            for (std::size_t k = 0; k < slot.defaults.size(); ++k) *w++ = tr ? sample_weight(*tr, t, k) : slot.defaults[k];
        }
    }
    return out;
}

}  // namespace quatvk::anim
