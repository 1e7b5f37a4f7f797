#version 450
// Bones as lines between joint positions, read straight from quatvk's model-matrix buffer (three
// vec4 rows per joint, the translation in .w): no read-back to the CPU (src/render/offscreen.cpp).
layout(std430, set = 0, binding = 0) readonly buffer Model { vec4 rows[]; };
layout(std430, set = 0, binding = 1) readonly buffer Ends { uint joints[]; };  // two per bone
layout(push_constant) uniform Push { mat4 view_projection; vec4 color; } pc;
layout(location = 0) out vec4 color;

void main() {
    uint j = joints[gl_VertexIndex];
    vec3 p = vec3(rows[3u * j].w, rows[3u * j + 1u].w, rows[3u * j + 2u].w);
    color = pc.color;
    gl_Position = pc.view_projection * vec4(p, 1.0);
    gl_PointSize = 1.0;
}
