// Euler angles: 12 axis sequences × intrinsic/extrinsic, to and from matrices and quaternions.
#include "math/detail.hpp"

namespace quatvk {

EulerSequence EulerSequence::parse(std::string_view text) {
    const std::string quoted = "Euler sequence '" + std::string(text) + "'";
    if (text.size() != 3) throw InvalidInput(quoted + " must be three letters from x, y, z (e.g. XYZ or zyx)");
    EulerSequence seq;
    int upper = 0;
    for (int n = 0; n < 3; ++n) {
        const char c = text[n];
        if (c >= 'X' && c <= 'Z') {
            seq.axes[n] = c - 'X';
            ++upper;
        } else if (c >= 'x' && c <= 'z') {
            seq.axes[n] = c - 'x';
        } else {
            throw InvalidInput(quoted + ": '" + std::string(1, c) + "' is not an axis (x, y or z)");
        }
    }
    if (upper != 0 && upper != 3)
        throw InvalidInput(quoted + " mixes upper case (intrinsic) and lower case (extrinsic) letters");
    // A repeated neighbour collapses into one rotation: two angles instead of three degrees of freedom.
    for (int n = 0; n < 2; ++n)
        if (seq.axes[n] == seq.axes[n + 1])
            throw InvalidInput(quoted + " repeats axis " + std::string(1, text[n]) + " in neighbouring positions");
    seq.intrinsic = upper == 3;
    return seq;
}

std::string EulerSequence::name() const {
    std::string s;
    for (int a : axes) s += static_cast<char>((intrinsic ? 'X' : 'x') + a);
    return s;
}

std::vector<EulerSequence> EulerSequence::all() {
    std::vector<EulerSequence> out;
    for (bool intrinsic : {true, false})
        for (const char* name : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"}) {
            EulerSequence s = parse(name);
            s.intrinsic = intrinsic;
            out.push_back(s);
        }
    return out;
}

namespace {

// Extrinsic "abc" by (α, β, γ) is Rot(c,γ)·Rot(b,β)·Rot(a,α) = intrinsic "CBA" by (γ, β, α):
// everything below works on the intrinsic product Rot(a0,·)·Rot(a1,·)·Rot(a2,·).
std::array<int, 3> product_axes(const EulerSequence& seq) {
    return seq.intrinsic ? seq.axes : std::array<int, 3>{seq.axes[2], seq.axes[1], seq.axes[0]};
}
template <class T> Vec3<T> product_angles(const EulerSequence& seq, const Vec3<T>& angles) {
    return seq.intrinsic ? angles : Vec3<T>(angles.z, angles.y, angles.x);
}

// Decomposes R = Rot(i,a)·Rot(j,b)·Rot(third,c). At gimbal lock only a ± c is determined; then
// `zero_last` chooses whether c (true) or a (false) is set to 0.
// a comes from entries scaled by cos b (sin b for proper sequences), so near the lock it is
// ill-conditioned; c is therefore taken from Rot(i,−a)·R, whose entries are O(1): c absorbs a's
// error and the decomposition still reproduces R to rounding (the peel-off of Shoemake/Eigen).
template <class T> EulerAngles<T> decompose_intrinsic(std::array<int, 3> ax, const Mat3<T>& r, T lock_tol,
                                                      bool zero_last) {
    using detail::at;
    const int i = ax[0], j = ax[1];
    const int k = 3 - i - j;                        // the axis not among i, j
    const T s = (j == (i + 1) % 3) ? T(1) : T(-1);  // +1 when (i, j, k) is a cyclic permutation
    const bool proper = ax[2] == i;
    EulerAngles<T> out;
    T a, b;
    if (!proper) {
        // Tait–Bryan: R(i,k) = s·sin b; cos b from the rest of row i (better than asin near ±π/2).
        const T cb = std::hypot(at(r, i, i), at(r, i, j));
        b = std::atan2(s * at(r, i, k), cb);
        out.gimbal_locked = !(cb > lock_tol);
        a = std::atan2(-s * at(r, j, k), at(r, k, k));
    } else {
        // Proper Euler: R(i,i) = cos b, b ∈ [0, π]; sin b from the rest of row i.
        const T sb = std::hypot(at(r, i, j), at(r, i, k));
        b = std::atan2(sb, at(r, i, i));
        out.gimbal_locked = !(sb > lock_tol);
        a = std::atan2(at(r, j, i), -s * at(r, k, i));
    }
    if (out.gimbal_locked) {
        // R = Rot(i,a)·Rot(j,b) when c = 0: column j of R is Rot(i,a)·e_j (either type).
        // Otherwise a = 0 and R = Rot(j,b)·Rot(third,c), solved below.
        a = zero_last ? std::atan2(s * at(r, k, j), at(r, j, j)) : T(0);
    }
    T c = T(0);
    if (!(out.gimbal_locked && zero_last)) {
        // n = Rot(i,−a)·R = Rot(j,b)·Rot(third,c); row j of n is row j of Rot(third,c).
        const Mat3<T> n = detail::basis_rotation(i, -a) * r;
        c = proper ? std::atan2(-s * at(n, j, k), at(n, j, j)) : std::atan2(s * at(n, j, i), at(n, j, j));
    }
    out.angles = Vec3<T>(detail::wrap_pi(a), b, detail::wrap_pi(c));
    return out;
}

}  // namespace

template <class T> Mat3<T> matrix_from_euler(const EulerSequence& seq, const Vec3<T>& angles) {
    detail::require_finite(angles, "Euler angles");
    const std::array<int, 3> ax = product_axes(seq);
    const Vec3<T> a = product_angles(seq, angles);
    return detail::basis_rotation(ax[0], a.x) * detail::basis_rotation(ax[1], a.y) *
           detail::basis_rotation(ax[2], a.z);
}

template <class T> Quat<T> quat_from_euler(const EulerSequence& seq, const Vec3<T>& angles) {
    detail::require_finite(angles, "Euler angles");
    const std::array<int, 3> ax = product_axes(seq);
    const Vec3<T> a = product_angles(seq, angles);
    auto basis = [](int axis, T angle) {
        Vec3<T> e(T(0));
        e[axis] = T(1);
        return quat_from_axis_angle(e, angle);
    };
    return hamilton(hamilton(basis(ax[0], a.x), basis(ax[1], a.y)), basis(ax[2], a.z));
}

template <class T> EulerAngles<T> euler_from_matrix(const EulerSequence& seq, const Mat3<T>& m, T lock_tol) {
    detail::require_finite(m, "matrix");
    if (!(lock_tol >= T(0)) || !std::isfinite(lock_tol)) throw InvalidInput("gimbal-lock tolerance must be a finite number >= 0");
    // The extrinsic sequence's third angle is the first factor of the product.
    EulerAngles<T> e = decompose_intrinsic(product_axes(seq), m, lock_tol, seq.intrinsic);
    e.angles = product_angles(seq, e.angles);
    return e;
}

template <class T> EulerAngles<T> euler_from_quat(const EulerSequence& seq, const Quat<T>& q, T lock_tol) {
    return euler_from_matrix(seq, matrix_from_quat(q), lock_tol);
}

#define QUATVK_INST(T)                                                                           \
    template Mat3<T> matrix_from_euler<T>(const EulerSequence&, const Vec3<T>&);                 \
    template Quat<T> quat_from_euler<T>(const EulerSequence&, const Vec3<T>&);                   \
    template EulerAngles<T> euler_from_matrix<T>(const EulerSequence&, const Mat3<T>&, T);       \
    template EulerAngles<T> euler_from_quat<T>(const EulerSequence&, const Quat<T>&, T);
QUATVK_INSTANTIATE_FLOAT_DOUBLE(QUATVK_INST)
#undef QUATVK_INST

}  // namespace quatvk
