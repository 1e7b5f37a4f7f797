// quatvk render: offscreen pictures with quatvk's renderer (src/render), no window, no display.
//   quatvk render --scene compare [--from Q1 --to Q2 --degrees --seq SEQ] --time T [--ghosts N] --size WxH -o FILE.png
//   quatvk render FILE.gltf [--animation N] --time T --size WxH -o FILE.png
//   ... --frames-at T1,T2,... -o DIR      one PNG per time (frame_000.png, ...)
#include "tools/commands.hpp"

#include "render/renderer.hpp"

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
    std::string file, scene, from = "0 0 0 1", to = "euler-ZYX:150,0,0", seq = "XYZ", size = "960x540", out;
    std::string time = "0.5", frames_at;
    int animation = 0;
    int ghosts = 8;
    bool radians = false;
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

std::vector<float> parse_time_list(const std::string& text, const char* option) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : text + ",") {
        if (c == ',') {
            parts.push_back(cur);
            cur.clear();
        } else if (c != ' ') {
            cur += c;
        }
    }
    std::vector<float> out;
    try {
        for (double v : parse_numbers(parts)) out.push_back(static_cast<float>(v));
    } catch (const UsageError& e) {
        throw UsageError(std::string(option) + ": " + e.what());
    }
    return out;
}

Mat3x4 rows_of(const glm::dmat3& m, glm::vec3 offset) {
    Mat3x4 r;
    for (int row = 0; row < 3; ++row)
        r.rows[row] = glm::vec4(float(m[0][row]), float(m[1][row]), float(m[2][row]), offset[row]);
    return r;
}

// The comparison scene: the letter F turned from q1 to q2 by each mode, one column per mode,
// ghosts at t = k / ghosts (lighter, behind) and the copy at `t` in front.
render::Scene compare_scene(const Q& q1, const Q& q2, const EulerSequence& seq, float t, int ghosts, float aspect,
                            const render::Mesh& mesh) {
    struct Column {
        InterpMode mode;
        glm::vec3 color;
    };
    const Column columns[] = {{InterpMode::matrix_lerp, {0.58f, 0.40f, 0.74f}}, {InterpMode::nlerp, {1.0f, 0.50f, 0.05f}},
                              {InterpMode::slerp, {0.17f, 0.63f, 0.17f}},       {InterpMode::euler_lerp, {0.55f, 0.34f, 0.29f}},
                              {InterpMode::matrix_power, {0.12f, 0.47f, 0.71f}}};
    const glm::dmat3 r1 = matrix_from_quat(q1), r2 = matrix_from_quat(q2);
    const glm::dvec3 e1 = euler_from_quat(seq, q1).angles, e2 = euler_from_quat(seq, q2).angles;
    auto matrix = [&](InterpMode mode, double u) -> glm::dmat3 {
        switch (mode) {
            case InterpMode::matrix_lerp: return matrix_lerp(r1, r2, u);  // not a rotation: it shrinks
            case InterpMode::matrix_power: return matrix_power(r1, r2, u);
            case InterpMode::nlerp: return matrix_from_quat(nlerp(q1, q2, u));
            case InterpMode::euler_lerp: return matrix_from_quat(quat_from_euler(seq, euler_lerp(e1, e2, u)));
            default: return matrix_from_quat(slerp(q1, q2, u));
        }
    };
    // One row per mode, top to bottom; in each row the copy at t on the left, then the ghosts at
    // t = 0, 1/N, ..., 1 left to right, so the spacing of each mode's steps shows.
    render::Scene scene;
    scene.mesh = &mesh;
    const float row_height = 1.3f, ghost_step = ghosts > 0 ? 9.0f / float(ghosts) : 0.0f;
    for (int c = 0; c < 5; ++c) {
        const float y = (2.0f - float(c)) * row_height;
        scene.instances.push_back({rows_of(matrix(columns[c].mode, t), glm::vec3(-6.0f, y, 0.0f)),
                                   glm::vec4(columns[c].color, 1.0f)});
        const glm::vec3 pale = glm::mix(columns[c].color, glm::vec3(1.0f), 0.45f);
        for (int k = 0; k <= ghosts && ghosts > 0; ++k)
            scene.instances.push_back({rows_of(0.8 * matrix(columns[c].mode, double(k) / ghosts),
                                               glm::vec3(-4.0f + float(k) * ghost_step, y, 0.0f)),
                                       glm::vec4(pale, 1.0f)});
    }
    // x from −7 to 6, y over the five rows, widened to the picture's aspect.
    float half_w = 6.5f, half_h = 3.3f;
    if (half_w / half_h < aspect) half_w = half_h * aspect; else half_h = half_w / aspect;
    const glm::vec3 centre(-0.5f, 0.0f, 0.0f);
    scene.view_projection = glm::orthoRH_ZO(-half_w, half_w, -half_h, half_h, 0.1f, 20.0f) *
                            glm::lookAtRH(centre + glm::vec3(0, 0, 5), centre, glm::vec3(0, 1, 0));
    return scene;
}

