#version 450
// Hierarchy scheme "levels": one workgroup per instance; its invocations pose the joints of one
// depth level at a time (sampling and composing in the same step), with a barrier between
// levels. Works for any joint count (the model matrices live in the output buffer, not in shared
// memory, so no skeleton is too big).
#extension GL_GOOGLE_include_directive : require
#include "anim_sample.glsl"
layout(local_size_x = QUATVK_ANIM_LOCAL_SIZE) in;
void main() {
    uint i = gl_WorkGroupID.x + gl_WorkGroupID.y * pc.groups_x;
    if (i >= pc.instance_count) return;  // the whole workgroup leaves: barriers stay uniform
    uvec4 inst = instances[i];
    uvec4 s0 = skeletons[2u * inst.x];
    uint base = s0.z, depth = s0.w, order = s0.z + s0.w + 1u;
    for (uint d = 0u; d < depth; ++d) {
        uint a = levels[base + d], b = levels[base + d + 1u];
        for (uint k = a + gl_LocalInvocationID.x; k < b; k += gl_WorkGroupSize.x)
            pose_joint(inst, levels[order + k]);
        memoryBarrierBuffer();
        barrier();
    }
}
