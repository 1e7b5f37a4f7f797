// The labels of every scene `quatvk render` and `quatvk view` draw, laid out in-process
// (src/render/labels.hpp) at picture sizes from 120x90 to 3840x600: each label's ink box lies
// inside the picture, 2 pixels from every edge, so no label is cut by one; the comparison's row
// labels keep their right ends at x = kCompareLabelRight (its view makes room for the longest,
// "euler-lerp XYZ", rather than the label being pushed into the copies beside it).
#include "device_skip.hpp"
#include "import/gltf_writer.hpp"
#include "render/labels.hpp"
#include "render/models.hpp"
#include "render/scenes.hpp"

#include <quatvk/device.hpp>
#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace quatvk;
using namespace quatvk::render;

namespace {

const glm::uvec2 kSizes[] = {{640, 360}, {800, 450}, {960, 540}, {1920, 1080}, {400, 400},
                             {320, 480}, {200, 200}, {3840, 600}, {120, 90}};

void require_inside(const Scene& scene, glm::uvec2 size, const std::string& what) {
    const std::vector<LabelBox> boxes = label_boxes(scene.labels, scene.view_projection, size);
    INFO(what << " at " << size.x << "x" << size.y);
    REQUIRE(boxes.size() == scene.labels.size());  // every label drawn: none is behind the camera here
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const LabelBox& b = boxes[i];
        INFO("label " << i << " '" << scene.labels[i].text << "': x " << b.x0 << ".." << b.x1 << ", y " << b.y0 << ".." << b.y1);
        CHECK(b.x0 >= 2);
        CHECK(b.y0 >= 2);
        CHECK(b.x1 <= float(size.x) - 2);
        CHECK(b.y1 <= float(size.y) - 2);
        CHECK(b.x1 > b.x0);
        CHECK(b.y1 > b.y0);
    }
}

}  // namespace

TEST_CASE("render labels: the comparison scene's labels lie inside the picture, the rows' right-aligned at their anchor",
          "[render][labels]") {
    const Mesh mesh = letter_f();
    for (const char* seq : {"XYZ", "zyx", "XYX"})
        for (glm::uvec2 size : kSizes) {
            const EulerSequence s = EulerSequence::parse(seq);
            const Scene scene = compare_scene(Quat<double>(1, 0, 0, 0), quat_from_euler(s, Vec3<double>(0.7, 1.4, 2.6)), s,
                                              0.5f, 8, size, mesh);
            REQUIRE(scene.labels.size() == 6);  // five rows, the time
            require_inside(scene, size, std::string("compare ") + seq);
            const std::vector<LabelBox> boxes = label_boxes(scene.labels, scene.view_projection, size);
            for (std::size_t row = 0; row < 5; ++row) {
                const glm::vec4 clip = scene.view_projection * glm::vec4(scene.labels[row].at, 1.0f);
                const float anchor = (clip.x / clip.w * 0.5f + 0.5f) * float(size.x);
                INFO("row " << row << " '" << scene.labels[row].text << "' at " << size.x << "x" << size.y << ": right end "
                            << boxes[row].x1 << ", anchor " << anchor << ", left end " << boxes[row].x0);
                CHECK(std::abs(boxes[row].x1 - anchor) <= 1.0f);
                CHECK(boxes[row].x0 >= kCompareLabelMargin - 1.0f);
            }
        }
}

TEST_CASE("render labels: text wider than the picture is cut short with '...', still inside", "[render][labels]") {
    const std::vector<Label> labels = {{std::string(200, 'W'), glm::vec3(0.5f, 0.5f, 0.0f), Label::Anchor::picture, Label::Align::centre},
                                       {"right", glm::vec3(1.2f, -0.3f, 0.0f), Label::Anchor::picture, Label::Align::left}};
    const std::vector<LabelBox> boxes = label_boxes(labels, glm::mat4(1.0f), {300, 100});
    REQUIRE(boxes.size() == 2);
    for (const LabelBox& b : boxes) {
        CHECK(b.x0 >= 2);
        CHECK(b.x1 <= 298);
        CHECK(b.y0 >= 2);
        CHECK(b.y1 <= 98);
    }
    CHECK(boxes[0].x1 - boxes[0].x0 > 250);  // as much of the text as fits
    CHECK(label_ink_width("euler-lerp XYZ") == 76);  // what the CLI test of the labels measures on the picture
}

TEST_CASE("render labels: the twist and model scenes' labels lie inside the picture", "[render][labels]") {
    QUATVK_REQUIRE_DEVICE();
    Device device;
    TwistModel twist(device, 1);
    // A model whose clip name is long: the picture's label at its top-left corner must still fit.
    quatvk::test::GltfWriter w;
    w.add_node({{"name", "root"}, {"children", {1}}});
    w.add_node({{"name", "child"}, {"translation", {0, 1, 0}}});
    const int t = w.add_floats({0.5f, 1.5f}, "SCALAR");
    const int tr = w.add_floats({0, 0, 0, 2, 0, 0}, "VEC3");
    w.add_animation({{0, "translation", t, tr}}, "a clip whose name is longer than a small picture is wide");
    const gltf::Asset asset = gltf::load(w.write_glb("labels.glb"));
    PosedModel model(device, asset, anim::SkinningMethod::lbs, 1);
    for (glm::uvec2 size : kSizes) {
        const float aspect = float(size.x) / float(size.y);
        require_inside(twist.scene(0, 1.0f, aspect, {}), size, "twist");
        require_inside(model.scene(0, 0, 1.0f, aspect, {}, false), size, "model");
        require_inside(model.scene(0, 0, 1.0f, aspect, {0.8f, 0.4f, 2.0f}, false), size, "model, orbited");
    }
}
