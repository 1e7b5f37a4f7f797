// `quatvk render`, run as a process: pictures of known scenes checked pixel by pixel — the size,
// not empty, the matrix lerp's object smaller than slerp's at t = ½, bones where the CPU
// reference's joint positions project — and its bad input (exit 2, one line).
#include "device_skip.hpp"
#include "import/gltf_writer.hpp"
#include "import/gltfpack_files.hpp"
#include "tools/run_cli.hpp"

#include <catch2/catch.hpp>

#include <stb_image.h>

#include <cmath>
#include <filesystem>
#include <memory>

using quatvk::clitest::run_cli;
using quatvk::test::GltfWriter;
using quatvk::test::temp_dir;
using Catch::Matchers::Contains;

namespace {

struct Picture {
    int width = 0, height = 0;
    std::vector<unsigned char> rgba;
    // Anything but the background (0.96, 0.96, 0.94) in 8 bits.
    bool drawn(int x, int y) const {
        const unsigned char* p = &rgba[4 * (std::size_t(y) * std::size_t(width) + std::size_t(x))];
        return std::abs(p[0] - 245) > 6 || std::abs(p[1] - 245) > 6 || std::abs(p[2] - 240) > 6;
    }
    // The labels' colour (0.1, 0.1, 0.1: 26 in 8 bits); the scenes' shaded colours all have a
    // channel above 60.
    bool text(int x, int y) const {
        const unsigned char* p = &rgba[4 * (std::size_t(y) * std::size_t(width) + std::size_t(x))];
        return p[0] < 45 && p[1] < 45 && p[2] < 45;
    }
    // The box of text pixels in [x0, x1) × [y0, y1); empty (x_max < x_min) when there are none.
    struct Box {
        int x_min = 1 << 30, x_max = -1, y_min = 1 << 30, y_max = -1;
        long pixels = 0;
    };
    Box text_box(int x0, int y0, int x1, int y1) const {
        Box b;
        for (int y = std::max(y0, 0); y < std::min(y1, height); ++y)
            for (int x = std::max(x0, 0); x < std::min(x1, width); ++x)
                if (text(x, y)) {
                    b.x_min = std::min(b.x_min, x), b.x_max = std::max(b.x_max, x);
                    b.y_min = std::min(b.y_min, y), b.y_max = std::max(b.y_max, y);
                    ++b.pixels;
                }
        return b;
    }
};

Picture load_png(const std::filesystem::path& file) {
    Picture p;
    int channels = 0;
    std::unique_ptr<unsigned char, void (*)(void*)> data(stbi_load(file.string().c_str(), &p.width, &p.height, &channels, 4),
                                                         stbi_image_free);
    REQUIRE(data);
    p.rgba.assign(data.get(), data.get() + std::size_t(p.width) * std::size_t(p.height) * 4);
    return p;
}

}  // namespace

