// What quatvk's renderer shows: the comparison scene of the notes' lesson and the framing of a
// posed skeleton, for `quatvk render` and `quatvk view`.
#pragma once

#include "render/renderer.hpp"

#include <quatvk/rotation.hpp>

#include <span>

namespace quatvk::render {

// An orbit camera: yaw and pitch (radians) about the scene's centre, zoom steps (wheel).
struct Orbit {
    float yaw = 0, pitch = 0, zoom = 0;
};

// A named pair of rotations for the comparison scene ("gimbal": from the notes' gimbal lock
// XYX(20, 0, 30), where the first and third axes coincide and the decomposition reads (50, 0, 0),
// to XYX(20, 60, 30): Euler-angle lerp takes another path than slerp). Sets from, to, seq; false
// when the name is unknown.
bool compare_preset(const std::string& name, std::string& from, std::string& to, std::string& seq);
glm::mat4 orbit_view(glm::vec3 centre, float distance, const Orbit& orbit);

// The letter F turned from q1 to q2 by matrix-lerp, nlerp, slerp, euler-lerp (seq) and the matrix
// power, a row each (top to bottom, or only row `solo` ≥ 0): the copy at t on the left, then
// `ghosts` + 1 copies at t = 0, 1/ghosts, ..., 1. Orthographic, framed for the picture's size
// (width, height in pixels): x from −9.8 to 6, extended left where the longest row label's
// measured width (labels.hpp) and kCompareLabelMargin pixels need more room, the rows at y = 2.6,
// 1.3, 0, −1.3, −2.6. Labels: each row's mode name (mode_name; euler-lerp with its sequence),
// right-aligned at x = kCompareLabelRight on the row's centre line, and "t = 0.50" at the
// picture's top-left corner.
inline constexpr float kCompareLabelRight = -6.8f;
inline constexpr float kCompareLabelMargin = 6.0f;  // pixels left of the longest row label
Scene compare_scene(const Quat<double>& q1, const Quat<double>& q2, const EulerSequence& seq, float t, int ghosts,
                    glm::uvec2 picture, const Mesh& mesh, int solo = -1, const Orbit& orbit = {});

// A view-projection that frames these points (orthographic, the box's height × 1.2 tall, seen
// from +z, then orbited): what `render FILE` and `view FILE` use for a skeleton.
glm::mat4 frame_points(std::span<const glm::vec3> points, float aspect, const Orbit& orbit = {});

// What to frame for a posed model: its joints' positions and, posed on the CPU by the same
// skinning matrices (sample_cpu's), every 8th vertex of its skinned meshes (LBS), and of its
// morphed meshes the corners of the box their vertices keep to for weights in [0, 1], placed by their nodes.
std::vector<glm::vec3> framing_points(const anim::PoseBatch& cpu, std::span<const anim::Mesh> meshes);

// The bones of a skeleton as joint pairs (parent, child) for Scene::bone_ends.
std::vector<std::uint32_t> bone_ends(const anim::Skeleton& skeleton);

// Sets the scene's ground grid (in the plane of the lowest point, around the points) and axis
// triads (a twentieth of the points' extent) for a skeleton of `joints` joints.
void add_grid_and_triads(Scene& scene, std::span<const glm::vec3> points);

}  // namespace quatvk::render
