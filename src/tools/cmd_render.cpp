// quatvk render: offscreen pictures with quatvk's renderer (src/render), no window, no display.
//   quatvk render --scene compare [--from Q1 --to Q2 --degrees --seq SEQ] --time T [--ghosts N] --size WxH -o FILE.png
//   quatvk render FILE.gltf [--animation N] --time T --size WxH -o FILE.png
//   ... --frames-at T1,T2,... -o DIR      one PNG per time (frame_000.png, ...)
#include "tools/commands.hpp"

#include "render/models.hpp"
#include "render/renderer.hpp"
#include "render/scenes.hpp"

#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/rotation.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

namespace quatvk::tools {

namespace {

using Q = Quat<double>;

struct RenderArgs {
    std::string file, scene, size = "960x540", out;
    CompareArgs compare;
    std::string time, frames_at;  // time: empty for the scene's default
    std::string skinning = "lbs";
    int animation = 0;
    int ghosts = 8;
    bool plain = false;  // bones only: no ground grid, no axis triads
    bool no_labels = false;
    bool compress = false;
    double error = 0, shell = 0, unit = 0, rate = 30;
};

std::pair<std::uint32_t, std::uint32_t> parse_size(const std::string& text) {
    const std::size_t x = text.find('x');
    if (x == std::string::npos) throw UsageError("--size '" + text + "': expected WxH, e.g. 960x360");
    const std::vector<double> v = parse_numbers({text.substr(0, x), text.substr(x + 1)});
    for (double d : v)
        if (d != std::floor(d) || d < 1 || d > 65536)
            throw UsageError("--size '" + text + "': width and height are whole numbers from 1 (the device's limit applies too)");
    return {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1])};
}

int run_render(const RenderArgs& a) {
    if (a.file.empty() == a.scene.empty())
        throw UsageError(a.file.empty() ? "render needs a glTF FILE or --scene compare|twist"
                                        : "render takes a FILE or --scene, not both");
    if (!a.scene.empty() && a.scene != "compare" && a.scene != "twist")
        throw UsageError("--scene: unknown scene '" + a.scene + "' (known: compare, twist)");
    const anim::SkinningMethod skinning = parse_skinning(a.skinning);
    if (a.out.empty()) throw UsageError("-o: the PNG file (or, with --frames-at, the folder) to write");
    if (a.ghosts < 0 || a.ghosts > 64) throw UsageError("--ghosts must be between 0 and 64");
    const auto [width, height] = parse_size(a.size);
    // twist: by default its last frame (the full twist); otherwise t = 0.5 (compare) or 0.5 s.
    const std::string time = !a.time.empty() ? a.time : a.scene == "twist" ? "1e9" : "0.5";
    const std::vector<float> times = a.frames_at.empty() ? parse_time_list(time, "--time") : parse_time_list(a.frames_at, "--frames-at");
    if (a.frames_at.empty() && times.size() != 1) throw UsageError("--time takes one time (--frames-at takes several)");
    if (!a.frames_at.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(a.out, ec);
        if (!std::filesystem::is_directory(a.out)) throw UsageError("-o " + a.out + ": cannot create the folder");
    }
    auto output = [&](std::size_t k) {
        if (a.frames_at.empty()) return std::filesystem::path(a.out);
        char name[32];
        std::snprintf(name, sizeof name, "frame_%03zu.png", k);
        return std::filesystem::path(a.out) / name;
    };

    // Inputs first (bad input is named before any device work).
    std::optional<gltf::Asset> asset;
    CompareRotations rotations;
    if (a.scene == "compare") {
        rotations = resolve_compare(a.compare);
    } else if (a.scene.empty()) {
        asset = load_animated_model(a.file, a.animation);
    }

    render::Offscreen renderer(width, height);
    const render::Mesh mesh = render::letter_f();
    const float aspect = float(width) / float(height);
    // The model's set and meshes uploaded once; its pose and skin jobs recorded into the
    // renderer's command buffer each picture (declared after the renderer: destroyed before it).
    std::unique_ptr<render::PosedModel> model;
    std::unique_ptr<render::TwistModel> twist;
    if (asset) model = std::make_unique<render::PosedModel>(renderer.device(), *asset, skinning, 1, keys_of(*asset, a.compress, a.error, a.shell, a.unit, a.rate));
    if (a.scene == "twist") twist = std::make_unique<render::TwistModel>(renderer.device(), 1);
    for (std::size_t k = 0; k < times.size(); ++k) {
        render::Scene scene;
        if (model) {
            scene = model->scene(0, std::uint32_t(a.animation), times[k], aspect, {}, a.plain);
        } else if (twist) {
            scene = twist->scene(0, times[k], aspect, {});
        } else {
            scene = render::compare_scene(rotations.q1, rotations.q2, rotations.seq, times[k], a.ghosts, glm::uvec2(width, height), mesh);
        }
        if (a.no_labels) scene.labels.clear();
        try {
            renderer.draw(scene).save_png(output(k));
        } catch (const Error& e) {
            throw UsageError(std::string("-o ") + e.what());
        }
    }
    if (renderer.validation_messages() != 0)
        throw Error("render: the validation layer reported " + std::to_string(renderer.validation_messages()) +
                    " message(s) (on stderr)");
    std::cout << "wrote " << times.size() << " picture(s) of " << width << "x" << height << " on "
              << renderer.device_name() << ": " << (a.frames_at.empty() ? a.out : a.out + "/frame_*.png") << "\n";
    return 0;
}

}  // namespace