TEST_CASE("cli render --scene compare: the matrix lerp's object shrinks, the rotations keep their area", "[cli][render]") {
    QUATVK_REQUIRE_DEVICE();
    const auto png = temp_dir() / "compare.png";
    // Identity to 150° about z, t = ½, no ghosts: one copy per mode, a row each.
    const auto r = run_cli({"render", "--scene", "compare", "--to", "euler-ZYX:150,0,0", "--time", "0.5", "--ghosts", "0",
                            "--size", "640x360", "-o", png.string()},
                           {"QUATVK_VALIDATION=1"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());  // no validation message
    const Picture p = load_png(png);
    REQUIRE(p.width == 640);
    REQUIRE(p.height == 360);
    // The rows' centres in world units are y = 2.6, 1.3, 0, −1.3, −2.6 (1.3 apart), and the view
    // spans x ∈ [−9.8, 6] widened to the aspect: half height 7.9 / (640/360) = 4.444 around y = 0.
    // Left of x = −6.7 are the labels (the next test), not counted here.
    const double half_w = 7.9, half_h = 7.9 / (640.0 / 360.0);
    std::vector<long> area(5, 0);
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x)
            if (p.drawn(x, y) && -1.9 - half_w + (x + 0.5) / p.width * 2 * half_w > -6.7) {
                const double world_y = half_h - (y + 0.5) / p.height * 2 * half_h;
                const int row = static_cast<int>(std::lround((2.6 - world_y) / 1.3));
                REQUIRE(row >= 0);
                REQUIRE(row < 5);
                ++area[std::size_t(row)];
            }
    INFO("areas (matrix-lerp, nlerp, slerp, euler-lerp, matrix-power): " << area[0] << " " << area[1] << " " << area[2]
                                                                        << " " << area[3] << " " << area[4]);
    // By hand: the F's front is 0.2·1 + 0.5·0.2 + 0.3·0.2 = 0.36 square units, and a unit is
    // 360 / (2 · 4.444) = 40.5 pixels: 591 pixels (rasterization: within 5 %).
    const double unit_px = 360.0 / (2 * half_h), f_area = 0.36 * unit_px * unit_px;
    CHECK(std::abs(double(area[2]) - f_area) <= 0.05 * f_area);
    // The matrix lerp's (I + R(150°))/2 scales the plane's areas by its determinant
    // (1 + cos 150°)/2 = 0.067: 40 pixels (a small shape: within 40 %), far below slerp's.
    const double shrunk = 0.5 * (1 + std::cos(150.0 * 3.14159265358979323846 / 180.0)) * f_area;
    CHECK(std::abs(double(area[0]) - shrunk) <= 0.4 * shrunk);
    CHECK(double(area[0]) < 0.5 * double(area[2]));
    // The other modes draw the same rotation here (about one axis): the same area within 5 %.
    for (int row : {1, 3, 4}) CHECK(std::abs(double(area[std::size_t(row)]) - double(area[2])) <= 0.05 * double(area[2]));
}

