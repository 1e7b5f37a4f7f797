#version 450
// Labels over the picture: stb_easy_font's quads as triangles in pixels (x right, y down from
// the top-left corner), in one colour (src/render/labels.cpp). The renderer's viewport is flipped
// (+y up), so the top row is NDC y = +1.
layout(location = 0) in vec2 pixel;
layout(push_constant) uniform Push {
    vec4 color;
    vec2 extent;  // the picture's size in pixels
} pc;
layout(location = 0) out vec4 color;

void main() {
    color = pc.color;
    gl_Position = vec4(2.0 * pixel.x / pc.extent.x - 1.0, 1.0 - 2.0 * pixel.y / pc.extent.y, 0.0, 1.0);
}
