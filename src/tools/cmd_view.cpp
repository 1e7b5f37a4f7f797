// quatvk view: a window on the renderer (src/render), the first host renderer of quatvk's
// embedding interface: the GPU sampler poses a glTF model's skeleton every frame into quatvk's
// buffers, which the vertex shader reads in the same command buffer; without a file, the
// comparison scene animates t.
//   quatvk view [FILE.gltf|.glb] [--animation N] [--from Q1 --to Q2 --seq SEQ --radians]
//               [--size WxH] [--frames N --screenshot FILE.png]
// Keys: space pause, ←/→ step, 1–5 solo a mode (compare), 0 all, R reset the camera, +/− speed,
// Tab next clip, Esc quit. Drag to orbit, wheel to zoom.
#include "tools/commands.hpp"

#include "render/models.hpp"
#include "render/renderer.hpp"
#include "render/scenes.hpp"

#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

namespace quatvk::tools {

namespace {

struct ViewArgs {
    std::string file, size = "960x540", screenshot;
    CompareArgs compare;
    int animation = 0;
    long long frames = 0;  // 0: until closed
    std::optional<double> frame_step;  // none: the wall clock advances the animation
    bool radians = false;
    bool exercise = false;  // resize, minimize, restore the window during the run (tests)
    bool no_labels = false;
    std::string preset, scene, skinning = "lbs";
    bool compress = false;
    double error = 0, shell = 0, unit = 0, rate = 30;
};

// What the keys and the mouse change between frames.
struct ViewState {
    render::Orbit start, orbit;
    double t = 0, speed = 1;
    bool paused = false;
    int solo = -1;
    std::uint32_t clip = 0;
};

void handle_input(const render::WindowInput& in, double duration, bool model, bool twist, std::uint32_t clips,
                  render::Window& window, ViewState& v) {
    for (int key : in.keys) {
        if (key == GLFW_KEY_ESCAPE) window.close();
        else if (key == GLFW_KEY_SPACE) v.paused = !v.paused;
        else if (key == GLFW_KEY_RIGHT) v.t += duration / 30;
        else if (key == GLFW_KEY_LEFT) v.t -= duration / 30;
        else if (key == GLFW_KEY_R) v.orbit = v.start;
        else if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_KP_ADD) v.speed *= 1.5;
        else if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) v.speed /= 1.5;
        else if (key == GLFW_KEY_TAB && model) v.clip = (v.clip + 1) % clips;
        else if (key >= GLFW_KEY_1 && key <= GLFW_KEY_5 && !model && !twist) v.solo = key - GLFW_KEY_1;
        else if (key == GLFW_KEY_0) v.solo = -1;
    }
    v.orbit.yaw -= 0.01f * in.drag.x;
    v.orbit.pitch += 0.01f * in.drag.y;
    v.orbit.zoom += in.scroll;
}

// This frame's scene (the model's, the twist's or the comparison's) and what the title says of it.
render::Scene frame_scene(const ViewArgs& a, const ViewState& v, double duration, glm::uvec2 size, render::Window& window,
                          render::PosedModel* model, render::TwistModel* twist, const CompareRotations& rotations,
                          const render::Mesh& mesh, std::string& what) {
    const double t = v.t;
    const std::uint32_t clip = v.clip;
    const render::Orbit& orbit = v.orbit;
    const float aspect = size.y ? float(size.x) / float(size.y) : 1.0f;
    render::Scene scene;
    // 0 → 1 → 0 over twice the duration (compare, twist)
    const float u = float(std::fmod(std::fmod(t, 2 * duration) + 2 * duration, 2 * duration) / duration);
    const float ping_pong = u <= 1 ? u : 2 - u;
    if (model) {
        const anim::Clip& c = model->set().clips[clip];
        const float time = c.start_time + float(std::fmod(std::fmod(t, duration) + duration, duration));
        scene = model->scene(window.frame_slot(), clip, time, aspect, orbit, false);
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s, animation %u '%s', %.3f s", a.file.c_str(), clip, c.name.c_str(), double(time));
        what = buf;
    } else if (twist) {
        const float time = ping_pong * float(duration);
        scene = twist->scene(window.frame_slot(), time, aspect, orbit);
        char buf[96];
        std::snprintf(buf, sizeof buf, "twist (left LBS, right DQS), %.2f s", double(time));
        what = buf;
    } else {
        const float tt = ping_pong;
        scene = render::compare_scene(rotations.q1, rotations.q2, rotations.seq, tt, 8, size, mesh, v.solo, orbit);
        char buf[160];
        std::snprintf(buf, sizeof buf, "compare (top to bottom: matrix-lerp, nlerp, slerp, euler-lerp %s, matrix-power), t = %.2f",
                      rotations.seq.name().c_str(), double(tt));
        what = buf;
    }
    return scene;
}