TEST_CASE("cli render --scene compare: each row carries its mode's name, the picture its time", "[cli][render][labels]") {
    QUATVK_REQUIRE_DEVICE();
    const auto png = temp_dir() / "compare_labels.png", bare = temp_dir() / "compare_bare.png";
    for (const auto& [file, extra] : {std::pair{png, std::string("--time")}, std::pair{bare, std::string("--no-labels")}}) {
        std::vector<std::string> args = {"render", "--scene", "compare", "--size", "640x360", "-o", file.string(), extra};
        if (extra == "--time") args.push_back("0.25");
        const auto r = run_cli(args, {"QUATVK_VALIDATION=1"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());
    }
    const Picture p = load_png(png), q = load_png(bare);
    // Framing as above: x = −9.8 … 6 over 640 pixels, y = ±4.444 over 360 (40.5 pixels a unit). A label is right-aligned at x = −6.8 (pixel 121.5) on its row's centre line, one pixel
    // a font unit at this height (round(360 / 270) = 1): its ink spans stb_easy_font's quads,
    // 57, 24, 23, 76 and 67 units wide for the five names (the default sequence XYZ), 9 tall
    // with a descender, from round(centre − 3.5).
    const double half_w = 7.9, half_h = 7.9 / (640.0 / 360.0);
    const double right = (-6.8 - (-1.9 - half_w)) / (2 * half_w) * 640;
    const int ink[5] = {57, 24, 23, 76, 67};
    for (int row = 0; row < 5; ++row) {
        const double centre = (half_h - (2.6 - 1.3 * row)) / (2 * half_h) * 360;
        const Picture::Box b = p.text_box(0, int(centre) - 12, int(right) + 8, int(centre) + 12);
        INFO("row " << row << ": text pixels " << b.pixels << " in x " << b.x_min << ".." << b.x_max << ", y " << b.y_min
                    << ".." << b.y_max << " (right edge expected at " << right << ", centre " << centre << ")");
        REQUIRE(b.pixels > 0);
        CHECK(std::abs(b.x_max + 1 - right) <= 1.5);  // the ink's right end, within rounding
        CHECK(std::abs((b.x_max - b.x_min + 1) - ink[row]) <= 1);
        CHECK(std::abs(b.y_min - std::round(centre - 3.5)) <= 1);
        CHECK(b.y_max - b.y_min + 1 == 9);
        CHECK(q.text_box(0, int(centre) - 12, int(right) + 8, int(centre) + 12).pixels == 0);
    }
    // "t = 0.25" at the top-left corner (x from 1 % of the width, centred at 4 % of the height),
    // 42 units wide; nothing there without labels.
    const Picture::Box t = p.text_box(0, 0, 100, 30);
    CHECK(t.pixels > 0);
    CHECK(std::abs(t.x_min - 6) <= 1);
    CHECK(std::abs((t.x_max - t.x_min + 1) - 42) <= 1);
    CHECK(q.text_box(0, 0, 640, 360).pixels == 0);  // no text-coloured pixel anywhere
}

TEST_CASE("cli render --scene twist: LBS collapses the middle ring to r|cos(theta/2)|, DQS keeps r", "[cli][render][twist]") {
    QUATVK_REQUIRE_DEVICE();
    // The cylinder (radius 0.5, y from 0 to 2) at x = −1 (LBS) and +1 (DQS), head-on: the view
    // spans y ∈ [−0.5, 2.5] over 360 pixels (120 a unit), x ∈ ±2.667 over 640: the panels' axes at
    // columns 200 and 440, the middle ring (y = 1) between rows 179 and 180.
    for (const auto& [time, degrees] : {std::pair{"2", 170.0}, std::pair{"1", 85.0}}) {
        const auto png = temp_dir() / (std::string("twist_") + time + ".png");
        const auto r = run_cli({"render", "--scene", "twist", "--time", time, "--size", "640x360", "-o", png.string()},
                               {"QUATVK_VALIDATION=1"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());
        const Picture p = load_png(png);
        auto width_at = [&](int axis, int y) {
            int n = 0;
            for (int x = axis - 100; x < axis + 100; ++x) n += p.drawn(x, y) && !p.text(x, y);
            return n;
        };
        const double theta = degrees * 3.14159265358979323846 / 180;
        // The silhouette of the 32-gon ring: between 2r·cos(π/32) and 2r of its radius, plus a
        // pixel of rasterization on each side (and the next rings' slope over half a pixel).
        const double lbs = 2 * 0.5 * std::abs(std::cos(theta / 2)) * 120, dqs = 2 * 0.5 * 120;
        for (int y : {179, 180}) {
            INFO("t = " << time << " s, row " << y << ": LBS " << width_at(200, y) << " px (by hand " << lbs << "), DQS "
                        << width_at(440, y) << " px (by hand " << dqs << ")");
            CHECK(std::abs(width_at(200, y) - lbs) <= 2.5);
            CHECK(std::abs(width_at(440, y) - dqs) <= 2.5);
        }
        // The labels: "LBS" and "DQS" centred above the panels (y = 2.25: row 30), 16 and 17 units wide.
        const Picture::Box l = p.text_box(150, 22, 250, 40), d = p.text_box(390, 22, 490, 40);
        CHECK(std::abs((l.x_min + l.x_max + 1) / 2.0 - 200) <= 1.5);
        CHECK(std::abs((l.x_max - l.x_min + 1) - 16) <= 1);
        CHECK(std::abs((d.x_min + d.x_max + 1) / 2.0 - 440) <= 1.5);
        CHECK(std::abs((d.x_max - d.x_min + 1) - 17) <= 1);
        CHECK(p.text_box(0, 0, 200, 14).pixels > 0);  // the twist angle and time, top-left
    }
}

TEST_CASE("cli render FILE: the bones, posed on the GPU, where the CPU reference's joints project", "[cli][render]") {
    QUATVK_REQUIRE_DEVICE();
    // Node 0 moves to x = 2 by t = 1.5, node 1 sits 1 above it: one bone from (2,0,0) to (2,1,0).
    GltfWriter w;
    w.add_node({{"name", "root"}, {"children", {1}}});
    w.add_node({{"name", "child"}, {"translation", {0, 1, 0}}});
    const int t = w.add_floats({0.5f, 1.5f}, "SCALAR");
    const int tr = w.add_floats({0, 0, 0, 2, 0, 0}, "VEC3");
    w.add_animation({{0, "translation", t, tr}}, "move");
    const std::string file = w.write_glb("render.glb");
    const auto png = temp_dir() / "bones.png";
    const auto r = run_cli({"render", file, "--time", "1.5", "--size", "200x200", "--plain", "--no-labels", "-o", png.string()},
                           {"QUATVK_VALIDATION=1"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const Picture p = load_png(png);
    // Framing: the joints' box (x = 2, y from 0 to 1) centred, half height 0.6 × its height:
    // y = 0 at pixel row (0.6 + 0.5) / 1.2 × 200 ≈ 183, y = 1 at ≈ 17, x = 2 at column 100.
    int hits = 0, strays = 0;
    for (int y = 25; y <= 175; y += 10) {
        bool near = false;
        for (int x = 97; x <= 103; ++x) near = near || p.drawn(x, y);
        hits += near;
    }
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x)
            if (p.drawn(x, y) && (std::abs(x - 100) > 3 || y < 13 || y > 187)) ++strays;
    CHECK(hits == 16);   // the bone is drawn along its whole length
    CHECK(strays == 0);  // and nowhere else
    // With the ground grid and the joints' axis triads: the grid is the plane y = 0 seen edge-on
    // (pixel row ≈ 183), the triads' x axes (red) reach right from each joint.
    const auto full = temp_dir() / "bones_full.png";
    REQUIRE(run_cli({"render", file, "--time", "1.5", "--size", "200x200", "-o", full.string()}).exit_code == 0);
    const Picture f = load_png(full);
    int grid = 0;
    for (int x = 10; x < 190; x += 10) grid += f.drawn(x, 183) || f.drawn(x, 182) || f.drawn(x, 184);
    CHECK(grid >= 17);
    // Joint 1 at (100, 17): its x axis, 0.05 long (8 pixels), reaches right in red.
    bool red = false;
    for (int y = 14; y <= 20; ++y)
        for (int x = 103; x <= 106; ++x) {
            const unsigned char* px = &f.rgba[4 * (std::size_t(y) * 200 + std::size_t(x))];
            red = red || (px[0] > 200 && px[1] < 100 && px[2] < 100);
        }
    CHECK(red);
}

TEST_CASE("cli render --frames-at writes one picture per time", "[cli][render]") {
    QUATVK_REQUIRE_DEVICE();
    const auto dir = temp_dir() / "frames";
    const auto r = run_cli({"render", "--scene", "compare", "--frames-at", "0,0.5,1", "--size", "96x54", "-o", dir.string()});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* name : {"frame_000.png", "frame_001.png", "frame_002.png"}) {
        const Picture p = load_png(dir / name);
        CHECK(p.width == 96);
        CHECK(p.height == 54);
    }
}

TEST_CASE("cli render: bad input is one line on stderr and exit 2", "[cli][render][errors]") {
    auto bad = [](std::vector<std::string> args, const std::string& needle) {
        const auto r = run_cli(args);
        INFO(r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err_lines() == 1);
        CHECK_THAT(r.err, Contains(needle));
    };
    const std::string out = (temp_dir() / "bad.png").string();
    bad({"render", "-o", out}, "render needs a glTF FILE or --scene compare|twist");
    bad({"render", "--scene", "twist", "--skinning", "quat", "-o", out}, "--skinning: unknown skinning method 'quat' (known: lbs, dqs)");
    bad({"render", "--scene", "cube", "-o", out}, "unknown scene 'cube'");
    bad({"render", "--scene", "compare", "--size", "0x10", "-o", out}, "--size '0x10'");
    bad({"render", "--scene", "compare", "--size", "wide", "-o", out}, "expected WxH");
    bad({"render", "--scene", "compare", "--time", "0,1", "-o", out}, "--time takes one time");
    bad({"render", "--scene", "compare", "--to", "0 0 0 0", "-o", out}, "--to: quaternion");
    bad({"render", (temp_dir() / "missing.glb").string(), "-o", out}, "cannot open file");
    QUATVK_REQUIRE_DEVICE();  // the rest reaches the device
    bad({"render", "--scene", "compare", "--size", "60000x10", "-o", out}, "maxImageDimension2D");
    bad({"render", "--scene", "compare", "--size", "32x32", "-o", (temp_dir() / "no/such/dir.png").string()},
        "cannot write the PNG");
}

namespace {
// xvfb-run (Debian's xvfb), for the viewer's window without a display of our own.
std::string xvfb_run() {
    for (const char* p : {"/usr/bin/xvfb-run", "/bin/xvfb-run"})
        if (std::filesystem::exists(p)) return p;
    return {};
}
}  // namespace

TEST_CASE("cli view --frames N --screenshot: a window under Xvfb, its last frame saved", "[cli][view]") {
    QUATVK_REQUIRE_DEVICE();
    const std::string xvfb = xvfb_run();
    if (xvfb.empty()) {
        WARN("SKIPPED: xvfb-run is not installed (Debian package xvfb)");
        return;
    }
    const auto png = temp_dir() / "view.png";
    const auto r = run_cli({"-a", QUATVK_CLI_PATH, "view", "--frames", "6", "--screenshot", png.string(), "--size", "320x180"},
                           {"QUATVK_VALIDATION=1"}, xvfb);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());  // no validation message, from the window's creation to its destruction
    const Picture p = load_png(png);
    CHECK(p.width == 320);
    CHECK(p.height == 180);
    long drawn = 0;
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) drawn += p.drawn(x, y);
    CHECK(drawn > 2000);  // the comparison scene: 5 rows of Fs
    CHECK(drawn < 320 * 180 / 2);

    // A model: its bone, posed by the GPU sampler every frame, read by the vertex shader.
    GltfWriter w;
    w.add_node({{"name", "root"}, {"children", {1}}});
    w.add_node({{"name", "child"}, {"translation", {0, 1, 0}}});
    const int t = w.add_floats({0.0f, 1.0f}, "SCALAR");
    const int tr = w.add_floats({0, 0, 0, 0, 0, 0}, "VEC3");
    w.add_animation({{0, "translation", t, tr}}, "still");
    const auto model_png = temp_dir() / "view_model.png";
    const auto m = run_cli({"-a", QUATVK_CLI_PATH, "view", w.write_glb("view.glb"), "--frames", "3", "--screenshot",
                            model_png.string(), "--size", "200x200"},
                           {"QUATVK_VALIDATION=1"}, xvfb);
    INFO(m.out << m.err);
    REQUIRE(m.exit_code == 0);
    CHECK(m.err.empty());
    const Picture q = load_png(model_png);
    int hits = 0;  // the bone from (0,0,0) to (0,1,0): the picture's centre column, rows 17..183
    for (int y = 25; y <= 175; y += 10)
        for (int x = 97; x <= 103; ++x)
            if (q.drawn(x, y)) {
                ++hits;
                break;
            }
    CHECK(hits == 16);
}