anim::SkinningMethod parse_skinning(const std::string& name) {
    try {
        return anim::parse_skinning_method(name);
    } catch (const InvalidInput& e) {
        throw UsageError(std::string("--skinning: ") + e.what());
    }
}

gltf::Asset load_animated_model(const std::string& file, int animation) {
    gltf::Asset asset = load_model_file(file);
    if (asset.clips.empty()) throw UsageError(file + ": the file has no animations");
    if (animation < 0 || std::size_t(animation) >= asset.clips.size())
        throw UsageError("--animation " + std::to_string(animation) + ": " + file + " has " +
                         std::to_string(asset.clips.size()) + " animation(s)");
    return asset;
}

void add_compare_options(CLI::App* c, CompareArgs& a) {
    c->add_option("--from", a.from, "compare: the start rotation, \"x y z w\" or REPR:numbers (default identity)");
    c->add_option("--to", a.to, "compare: the end rotation (default euler-ZYX:150,0,0)");
    c->add_option("--seq", a.seq, "compare: the Euler sequence of euler-lerp (default XYZ)");
    c->add_option("--preset", a.preset, "compare: gimbal (the notes' lock XYX(20,0,30) to XYX(20,60,30)); sets --from/--to/--seq");
    c->add_flag("--radians", a.radians, "compare: angles of --from/--to in radians (default degrees)");
}

CompareRotations resolve_compare(const CompareArgs& args) {
    CompareArgs a = args;
    if (!a.preset.empty() && !render::compare_preset(a.preset, a.from, a.to, a.seq))
        throw UsageError("--preset: unknown preset '" + a.preset + "' (known: gimbal)");
    const double unit = a.radians ? 1.0 : 3.14159265358979323846 / 180.0;
    CompareRotations r;
    r.q1 = parse_rotation_argument(a.from, unit, "--from");
    r.q2 = parse_rotation_argument(a.to, unit, "--to");
    try {
        r.seq = EulerSequence::parse(a.seq);
    } catch (const InvalidInput& e) {
        throw UsageError(std::string("--seq: ") + e.what());
    }
    return r;
}

void add_render_command(CLI::App& app, Action& action) {
    auto ra = std::make_shared<RenderArgs>();
    auto r = app.add_subcommand("render", "Render a picture offscreen (no window, no display) with quatvk's renderer: "
                                          "a glTF model's bones posed by the GPU sampler, or the comparison scene");
    r->add_option("file", ra->file, ".gltf/.glb, or FBX, BVH, Collada, .x, SMD (through assimp); or use --scene");
    r->add_option("--scene", ra->scene, "twist: a cylinder twisted 0 to 170 degrees over 2 s, skinned by LBS (left) and "
                                        "DQS (right); compare: the letter F turned by matrix-lerp, nlerp, slerp, euler-lerp and "
                                        "the matrix power, a row each (the copy at --time, then ghosts at even t)");
    add_compare_options(r, ra->compare);
    r->add_option("--ghosts", ra->ghosts, "compare: ghost copies at t = k/N (default 8; 0: none)");
    r->add_option("--animation", ra->animation, "FILE: animation index (default 0)");
    add_compress_options(r, ra->compress, ra->error, ra->shell, ra->unit, ra->rate);
    r->add_flag("--plain", ra->plain, "FILE: the bones only (no ground grid, no axis triads at the joints)");
    r->add_option("--skinning", ra->skinning, "FILE: lbs (default) or dqs, the skin cache's method for the skinned meshes");
    r->add_flag("--no-labels", ra->no_labels, "no text over the picture (the rows' modes, the panels' skinning, the time)");
    r->add_option("--time", ra->time,
                  "the time (FILE, twist: seconds, clamped to the clip) or t (compare); default 0.5 (twist: the clip's end)");
    r->add_option("--frames-at", ra->frames_at, "several times T1,T2,...: one PNG per time into the folder -o");
    r->add_option("--size", ra->size, "WxH in pixels (default 960x540)");
    r->add_option("-o,--output", ra->out, "the PNG file (a folder with --frames-at)")->required();
    r->callback([&action, ra] { action = [ra] { return run_render(*ra); }; });
}

}  // namespace quatvk::tools
