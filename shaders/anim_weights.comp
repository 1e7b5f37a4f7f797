#version 450
// Morph weights of the sample and pose jobs (anim_jobs.hpp MorphWeights): per instance, each morph
// slot of its skeleton from its clip's weight track of the slot's joint (STEP, LINEAR, or
// CUBICSPLINE's Hermite with tangents scaled by the key interval, as anim_sample.glsl does a
// translation component), else the slot's defaults. The CPU reference: sample_weight() in
// src/anim/sample_cpu.cpp. Weights are not clamped to [0, 1].
#extension GL_GOOGLE_include_directive : require
#include "anim_stage.glsl"

layout(std430, binding = QUATVK_WEIGHTS_BINDING_RECORDS) readonly buffer Records { uvec4 morph[]; };
layout(std430, binding = QUATVK_WEIGHTS_BINDING_VALUES) readonly buffer Values { float morph_values[]; };
layout(std430, binding = QUATVK_WEIGHTS_BINDING_INSTANCES) readonly buffer Instances { uvec4 instances[]; };
layout(std430, binding = QUATVK_WEIGHTS_BINDING_OUT) writeonly buffer Out { float weights_out[]; };

layout(push_constant) uniform Push { QUATVK_WEIGHTS_PUSH_FIELDS } pc;

float anim_time(uint i) { return morph_values[i]; }
#include "anim_search.glsl"

const uint INTERP_STEP = QUATVK_INTERPOLATION_STEP;
const uint INTERP_CUBIC = QUATVK_INTERPOLATION_CUBIC;

void main() {
    uint i = stage_instance(pc.groups_x);
    if (i >= pc.instance_count) return;
    uvec4 inst = instances[i];
    uvec4 sk = morph[inst.x];
    uvec4 clip = morph[pc.skeleton_count + inst.y];
    float t = uintBitsToFloat(inst.z);
    for (uint s = 0u; s < sk.y; ++s) {
        uvec4 slot = morph[sk.x + s];  // (joint, K, first default, first weight)
        uint out0 = inst.w + slot.w;
        uvec4 tr = uvec4(0u);
        for (uint c = 0u; c < clip.y; ++c) {
            uvec4 r = morph[clip.x + c];  // (joint, K | interpolation << 16, keys, first time)
            if (r.x == slot.x) tr = r;
        }
        uint keys = tr.z;
        if (keys == 0u) {  // no track drives the slot
            for (uint k = 0u; k < slot.y; ++k) weights_out[out0 + k] = morph_values[slot.z + k];
            continue;
        }
        uint K = slot.y;  // = the track's K (anim::build refuses another)
        uint interp = tr.y >> QUATVK_WEIGHTS_INTERPOLATION_SHIFT;
        bool cubic = interp == INTERP_CUBIC;
        uint stride = cubic ? 3u * K : K;  // floats per key
        uint v0 = tr.w + keys;             // the values follow the times
        uint at = cubic ? K : 0u;          // the value inside a CUBICSPLINE triple
        float first = anim_time(tr.w), last = anim_time(tr.w + keys - 1u);
        if (keys == 1u || t <= first || t >= last) {
            uint held = (keys == 1u || t <= first) ? 0u : keys - 1u;
            for (uint k = 0u; k < K; ++k) weights_out[out0 + k] = morph_values[v0 + held * stride + at + k];
            continue;
        }
        uint key = anim_search_key(tr.w, keys, t);
        float t0 = anim_time(tr.w + key), t1 = anim_time(tr.w + key + 1u);
        float dt = t1 - t0;
        float u = (t - t0) / dt;
        uint a = v0 + key * stride, b = a + stride;
        float u2 = u * u, u3 = u2 * u;
        float h00 = 2.0 * u3 - 3.0 * u2 + 1.0, h10 = u3 - 2.0 * u2 + u;
        float h01 = -2.0 * u3 + 3.0 * u2, h11 = u3 - u2;
        for (uint k = 0u; k < K; ++k) {
            float w;
            if (interp == INTERP_STEP) {
                w = morph_values[a + k];
            } else if (!cubic) {
                float wa = morph_values[a + k], wb = morph_values[b + k];
                w = wa + (wb - wa) * u;
            } else {  // value and out-tangent of key, in-tangent and value of key + 1
                w = h00 * morph_values[a + K + k] + (h10 * dt) * morph_values[a + 2u * K + k] +
                    h01 * morph_values[b + K + k] + (h11 * dt) * morph_values[b + k];
            }
            weights_out[out0 + k] = w;
        }
    }
}