TEST_CASE("cli view: a window resized, minimized, restored and closed reports no validation message", "[cli][view]") {
    QUATVK_REQUIRE_DEVICE();
    const std::string xvfb = xvfb_run();
    if (xvfb.empty()) {
        WARN("SKIPPED: xvfb-run is not installed (Debian package xvfb)");
        return;
    }
    const auto png = temp_dir() / "view_exercised.png";
    const auto r = run_cli({"-a", QUATVK_CLI_PATH, "view", "--frames", "8", "--exercise-window", "--screenshot", png.string(),
                            "--size", "300x200"},
                           {"QUATVK_VALIDATION=1"}, xvfb);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const Picture p = load_png(png);
    CHECK(p.width == 300);  // back to its size after the half-size frames
    CHECK(p.height == 200);
}

TEST_CASE("cli view --scene twist and --skinning dqs: the skin cache per frame in flight", "[cli][view][twist]") {
    QUATVK_REQUIRE_DEVICE();
    const std::string xvfb = xvfb_run();
    if (xvfb.empty()) {
        WARN("SKIPPED: xvfb-run is not installed (Debian package xvfb)");
        return;
    }
    // Four frames: both slots' skin outputs written and drawn twice, in flight one after the other.
    // A fixed frame step: by the wall clock a slow run (ASan) reached a 160-degree twist by frame 4.
    const auto png = temp_dir() / "view_twist.png";
    const auto r = run_cli({"-a", QUATVK_CLI_PATH, "view", "--scene", "twist", "--frames", "4", "--frame-step", "0.01",
                            "--screenshot", png.string(), "--size", "320x180"},
                           {"QUATVK_VALIDATION=1"}, xvfb);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const Picture p = load_png(png);
    // At t = 0.03 s: both cylinders untwisted, 2r = 60 pixels wide at mid-height
    // (y from −0.5 to 2.5 over 180 rows: 60 a unit), their axes at columns 100 and 220.
    int lbs = 0, dqs = 0;
    for (int x = 0; x < p.width; ++x) (x < 160 ? lbs : dqs) += p.drawn(x, 90) && !p.text(x, 90);
    CHECK(std::abs(lbs - 60) <= 3);
    CHECK(std::abs(dqs - 60) <= 3);

    const auto model = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf" / "CesiumMan" / "CesiumMan.glb";
    if (!std::filesystem::exists(model)) {
        WARN("skipped: " << model.string() << " is absent");
        return;
    }
    const auto man = temp_dir() / "view_cesium_dqs.png";
    const auto m = run_cli({"-a", QUATVK_CLI_PATH, "view", model.string(), "--skinning", "dqs", "--frames", "3", "--screenshot",
                            man.string(), "--size", "200x250"},
                           {"QUATVK_VALIDATION=1"}, xvfb);
    INFO(m.out << m.err);
    REQUIRE(m.exit_code == 0);
    CHECK(m.err.empty());
    const Picture q = load_png(man);
    long skin = 0;
    for (int y = 0; y < q.height; ++y)
        for (int x = 0; x < q.width; ++x) {
            const unsigned char* c = &q.rgba[4 * (std::size_t(y) * std::size_t(q.width) + std::size_t(x))];
            skin += q.drawn(x, y) && c[0] > c[1] + 4 && c[1] > c[2] + 4;
        }
    CHECK(skin > 2000);  // seen from above and the side, smaller than head-on
}

