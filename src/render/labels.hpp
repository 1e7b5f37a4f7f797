// Labels (renderer.hpp Label) laid out in pixels: stb_easy_font's strokes, measured, placed by
// their anchor and alignment, and kept whole inside the picture. Internal header.
#pragma once

#include "render/renderer.hpp"

#include <glm/glm.hpp>

#include <span>
#include <string>
#include <vector>

namespace quatvk::render {

// The ink's box of a laid-out label in pixels (x right, y down from the top-left corner):
// [x0, x1) × [y0, y1), whole pixels.
struct LabelBox {
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The width of `text`'s ink in font units (stb_easy_font's: a capital is 7 units tall); 0 for no ink.
float label_ink_width(const std::string& text);

// The boxes of the labels drawn in a picture of `picture` pixels (width, height), one per label
// with ink that is in front of the camera, in the order of `labels`. A label is placed by its
// anchor and alignment, then moved where it must to lie at least 2 pixels inside every edge, so
// none is cut by one; a text wider than the picture is cut short with "...", and a picture too
// low for a line of text draws none.
std::vector<LabelBox> label_boxes(std::span<const Label> labels, const glm::mat4& view_projection, glm::uvec2 picture);

// The same labels as triangles in pixels, three vertices a triangle, inside their boxes.
std::vector<glm::vec2> label_triangles(std::span<const Label> labels, const glm::mat4& view_projection, glm::uvec2 picture);

}  // namespace quatvk::render
