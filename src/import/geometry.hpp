// Internal to the importers (glTF here, assimp in src/import/assimp): the geometry both need, once.
#pragma once

#include <quatvk/animation.hpp>
#include <quatvk/mesh.hpp>

#include <glm/glm.hpp>

#include <string>

namespace quatvk::import {

// An affine matrix split into translation, rotation and scale (T·R·S), or why it cannot be:
// `problem` is empty on success, else a phrase that follows the matrix's name ("is not affine
// (last row is not 0 0 0 1): …", "has a zero-length column 1: …", "has shear …"). A mirror
// (negative determinant) becomes a negative x scale.
struct Decomposed {
    anim::Transform transform;
    std::string problem;
};
Decomposed decompose_affine(const glm::dmat4& m);

// Per-vertex normals of a mesh without them: the area-weighted sum of the face normals of its
// triangles (not normalized: the skin job normalizes).
void set_face_normals(anim::Mesh& mesh);

}  // namespace quatvk::import
