#version 450
// Lines from quatvk's model-matrix buffer (three vec4 rows per joint: the rotation·scale columns
// and the translation in .w), read straight from the GPU sampler's output: no read-back to the
// CPU (src/render/renderer.cpp). Three kinds, by the push constant `mode`:
//   0 bones: the joint pairs of Ends, in the push colour;
//   1 axis triads: three short lines per joint along its x (red), y (green), z (blue) axes;
//   2 ground grid: 21 + 21 lines in the plane y = grid.y around (grid.x, grid.z), half size grid.w.
layout(std430, set = 0, binding = 0) readonly buffer Model { vec4 rows[]; };
layout(std430, set = 0, binding = 1) readonly buffer Ends { uint joints[]; };  // two per bone
layout(push_constant) uniform Push {
    mat4 view_projection;
    vec4 color;
    vec4 grid;
    uint mode;
    float triad;  // length of a triad's lines
} pc;
layout(location = 0) out vec4 color;

vec3 position_of(uint j) { return vec3(rows[3u * j].w, rows[3u * j + 1u].w, rows[3u * j + 2u].w); }

void main() {
    uint v = uint(gl_VertexIndex);
    vec3 p;
    color = pc.color;
    if (pc.mode == 0u) {
        p = position_of(joints[v]);
    } else if (pc.mode == 1u) {
        uint j = v / 6u, axis = (v % 6u) / 2u;
        vec3 dir = vec3(rows[3u * j][axis], rows[3u * j + 1u][axis], rows[3u * j + 2u][axis]);
        float n = length(dir);
        p = position_of(j) + ((v & 1u) == 1u && n > 0.0 ? pc.triad / n : 0.0) * dir;
        color = vec4(axis == 0u ? 1.0 : 0.15, axis == 1u ? 0.8 : 0.15, axis == 2u ? 1.0 : 0.15, 1.0);
    } else {
        uint line = v / 2u, k = line % 21u;
        float a = -1.0 + 0.1 * float(k), b = (v & 1u) == 1u ? 1.0 : -1.0;
        vec2 xz = line < 21u ? vec2(a, b) : vec2(b, a);
        p = vec3(pc.grid.x + pc.grid.w * xz.x, pc.grid.y, pc.grid.z + pc.grid.w * xz.y);
        color = vec4(0.78, 0.78, 0.76, 1.0);
    }
    gl_Position = pc.view_projection * vec4(p, 1.0);
}
