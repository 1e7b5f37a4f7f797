// What the stage shaders share: the instance index of this invocation (one per instance, eight
// per workgroup, rows of at most 65535 workgroups: as the serial sampler) and the engine's
// skeleton records. Bindings are declared by each shader (shared.h numbers).
#ifndef QUATVK_ANIM_STAGE_GLSL
#define QUATVK_ANIM_STAGE_GLSL

#include "shared.h"

layout(local_size_x = QUATVK_STAGE_LOCAL_SIZE) in;

uint stage_instance(uint groups_x) {
    return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * groups_x * QUATVK_STAGE_LOCAL_SIZE;
}

#endif
