// The CPU reference of BlendJob (quatvk/anim_jobs.hpp): ozz-animation's blending equations on
// the CPU library, one instance and joint at a time. shaders/anim_blend.comp computes the same.
#include <quatvk/anim_jobs.hpp>

#include <algorithm>
#include <cmath>

namespace quatvk::anim {

namespace {

glm::vec4 as_vec4(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }
glm::quat as_quat(const glm::vec4& v) { return glm::quat(v.w, v.x, v.y, v.z); }

void check_layer(const BlendLayerCpu& l, std::size_t n, std::size_t joints, const char* what) {
    if (l.weights.size() != n || l.first_joint.size() < n || (!l.joint_weights.empty() && l.joint_weights.size() != joints))
        throw InvalidInput(std::string("blend_cpu: ") + what + ": weights, first joints or joint weights do not match the output");
}

}  // namespace

void blend_cpu(const AnimationSet& set, std::span<const std::uint32_t> skeletons, std::span<const std::uint32_t> first_joint,
               std::span<const BlendLayerCpu> layers, std::span<const BlendLayerCpu> additive, float threshold,
               std::span<Transform> output) {
    const std::size_t n = skeletons.size();
    if (first_joint.size() != n) throw InvalidInput("blend_cpu: first_joint and skeletons differ in length");
    if (!(threshold > 0.0f) || !std::isfinite(threshold)) throw InvalidInput("blend_cpu: threshold must be finite and > 0");
    for (const auto& l : layers) check_layer(l, n, output.size(), "layer");
    for (const auto& l : additive) check_layer(l, n, output.size(), "additive layer");
    auto weight = [&](const BlendLayerCpu& l, std::size_t i, std::size_t o) {
        return l.weights[i] * (l.joint_weights.empty() ? 1.0f : l.joint_weights[o]);
    };
    for (std::size_t i = 0; i < n; ++i) {
        const Skeleton& sk = set.skeletons.at(skeletons[i]);
        for (std::size_t j = 0; j < sk.joint_count(); ++j) {
            const std::size_t o = first_joint[i] + j;
            glm::vec4 q(0.0f);
            glm::vec3 t(0.0f), s(0.0f);
            float sum = 0;
            for (const BlendLayerCpu& l : layers) {
                const float w = weight(l, i, o);
                if (!(w > 0.0f)) continue;
                const Transform& x = l.pose[l.first_joint[i] + j];
                glm::vec4 lq = as_vec4(x.rotation);
                if (glm::dot(q, lq) < 0.0f) lq = -lq;  // the shortest path to the sum so far
                q += w * lq;
                t += w * x.translation;
                s += w * x.scale;
                sum += w;
            }
            if (sum < threshold) {  // the rest pose fills up to the threshold
                const Transform& rest = sk.rest_pose[j];
                const float w = threshold - sum;
                glm::vec4 rq = as_vec4(normalized(rest.rotation));
                if (glm::dot(q, rq) < 0.0f) rq = -rq;
                q += w * rq;
                t += w * rest.translation;
                s += w * rest.scale;
                sum = threshold;
            }
            Transform out;
            out.rotation = glm::dot(q, q) > 0.0f ? normalized(as_quat(q)) : glm::quat(1, 0, 0, 0);
            out.translation = t / sum;
            out.scale = s / sum;
            for (const BlendLayerCpu& l : additive) {
                const float w = weight(l, i, o);
                if (!(w > 0.0f)) continue;
                const Transform& x = l.pose[l.first_joint[i] + j];
                glm::quat aq = x.rotation;
                if (aq.w < 0.0f) aq = -aq;  // the short way from the identity
                const glm::quat d = nlerp(glm::quat(1, 0, 0, 0), aq, w);
                out.rotation = hamilton(d, out.rotation);
                out.translation += w * x.translation;
                out.scale *= glm::mix(glm::vec3(1.0f), x.scale, w);
            }
            output[o] = out;
        }
    }
}

}  // namespace quatvk::anim
