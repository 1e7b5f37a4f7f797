// What every batch shader of the engine shares: the push constants and the element index.
// The engine splits a batch into chunks (one set of buffers each) and a chunk into dispatches of
// at most 65535 workgroups; `base` is the dispatch's first element within the chunk.
#ifndef QUATVK_BATCH_GLSL
#define QUATVK_BATCH_GLSL

#include "shared.h"

layout(local_size_x = QUATVK_BATCH_LOCAL_SIZE) in;

// base: first element of this dispatch in the bound buffers; count: elements in this dispatch;
// flags: operation-specific switches; param: t in .x, or a constant quaternion (shared.h).
layout(push_constant) uniform Push { QUATVK_BATCH_PUSH_FIELDS } pc;

// Input checks, where the shader defines QUATVK_INVALID_BINDING: an element whose inputs are
// invalid (input_check.h: zero, NaN or infinite) always gets the documented output (identity, or
// zeros); with CHECK_INPUTS it is also counted, with the smallest such index of the chunk (the
// count's atomics are what the option costs).
#ifdef QUATVK_INVALID_BINDING
#include "input_check.h"
layout(constant_id = QUATVK_SPEC_CHECK_INPUTS) const bool CHECK_INPUTS = true;
layout(std430, binding = QUATVK_INVALID_BINDING) buffer Invalid { uint count; uint first; } invalid;
void report_invalid(uint i) {
    if (!CHECK_INPUTS) return;
    atomicAdd(invalid.count, 1u);
    atomicMin(invalid.first, i);
}
#endif

// Element index of this invocation in the bound buffers, or ~0u past the end.
uint element_index() {
    uint i = gl_GlobalInvocationID.x;
    return i < pc.count ? pc.base + i : 0xFFFFFFFFu;
}

#endif
