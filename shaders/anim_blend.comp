#version 450
// BlendJob (anim_jobs.hpp): per output instance and joint, the weighted blend of its layers' local
// transforms, then the additive layers on top, as ozz-animation's BlendingJob:
//  - layer l's weight = its instance weight × its joint weight (mask), layers of weight ≤ 0 skip;
//  - rotations: sum of w·q, each q sign-aligned with the sum so far (shortest path), normalized;
//    translations and scales: Σ w·x / Σ w;
//  - below `threshold` of total weight the rest pose fills the rest: weight threshold − Σ w;
//  - additive layer of weight w: rotation ← nlerp(identity, q, w) ⊗ rotation (shortest path),
//    translation += w·t, scale ∘= lerp(1, s, w).
// The CPU reference is blend_cpu (src/anim/blend_cpu.cpp).
#extension GL_GOOGLE_include_directive : require
#include "anim_stage.glsl"
#include "quat.glsl"

layout(std430, binding = QUATVK_BLEND_BINDING_SKELETONS) readonly buffer Skeletons { uvec4 skeletons[]; };
struct Joint { vec4 rotation; vec4 translation; vec4 scale; ivec4 info; };
layout(std430, binding = QUATVK_BLEND_BINDING_JOINTS) readonly buffer Joints { Joint joints[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_OUT_RECORDS) readonly buffer OutRecords { uvec4 out_records[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_OUT) writeonly buffer Out { vec4 pose_out[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_LAYER_RECORDS) readonly buffer LayerRecords { uvec4 layer_records[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_LAYERS) readonly buffer Layers { vec4 layers[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_ADDITIVE_RECORDS) readonly buffer AdditiveRecords { uvec4 additive_records[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_ADDITIVE) readonly buffer Additive { vec4 additive[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_WEIGHTS) readonly buffer Weights { float weights[]; };
layout(std430, binding = QUATVK_BLEND_BINDING_MASKS) readonly buffer Masks { float masks[]; };

layout(push_constant) uniform Push { QUATVK_BLEND_PUSH_FIELDS } pc;

void main() {
    uint i = stage_instance(pc.groups_x);
    if (i >= pc.instance_count) return;
    uvec4 rec = out_records[i];
    uvec4 s0 = skeletons[2u * rec.x];
    // Per layer, what does not change from joint to joint, read once (on lavapipe every buffer
    // access is a loop over the lanes): the instance weight and where its pose starts.
    uint count = pc.layers + pc.additive;
    float lw[2 * QUATVK_MAX_BLEND_LAYERS];
    uint base[2 * QUATVK_MAX_BLEND_LAYERS];
    for (uint l = 0u; l < count; ++l) {
        lw[l] = weights[l * pc.instance_count + i];
        base[l] = l < pc.layers ? layer_records[pc.layer_first[l] + i].w
                                : additive_records[pc.additive_first[l - pc.layers] + i].w;
    }
    bool masked = (pc.flags & QUATVK_BLEND_FLAG_MASKS) != 0u;
    for (uint j = 0u; j < s0.y; ++j) {
        uint o = rec.w + j;
        vec4 q = vec4(0.0);
        vec3 t = vec3(0.0), s = vec3(0.0);
        float sum = 0.0;
        for (uint l = 0u; l < pc.layers; ++l) {
            float w = masked ? lw[l] * masks[l * pc.total_joints + o] : lw[l];
            if (!(w > 0.0)) continue;
            uint src = 3u * (base[l] + j);
            vec4 lq = layers[src];
            if (dot(q, lq) < 0.0) lq = -lq;
            q += w * lq;
            t += w * layers[src + 1u].xyz;
            s += w * layers[src + 2u].xyz;
            sum += w;
        }
        if (sum < pc.threshold) {  // the rest pose fills up to the threshold
            Joint rest = joints[s0.x + j];
            float w = pc.threshold - sum;
            vec4 rq = rest.rotation;
            if (dot(q, rq) < 0.0) rq = -rq;
            q += w * rq;
            t += w * rest.translation.xyz;
            s += w * rest.scale.xyz;
            sum = pc.threshold;
        }
        float n2 = dot(q, q);
        q = n2 > 0.0 ? q * inversesqrt(n2) : QUAT_IDENTITY;
        t /= sum;
        s /= sum;
        for (uint l = pc.layers; l < count; ++l) {
            float w = masked ? lw[l] * masks[l * pc.total_joints + o] : lw[l];
            if (!(w > 0.0)) continue;
            uint src = 3u * (base[l] + j);
            vec4 aq = additive[src];
            if (aq.w < 0.0) aq = -aq;  // the short way from the identity
            vec4 d = mix(QUAT_IDENTITY, aq, w);
            q = hamilton(d * inversesqrt(dot(d, d)), q);
            t += w * additive[src + 1u].xyz;
            s *= mix(vec3(1.0), additive[src + 2u].xyz, w);
        }
        pose_out[3u * o] = q;
        pose_out[3u * o + 1u] = vec4(t, 0.0);
        pose_out[3u * o + 2u] = vec4(s, 0.0);
    }
}
