// The scenes of quatvk's renderer (scenes.hpp).
#include "render/scenes.hpp"
#include "render/labels.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace quatvk::render {

namespace {

Mat3x4 rows_of(const glm::dmat3& m, glm::vec3 offset) {
    Mat3x4 r;
    for (int row = 0; row < 3; ++row)
        r.rows[row] = glm::vec4(float(m[0][row]), float(m[1][row]), float(m[2][row]), offset[row]);
    return r;
}

// The left end of the comparison's view (world x): −9.8, or further left where the longest row
// label, right-aligned at kCompareLabelRight, needs more room to keep kCompareLabelMargin pixels
// from the picture's edge. The view spans [left, 6] (widened to the aspect), so a wider span
// shrinks the pixels a unit: iterated to its fixed point (each step shrinks the gap by the
// label's share of the picture's width).
float compare_view_left(float label_pixels, glm::uvec2 picture) {
    const float aspect = picture.y ? float(picture.x) / float(picture.y) : 1.0f;
    float left = -9.8f;
    for (int k = 0; k < 32 && picture.y > 0; ++k) {
        float half_w = 0.5f * (6.0f - left), half_h = 3.3f;
        if (half_w / half_h < aspect) half_w = half_h * aspect; else half_h = half_w / aspect;
        const float pixels_per_unit = float(picture.y) / (2.0f * half_h);
        const float wanted = std::min(-9.8f, kCompareLabelRight - label_pixels / pixels_per_unit);
        if (std::abs(wanted - left) < 1e-4f) break;
        left = wanted;
    }
    return left;
}

}  // namespace

Scene compare_scene(const Quat<double>& q1, const Quat<double>& q2, const EulerSequence& seq, float t, int ghosts,
                    glm::uvec2 picture, const Mesh& mesh, int solo, const Orbit& orbit) {
    const float aspect = picture.y ? float(picture.x) / float(picture.y) : 1.0f;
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
    Scene scene;
    scene.mesh = &mesh;
    const float row_height = 1.3f, ghost_step = ghosts > 0 ? 9.0f / float(ghosts) : 0.0f;
    float label_units = 0;  // the longest row label's ink, font units
    for (int c = 0; c < 5; ++c) {
        if (solo >= 0 && solo != c) continue;
        const float y = (2.0f - float(c)) * row_height;
        scene.instances.push_back({rows_of(matrix(columns[c].mode, t), glm::vec3(-6.0f, y, 0.0f)),
                                   glm::vec4(columns[c].color, 1.0f)});
        std::string name(mode_name(columns[c].mode));
        if (columns[c].mode == InterpMode::euler_lerp) {
            name += ' ';  // appended piece by piece: `" " + std::string` trips GCC 12's false -Wrestrict
            name += seq.name();
        }
        label_units = std::max(label_units, label_ink_width(name));
        scene.labels.push_back({name, glm::vec3(kCompareLabelRight, y, 0.0f), Label::Anchor::world, Label::Align::right});
        const glm::vec3 pale = glm::mix(columns[c].color, glm::vec3(1.0f), 0.45f);
        for (int k = 0; k <= ghosts && ghosts > 0; ++k)
            scene.instances.push_back({rows_of(0.8 * matrix(columns[c].mode, double(k) / ghosts),
                                               glm::vec3(-4.0f + float(k) * ghost_step, y, 0.0f)),
                                       glm::vec4(pale, 1.0f)});
    }
    char time[32];
    std::snprintf(time, sizeof time, "t = %.2f", double(t));
    scene.labels.push_back({time, glm::vec3(0.01f, 0.04f, 0.0f), Label::Anchor::picture, Label::Align::left});
    // x from −9.8 (the labels' column left of kCompareLabelRight, further where the longest label
    // needs it) to 6, y over the five rows, widened to the picture's aspect.
    const float left = compare_view_left(label_units * label_scale(picture.y) + kCompareLabelMargin, picture);
    float half_w = 0.5f * (6.0f - left), half_h = 3.3f;
    if (half_w / half_h < aspect) half_w = half_h * aspect; else half_h = half_w / aspect;
    const glm::vec3 centre(0.5f * (left + 6.0f), 0.0f, 0.0f);
    const float zoom = std::exp(-0.1f * orbit.zoom);
    scene.view_projection = glm::orthoRH_ZO(-half_w * zoom, half_w * zoom, -half_h * zoom, half_h * zoom, 0.1f, 40.0f) *
                            orbit_view(centre, 12.0f, orbit);
    return scene;
}

