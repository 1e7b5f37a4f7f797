#version 450
// Fast path of the "serial" scheme for grid clips: every track LINEAR and all tracks on one
// shared key-time array (what the generator makes, and what resampling exporters write). The key
// interval is found once per instance instead of once per track, and the key values of a grid
// clip are stored densely, key by key: values[first + (k·blocks + block)·table + joint], one block
// per path the clip animates (rotation, translation, scale, in that order). Same results as
// anim_pose_serial (the same k, u and the same expressions).
//
// Why so lean: on lavapipe every buffer access in a loop is a loop over the 8 lanes per
// component, and masked-off branches still run, so the cost is the number of loads and stores on
// the path, not the arithmetic.
#extension GL_GOOGLE_include_directive : require
// Specialization constants, chosen per uploaded set (src/anim/gpu_sampler.cpp): code that a set
// does not need is compiled out instead of running masked off (which costs on lavapipe).
layout(constant_id = 0) const bool WRITE_LOCAL_OUTPUT = true;  // the engine's write_local option
layout(constant_id = 1) const bool HAS_BIND = true;    // some skeleton has inverse bind matrices
layout(constant_id = 2) const bool HAS_SCALE = true;   // some grid clip animates scale, or some
                                                       // rest scale is not (1, 1, 1)
#define ANIM_HAS_BIND HAS_BIND
#include "anim_sample.glsl"
layout(local_size_x = 8) in;
void main() {
    uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * pc.groups_x * 8u;
    if (i >= pc.instance_count) return;
    uvec4 inst = instances[i];
    uvec4 s0 = skeletons[2u * inst.x];
    uint bind = skeletons[2u * inst.x + 1u].x;
    uvec4 c0 = clips[2u * inst.y];
    uvec4 c1 = clips[2u * inst.y + 1u];
    float t = uintBitsToFloat(inst.z);
    // The key interval [k, k1] and the weight u, once for every track (t is inside the clip).
    uint count = c1.y;
    uint k = 0u;
    float u = 0.0;
    // Held at the first / last key: the stored key itself, as anim_sample_track returns it.
    bool hold = count == 1u || t <= times[c1.x];
    if (!hold) {
        uint lo = 0u, hi = count - 1u;
        if (t >= times[c1.x + hi]) {
            lo = hi;
            hold = true;
        } else {
            while (hi - lo > 1u) {  // times[lo] ≤ t < times[hi]
                uint mid = (lo + hi) >> 1;
                if (times[c1.x + mid] <= t) lo = mid; else hi = mid;
            }
            float t0 = times[c1.x + lo], t1 = times[c1.x + lo + 1u];
            u = (t - t0) / (t1 - t0);
        }
        k = lo;
    }
    uint k1 = min(k + 1u, count - 1u);
    uint table = c0.y;
    uint present = c0.z;
    uint blocks = bitCount(present);
    uint block_t = present & 1u;
    uint block_s = block_t + ((present >> 1) & 1u);
    uint row0 = c1.z + k * blocks * table;   // first value of key k
    uint row1 = c1.z + k1 * blocks * table;  // first value of key k1
    // The previous joint's model rows: in a depth-first skeleton most joints follow their parent
    // directly (a limb is a chain), and then the parent is not read back from memory.
    vec4 q0 = vec4(0.0), q1 = vec4(0.0), q2 = vec4(0.0);
    for (uint j = 0u; j < s0.y; ++j) {
        uint g = j < table ? grid_joints[c1.w + j] : 0u;
        uint jj = s0.x + j;
        vec4 jt = joints[jj].translation;  // rest translation, parent in .w
        int parent = int(jt.w);
        vec4 r, tr, sc;
        if ((g & 1u) != 0u) {
            vec4 a = values[row0 + j];
            r = hold ? a : anim_normalize_or_identity(anim_slerp_shortest(a, values[row1 + j], u));
        } else {
            r = joints[jj].rotation;
        }
        if ((g & 2u) != 0u) {
            vec4 a = values[row0 + block_t * table + j], b = values[row1 + block_t * table + j];
            tr = vec4((a + (b - a) * u).xyz, 0.0);
        } else {
            tr = vec4(jt.xyz, 0.0);
        }
        if (!HAS_SCALE) {
            sc = vec4(1.0, 1.0, 1.0, 0.0);
        } else if ((g & 4u) != 0u) {
            vec4 a = values[row0 + block_s * table + j], b = values[row1 + block_s * table + j];
            sc = vec4((a + (b - a) * u).xyz, 0.0);
        } else {
            sc = joints[jj].scale;
        }
        uint o = inst.w + j;
        if (WRITE_LOCAL_OUTPUT) {
            local_out[3u * o] = r;
            local_out[3u * o + 1u] = tr;
            local_out[3u * o + 2u] = sc;
        }
        vec4 p0 = q0, p1 = q1, p2 = q2;
        if (parent >= 0 && uint(parent) + 1u != j) {
            uint po = 3u * (inst.w + uint(parent));
            p0 = model_out[po]; p1 = model_out[po + 1u]; p2 = model_out[po + 2u];
        }
        compose_store_rows(o, parent >= 0, p0, p1, p2, bind, j, r, tr, sc, q0, q1, q2);
    }
}
