// Rotation matrices: the SO(3) check of the notes, projection onto SO(3), Rodrigues, rigid transforms.
#include "math/detail.hpp"

#include <cstdio>

namespace quatvk {

namespace {
std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.8g", v);
    return buf;
}
}  // namespace

std::string RotationDefect::describe() const {
    switch (kind) {
    case Kind::not_finite: return "an entry is not finite (NaN or infinity)";
    case Kind::column_not_unit: return "column " + std::to_string(index) + " has norm " + num(value) + " (should be 1)";
    case Kind::row_not_unit: return "row " + std::to_string(index) + " has norm " + num(value) + " (should be 1)";
    case Kind::columns_not_orthogonal:
        return "columns " + std::to_string(index) + " and " + std::to_string(other) + " are not orthogonal (dot " +
               num(value) + ", should be 0)";
    case Kind::rows_not_orthogonal:
        return "rows " + std::to_string(index) + " and " + std::to_string(other) + " are not orthogonal (dot " +
               num(value) + ", should be 0)";
    case Kind::mirror: return "determinant is " + num(value) + ": a mirror (reflection), not a rotation";
    case Kind::determinant_not_one: return "determinant is " + num(value) + " (should be 1)";
    }
    return "unknown defect";
}

template <class T> RotationCheck check_rotation(const Mat3<T>& m, T tol) {
    using K = RotationDefect::Kind;
    if (!(tol >= T(0)) || !std::isfinite(tol)) throw InvalidInput("rotation check tolerance must be a finite number >= 0");
    RotationCheck out;
    if (!detail::finite_mat(m)) {
        out.defects.push_back({K::not_finite});
        return out;
    }
    // Measured in double so a float matrix is judged by its own error, not by the check's rounding.
    const Mat3<double> d(m);
    const Mat3<double> t = glm::transpose(d);  // t[i] is row i
    auto unit = [&](const Mat3<double>& vecs, K kind) {
        for (int i = 0; i < 3; ++i) {
            const double n = glm::length(vecs[i]);
            if (std::abs(n - 1.0) > double(tol)) out.defects.push_back({kind, i, -1, n});
        }
    };
    auto orthogonal = [&](const Mat3<double>& vecs, K kind) {
        for (int i = 0; i < 3; ++i)
            for (int j = i + 1; j < 3; ++j) {
                const double p = glm::dot(vecs[i], vecs[j]);
                if (std::abs(p) > double(tol)) out.defects.push_back({kind, i, j, p});
            }
    };
    unit(d, K::column_not_unit);
    unit(t, K::row_not_unit);
    orthogonal(d, K::columns_not_orthogonal);
    orthogonal(t, K::rows_not_orthogonal);
    const double det = glm::determinant(d);
    if (det < 0.0)
        out.defects.push_back({K::mirror, -1, -1, det});  // never a rotation, whatever the tolerance
    else if (std::abs(det - 1.0) > double(tol))
        out.defects.push_back({K::determinant_not_one, -1, -1, det});
    return out;
}

template <class T> Mat3<T> project_to_rotation(const Mat3<T>& m) {
    detail::require_finite(m, "matrix");
    // Work in double for both types: the iteration then converges far below float rounding.
    Mat3<double> r(m);
    const double scale = std::sqrt(glm::dot(r[0], r[0]) + glm::dot(r[1], r[1]) + glm::dot(r[2], r[2])) / std::sqrt(3.0);
    if (!(scale > 0.0)) throw InvalidInput("matrix is zero, not near a rotation");
    r /= scale;  // det is now relative: ±1 for a scaled rotation, ≈ 0 for a singular matrix
    const double det = glm::determinant(r);
    if (std::abs(det) < 1e-9) throw InvalidInput("matrix is singular (determinant " + num(det * scale * scale * scale) + "), not near a rotation");
    if (det < 0.0) throw InvalidInput("matrix is a mirror (determinant " + num(det * scale * scale * scale) + " < 0), not near a rotation");
    // Newton iteration for the polar factor, R ← (R + R⁻ᵀ)/2: converges quadratically to the
    // orthogonal factor, which has det +1 because det stays positive along the way.
    auto step = [](const Mat3<double>& x) { return 0.5 * (x + glm::transpose(glm::inverse(x))); };
    for (int iter = 0; iter < 100; ++iter) {
        const Mat3<double> next = step(r);
        const Mat3<double> diff = next - r;
        const double change = std::sqrt(glm::dot(diff[0], diff[0]) + glm::dot(diff[1], diff[1]) + glm::dot(diff[2], diff[2]));
        r = next;
        // A change of 1e-10 means an error of about that; one more quadratic step reaches rounding.
        if (change < 1e-10) return Mat3<T>(step(r));
    }
    // Quadratic convergence makes this unreachable for any finite, non-singular input.
    throw Error("project_to_rotation did not converge");
}

