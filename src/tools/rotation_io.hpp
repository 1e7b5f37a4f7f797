// Rotations as the math commands (convert, check, interp, plot, tour) read and print them: the
// representations and their numbers, the JSON of float results, and the interpolation of one
// rotation into another in every mode. All in double on the CPU library; numbers are printed so
// they round-trip in float.
#pragma once

#include "tools/commands.hpp"

#include <quatvk/rotation.hpp>

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace quatvk::tools::rotation_io {

using Q = Quat<double>;
using V = Vec3<double>;
using M = Mat3<double>;
// JSON whose numbers are floats, so dump() prints the shortest text that reads back as the float.
using FJson = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t, std::uint64_t, float>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegree = kPi / 180.0;
// Hand-typed matrices carry about four digits; within this they are accepted and projected.
inline constexpr double kMatrixInputTol = 1e-3;

// A representation of convert's --from/--to, and how many numbers it takes.
struct Repr {
    enum class Kind { quat, matrix, axis_angle, rotvec, euler } kind;
    EulerSequence seq;  // for euler
    std::size_t count() const;
};
// "quat", "matrix", "axis-angle", "rotvec", "euler-SEQ"; UsageError naming `option` otherwise.
Repr parse_repr(const std::string& text, const std::string& option);

// Row-major 9 numbers (as written on paper) ↔ GLM's column-major matrix.
M matrix_from_rows(const double* v);
std::vector<double> rows_of(const M& m);

// "normalize or explain which input is bad" for the CLI.
Q unit_quat(const Q& q, const std::string& which);
std::string describe_defects(const RotationCheck& c);

// Reads a rotation in any representation; angles scaled by `unit` (1 or degrees → radians).
Q read_rotation(const Repr& r, const std::vector<double>& v, double unit);

struct Written {
    std::vector<std::vector<double>> rows;  // one row, or three for a matrix
    bool gimbal_locked = false;
};
Written write_rotation(const Repr& r, const Q& q, double unit);

std::string join(const std::vector<double>& v);  // format_float's, space-separated
FJson json_numbers(const std::vector<double>& v);
FJson json_rows(const std::vector<std::vector<double>>& rows);

// A numeric option value with the CLI's error policy (finite, one line naming the option).
double option_number(const std::string& text, const std::string& option);

void warn_gimbal_lock(const EulerSequence& seq, const std::string& what);

// One rotation into another by one interpolation mode (interp, plot).
struct Interpolator {
    InterpMode mode;
    Q q1, q2;
    std::optional<EulerSequence> seq;
    V e1{0}, e2{0};

    bool is_matrix() const { return mode == InterpMode::matrix_lerp || mode == InterpMode::matrix_power; }

    // The result at t as printed numbers (quaternion x y z w with w ≥ 0, or a matrix row-major),
    // plus the rotation it stands for (the nearest one for matrix lerp; NaN where there is none).
    std::pair<std::vector<double>, std::optional<Q>> at(double t) const;
    static std::pair<std::vector<double>, std::optional<Q>> quat_result(const Q& q);
};

}  // namespace quatvk::tools::rotation_io
