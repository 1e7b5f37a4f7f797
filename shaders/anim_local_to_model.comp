#version 450
// LocalToModelJob (anim_jobs.hpp): model[j] = model[parent[j]] · [R·S | T](local[j]) in
// parent-before-child order, one invocation per instance (the serial scheme); a root's parent is
// the instance's root matrix where one is given. The same compose_rows as the fused sampler.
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
    bool rooted = (pc.flags & QUATVK_HIERARCHY_FLAG_ROOTS) != 0u;
    // The previous joint's rows: in a depth-first skeleton most joints follow their parent
    // directly, and then the parent is not read back from memory (as the grid sampler does).
    vec4 m0 = vec4(0.0), m1 = vec4(0.0), m2 = vec4(0.0);
    for (uint j = 0u; j < s0.y; ++j) {
        int parent = int(joints[s0.x + j].translation.w);
        uint o = rec.w + j;
        vec4 p0 = m0, p1 = m1, p2 = m2;
        if (parent >= 0 && uint(parent) + 1u != j) {
            uint po = 3u * (rec.w + uint(parent));
            p0 = pose_out[po]; p1 = pose_out[po + 1u]; p2 = pose_out[po + 2u];
        } else if (parent < 0 && rooted) {
            p0 = roots[3u * i]; p1 = roots[3u * i + 1u]; p2 = roots[3u * i + 2u];
        }
        compose_rows(parent >= 0 || rooted, p0, p1, p2, pose_in[3u * o], pose_in[3u * o + 1u], pose_in[3u * o + 2u],
                     m0, m1, m2);
        pose_out[3u * o] = m0;
        pose_out[3u * o + 1u] = m1;
        pose_out[3u * o + 2u] = m2;
    }
}
