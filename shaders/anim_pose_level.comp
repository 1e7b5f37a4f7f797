#version 450
// Hierarchy scheme "dispatch per level": one dispatch per depth level (pc.level), a pipeline
// barrier between them; workgroup.y (+ .z) is the instance, x runs over the joints of the level.
#extension GL_GOOGLE_include_directive : require
#include "anim_sample.glsl"
layout(local_size_x = QUATVK_ANIM_LOCAL_SIZE) in;
void main() {
    uint i = gl_WorkGroupID.y + gl_WorkGroupID.z * QUATVK_MAX_GROUPS;
    if (i >= pc.instance_count) return;
    uvec4 inst = instances[i];
    uvec4 s0 = skeletons[2u * inst.x];
    if (pc.level >= s0.w) return;
    uint base = s0.z, order = s0.z + s0.w + 1u;
    uint k = levels[base + pc.level] + gl_GlobalInvocationID.x;
    if (k >= levels[base + pc.level + 1u]) return;
    pose_joint(inst, levels[order + k]);
}
