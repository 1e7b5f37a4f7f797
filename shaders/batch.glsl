// What every batch shader of the engine shares: the push constants and the element index.
// The engine splits a batch into chunks (one set of buffers each) and a chunk into dispatches of
// at most 65535 workgroups; `base` is the dispatch's first element within the chunk.
#ifndef QUATVK_BATCH_GLSL
#define QUATVK_BATCH_GLSL

#define QUATVK_LOCAL_SIZE 64
layout(local_size_x = QUATVK_LOCAL_SIZE) in;

layout(push_constant) uniform Push {
    uint base;    // first element of this dispatch in the bound buffers
    uint count;   // elements in this dispatch
    uint flags;   // operation-specific switches
    uint unused;
    vec4 param;   // operation-specific constant: t in .x, or a constant quaternion
} pc;

// Element index of this invocation in the bound buffers, or ~0u past the end.
uint element_index() {
    uint i = gl_GlobalInvocationID.x;
    return i < pc.count ? pc.base + i : 0xFFFFFFFFu;
}

#endif
