// Labels laid out in pixels (labels.hpp): stb_easy_font's quads, measured and placed, as triangles.
#include "render/labels.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace quatvk::render {

namespace {

struct FontVertex {  // stb_easy_font's vertex: x, y, z, then an RGBA colour
    float x, y, z;
    unsigned char rgba[4];
};
static_assert(sizeof(FontVertex) == 16);

// A label's strokes in font units, and the box of their ink.
struct Strokes {
    std::vector<FontVertex> quads;  // four corners a quad
    float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
};

Strokes strokes_of(const std::string& label) {
    Strokes s;
    if (label.empty()) return s;
    std::string text = label;  // stb_easy_font takes a char*
    s.quads.resize(text.size() * 64 + 16);  // a character is at most a few dozen segments
    const int n = stb_easy_font_print(0, 0, text.data(), nullptr, s.quads.data(), int(s.quads.size() * sizeof(FontVertex)));
    s.quads.resize(std::size_t(std::max(n, 0)) * 4);
    for (const FontVertex& v : s.quads) {
        s.x0 = std::min(s.x0, v.x), s.x1 = std::max(s.x1, v.x);
        s.y0 = std::min(s.y0, v.y), s.y1 = std::max(s.y1, v.y);
    }
    return s;
}

constexpr float kMargin = 2.0f;  // pixels between a label's ink and the picture's edges

// The label's strokes, its text cut short with "..." where the whole is wider than the picture
// (less the margins); no strokes where not even "..." fits, or the picture is too low for a line.
Strokes fitted(const std::string& label, float scale, glm::uvec2 picture) {
    const float room = float(picture.x) - 2 * kMargin;
    Strokes s = strokes_of(label);
    if (s.quads.empty()) return s;
    if ((s.y1 - s.y0) * scale > float(picture.y) - 2 * kMargin) return {};
    for (std::size_t keep = label.size(); (s.x1 - s.x0) * scale > room; --keep) {
        if (keep == 0) return {};
        s = strokes_of(label.substr(0, keep - 1) + "...");
    }
    return s;
}

// Where a label's strokes go: the pixel of font unit (x0, 0), and the scale; false when the label
// is not drawn (no ink, or a world anchor behind the camera).
struct Placement {
    float left = 0, top = 0, scale = 1;
};

bool place(const Label& label, const Strokes& s, const glm::mat4& view_projection, glm::uvec2 picture, Placement& p) {
    if (s.quads.empty()) return false;
    const float w = float(picture.x), h = float(picture.y);
    p.scale = label_scale(picture.y);
    glm::vec2 anchor(label.at.x * w, label.at.y * h);
    if (label.anchor == Label::Anchor::world) {
        const glm::vec4 clip = view_projection * glm::vec4(label.at, 1.0f);
        if (clip.w <= 0) return false;
        anchor = glm::vec2((clip.x / clip.w * 0.5f + 0.5f) * w, (0.5f - clip.y / clip.w * 0.5f) * h);
    }
    // The anchor is the ink's left end, centre or right end, and the vertical centre of a capital.
    const float width = (s.x1 - s.x0) * p.scale;
    float left = label.align == Label::Align::left     ? anchor.x
                 : label.align == Label::Align::centre ? anchor.x - 0.5f * width
                                                       : anchor.x - width;
    float top = anchor.y - 3.5f * p.scale;
    // Whole pixels keep the strokes even; a margin of 2 pixels from every edge where the label fits.
    const float margin = kMargin, ink_top = s.y0 * p.scale, ink_bottom = s.y1 * p.scale;
    left = std::round(std::clamp(left, margin, std::max(margin, w - margin - width)));
    top = std::round(std::clamp(top, margin - ink_top, std::max(margin - ink_top, h - margin - ink_bottom)));
    p.left = left;
    p.top = top;
    return true;
}

}  // namespace

float label_scale(std::uint32_t picture_height) { return std::max(1.0f, std::round(float(picture_height) / 270.0f)); }

float label_ink_width(const std::string& text) {
    const Strokes s = strokes_of(text);
    return s.quads.empty() ? 0.0f : s.x1 - s.x0;
}

std::vector<LabelBox> label_boxes(std::span<const Label> labels, const glm::mat4& view_projection, glm::uvec2 picture) {
    std::vector<LabelBox> out;
    const float scale = label_scale(picture.y);
    for (const Label& label : labels) {
        const Strokes s = fitted(label.text, scale, picture);
        Placement p;
        if (!place(label, s, view_projection, picture, p)) continue;
        out.push_back({p.left, p.top + s.y0 * p.scale, p.left + (s.x1 - s.x0) * p.scale, p.top + s.y1 * p.scale});
    }
    return out;
}

std::vector<glm::vec2> label_triangles(std::span<const Label> labels, const glm::mat4& view_projection, glm::uvec2 picture) {
    std::vector<glm::vec2> out;
    const float scale = label_scale(picture.y);
    for (const Label& label : labels) {
        const Strokes s = fitted(label.text, scale, picture);
        Placement p;
        if (!place(label, s, view_projection, picture, p)) continue;
        for (std::size_t q = 0; q + 4 <= s.quads.size(); q += 4) {
            glm::vec2 c[4];
            for (std::size_t k = 0; k < 4; ++k) c[k] = {p.left + (s.quads[q + k].x - s.x0) * p.scale, p.top + s.quads[q + k].y * p.scale};
            for (int k : {0, 1, 2, 0, 2, 3}) out.push_back(c[k]);
        }
    }
    return out;
}

}  // namespace quatvk::render