TEST_CASE("cli view: no display, and bad input, are one line on stderr and exit 2", "[cli][view][errors]") {
    const auto r = run_cli({"view", "--frames", "1"}, {"DISPLAY=", "WAYLAND_DISPLAY="});
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err_lines() == 1);
    CHECK_THAT(r.err, Contains("xvfb-run") || Contains("no Vulkan"));
    for (const auto& [args, needle] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"view", "--screenshot", "x.png"}, "--screenshot needs --frames N"},
             {{"view", "--size", "0x5"}, "--size '0x5'"},
             {{"view", "--frame-step", "-2"}, "--frame-step must be"},
             {{"view", "--frame-step", "-1"}, "--frame-step must be"},
             {{"view", "--to", "euler-XXY:1,2,3"}, "--to"},
             {{"view", "--scene", "cube"}, "unknown scene 'cube'"},
             {{"view", "--skinning", "dq"}, "--skinning: unknown skinning method 'dq'"},
             {{"view", (temp_dir() / "missing.glb").string()}, "cannot open file"}}) {
        const auto b = run_cli(args);
        INFO(b.err);
        CHECK(b.exit_code == 2);
        CHECK(b.err_lines() == 1);
        CHECK_THAT(b.err, Contains(needle));
    }
}

TEST_CASE("cli render: CesiumMan's skinned mesh, posed by the GPU sampler's skinning matrices", "[cli][render][mesh]") {
    QUATVK_REQUIRE_DEVICE();
    const auto model = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf" / "CesiumMan" / "CesiumMan.glb";
    if (!std::filesystem::exists(model)) {
        WARN("skipped: " << model.string() << " is absent");
        return;
    }
    std::vector<std::vector<bool>> skin;
    for (const char* time : {"0.3", "1.1"}) {
        const auto png = temp_dir() / (std::string("cesium_") + time + ".png");
        const auto r = run_cli({"render", model.string(), "--time", time, "--size", "200x250", "--plain", "-o", png.string()},
                               {"QUATVK_VALIDATION=1"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());
        const Picture p = load_png(png);
        std::vector<bool> mask(std::size_t(p.width * p.height));
        long count = 0;
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x) {
                // The mesh's colour (0.80, 0.72, 0.62) under any light: red above green above blue.
                const unsigned char* c = &p.rgba[4 * (std::size_t(y) * 200 + std::size_t(x))];
                const bool s = p.drawn(x, y) && c[0] > c[1] + 4 && c[1] > c[2] + 4;
                mask[std::size_t(y * p.width + x)] = s;
                count += s;
            }
        INFO("mesh pixels at t = " << time << ": " << count);
        CHECK(count > 4000);  // the figure fills a good part of the frame
        skin.push_back(mask);
    }
    long changed = 0;
    for (std::size_t i = 0; i < skin[0].size(); ++i) changed += skin[0][i] != skin[1][i];
    CHECK(changed > 500);  // it walks: the silhouette moves between the two times

    // --skinning dqs: the same figure (CesiumMan's joints are rigid: no collapse to undo), its
    // silhouette within a few percent of LBS's at the same time.
    const auto dqs_png = temp_dir() / "cesium_dqs.png";
    const auto r = run_cli({"render", model.string(), "--time", "0.3", "--skinning", "dqs", "--size", "200x250", "--plain",
                            "-o", dqs_png.string()},
                           {"QUATVK_VALIDATION=1"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.empty());
    const Picture d = load_png(dqs_png);
    long count = 0, differ = 0;
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x) {
            const unsigned char* c = &d.rgba[4 * (std::size_t(y) * 200 + std::size_t(x))];
            const bool s = d.drawn(x, y) && c[0] > c[1] + 4 && c[1] > c[2] + 4;
            count += s;
            differ += s != skin[0][std::size_t(y * d.width + x)];
        }
    INFO("DQS mesh pixels " << count << ", differing from LBS " << differ);
    CHECK(count > 4000);
    CHECK(differ < count / 20);
}

