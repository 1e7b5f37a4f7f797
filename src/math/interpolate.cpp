// Interpolation of two rotations: the modes shared by the CPU library, the shaders and the CLI.
#include "math/detail.hpp"

namespace quatvk {

namespace {
struct ModeName {
    InterpMode mode;
    std::string_view name;
};
constexpr ModeName kModes[] = {
    {InterpMode::lerp, "lerp"},
    {InterpMode::nlerp, "nlerp"},
    {InterpMode::slerp, "slerp"},
    {InterpMode::matrix_lerp, "matrix-lerp"},
    {InterpMode::matrix_power, "matrix-power"},
    {InterpMode::euler_lerp, "euler-lerp"},
};

// Unit inputs, with q2 flipped onto q1's hemisphere: the shortest of the two arcs between the
// rotations (q and −q are the same rotation).
template <class T> std::pair<Quat<T>, Quat<T>> shortest_pair(const Quat<T>& q1, const Quat<T>& q2) {
    const Quat<T> a = normalized(q1);
    Quat<T> b = normalized(q2);
    if (dot(a, b) < T(0)) b = -b;
    return {a, b};
}
}  // namespace

std::string_view mode_name(InterpMode mode) {
    for (const ModeName& m : kModes)
        if (m.mode == mode) return m.name;
    return "unknown";
}

InterpMode parse_mode(std::string_view name) {
    std::string dashed(name);
    for (char& c : dashed)
        if (c == '_') c = '-';  // accept the enum spelling (matrix_lerp) too
    for (const ModeName& m : kModes)
        if (m.name == dashed) return m.mode;
    std::string known;
    for (const ModeName& m : kModes) known += (known.empty() ? "" : ", ") + std::string(m.name);
    throw InvalidInput("unknown interpolation mode '" + std::string(name) + "' (known: " + known + ")");
}

template <class T> Quat<T> lerp(const Quat<T>& q1, const Quat<T>& q2, T t) {
    detail::require_finite(t, "interpolation parameter t");
    if (!is_finite(q1) || !is_finite(q2)) throw InvalidInput("quaternion is not finite (NaN or infinity)");
    return (T(1) - t) * q1 + t * q2;  // deliberately raw: no normalization, no shortest path
}

template <class T> Quat<T> nlerp(const Quat<T>& q1, const Quat<T>& q2, T t) {
    detail::require_finite(t, "interpolation parameter t");
    const auto [a, b] = shortest_pair(q1, q2);
    return normalized((T(1) - t) * a + t * b);
}

template <class T> Quat<T> slerp(const Quat<T>& q1, const Quat<T>& q2, T t) {
    detail::require_finite(t, "interpolation parameter t");
    const auto [a, b] = shortest_pair(q1, q2);
    // Arc Ω on S³ (cos Ω = a·b) from atan2 of chord lengths: accurate near 0, where acos is not.
    const T omega = T(2) * std::atan2(norm(a - b), norm(a + b));
    // Below 1e-5 rad nlerp differs from slerp by O(Ω³) < 1e-16: use it and avoid 0/0.
    if (omega < T(1e-5)) return normalized((T(1) - t) * a + t * b);
    const T s = std::sin(omega);
    const T wa = std::sin((T(1) - t) * omega) / s, wb = std::sin(t * omega) / s;
    return normalized(wa * a + wb * b);  // normalizing only removes rounding drift
}

template <class T> Mat3<T> matrix_lerp(const Mat3<T>& r1, const Mat3<T>& r2, T t) {
    detail::require_finite(t, "interpolation parameter t");
    detail::require_finite(r1, "matrix");
    detail::require_finite(r2, "matrix");
    return (T(1) - t) * r1 + t * r2;  // deliberately raw: shows that the object shrinks
}

template <class T> Mat3<T> matrix_power(const Mat3<T>& r1, const Mat3<T>& r2, T t) {
    detail::require_finite(t, "interpolation parameter t");
    // R1⁻¹ = R1ᵀ only holds for rotations, so non-rotations are refused rather than silently bent.
    const T tol = T(8) * std::sqrt(std::numeric_limits<T>::epsilon());
    for (const Mat3<T>* r : {&r1, &r2}) {
        const RotationCheck c = check_rotation(*r, tol);
        if (!c.is_rotation()) throw InvalidInput("matrix_power needs rotation matrices: " + c.defects.front().describe());
    }
    // (R1ᵀR2)^t = exp(t·log(R1ᵀR2)); the log goes through Shepperd and atan2, so it is stable
    // up to θ = π. Result: R1 · that, the matrix twin of slerp.
    const Vec3<T> a = rotvec_from_quat(quat_from_matrix(glm::transpose(r1) * r2));
    return r1 * matrix_from_quat(quat_from_rotvec(t * a));
}

template <class T> Vec3<T> euler_lerp(const Vec3<T>& e1, const Vec3<T>& e2, T t) {
    detail::require_finite(t, "interpolation parameter t");
    detail::require_finite(e1, "Euler angles");
    detail::require_finite(e2, "Euler angles");
    return (T(1) - t) * e1 + t * e2;
}

#define QUATVK_INST(T)                                                          \
    template Quat<T> lerp<T>(const Quat<T>&, const Quat<T>&, T);                \
    template Quat<T> nlerp<T>(const Quat<T>&, const Quat<T>&, T);               \
    template Quat<T> slerp<T>(const Quat<T>&, const Quat<T>&, T);               \
    template Mat3<T> matrix_lerp<T>(const Mat3<T>&, const Mat3<T>&, T);         \
    template Mat3<T> matrix_power<T>(const Mat3<T>&, const Mat3<T>&, T);        \
    template Vec3<T> euler_lerp<T>(const Vec3<T>&, const Vec3<T>&, T);
QUATVK_INSTANTIATE_FLOAT_DOUBLE(QUATVK_INST)
#undef QUATVK_INST

}  // namespace quatvk