int run_render(const RenderArgs& a) {
    if (a.file.empty() == a.scene.empty())
        throw UsageError(a.file.empty() ? "render needs a glTF FILE or --scene compare" : "render takes a FILE or --scene, not both");
    if (!a.scene.empty() && a.scene != "compare") throw UsageError("--scene: unknown scene '" + a.scene + "' (known: compare)");
    if (a.out.empty()) throw UsageError("-o: the PNG file (or, with --frames-at, the folder) to write");
    if (a.ghosts < 0 || a.ghosts > 64) throw UsageError("--ghosts must be between 0 and 64");
    const auto [width, height] = parse_size(a.size);
    const std::vector<float> times = a.frames_at.empty() ? parse_time_list(a.time, "--time") : parse_time_list(a.frames_at, "--frames-at");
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
    const double unit = a.radians ? 1.0 : 3.14159265358979323846 / 180.0;
    std::optional<gltf::Asset> asset;
    Q q1{}, q2{};
    EulerSequence seq;
    if (a.scene == "compare") {
        q1 = parse_rotation_argument(a.from, unit, "--from");
        q2 = parse_rotation_argument(a.to, unit, "--to");
        try {
            seq = EulerSequence::parse(a.seq);
        } catch (const InvalidInput& e) {
            throw UsageError(std::string("--seq: ") + e.what());
        }
    } else {
        asset = gltf::load(a.file);
        if (asset->clips.empty()) throw UsageError(a.file + ": the file has no animations");
        if (a.animation < 0 || std::size_t(a.animation) >= asset->clips.size())
            throw UsageError("--animation " + std::to_string(a.animation) + ": " + a.file + " has " +
                             std::to_string(asset->clips.size()) + " animation(s)");
    }

    render::Offscreen renderer(width, height);
    const render::Mesh mesh = render::letter_f();
    std::unique_ptr<anim::AnimationEngine> engine;
    anim::AnimationSet set;
    if (asset) {
        set = {{asset->skeleton}, asset->clips};
        engine = std::make_unique<anim::AnimationEngine>(renderer.device());
        engine->upload(set);
    }
    for (std::size_t k = 0; k < times.size(); ++k) {
        render::Scene scene;
        std::vector<anim::Instance> instances;
        if (!asset) {
            scene = compare_scene(q1, q2, seq, times[k], a.ghosts, float(width) / float(height), mesh);
        } else {
            instances = {{0, std::uint32_t(a.animation), times[k], anim::WrapMode::clamp}};
            // Framing from the CPU reference's joint positions (the picture itself is the GPU's).
            const anim::PoseBatch cpu = anim::sample_cpu(set, instances);
            glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
            for (const Mat3x4& m : cpu.model) {
                const glm::vec3 p(m.rows[0].w, m.rows[1].w, m.rows[2].w);
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
            const glm::vec3 centre = 0.5f * (lo + hi);
            const float aspect = float(width) / float(height);
            float half = 0.6f * std::max({hi.y - lo.y, (hi.x - lo.x) / aspect, 1e-3f});
            const float depth = std::max(hi.z - lo.z, 1e-3f);
            scene.view_projection =
                glm::orthoRH_ZO(-half * aspect, half * aspect, -half, half, 0.1f, 4.0f * depth + 10.0f) *
                glm::lookAtRH(centre + glm::vec3(0, 0, 2.0f * depth + 5.0f), centre, glm::vec3(0, 1, 0));
            scene.engine = engine.get();
            scene.animated = instances;
            for (std::size_t j = 0; j < asset->skeleton.joint_count(); ++j)
                if (asset->skeleton.parents[j] >= 0) {
                    scene.bone_ends.push_back(std::uint32_t(asset->skeleton.parents[j]));
                    scene.bone_ends.push_back(std::uint32_t(j));
                }
        }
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

void add_render_commands(CLI::App& app, Action& action) {
    auto ra = std::make_shared<RenderArgs>();
    auto r = app.add_subcommand("render", "Render a picture offscreen (no window, no display) with quatvk's renderer: "
                                          "a glTF model's bones posed by the GPU sampler, or the comparison scene");
    r->add_option("file", ra->file, ".gltf or .glb file (or use --scene)");
    r->add_option("--scene", ra->scene, "compare: the letter F turned by matrix-lerp, nlerp, slerp, euler-lerp and "
                                        "the matrix power, a row each (the copy at --time, then ghosts at even t)");
    r->add_option("--from", ra->from, "compare: the start rotation, \"x y z w\" or REPR:numbers (default identity)");
    r->add_option("--to", ra->to, "compare: the end rotation (default euler-ZYX:150,0,0)");
    r->add_option("--seq", ra->seq, "compare: the Euler sequence of euler-lerp (default XYZ)");
    r->add_flag("--radians", ra->radians, "compare: angles of --from/--to in radians (default degrees)");
    r->add_option("--ghosts", ra->ghosts, "compare: ghost copies at t = k/N (default 8; 0: none)");
    r->add_option("--animation", ra->animation, "FILE: animation index (default 0)");
    r->add_option("--time", ra->time, "the time (FILE: seconds, clamped to the clip) or t (compare), default 0.5");
    r->add_option("--frames-at", ra->frames_at, "several times T1,T2,...: one PNG per time into the folder -o");
    r->add_option("--size", ra->size, "WxH in pixels (default 960x540)");
    r->add_option("-o,--output", ra->out, "the PNG file (a folder with --frames-at)")->required();
    r->callback([&action, ra] { action = [ra] { return run_render(*ra); }; });
}

}  // namespace quatvk::tools
