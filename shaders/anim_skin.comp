#version 450
// SkinJob (anim_jobs.hpp): skinning[j] = model[j] · inverse bind[j], or model[j] where the
// instance's skeleton has no inverse binds. The same skin_row as the fused sampler.
#extension GL_GOOGLE_include_directive : require
#include "anim_stage.glsl"
#include "affine.glsl"

layout(std430, binding = QUATVK_HIERARCHY_BINDING_SKELETONS) readonly buffer Skeletons { uvec4 skeletons[]; };
struct Joint { vec4 rotation; vec4 translation; vec4 scale; ivec4 info; };
layout(std430, binding = QUATVK_HIERARCHY_BINDING_JOINTS) readonly buffer Joints { Joint joints[]; };
layout(std430, binding = QUATVK_HIERARCHY_BINDING_BINDS) readonly buffer Binds { vec4 binds[]; };
layout(std430, binding = QUATVK_HIERARCHY_BINDING_RECORDS) readonly buffer Records { uvec4 records[]; };
layout(std430, binding = QUATVK_HIERARCHY_BINDING_IN) readonly buffer In { vec4 pose_in[]; };
layout(std430, binding = QUATVK_HIERARCHY_BINDING_ROOTS) readonly buffer Roots { vec4 roots[]; };
layout(std430, binding = QUATVK_HIERARCHY_BINDING_OUT) buffer Out { vec4 pose_out[]; };

layout(push_constant) uniform Push { QUATVK_HIERARCHY_PUSH_FIELDS } pc;

void main() {
    uint i = stage_instance(pc.groups_x);
    if (i >= pc.instance_count) return;
    uvec4 rec = records[i];
    uvec4 s0 = skeletons[2u * rec.x];
    uint bind = skeletons[2u * rec.x + 1u].x;
    for (uint j = 0u; j < s0.y; ++j) {
        uint o = 3u * (rec.w + j);
        vec4 m0 = pose_in[o], m1 = pose_in[o + 1u], m2 = pose_in[o + 2u];
        if (bind != QUATVK_NO_BIND) {
            uint b = 3u * (bind + j);
            vec4 b0 = binds[b], b1 = binds[b + 1u], b2 = binds[b + 2u];
            m0 = skin_row(m0, b0, b1, b2);
            m1 = skin_row(m1, b0, b1, b2);
            m2 = skin_row(m2, b0, b1, b2);
        }
        pose_out[o] = m0;
        pose_out[o + 1u] = m1;
        pose_out[o + 2u] = m2;
    }
}
