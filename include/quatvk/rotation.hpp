// quatvk CPU rotation library: the reference path every GPU result is compared against.
//
// Conventions (also in docs/conventions.md):
//  - quaternions are glm::qua<T>, stored x,y,z,w in memory (GLM and glTF order); Hamilton product
//    (i·j = k), right-handed, active rotations; a unit quaternion q rotates a point p as q⊗(0,p)⊗q̄.
//  - matrices act on column vectors: P_w = M · P_obj. glm::mat3 is column-major: m[c][r].
//  - angles in radians.
//  - Euler sequences are three letters: uppercase = intrinsic (about the moving axes, "XYZ" =
//    Rot(x,a)·Rot(y,b)·Rot(z,c)), lowercase = extrinsic (about the fixed axes, "xyz" = first x by a,
//    then y by b, then z by c, i.e. Rot(z,c)·Rot(y,b)·Rot(x,a)).
// Every function is available for float and double (explicit instantiations in src/math/).
// Threading: every function is pure (no global state): call them from any number of threads.

#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace quatvk {

template <class T> using Quat = glm::qua<T, glm::defaultp>;
template <class T> using Vec3 = glm::vec<3, T, glm::defaultp>;
template <class T> using Mat3 = glm::mat<3, 3, T, glm::defaultp>;
template <class T> using Mat4 = glm::mat<4, 4, T, glm::defaultp>;

// `text` as one printable line: bytes that are not printable UTF-8 (control characters, stray
// or overlong bytes, e.g. from a hostile file quoted in a message) become \xNN, line breaks
// spaces, and text longer than 400 characters is cut at a character boundary with "...".
std::string printable_line(std::string_view text);

// Base of every error quatvk throws; what() is one line that names the problem, made printable
// by the constructor (printable_line), whatever bytes of a file the message quotes.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& what) : std::runtime_error(printable_line(what)) {}
    explicit Error(const char* what) : Error(std::string(what)) {}
};
// The caller passed something that is not a valid input (zero quaternion, NaN, bad sequence, ...).
class InvalidInput : public Error {
public:
    using Error::Error;
};

// ---------------------------------------------------------------------------------------------
// Quaternions
// ---------------------------------------------------------------------------------------------
template <class T> Quat<T> make_quat(T x, T y, T z, T w);          // from storage order x,y,z,w
template <class T> Quat<T> hamilton(const Quat<T>& a, const Quat<T>& b);  // a ⊗ b
template <class T> Quat<T> conjugate(const Quat<T>& q);
template <class T> T norm(const Quat<T>& q);
template <class T> T dot(const Quat<T>& a, const Quat<T>& b);
template <class T> bool is_finite(const Quat<T>& q);
// q / |q|. Throws InvalidInput for a zero (|q| < tiny) or non-finite quaternion.
template <class T> Quat<T> normalized(const Quat<T>& q);
// q̄ / |q|². Throws InvalidInput for zero or non-finite q.
template <class T> Quat<T> inverse(const Quat<T>& q);
// Rotates p by unit q: the sandwich q ⊗ (0,p) ⊗ q̄ (reference) and the cheaper
// p + 2w(v×p) + 2v×(v×p) (what the shaders use). They agree to rounding.
template <class T> Vec3<T> rotate_sandwich(const Quat<T>& q, const Vec3<T>& p);
template <class T> Vec3<T> rotate(const Quat<T>& q, const Vec3<T>& p);
// Angle in [0, π] of the rotation that takes a to b, treating q and −q as the same rotation.
// After aligning signs, Ω = 2·atan2(|a−b|, |a+b|) is the arc between them on the unit sphere
// (cos Ω = a·b) and the rotation angle is 2Ω: accurate near 0, unlike 2·acos(|a·b|).
// Inputs are normalized first; throws InvalidInput for zero or non-finite inputs.
template <class T> T angle_between(const Quat<T>& a, const Quat<T>& b);
// Angle in [0, π] between two directions (normals, tangents): 2·atan2(|â−b̂|, |â+b̂|) of the
// normalized vectors, accurate near 0 and near π. Throws InvalidInput for zero or non-finite inputs.
template <class T> T angle_between_directions(const Vec3<T>& a, const Vec3<T>& b);
// Returns q or −q, whichever has w ≥ 0 (for printing; same rotation).
template <class T> Quat<T> canonical_sign(const Quat<T>& q);