TEST_CASE("cli render: gltfpack's quantized, meshopt-compressed CesiumMan renders as the float file does", "[cli][render][mesh]") {
    QUATVK_REQUIRE_DEVICE();
    const std::string original = quatvk::test::shared_model("CesiumMan");
    const std::string packed = quatvk::test::gltfpack_file("CesiumMan", "cc");
    if (original.empty() || packed.empty()) return;
    std::vector<std::vector<bool>> masks;
    for (const std::string& file : {original, packed}) {
        const auto png = temp_dir() / (std::filesystem::path(file).stem().string() + ".png");
        const auto r = run_cli({"render", file, "--time", "0.3", "--size", "200x250", "--plain", "-o", png.string()},
                               {"QUATVK_VALIDATION=1"});
        INFO(file << ": " << r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());
        const Picture p = load_png(png);
        std::vector<bool> mask(std::size_t(p.width * p.height));
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x) {
                const unsigned char* c = &p.rgba[4 * (std::size_t(y) * 200 + std::size_t(x))];
                mask[std::size_t(y * p.width + x)] = p.drawn(x, y) && c[0] > c[1] + 4 && c[1] > c[2] + 4;
            }
        masks.push_back(mask);
    }
    // gltfpack adds the mesh's node as a root of its own, which the picture frames with the rest:
    // the figure may sit elsewhere in the frame. Aligned by their boxes' corners, the silhouettes
    // differ only along their edges.
    auto corner = [](const std::vector<bool>& m) {
        int x0 = 200, y0 = 250;
        for (int y = 0; y < 250; ++y)
            for (int x = 0; x < 200; ++x)
                if (m[std::size_t(y * 200 + x)]) x0 = std::min(x0, x), y0 = std::min(y0, y);
        return std::pair{x0, y0};
    };
    const auto [ax, ay] = corner(masks[0]);
    const auto [bx, by] = corner(masks[1]);
    long pixels = 0, differ = 0;
    for (int y = 0; y < 250; ++y)
        for (int x = 0; x < 200; ++x) {
            const bool a = masks[0][std::size_t(y * 200 + x)];
            const int xb = x - ax + bx, yb = y - ay + by;
            const bool b = xb >= 0 && xb < 200 && yb >= 0 && yb < 250 && masks[1][std::size_t(yb * 200 + xb)];
            pixels += a;
            differ += a != b;
        }
    long edge = 0;  // pixels of the float file's silhouette with a 4-neighbour outside it
    for (int y = 1; y + 1 < 250; ++y)
        for (int x = 1; x + 1 < 200; ++x) {
            const auto at = [&](int u, int v) { return bool(masks[0][std::size_t(v * 200 + u)]); };
            edge += at(x, y) && !(at(x - 1, y) && at(x + 1, y) && at(x, y - 1) && at(x, y + 1));
        }
    INFO("mesh pixels " << pixels << ", edge " << edge << ", differing " << differ << " after moving by " << bx - ax
                        << ", " << by - ay);
    CHECK(pixels > 4000);
    CHECK(differ <= edge);
}

