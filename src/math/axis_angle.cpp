// Angle-axis, the exponential/log map, and quaternion ↔ matrix conversion (Shepperd).
#include "math/detail.hpp"

namespace quatvk {

template <class T> Quat<T> quat_from_axis_angle(const Vec3<T>& axis, T angle) {
    detail::require_finite(angle, "rotation angle");
    const Vec3<T> k = detail::unit_or_throw(axis, "rotation axis");
    const T h = angle / T(2);  // half angle: q and −q cover the rotation twice
    const T s = std::sin(h);
    return Quat<T>(std::cos(h), s * k.x, s * k.y, s * k.z);
}

template <class T> AxisAngle<T> axis_angle_from_quat(const Quat<T>& q) {
    const Quat<T> u = canonical_sign(normalized(q));  // w ≥ 0 → angle in [0, π]
    const Vec3<T> v(u.x, u.y, u.z);
    const T s = detail::scaled_length(v);
    AxisAngle<T> out;
    if (s == T(0)) return out;  // identity: axis (1,0,0), angle 0
    out.axis = v / s;
    out.angle = T(2) * std::atan2(s, u.w);  // atan2, not acos: accurate near 0 and near π
    return out;
}

template <class T> Quat<T> quat_from_rotvec(const Vec3<T>& rotvec) {
    detail::require_finite(rotvec, "rotation vector");
    const T theta = detail::scaled_length(rotvec);
    // v = A · sin(θ/2)/θ; the ratio is 0/0 at θ = 0, so use its Taylor series for small θ
    // (truncation error θ⁶/645120 < 1e-17 below 0.01).
    T k;
    if (theta < T(1e-2)) {
        const T t2 = theta * theta;
        k = T(0.5) - t2 / T(48) + t2 * t2 / T(3840);
    } else {
        k = std::sin(theta / T(2)) / theta;
    }
    return Quat<T>(std::cos(theta / T(2)), k * rotvec.x, k * rotvec.y, k * rotvec.z);
}

template <class T> Vec3<T> rotvec_from_quat(const Quat<T>& q) {
    const Quat<T> u = canonical_sign(normalized(q));  // θ ∈ [0, π]
    const Vec3<T> v(u.x, u.y, u.z);
    const T s = detail::scaled_length(v);
    if (s == T(0)) return Vec3<T>(T(0));
    // θ = 2·atan2(|v|, w) keeps full relative accuracy near 0 (|v| ≈ θ/2) and near π (w ≈ 0).
    const T theta = T(2) * std::atan2(s, u.w);
    return v * (theta / s);
}

template <class T> Quat<T> quat_from_matrix(const Mat3<T>& m) {
    detail::require_finite(m, "matrix");
    using detail::at;
    const T r00 = at(m, 0, 0), r11 = at(m, 1, 1), r22 = at(m, 2, 2);
    const T tr = r00 + r11 + r22;
    // Shepperd: 4w² = 1+tr, 4x² = 1+r00−r11−r22, ...; take the square root of the largest
    // (at least 1/4 of the total, so never near 0) and get the others from off-diagonal sums.
    T w, x, y, z;
    if (tr >= r00 && tr >= r11 && tr >= r22) {
        const T f = T(2) * std::sqrt(std::max(T(1) + tr, T(0)));  // 4w
        w = f / T(4);
        x = (at(m, 2, 1) - at(m, 1, 2)) / f;
        y = (at(m, 0, 2) - at(m, 2, 0)) / f;
        z = (at(m, 1, 0) - at(m, 0, 1)) / f;
    } else if (r00 >= r11 && r00 >= r22) {
        const T f = T(2) * std::sqrt(std::max(T(1) + r00 - r11 - r22, T(0)));  // 4x
        x = f / T(4);
        w = (at(m, 2, 1) - at(m, 1, 2)) / f;
        y = (at(m, 0, 1) + at(m, 1, 0)) / f;
        z = (at(m, 0, 2) + at(m, 2, 0)) / f;
    } else if (r11 >= r22) {
        const T f = T(2) * std::sqrt(std::max(T(1) - r00 + r11 - r22, T(0)));  // 4y
        y = f / T(4);
        w = (at(m, 0, 2) - at(m, 2, 0)) / f;
        x = (at(m, 0, 1) + at(m, 1, 0)) / f;
        z = (at(m, 1, 2) + at(m, 2, 1)) / f;
    } else {
        const T f = T(2) * std::sqrt(std::max(T(1) - r00 - r11 + r22, T(0)));  // 4z
        z = f / T(4);
        w = (at(m, 1, 0) - at(m, 0, 1)) / f;
        x = (at(m, 0, 2) + at(m, 2, 0)) / f;
        y = (at(m, 1, 2) + at(m, 2, 1)) / f;
    }
    // normalized() also rejects a matrix so far from a rotation that the result is zero.
    return canonical_sign(normalized(Quat<T>(w, x, y, z)));
}

template <class T> Mat3<T> matrix_from_quat(const Quat<T>& q) {
    const Quat<T> u = normalized(q);
    const T x = u.x, y = u.y, z = u.z, w = u.w;
    Mat3<T> m;
    using detail::at;
    at(m, 0, 0) = T(1) - T(2) * (y * y + z * z);
    at(m, 0, 1) = T(2) * (x * y - w * z);
    at(m, 0, 2) = T(2) * (x * z + w * y);
    at(m, 1, 0) = T(2) * (x * y + w * z);
    at(m, 1, 1) = T(1) - T(2) * (x * x + z * z);
    at(m, 1, 2) = T(2) * (y * z - w * x);
    at(m, 2, 0) = T(2) * (x * z - w * y);
    at(m, 2, 1) = T(2) * (y * z + w * x);
    at(m, 2, 2) = T(1) - T(2) * (x * x + y * y);
    return m;
}

#define QUATVK_INST(T)                                                    \
    template Quat<T> quat_from_axis_angle<T>(const Vec3<T>&, T);          \
    template AxisAngle<T> axis_angle_from_quat<T>(const Quat<T>&);        \
    template Quat<T> quat_from_rotvec<T>(const Vec3<T>&);                 \
    template Vec3<T> rotvec_from_quat<T>(const Quat<T>&);                 \
    template Quat<T> quat_from_matrix<T>(const Mat3<T>&);                 \
    template Mat3<T> matrix_from_quat<T>(const Quat<T>&);
QUATVK_INSTANTIATE_FLOAT_DOUBLE(QUATVK_INST)
#undef QUATVK_INST

}  // namespace quatvk
