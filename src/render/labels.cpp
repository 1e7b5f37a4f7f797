// Labels (renderer.hpp Label): stb_easy_font's quads, placed in pixels, as triangles.
#include "render/core.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace quatvk::render {

float label_scale(std::uint32_t picture_height) { return std::max(1.0f, std::round(float(picture_height) / 270.0f)); }

std::vector<glm::vec2> label_triangles(std::span<const Label> labels, const glm::mat4& view_projection, VkExtent2D extent) {
    struct FontVertex {  // stb_easy_font's vertex: x, y, z, then an RGBA colour
        float x, y, z;
        unsigned char rgba[4];
    };
    static_assert(sizeof(FontVertex) == 16);
    const float scale = label_scale(extent.height), w = float(extent.width), h = float(extent.height);
    std::vector<glm::vec2> out;
    std::vector<FontVertex> quads;
    for (const Label& label : labels) {
        if (label.text.empty()) continue;
        std::string text = label.text;  // stb_easy_font takes a char*
        quads.resize(text.size() * 64 + 16);  // a character is at most a few dozen segments
        const int n = stb_easy_font_print(0, 0, text.data(), nullptr, quads.data(), int(quads.size() * sizeof(FontVertex)));
        if (n <= 0) continue;
        // The ink's box in font units (a capital spans y 0..7).
        float x0 = 1e30f, x1 = -1e30f;
        for (int i = 0; i < 4 * n; ++i) x0 = std::min(x0, quads[std::size_t(i)].x), x1 = std::max(x1, quads[std::size_t(i)].x);
        glm::vec2 anchor(label.at.x * w, label.at.y * h);
        if (label.anchor == Label::Anchor::world) {
            const glm::vec4 clip = view_projection * glm::vec4(label.at, 1.0f);
            if (clip.w <= 0) continue;
            anchor = glm::vec2((clip.x / clip.w * 0.5f + 0.5f) * w, (0.5f - clip.y / clip.w * 0.5f) * h);
        }
        const float width = (x1 - x0) * scale;
        float left = label.align == Label::Align::left     ? anchor.x
                     : label.align == Label::Align::centre ? anchor.x - 0.5f * width
                                                           : anchor.x - width;
        left = std::round(std::max(left, 2.0f));  // whole pixels keep the strokes even; never off the left edge
        const float top = std::round(anchor.y - 3.5f * scale);
        for (int q = 0; q < n; ++q) {
            glm::vec2 c[4];
            for (int k = 0; k < 4; ++k) {
                const FontVertex& v = quads[std::size_t(4 * q + k)];
                c[k] = {left + (v.x - x0) * scale, top + v.y * scale};
            }
            for (int k : {0, 1, 2, 0, 2, 3}) out.push_back(c[k]);
        }
    }
    return out;
}

}  // namespace quatvk::render
