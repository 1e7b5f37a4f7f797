// Shared helpers of the math tests: a deterministic random-rotation source and error measures.
#pragma once

#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace quatvk::test {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Every random test uses this seed (std::mt19937_64's output is fixed by the standard, and the
// mapping to [0,1) and to rotations below is ours, so the samples are the same everywhere).
constexpr std::uint64_t kSeed = 20261213;

class Rng {
public:
    explicit Rng(std::uint64_t seed = kSeed) : gen_(seed) {}
    double uniform() { return double(gen_() >> 11) * 0x1p-53; }  // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Uniformly distributed rotation (Shoemake, "Uniform random rotations", Graphics Gems III).
    Quat<double> rotation() {
        const double u1 = uniform(), u2 = uniform(), u3 = uniform();
        const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
        return Quat<double>(b * std::cos(2 * kPi * u3), a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2),
                            b * std::sin(2 * kPi * u3));
    }
    Vec3<double> unit_vector() {
        const double z = uniform(-1, 1), phi = uniform(0, 2 * kPi), r = std::sqrt(1 - z * z);
        return {r * std::cos(phi), r * std::sin(phi), z};
    }

private:
    std::mt19937_64 gen_;
};

template <class T> double max_abs_diff(const Mat3<T>& a, const Mat3<double>& b) {
    double m = 0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) m = std::max(m, std::abs(double(a[c][r]) - b[c][r]));
    return m;
}
template <class T> double max_abs_diff(const Vec3<T>& a, const Vec3<double>& b) {
    return std::max({std::abs(double(a.x) - b.x), std::abs(double(a.y) - b.y), std::abs(double(a.z) - b.z)});
}
// Rotation angle between two quaternions, measured in double (sign-blind).
template <class T> double angle_err(const Quat<T>& a, const Quat<double>& b) {
    return angle_between(Quat<double>(a), b);
}
// Component distance up to the sign of q (q and −q are the same rotation).
template <class T> double quat_diff(const Quat<T>& a, const Quat<double>& b) {
    const Quat<double> d(a);
    double p = 0, m = 0;
    for (int i = 0; i < 4; ++i) {
        p = std::max(p, std::abs(d[i] - b[i]));
        m = std::max(m, std::abs(d[i] + b[i]));
    }
    return std::min(p, m);
}

// Checks a measured worst-case error against the tolerance stated in the test. With
// QUATVK_PRINT_ERRORS=1 in the environment, every measurement is printed (how the tolerances
// were chosen: measured worst case, then headroom).
inline void check_error(const char* what, double measured, double tol) {
    if (std::getenv("QUATVK_PRINT_ERRORS")) std::printf("measured %-60s %.3g (tol %.3g)\n", what, measured, tol);
    INFO(what << ": measured worst error " << measured << ", tolerance " << tol);
    CHECK(measured <= tol);
}

template <class T> Quat<T> qcast(const Quat<double>& q) { return Quat<T>(q); }
template <class T> Mat3<T> mcast(const Mat3<double>& m) { return Mat3<T>(m); }

}  // namespace quatvk::test
