// The body of anim_pose_serial.comp and anim_pose_serial_texel.comp (see there).
// Specialization constants chosen per uploaded set (see anim_sample.glsl).
#include "shared.h"
layout(constant_id = QUATVK_SERIAL_SPEC_WRITE_LOCAL) const bool WRITE_LOCAL_OUTPUT = true;
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_BIND) const bool HAS_BIND = true;
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_STEP) const bool HAS_STEP = true;
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_CUBIC) const bool HAS_CUBIC = true;
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_SEARCH) const bool HAS_SEARCH = true;
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_SCALE) const bool HAS_SCALE = true;
layout(constant_id = QUATVK_SERIAL_SPEC_SLERP_TERMS) const int SLERP_TERMS = 8;
layout(constant_id = QUATVK_SERIAL_SPEC_HIERARCHY) const bool HIERARCHY = true;  // false: local only
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_QUANTIZED) const bool HAS_QUANTIZED = true;
layout(constant_id = QUATVK_SERIAL_SPEC_HAS_COMPACT) const bool HAS_COMPACT = true;
#define ANIM_HIERARCHY HIERARCHY
#define ANIM_SLERP_TERMS SLERP_TERMS
#define ANIM_WRITE_LOCAL WRITE_LOCAL_OUTPUT
#define ANIM_HAS_BIND HAS_BIND
#define ANIM_HAS_STEP HAS_STEP
#define ANIM_HAS_CUBIC HAS_CUBIC
#define ANIM_HAS_SEARCH HAS_SEARCH
#define ANIM_HAS_SCALE HAS_SCALE
#define ANIM_HAS_QUANTIZED HAS_QUANTIZED
#define ANIM_HAS_COMPACT HAS_COMPACT
#include "anim_sample.glsl"
layout(local_size_x = QUATVK_ANIM_LOCAL_SIZE) in;
void main() {
    // What does not change from joint to joint, loaded once.
    uvec4 inst, s0;
    uint bind;
    if (!load_instance(inst, s0, bind)) return;
    uvec4 c = clips[2u * inst.y];
    float t = uintBitsToFloat(inst.z);
    for (uint j = 0u; j < s0.y; ++j) pose_joint_of(inst, s0, bind, c, t, j);
}
