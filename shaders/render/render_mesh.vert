#version 450
// A mesh drawn once per instance: the instance's [R·S | T] rows and colour from a storage buffer,
// flat-ish shading from one directional light (src/render/offscreen.cpp).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
struct Instance { vec4 rows[3]; vec4 color; };
layout(std430, set = 0, binding = 0) readonly buffer Instances { Instance instances[]; };
layout(push_constant) uniform Push { mat4 view_projection; } pc;
layout(location = 0) out vec4 color;

void main() {
    Instance inst = instances[gl_InstanceIndex];
    vec4 p = vec4(position, 1.0);
    vec3 world = vec3(dot(inst.rows[0], p), dot(inst.rows[1], p), dot(inst.rows[2], p));
    vec3 n = normalize(vec3(dot(inst.rows[0].xyz, normal), dot(inst.rows[1].xyz, normal), dot(inst.rows[2].xyz, normal)));
    float light = 0.45 + 0.55 * max(dot(n, normalize(vec3(0.3, 0.5, 1.0))), 0.0);
    color = vec4(inst.color.rgb * light, inst.color.a);
    gl_Position = pc.view_projection * vec4(world, 1.0);
}