// A block letter F in the xy plane, 1 tall and 0.2 deep, centred near the origin: a bar, a long
// arm at the top and a short one in the middle, so every rotation of it can be told apart.
Mesh letter_f() {
    Mesh m;
    auto box = [&m](glm::vec3 lo, glm::vec3 hi) {
        const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                                {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
        const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
        const glm::vec3 normals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
        for (int f = 0; f < 6; ++f)
            for (int k : {0, 1, 2, 0, 2, 3}) {
                m.positions.push_back(c[faces[f][k]]);
                m.normals.push_back(normals[f]);
            }
    };
    box({-0.3f, -0.5f, -0.1f}, {-0.1f, 0.5f, 0.1f});  // the bar
    box({-0.1f, 0.3f, -0.1f}, {0.4f, 0.5f, 0.1f});    // the top arm
    box({-0.1f, -0.05f, -0.1f}, {0.2f, 0.15f, 0.1f}); // the middle arm
    return m;
}

glm::mat4 orbit_view(glm::vec3 centre, float distance, const Orbit& orbit) {
    const float pitch = std::clamp(orbit.pitch, -1.5f, 1.5f);
    const glm::vec3 eye = centre + distance * glm::vec3(std::sin(orbit.yaw) * std::cos(pitch), std::sin(pitch),
                                                         std::cos(orbit.yaw) * std::cos(pitch));
    return glm::lookAtRH(eye, centre, glm::vec3(0, 1, 0));
}

bool compare_preset(const std::string& name, std::string& from, std::string& to, std::string& seq) {
    if (name != "gimbal") return false;
    from = "euler-XYX:20,0,30";
    to = "euler-XYX:20,60,30";
    seq = "XYX";
    return true;
}

std::vector<glm::vec3> framing_points(const anim::PoseBatch& cpu, std::span<const anim::Mesh> meshes) {
    std::vector<glm::vec3> out;
    for (const Mat3x4& m : cpu.model) out.emplace_back(m.rows[0].w, m.rows[1].w, m.rows[2].w);
    const std::size_t joints = out.size();
    for (const auto& mesh : meshes)
        for (std::size_t i = 0; mesh.skinned && i < mesh.positions.size(); i += 8) {
            const glm::vec4 p(mesh.positions[i], 1.0f);
            glm::vec3 q(0.0f);
            for (int k = 0; k < 4; ++k) {
                const Mat3x4& s = cpu.skinning.at(mesh.joints[i][k]);
                q += mesh.weights[i][k] * glm::vec3(glm::dot(s.rows[0], p), glm::dot(s.rows[1], p), glm::dot(s.rows[2], p));
            }
            out.push_back(q);
        }
    // Morphed meshes, placed by their node: the corners of the box that every weight in [0, 1]
    // keeps each vertex in (base + Σ min(0, Δ) … base + Σ max(0, Δ)), so the framing holds still
    // while the weights move.
    for (const auto& mesh : meshes) {
        if (mesh.skinned || mesh.node_joint < 0 || mesh.positions.empty()) continue;
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            glm::vec3 a = mesh.positions[i], b = a;
            for (const anim::MorphTarget& t : mesh.targets)
                if (!t.positions.empty()) a += glm::min(t.positions[i], glm::vec3(0.0f)), b += glm::max(t.positions[i], glm::vec3(0.0f));
            lo = glm::min(lo, a);
            hi = glm::max(hi, b);
        }
        const Mat3x4& n = cpu.model.at(std::size_t(mesh.node_joint));
        for (int c = 0; c < 8; ++c) {
            const glm::vec4 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1.0f);
            out.emplace_back(glm::dot(n.rows[0], p), glm::dot(n.rows[1], p), glm::dot(n.rows[2], p));
        }
    }
    out.resize(std::max(out.size(), joints));
    return out;
}

std::vector<std::uint32_t> bone_ends(const anim::Skeleton& skeleton) {
    std::vector<std::uint32_t> out;
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j)
        if (skeleton.parents[j] >= 0) {
            out.push_back(std::uint32_t(skeleton.parents[j]));
            out.push_back(std::uint32_t(j));
        }
    return out;
}

void add_grid_and_triads(Scene& scene, std::span<const glm::vec3> points) {
    if (points.empty()) return;
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const float extent = std::max(glm::length(hi - lo), 1e-3f);
    scene.grid = glm::vec4(0.5f * (lo.x + hi.x), lo.y, 0.5f * (lo.z + hi.z), extent);
    scene.triad = 0.05f * extent;
    scene.animated_joints = points.size();
}

glm::mat4 frame_points(std::span<const glm::vec3> points, float aspect, const Orbit& orbit) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (points.empty()) lo = hi = glm::vec3(0);
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float half = 0.6f * std::max({hi.y - lo.y, (hi.x - lo.x) / aspect, 1e-3f}) * std::exp(-0.1f * orbit.zoom);
    const float reach = glm::length(hi - lo) + 1.0f;
    return glm::orthoRH_ZO(-half * aspect, half * aspect, -half, half, 0.01f, 4.0f * reach) *
           orbit_view(centre, 2.0f * reach, orbit);
}

}  // namespace quatvk::render
