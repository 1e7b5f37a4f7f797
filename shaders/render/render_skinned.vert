#version 450
// A skinned mesh posed by quatvk: each vertex blends up to four skinning matrices (model · inverse
// bind, three vec4 rows per joint) read straight from the GPU sampler's skinning buffer.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in uvec4 joints;
layout(location = 3) in vec4 weights;
layout(std430, set = 0, binding = 0) readonly buffer Skinning { vec4 rows[]; };
layout(push_constant) uniform Push { mat4 view_projection; vec4 color; } pc;
layout(location = 0) out vec4 color;

void main() {
    vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
        uint j = 3u * joints[k];
        r0 += weights[k] * rows[j];
        r1 += weights[k] * rows[j + 1u];
        r2 += weights[k] * rows[j + 2u];
    }
    vec4 p = vec4(position, 1.0);
    vec3 world = vec3(dot(r0, p), dot(r1, p), dot(r2, p));
    vec3 n = vec3(dot(r0.xyz, normal), dot(r1.xyz, normal), dot(r2.xyz, normal));
    float len = length(n);
    float light = len > 0.0 ? 0.45 + 0.55 * abs(dot(n / len, normalize(vec3(0.3, 0.5, 1.0)))) : 0.7;
    color = vec4(pc.color.rgb * light, pc.color.a);
    gl_Position = pc.view_projection * vec4(world, 1.0);
}