void save_screenshot(const ViewArgs& a, const render::Image& last, const render::Window& window) {
    if (last.rgba.empty()) throw UsageError("--screenshot: the window closed before frame " + std::to_string(a.frames));
    try {
        last.save_png(a.screenshot);
    } catch (const Error& e) {
        throw UsageError(std::string("--screenshot ") + e.what());
    }
    std::cout << "wrote " << a.screenshot << " (" << last.width << "x" << last.height << ", frame " << a.frames
              << ", " << window.device_name() << ")\n";
}

int run_view(const ViewArgs& a) {
    if (a.frames < 0) throw UsageError("--frames must be 0 or more");
    if (!a.screenshot.empty() && a.frames == 0) throw UsageError("--screenshot needs --frames N (the frame it saves)");
    if (a.frame_step && !(*a.frame_step >= 0 && std::isfinite(*a.frame_step)))
        throw UsageError("--frame-step must be a number of seconds, 0 or more");
    const std::size_t x = a.size.find('x');
    if (x == std::string::npos) throw UsageError("--size '" + a.size + "': expected WxH, e.g. 960x540");
    const std::vector<double> wh = parse_numbers({a.size.substr(0, x), a.size.substr(x + 1)});
    if (wh[0] < 1 || wh[1] < 1 || wh[0] > 16384 || wh[1] > 16384 || wh[0] != std::floor(wh[0]) || wh[1] != std::floor(wh[1]))
        throw UsageError("--size '" + a.size + "': width and height are whole numbers from 1 to 16384");
    if (!a.scene.empty() && a.scene != "compare" && a.scene != "twist")
        throw UsageError("--scene: unknown scene '" + a.scene + "' (known: compare, twist)");
    if (!a.scene.empty() && !a.file.empty()) throw UsageError("view takes a FILE or --scene, not both");
    const anim::SkinningMethod skinning = parse_skinning(a.skinning);
    const CompareRotations rotations = resolve_compare(a.compare);
    std::optional<gltf::Asset> asset;
    if (!a.file.empty()) {
        asset = load_animated_model(a.file, a.animation);
    }

    render::Window window{static_cast<std::uint32_t>(wh[0]), static_cast<std::uint32_t>(wh[1]), "quatvk view"};
    const render::Mesh mesh = render::letter_f();
    // Two frames in flight over one engine: the set and meshes uploaded once, a Frame, pose
    // buffers and skinned vertices per frame slot.
    std::unique_ptr<render::PosedModel> model;
    std::unique_ptr<render::TwistModel> twist;
    if (asset) model = std::make_unique<render::PosedModel>(window.device(), *asset, skinning, render::Window::frame_slots,
                                                         keys_of(*asset, a.compress, a.error, a.shell, a.unit, a.rate));
    if (a.scene == "twist") twist = std::make_unique<render::TwistModel>(window.device(), render::Window::frame_slots);
    ViewState v;
    v.clip = std::uint32_t(a.animation);
    // Models seen a little from above and the side (the ground grid shows); the comparison head-on.
    v.start = asset ? render::Orbit{0.5f, 0.3f, 0.0f} : render::Orbit{};
    v.orbit = v.start;
    render::Image last;
    auto previous = std::chrono::steady_clock::now();
    double frame_seconds = 0;
    for (long long frame = 0; window.open() && (a.frames == 0 || frame < a.frames); ++frame) {
        const render::WindowInput in = window.poll();
        // compare: t over 2 s
        const double duration = model ? std::max(1e-3f, model->set().clips[v.clip].duration()) : twist ? twist->duration() : 2.0;
        handle_input(in, duration, model != nullptr, twist != nullptr, model ? std::uint32_t(model->set().clips.size()) : 1,
                     window, v);
        const auto now = std::chrono::steady_clock::now();
        frame_seconds = std::chrono::duration<double>(now - previous).count();
        previous = now;
        // A fixed step makes a --frames run draw the same times on a slow machine (tests, screenshots).
        if (!v.paused && frame > 0) v.t += a.frame_step.value_or(frame_seconds) * v.speed;
        const glm::uvec2 size = window.size();
        std::string what;
        render::Scene scene = frame_scene(a, v, duration, size, window, model.get(), twist.get(), rotations, mesh, what);
        if (a.no_labels) scene.labels.clear();
        if (a.exercise) {  // what a user does to a window, each on its own frame
            if (frame == 1) window.resize(std::uint32_t(wh[0]) / 2, std::uint32_t(wh[1]) / 2);
            if (frame == 2) window.minimize();
            if (frame == 3) window.restore();
            if (frame == 4) window.resize(std::uint32_t(wh[0]), std::uint32_t(wh[1]));
        }
        const bool keep = !a.screenshot.empty() && a.frames > 0 && frame == a.frames - 1;
        window.draw(scene, keep ? &last : nullptr);
        char title[320];
        const double joints = model ? double(asset->skeleton.joint_count()) : 0.0;
        std::snprintf(title, sizeof title, "quatvk view - %s - %.1f ms/frame%s", what.c_str(), frame_seconds * 1e3,
                      asset ? (", " + std::to_string(std::lround(joints / std::max(frame_seconds, 1e-6) / 1e3)) + " k joints/s").c_str()
                            : "");
        window.set_title(title);
    }
    if (!a.screenshot.empty()) save_screenshot(a, last, window);
    if (window.validation_messages() != 0)
        throw Error("view: the validation layer reported " + std::to_string(window.validation_messages()) + " message(s) (on stderr)");
    return 0;
}

}  // namespace