TEST_CASE("cli render: SimpleMorph's triangle morphed by its weights channel, drawn from the skin cache", "[cli][render][mesh][morph]") {
    QUATVK_REQUIRE_DEVICE();
    const std::string model = (quatvk::test::shared_gltf_dir() / "SimpleMorph" / "SimpleMorph.gltf").string();
    if (!std::filesystem::exists(model)) {
        WARN("skipped: " << model << " is absent (the glTF sample models are not part of the project)");
        return;
    }
    // By hand: the base triangle (0,0), (1,0), (0.5,0.5); target 0 moves the third vertex by
    // (−1, 1), target 1 by (1, 1). Weights (reference_weights.csv): (0, 0) at t = 0, (0, 1) at
    // t = 1 s: areas 0.25 and 0.75 square units. Framing holds every weight in [0, 1]: x from −0.5
    // to 1.5, y from 0 to 2.5, so half height 0.6 × 2.5 = 1.5 around y = 1.25: 100 pixels a unit
    // at 300x300, x = 0.5 at column 150.
    std::vector<long> areas;
    std::vector<int> tops;
    for (const char* time : {"0", "1"}) {
        const auto png = temp_dir() / (std::string("simple_morph_") + time + ".png");
        const auto r = run_cli({"render", model, "--time", time, "--size", "300x300", "--plain", "--no-labels", "-o", png.string()},
                               {"QUATVK_VALIDATION=1"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.empty());
        const Picture p = load_png(png);
        long area = 0;
        int top = p.height;
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x) {
                const unsigned char* c = &p.rgba[4 * (std::size_t(y) * 300 + std::size_t(x))];
                if (p.drawn(x, y) && c[0] > c[1] + 4 && c[1] > c[2] + 4) ++area, top = std::min(top, y);
            }
        areas.push_back(area);
        tops.push_back(top);
    }
    INFO("areas " << areas[0] << ", " << areas[1] << " px; top rows " << tops[0] << ", " << tops[1]);
    CHECK(std::abs(double(areas[0]) - 2500) <= 0.04 * 2500);  // rasterization of the edges: within 4 %
    CHECK(std::abs(double(areas[1]) - 7500) <= 0.04 * 7500);
    // The apex: y = 0.5 (row 225) at t = 0, y = 1.5 (row 125) at t = 1 s.
    CHECK(std::abs(tops[0] - 225) <= 1);
    CHECK(std::abs(tops[1] - 125) <= 1);
}
