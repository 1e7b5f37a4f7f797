#version 450
// Hierarchy scheme "serial": one invocation per instance walks its joints in parent-before-child
// order, so a parent is always posed before its children and no barrier is needed. Eight
// instances share a workgroup (lavapipe's SIMD width); with one skeleton every lane runs the same
// joint at the same time.
#extension GL_GOOGLE_include_directive : require
// Specialization constants chosen per uploaded set (see anim_sample.glsl).
layout(constant_id = 0) const bool WRITE_LOCAL_OUTPUT = true;
layout(constant_id = 1) const bool HAS_BIND = true;
layout(constant_id = 2) const bool HAS_STEP = true;
layout(constant_id = 3) const bool HAS_CUBIC = true;
layout(constant_id = 4) const bool HAS_SEARCH = true;
layout(constant_id = 5) const bool HAS_SCALE = true;
layout(constant_id = 6) const int SLERP_TERMS = 8;
#define ANIM_SLERP_TERMS SLERP_TERMS
#define ANIM_WRITE_LOCAL WRITE_LOCAL_OUTPUT
#define ANIM_HAS_BIND HAS_BIND
#define ANIM_HAS_STEP HAS_STEP
#define ANIM_HAS_CUBIC HAS_CUBIC
#define ANIM_HAS_SEARCH HAS_SEARCH
#define ANIM_HAS_SCALE HAS_SCALE
#include "anim_sample.glsl"
layout(local_size_x = 8) in;
void main() {
    uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * pc.groups_x * 8u;
    if (i >= pc.instance_count) return;
    uvec4 inst = instances[i];
    // What does not change from joint to joint, loaded once.
    uvec4 s0 = skeletons[2u * inst.x];
    uint bind = skeletons[2u * inst.x + 1u].x;
    uvec4 c = clips[2u * inst.y];
    float t = uintBitsToFloat(inst.z);
    for (uint j = 0u; j < s0.y; ++j) pose_joint_of(inst, s0, bind, c, t, j);
}