// ---------------------------------------------------------------------------------------------
// Rotation matrices and rigid transforms
// ---------------------------------------------------------------------------------------------
struct RotationDefect {
    enum class Kind {
        not_finite,          // an entry is NaN or infinite
        column_not_unit,     // | column i | ≠ 1   (index = i, value = |col i|)
        row_not_unit,        // | row i | ≠ 1      (index = i, value = |row i|)
        columns_not_orthogonal,  // col i · col j ≠ 0 (index = i, other = j, value = dot)
        rows_not_orthogonal,     // row i · row j ≠ 0
        mirror,              // det < 0: a reflection, not a rotation (value = det)
        determinant_not_one  // det ≠ 1 beyond tolerance, but > 0 (value = det)
    };
    Kind kind;
    int index = -1;
    int other = -1;
    double value = 0;
    std::string describe() const;  // e.g. "column 0 has norm 1.7320508 (should be 1)"
};
struct RotationCheck {
    std::vector<RotationDefect> defects;
    bool is_rotation() const { return defects.empty(); }
};
// Checks the 6 constraints and det = +1 of the notes, each within tol (measured in double), and
// lists every failed one; det < 0 is always a mirror. Throws InvalidInput for tol < 0 or NaN.
template <class T> RotationCheck check_rotation(const Mat3<T>& m, T tol);
// Nearest rotation (polar decomposition) of a matrix that is nearly a rotation.
// Throws InvalidInput if m is singular, a mirror (det ≤ 0) or not finite.
template <class T> Mat3<T> project_to_rotation(const Mat3<T>& m);
// Rot(axis, angle), axis of any nonzero length (normalized here).
template <class T> Mat3<T> axis_rotation_matrix(const Vec3<T>& axis, T angle);  // Rodrigues
template <class T> Mat3<T> rotation_x(T angle);
template <class T> Mat3<T> rotation_y(T angle);
template <class T> Mat3<T> rotation_z(T angle);

// A 3×4 affine matrix [R·S | T] as three rows of four (rows[r][c] = m_rc), the layout the shaders
// write (batch to-matrix, model and skinning matrices): the one matrix type of the GPU results.
struct Mat3x4 {
    glm::vec4 rows[3] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
};
static_assert(sizeof(Mat3x4) == 48);

// [R T; 0 1] for rigid motion: P_w = R · P_obj + T.
template <class T> struct RigidTransform {
    Mat3<T> rotation{T(1)};
    Vec3<T> translation{T(0)};
};
template <class T> RigidTransform<T> compose(const RigidTransform<T>& a, const RigidTransform<T>& b);  // a·b
template <class T> RigidTransform<T> inverse(const RigidTransform<T>& a);  // [Rᵀ −RᵀT]
template <class T> Vec3<T> apply(const RigidTransform<T>& a, const Vec3<T>& p);
template <class T> Mat4<T> to_mat4(const RigidTransform<T>& a);

// ---------------------------------------------------------------------------------------------
// Angle-axis and rotation vector (exponential map A = θ·u)
// ---------------------------------------------------------------------------------------------
template <class T> struct AxisAngle {
    Vec3<T> axis{T(1), T(0), T(0)};  // unit length
    T angle = 0;                     // radians, in [0, π] when produced by this library
};
// Rot(K, θ) = (cos θ/2, sin θ/2 · K̂). Throws InvalidInput for a zero or non-finite axis.
template <class T> Quat<T> quat_from_axis_angle(const Vec3<T>& axis, T angle);
// Angle in [0, π]; for the identity the axis is (1,0,0) and the angle 0.
template <class T> AxisAngle<T> axis_angle_from_quat(const Quat<T>& q);
// exp map: A = θ·u ↦ q; accurate as θ → 0 (series for sin(θ/2)/θ).
template <class T> Quat<T> quat_from_rotvec(const Vec3<T>& rotvec);
// log map: q ↦ θ·u with θ ∈ [0, π]; accurate near 0 and near π (atan2, not acos).
template <class T> Vec3<T> rotvec_from_quat(const Quat<T>& q);

