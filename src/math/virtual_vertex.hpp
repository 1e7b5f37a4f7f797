// The virtual-vertex formula (quatvk/compare.hpp, VirtualVertexMetric) in one place: the metric
// and the compressor's bit-rate search (src/anim/compact.cpp, which re-poses only the joints a
// change moves) both compose and measure with these. Float64. Internal header.
#pragma once

#include <quatvk/animation.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace quatvk::detail {

// [R·S | T] in double: the linear part's columns are the joint's axes scaled.
struct AffineD {
    glm::dmat3 m{1.0};
    glm::dvec3 t{0.0};
};

inline AffineD local_affine(const anim::Transform& x) {
    glm::dquat q(x.rotation.w, x.rotation.x, x.rotation.y, x.rotation.z);
    // Normalized in double; a zero rotation stays NaN (counted as not finite, never hidden).
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    q = glm::dquat(q.w / n, q.x / n, q.y / n, q.z / n);
    const glm::dmat3 r = glm::mat3_cast(q);
    return {glm::dmat3(r[0] * double(x.scale.x), r[1] * double(x.scale.y), r[2] * double(x.scale.z)),
            glm::dvec3(x.translation)};
}

inline AffineD compose(const AffineD& parent, const AffineD& local) {
    return {parent.m * local.m, parent.m * local.t + parent.t};
}

// The three vertices at `shell` along the joint's axes, in object space.
inline void joint_vertices(const AffineD& model, double shell, glm::dvec3* out) {
    for (int a = 0; a < 3; ++a) out[a] = model.t + model.m[a] * shell;
}

// The largest of the three vertices' displacements (∞ where one is not finite).
inline double vertex_error(const glm::dvec3* reference, const glm::dvec3* candidate) {
    double e = 0;
    for (int a = 0; a < 3; ++a) {
        const glm::dvec3 d = candidate[a] - reference[a];
        const double l = std::sqrt(glm::dot(d, d));
        if (!std::isfinite(l)) return std::numeric_limits<double>::infinity();
        e = std::max(e, l);
    }
    return e;
}

}  // namespace quatvk::detail