template <class T> Mat3<T> axis_rotation_matrix(const Vec3<T>& axis, T angle) {
    detail::require_finite(angle, "rotation angle");
    const Vec3<T> u = detail::unit_or_throw(axis, "rotation axis");
    // Rodrigues' formula as in the notes: R = cos θ·I + (1 − cos θ)·u uᵀ + sin θ·[u]×.
    const T c = std::cos(angle), s = std::sin(angle), k = T(1) - c;
    Mat3<T> r;
    detail::at(r, 0, 0) = c + u.x * u.x * k;
    detail::at(r, 0, 1) = u.x * u.y * k - u.z * s;
    detail::at(r, 0, 2) = u.x * u.z * k + u.y * s;
    detail::at(r, 1, 0) = u.y * u.x * k + u.z * s;
    detail::at(r, 1, 1) = c + u.y * u.y * k;
    detail::at(r, 1, 2) = u.y * u.z * k - u.x * s;
    detail::at(r, 2, 0) = u.z * u.x * k - u.y * s;
    detail::at(r, 2, 1) = u.z * u.y * k + u.x * s;
    detail::at(r, 2, 2) = c + u.z * u.z * k;
    return r;
}

template <class T> Mat3<T> rotation_x(T angle) { return detail::basis_rotation(0, angle); }
template <class T> Mat3<T> rotation_y(T angle) { return detail::basis_rotation(1, angle); }
template <class T> Mat3<T> rotation_z(T angle) { return detail::basis_rotation(2, angle); }

template <class T> RigidTransform<T> compose(const RigidTransform<T>& a, const RigidTransform<T>& b) {
    // [Ra Ta][Rb Tb] = [Ra·Rb  Ra·Tb + Ta]
    return {a.rotation * b.rotation, a.rotation * b.translation + a.translation};
}

template <class T> RigidTransform<T> inverse(const RigidTransform<T>& a) {
    const Mat3<T> rt = glm::transpose(a.rotation);  // R⁻¹ = Rᵀ for a rotation
    return {rt, -(rt * a.translation)};
}

template <class T> Vec3<T> apply(const RigidTransform<T>& a, const Vec3<T>& p) {
    return a.rotation * p + a.translation;
}

template <class T> Mat4<T> to_mat4(const RigidTransform<T>& a) {
    Mat4<T> m(a.rotation);  // upper 3×3 = R, rest identity
    m[3] = glm::vec<4, T, glm::defaultp>(a.translation, T(1));
    return m;
}

#define QUATVK_INST(T)                                                                            \
    template RotationCheck check_rotation<T>(const Mat3<T>&, T);                                  \
    template Mat3<T> project_to_rotation<T>(const Mat3<T>&);                                      \
    template Mat3<T> axis_rotation_matrix<T>(const Vec3<T>&, T);                                  \
    template Mat3<T> rotation_x<T>(T);                                                            \
    template Mat3<T> rotation_y<T>(T);                                                            \
    template Mat3<T> rotation_z<T>(T);                                                            \
    template RigidTransform<T> compose<T>(const RigidTransform<T>&, const RigidTransform<T>&);    \
    template RigidTransform<T> inverse<T>(const RigidTransform<T>&);                              \
    template Vec3<T> apply<T>(const RigidTransform<T>&, const Vec3<T>&);                          \
    template Mat4<T> to_mat4<T>(const RigidTransform<T>&);
QUATVK_INSTANTIATE_FLOAT_DOUBLE(QUATVK_INST)
#undef QUATVK_INST

}  // namespace quatvk