// ---------------------------------------------------------------------------------------------
// Conversions
// ---------------------------------------------------------------------------------------------
// Shepperd's method: picks the largest of w², x², y², z² so it is stable for every rotation.
// Expects a rotation matrix (use project_to_rotation first for a noisy one). Result has w ≥ 0.
template <class T> Quat<T> quat_from_matrix(const Mat3<T>& m);
template <class T> Mat3<T> matrix_from_quat(const Quat<T>& q);  // q normalized first

// ---------------------------------------------------------------------------------------------
// Euler angles: 12 axis sequences × intrinsic/extrinsic = 24 conventions
// ---------------------------------------------------------------------------------------------
struct EulerSequence {
    std::array<int, 3> axes{0, 1, 2};  // 0 = x, 1 = y, 2 = z, in the order written
    bool intrinsic = true;             // uppercase letters
    // Parses "XYZ", "zyx", "XYX", ...: three letters of one case, neighbours distinct.
    // Throws InvalidInput naming the problem ("XXY": repeated neighbouring axis, "XyZ": mixed case).
    static EulerSequence parse(std::string_view text);
    std::string name() const;          // back to the three letters
    bool is_proper() const { return axes[0] == axes[2]; }  // XYX-type (proper Euler) vs Tait–Bryan
    static std::vector<EulerSequence> all();  // the 24 conventions
};
template <class T> struct EulerAngles {
    Vec3<T> angles{T(0)};        // in the order of the sequence's letters
    bool gimbal_locked = false;  // the middle angle made the first and third axes coincide
};
template <class T> Mat3<T> matrix_from_euler(const EulerSequence& seq, const Vec3<T>& angles);
template <class T> Quat<T> quat_from_euler(const EulerSequence& seq, const Vec3<T>& angles);
// A decomposition with matrix_from_euler(seq, result.angles) == m. First and third angles in
// (−π, π]; middle in [−π/2, π/2] (Tait–Bryan) or [0, π] (proper). At gimbal lock (within
// lock_tol of the singular middle angle) the third angle is 0 and gimbal_locked is set.
template <class T> EulerAngles<T> euler_from_matrix(const EulerSequence& seq, const Mat3<T>& m,
                                                    T lock_tol = T(1e-6));
template <class T> EulerAngles<T> euler_from_quat(const EulerSequence& seq, const Quat<T>& q,
                                                  T lock_tol = T(1e-6));

// ---------------------------------------------------------------------------------------------
// Interpolation of two rotations at t. The mode names are shared by the CPU library, the
// shaders and the command line.
// ---------------------------------------------------------------------------------------------
enum class InterpMode {
    lerp,          // (1−t)·q1 + t·q2, raw components: not unit length, not a rotation in general
    nlerp,         // lerp on the shortest path, normalized
    slerp,         // shortest-path spherical interpolation, constant angular speed
    matrix_lerp,   // (1−t)·R1 + t·R2: not a rotation (the object shrinks)
    matrix_power,  // R1 · (R1⁻¹ R2)^t: the rotation-matrix twin of slerp (same result)
    euler_lerp     // component-wise lerp of Euler angles in a given sequence
};
std::string_view mode_name(InterpMode mode);
// Names as printed by mode_name ("matrix-lerp"); the enum spelling ("matrix_lerp") is accepted too.
// Throws InvalidInput listing the known names.
InterpMode parse_mode(std::string_view name);

template <class T> Quat<T> lerp(const Quat<T>& q1, const Quat<T>& q2, T t);
template <class T> Quat<T> nlerp(const Quat<T>& q1, const Quat<T>& q2, T t);
// If q1·q2 < 0, −q2 is used (shortest path). Near-parallel inputs fall back to nlerp.
// Inputs are normalized first; throws InvalidInput for zero or non-finite inputs. Any t works
// (extrapolates outside [0,1]).
template <class T> Quat<T> slerp(const Quat<T>& q1, const Quat<T>& q2, T t);
template <class T> Mat3<T> matrix_lerp(const Mat3<T>& r1, const Mat3<T>& r2, T t);
template <class T> Mat3<T> matrix_power(const Mat3<T>& r1, const Mat3<T>& r2, T t);
template <class T> Vec3<T> euler_lerp(const Vec3<T>& e1, const Vec3<T>& e2, T t);

}  // namespace quatvk
