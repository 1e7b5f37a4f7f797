#include "import/geometry.hpp"

#include <glm/gtc/quaternion.hpp>

#include <cmath>

namespace quatvk::import {

Decomposed decompose_affine(const glm::dmat4& m) {
    Decomposed out;
    const double tol = 1e-5;
    if (std::abs(m[0][3]) > tol || std::abs(m[1][3]) > tol || std::abs(m[2][3]) > tol || std::abs(m[3][3] - 1.0) > tol) {
        out.problem = "is not affine (last row is not 0 0 0 1): not decomposable into translation, rotation and scale";
        return out;
    }
    glm::dvec3 c[3];
    for (int i = 0; i < 3; ++i) c[i] = glm::dvec3(m[i][0], m[i][1], m[i][2]);
    double s[3];
    for (int i = 0; i < 3; ++i) {
        s[i] = glm::length(c[i]);
        if (!(s[i] > 1e-12)) {
            out.problem = "has a zero-length column " + std::to_string(i) +
                          ": not decomposable into translation, rotation and scale";
            return out;
        }
    }
    if (glm::dot(c[0], glm::cross(c[1], c[2])) < 0) s[0] = -s[0];  // a mirror: negative x scale
    glm::dmat3 r;
    for (int i = 0; i < 3; ++i) r[i] = c[i] / s[i];
    const double shear_tol = 1e-4;
    if (std::abs(glm::dot(r[0], r[1])) > shear_tol || std::abs(glm::dot(r[0], r[2])) > shear_tol ||
        std::abs(glm::dot(r[1], r[2])) > shear_tol) {
        out.problem = "has shear (its columns are not orthogonal): not decomposable into translation, rotation and scale";
        return out;
    }
    const glm::dquat q = glm::normalize(glm::quat_cast(r));
    out.transform.translation = glm::vec3(m[3][0], m[3][1], m[3][2]);
    out.transform.rotation = glm::quat(float(q.w), float(q.x), float(q.y), float(q.z));
    out.transform.scale = glm::vec3(float(s[0]), float(s[1]), float(s[2]));
    return out;
}

void set_face_normals(anim::Mesh& mesh) {
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                        c = mesh.positions[mesh.indices[t + 2]];
        const glm::vec3 f = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k) mesh.normals[mesh.indices[t + std::size_t(k)]] += f;
    }
}

}  // namespace quatvk::import
