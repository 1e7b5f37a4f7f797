#version 450
// A GPU-driven renderer's culling pass in tests: writes this frame's instance list (anim::Instance
// records: skeleton, clip, time bits, wrap) and its count into the renderer's own buffers, which
// quatvk's GPU-driven input reads without a host read-back. The list depends on the frame, and so
// does the count: 20 − 3·frame records, one of them (index 3) naming a clip out of range in odd
// frames. tests/gpu/test_interop.cpp computes the same records on the host for its reference.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) writeonly buffer List { uvec4 records[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Count { uint count; };
layout(push_constant) uniform Push { uint frame; } pc;
const uint kCapacity = 20u, kClips = 3u;
void main() {
    uint i = gl_GlobalInvocationID.x;
    uint n = kCapacity - 3u * pc.frame;
    if (i == 0u) count = n;
    if (i >= kCapacity) return;
    uint clip = (i + pc.frame) % kClips;
    if (i == 3u && (pc.frame & 1u) == 1u) clip = 7u;  // invalid: identity transforms
    float time = float(i) * 0.25 + float(pc.frame) * 0.5 - 0.75;  // exact in float: the host agrees
    records[i] = uvec4(0u, clip, floatBitsToUint(time), i % 2u);
}
