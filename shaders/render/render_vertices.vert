#version 450
// A mesh from a vertex buffer of anim::SkinnedVertex (position, normal, tangent: 48 bytes, what
// the skin cache writes), drawn as it is: no skinning here. Placed by the push [R | T] rows
// (rigid: normals turned by R), one colour, lit from both sides.
layout(location = 0) in vec4 position;
layout(location = 1) in vec4 normal;
layout(push_constant) uniform Push {
    mat4 view_projection;
    vec4 color;
    vec4 model[3];
} pc;
layout(location = 0) out vec4 color;

void main() {
    vec4 p = vec4(position.xyz, 1.0);
    vec3 world = vec3(dot(pc.model[0], p), dot(pc.model[1], p), dot(pc.model[2], p));
    vec3 n = vec3(dot(pc.model[0].xyz, normal.xyz), dot(pc.model[1].xyz, normal.xyz), dot(pc.model[2].xyz, normal.xyz));
    float len = length(n);
    float light = len > 0.0 ? 0.45 + 0.55 * abs(dot(n / len, normalize(vec3(0.3, 0.5, 1.0)))) : 0.7;
    color = vec4(pc.color.rgb * light, pc.color.a);
    gl_Position = pc.view_projection * vec4(world, 1.0);
}
