#version 450
// A host renderer's own compute pass in tests: copies `count` 32-bit words from binding 0
// (a buffer quatvk wrote) to binding 1 (the test's own buffer), without a host read-back.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { uint dst[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() { uint i = gl_GlobalInvocationID.x; if (i < pc.count) dst[i] = src[i]; }
