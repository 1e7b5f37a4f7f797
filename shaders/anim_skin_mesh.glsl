// The body of anim_skin_mesh.comp and anim_skin_mesh_texel.comp: SkinMeshJob (anim_jobs.hpp), the
// skin cache. One invocation per vertex per instance morphs the mesh's vertex (base + Σ w_k·Δ_k)
// and skins it by LBS or DQS, as skin_cpu (quatvk/mesh.hpp) states.
//
// QUATVK_TEXEL_READS (anim_skin_mesh_texel.comp, AnimationEngineOptions::texel_reads): the read-only
// per-vertex data and the skinning matrices through uniform texel buffers (R32G32B32A32_UINT,
// raw bits), as the samplers read their resident data: on lavapipe a texel fetch gathers the
// lanes where a storage-buffer read loops over them. Same bits either way.
#include "shared.h"
#include "quat.glsl"

layout(local_size_x = QUATVK_SKIN_LOCAL_SIZE) in;
layout(constant_id = QUATVK_SKIN_SPEC_METHOD) const uint METHOD = QUATVK_SKIN_METHOD_LBS;
layout(constant_id = QUATVK_SKIN_SPEC_INFLUENCES) const uint INFLUENCES = 4u;

struct Vertex { vec4 position; vec4 normal; vec4 tangent; };
#ifdef QUATVK_TEXEL_READS
layout(binding = QUATVK_SKIN_BINDING_BASE) uniform usamplerBuffer base_texels;  // three per vertex
layout(binding = QUATVK_SKIN_BINDING_INFLUENCES) uniform usamplerBuffer influence_texels;
layout(binding = QUATVK_SKIN_BINDING_DELTAS) uniform usamplerBuffer delta_texels;  // three per vertex and target
layout(binding = QUATVK_SKIN_BINDING_MATRICES) uniform usamplerBuffer matrix_texels;
vec4 texel_row(usamplerBuffer b, uint i) { return uintBitsToFloat(texelFetch(b, int(i))); }
Vertex base_vertex(uint v) {
    return Vertex(texel_row(base_texels, 3u * v), texel_row(base_texels, 3u * v + 1u), texel_row(base_texels, 3u * v + 2u));
}
Vertex delta_vertex(uint i) {
    return Vertex(texel_row(delta_texels, 3u * i), texel_row(delta_texels, 3u * i + 1u), texel_row(delta_texels, 3u * i + 2u));
}
uvec4 influence(uint i) { return texelFetch(influence_texels, int(i)); }
vec4 matrix_row(uint i) { return texel_row(matrix_texels, i); }
#else
layout(std430, binding = QUATVK_SKIN_BINDING_BASE) readonly buffer Base { Vertex base[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_INFLUENCES) readonly buffer Influences { uvec4 influences[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_DELTAS) readonly buffer Deltas { Vertex deltas[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_MATRICES) readonly buffer Matrices { vec4 rows[]; };
Vertex base_vertex(uint v) { return base[v]; }
Vertex delta_vertex(uint i) { return deltas[i]; }
uvec4 influence(uint i) { return influences[i]; }
vec4 matrix_row(uint i) { return rows[i]; }
#endif
layout(std430, binding = QUATVK_SKIN_BINDING_WEIGHTS) readonly buffer Weights { float weights[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_WEIGHT_OFFSETS) readonly buffer WeightOffsets { uint weight_offsets[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_RECORDS) readonly buffer Records { uvec4 records[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_OUT) writeonly buffer Out { Vertex skinned[]; };
layout(std430, binding = QUATVK_SKIN_BINDING_COUNTERS) buffer Counters { uint rigid_fallbacks; };

layout(push_constant) uniform Push { QUATVK_SKIN_PUSH_FIELDS } pc;

vec3 normalized_or_zero(vec3 v) {
    float l = length(v);
    return l > 0.0 ? v / l : vec3(0.0);
}

// R·Rᵀ − I within the tolerance per element, and det R > 0.
bool is_rigid(mat3 r) {
    mat3 e = r * transpose(r) - mat3(1.0);
    const float tol = float(QUATVK_SKIN_RIGID_TOLERANCE);
    for (int c = 0; c < 3; ++c)
        if (!all(lessThanEqual(abs(e[c]), vec3(tol)))) return false;
    return determinant(r) > 0.0;
}

void main() {
    uint v = pc.vertex_base + gl_GlobalInvocationID.x;
    if (v >= pc.vertex_count) return;
    uint k = pc.instance_base + gl_WorkGroupID.y;

    Vertex b = base_vertex(v);
    vec3 p = b.position.xyz, n = b.normal.xyz, t = b.tangent.xyz;
    uint w0 = weight_offsets[k];
    for (uint m = 0u; m < pc.targets; ++m) {
        float w = weights[w0 + m];
        if (w == 0.0) continue;
        Vertex d = delta_vertex(m * pc.vertex_count + v);
        p += w * d.position.xyz;
        n += w * d.normal.xyz;
        t += w * d.tangent.xyz;
    }
    n = normalized_or_zero(n);
    t = normalized_or_zero(t);

    if (INFLUENCES > 0u) {
        // The influences of nonzero weight (a zero-weight joint's matrix is not read).
        uint stride = INFLUENCES / 2u;  // uvec4 per vertex: joints, weights (, joints, weights)
        uint first_joint = records[pc.first_record + k].w;
        uint joint[8];
        float weight[8];
        uint count = 0u;
        for (uint set = 0u; set < INFLUENCES / 4u; ++set) {
            uvec4 j = influence(stride * v + 2u * set);
            vec4 a = uintBitsToFloat(influence(stride * v + 2u * set + 1u));
            for (int i = 0; i < 4; ++i)
                if (a[i] != 0.0) {
                    joint[count] = 3u * (first_joint + j[i]);
                    weight[count] = a[i];
                    ++count;
                }
        }
        bool lbs = METHOD == QUATVK_SKIN_METHOD_LBS || count == 0u;
        if (!lbs) {
            // DQS: unit dual quaternions q + ε·½(0, T) ⊗ q, signs aligned to the largest influence.
            vec4 real[8], dual[8];
            uint pivot = 0u;
            for (uint i = 0u; i < count; ++i) {
                vec4 r0 = matrix_row(joint[i]), r1 = matrix_row(joint[i] + 1u), r2 = matrix_row(joint[i] + 2u);
                mat3 r = transpose(mat3(r0.xyz, r1.xyz, r2.xyz));
                if (!is_rigid(r)) {
                    lbs = true;
                    break;
                }
                real[i] = quat_from_matrix(r);
                dual[i] = 0.5 * hamilton(vec4(r0.w, r1.w, r2.w, 0.0), real[i]);
                if (weight[i] > weight[pivot]) pivot = i;  // ties: the lowest index
            }
            if (lbs) {
                atomicAdd(rigid_fallbacks, 1u);
            } else {
                vec4 sr = vec4(0.0), sd = vec4(0.0);
                for (uint i = 0u; i < count; ++i) {
                    float s = dot(real[i], real[pivot]) < 0.0 ? -weight[i] : weight[i];
                    sr += s * real[i];
                    sd += s * dual[i];
                }
                float l = length(sr);  // ≥ the pivot's weight
                vec4 c0 = sr / l, ce = sd / l;
                p = rotate(c0, p) + 2.0 * hamilton(ce, conjugate(c0)).xyz;
                n = rotate(c0, n);
                t = rotate(c0, t);
            }
        }
        if (lbs) {
            // A = Σ a_i·M_i as rows; n by the cofactor of its 3×3, t by the 3×3 itself.
            vec4 a0 = vec4(0.0), a1 = vec4(0.0), a2 = vec4(0.0);
            for (uint i = 0u; i < count; ++i) {
                a0 += weight[i] * matrix_row(joint[i]);
                a1 += weight[i] * matrix_row(joint[i] + 1u);
                a2 += weight[i] * matrix_row(joint[i] + 2u);
            }
            p = vec3(dot(a0.xyz, p), dot(a1.xyz, p), dot(a2.xyz, p)) + vec3(a0.w, a1.w, a2.w);
            n = normalized_or_zero(vec3(dot(cross(a1.xyz, a2.xyz), n), dot(cross(a2.xyz, a0.xyz), n),
                                        dot(cross(a0.xyz, a1.xyz), n)));
            t = normalized_or_zero(vec3(dot(a0.xyz, t), dot(a1.xyz, t), dot(a2.xyz, t)));
        }
    }
    skinned[k * pc.vertex_count + v] = Vertex(vec4(p, 1.0), vec4(n, 0.0), vec4(t, b.tangent.w));
}
