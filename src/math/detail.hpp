// Private helpers shared by the src/math translation units (not part of the public API).
#pragma once

#include <quatvk/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace quatvk::detail {

// Explicit instantiation helper: every public template exists for float and double.
#define QUATVK_INSTANTIATE_FLOAT_DOUBLE(MACRO) \
    MACRO(float)                               \
    MACRO(double)

template <class T> bool finite3(const Vec3<T>& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

template <class T> bool finite_mat(const Mat3<T>& m) {
    return finite3(m[0]) && finite3(m[1]) && finite3(m[2]);
}

// Throws InvalidInput "<what> is not finite" for NaN/Inf.
template <class T> void require_finite(T value, const char* what) {
    if (!std::isfinite(value)) throw InvalidInput(std::string(what) + " is not finite (NaN or infinity)");
}
template <class T> void require_finite(const Vec3<T>& v, const char* what) {
    if (!finite3(v)) throw InvalidInput(std::string(what) + " is not finite (NaN or infinity)");
}
template <class T> void require_finite(const Mat3<T>& m, const char* what) {
    if (!finite_mat(m)) throw InvalidInput(std::string(what) + " is not finite (NaN or infinity)");
}

// |v| scaled by the largest component first, so tiny or huge vectors neither underflow nor overflow.
template <class T> T scaled_length(const Vec3<T>& v) {
    const T m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (m == T(0)) return T(0);
    const Vec3<T> s = v / m;
    return m * std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
}

// v / |v|, or InvalidInput "<what> is zero" / "... is not finite". The one place where
// "normalize or throw" is decided for vectors (quaternions use quatvk::normalized).
template <class T> Vec3<T> unit_or_throw(const Vec3<T>& v, const char* what) {
    require_finite(v, what);
    const T len = scaled_length(v);
    if (!(len >= std::numeric_limits<T>::min())) throw InvalidInput(std::string(what) + " is zero");
    return v / len;
}

// Row r, column c of a GLM (column-major) matrix, as written on paper.
template <class T> T& at(Mat3<T>& m, int r, int c) { return m[c][r]; }
template <class T> T at(const Mat3<T>& m, int r, int c) { return m[c][r]; }

// Maps atan2's −π to π so angles lie in (−π, π].
template <class T> T wrap_pi(T a) {
    const T pi = T(3.14159265358979323846);
    return a <= -pi ? a + T(2) * pi : (a > pi ? a - T(2) * pi : a);
}

// Rot(axis e_k, angle) for k = 0, 1, 2.
template <class T> Mat3<T> basis_rotation(int k, T angle) {
    const T c = std::cos(angle), s = std::sin(angle);
    Mat3<T> m(T(1));
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    at(m, i, i) = c;
    at(m, i, j) = -s;
    at(m, j, i) = s;
    at(m, j, j) = c;
    return m;
}

}  // namespace quatvk::detail