void add_view_command(CLI::App& app, Action& action) {
    auto va = std::make_shared<ViewArgs>();
    auto v = app.add_subcommand("view", "Open a window: a glTF model's skeleton posed every frame by the GPU sampler, or "
                                        "without a file the comparison scene (keys: space, arrows, 1-5, 0, R, +/-, Tab, Esc)");
    v->add_option("file", va->file, ".gltf/.glb, or FBX, BVH, Collada, .x, SMD (through assimp); none: the comparison scene, or --scene");
    add_compress_options(v, va->compress, va->error, va->shell, va->unit, va->rate);
    v->add_option("--scene", va->scene, "compare (the default without FILE) or twist: a cylinder twisted 0 to 170 degrees "
                                        "and back, skinned by LBS (left) and DQS (right)");
    v->add_option("--skinning", va->skinning, "FILE: lbs (default) or dqs, the skin cache's method for the skinned meshes");
    v->add_option("--animation", va->animation, "animation index to start with (default 0; Tab: the next)");
    add_compare_options(v, va->compare);
    v->add_option("--size", va->size, "window size WxH (default 960x540)");
    v->add_option("--frames", va->frames, "draw N frames, then exit (0: until closed)");
    v->add_option("--screenshot", va->screenshot, "with --frames N: save frame N as PNG");
    v->add_option_function<double>(
        "--frame-step", [va](double s) { va->frame_step = s; }, "advance the animation S seconds a frame instead of by the wall clock "
                                                  "(the same pictures on any machine)");
    v->add_flag("--no-labels", va->no_labels, "no text over the picture (the rows' modes, the panels' skinning, the time)");
    v->add_flag("--exercise-window", va->exercise, "resize, minimize and restore the window in the first frames (tests)");
    v->callback([&action, va] { action = [va] { return run_view(*va); }; });
}

}  // namespace quatvk::tools
