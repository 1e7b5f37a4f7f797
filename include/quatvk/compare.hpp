// How far GPU results are from a reference: the CPU library in float, or float64.
//
//   quatvk::CompareReport r = quatvk::compare(gpu_out, cpu_out);
//   r.max_error, r.p999_error  // radians of rotation angle for quaternions (q ≡ −q)
//   r.max_ulp, r.worst_index
//
// and float64 twins of every engine operation on the same float inputs (reference_*), computed
// with the CPU library in double precision; and quatvk::check, the pose and skinned-vertex
// metrics with the bounds the documentation states (one copy, used by the tests, the examples,
// `quatvk verify`, the bench and the CLI).
// Threading: pure functions; call them from any number of threads.

#pragma once

#include <quatvk/animation.hpp>
#include <quatvk/engine.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace quatvk {

struct CompareReport {
    std::size_t count = 0;
    // Per-element error: quaternions: the angle in radians of the rotation between the two results
    // after normalizing both (4·atan2(|g−r|, |g+r|) with signs aligned, so q ≡ −q); points: the
    // distance |g − r|; matrices: the largest absolute difference of the 12 entries.
    double max_error = 0;
    double p999_error = 0;        // 99.9th percentile of the per-element error
    std::size_t worst_index = 0;  // element with max_error
    // Largest component difference in ULPs of float at the reference value, after sign alignment
    // (quaternions). Components near 0 have tiny ULPs, so this is large where values cancel.
    double max_ulp = 0;
    // Quaternions only: largest | |g| − |r| |, the departure from the reference's length.
    double max_norm_error = 0;
    // Elements where the GPU result is NaN/Inf and the reference is not (counted as error ∞).
    std::size_t non_finite = 0;
    // Elements by their max_ulp measure (the largest component difference in ULPs), in the buckets
    // 0, 1, 2, 3–4, 5–8, 9–16, > 16 (ulp_bucket_names(); a fraction of a ULP rounds up). Empty for
    // compare_errors().
    static constexpr std::size_t ulp_buckets = 7;
    std::array<std::size_t, ulp_buckets> ulp_histogram{};
    static const std::array<const char*, ulp_buckets>& ulp_bucket_names();  // "0", "1", "2", "3-4", ...

    std::string summary() const;  // one line, e.g. "max 2.9e-07 rad (index 17), p99.9 1.6e-07, 3 ULP"
};

CompareReport compare(std::span<const glm::quat> gpu, std::span<const glm::quat> ref);
CompareReport compare(std::span<const glm::quat> gpu, std::span<const glm::dquat> ref);
// With an alternative reference: each element's error is the smaller of the two (used where two
// answers are equally right, e.g. the two equally short paths between rotations 180° apart).
CompareReport compare(std::span<const glm::quat> gpu, std::span<const glm::dquat> ref,
                      std::span<const glm::dquat> alternative);
// Raw components, no normalization or sign alignment: the error is the largest absolute component
// difference. For lerp, whose result is not a rotation: its direction is ill-conditioned where the
// result nearly cancels (a·b < 0, t ≈ ½), so an angle says little there.
CompareReport compare_components(std::span<const glm::quat> gpu, std::span<const glm::dquat> ref);
CompareReport compare_components(std::span<const glm::quat> gpu, std::span<const glm::quat> ref);
CompareReport compare(std::span<const glm::vec3> gpu, std::span<const glm::vec3> ref);
CompareReport compare(std::span<const glm::vec3> gpu, std::span<const glm::dvec3> ref);

// A report of per-element errors measured elsewhere (an animation pose, a skinned vertex): max,
// its index, p99.9 and non-finite count, by the same rules as compare(); no ULPs.
CompareReport compare_errors(std::span<const double> errors);

struct Mat3x4d {
    glm::dvec4 rows[3];
};
CompareReport compare(std::span<const Mat3x4> gpu, std::span<const Mat3x4> ref);
CompareReport compare(std::span<const Mat3x4> gpu, std::span<const Mat3x4d> ref);

// ---------------------------------------------------------------------------------------------
// References: the engine's operations computed on the CPU from the same float inputs.
// ---------------------------------------------------------------------------------------------
// In float with the CPU library (quatvk::slerp<float>, ...: the "CPU" column of comparisons).
void cpu_interpolate(GpuMode mode, std::span<const glm::quat> a, std::span<const glm::quat> b,
                     std::span<const float> t, std::span<glm::quat> out);
void cpu_compose(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<glm::quat> out);
void cpu_rotate(std::span<const glm::quat> q, std::span<const glm::vec3> p, std::span<glm::vec3> out);
void cpu_to_matrix(std::span<const glm::quat> q, std::span<const glm::vec3> translation,
                   std::span<Mat3x4> out);
void cpu_normalize(std::span<const glm::quat> q, std::span<glm::quat> out, std::span<NormalizeStatus> status);

// In float64. For interpolation, `alternative` (may be empty) receives the other equally short
// path where |a·b| < 1e-5 after normalization (the two paths are equally right there, and float
// rounding decides which one the GPU takes); elsewhere it is a copy of out.
void reference_interpolate(GpuMode mode, std::span<const glm::quat> a, std::span<const glm::quat> b,
                           std::span<const float> t, std::span<glm::dquat> out,
                           std::span<glm::dquat> alternative = {});
void reference_compose(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<glm::dquat> out);
void reference_rotate(std::span<const glm::quat> q, std::span<const glm::vec3> p, std::span<glm::dvec3> out);
void reference_to_matrix(std::span<const glm::quat> q, std::span<const glm::vec3> translation,
                         std::span<Mat3x4d> out);
void reference_normalize(std::span<const glm::quat> q, std::span<glm::dquat> out,
                         std::span<NormalizeStatus> status);


// ---------------------------------------------------------------------------------------------
// The animation-compression error of the field: ACL's virtual vertices (its docs/error_metrics.md).
// ---------------------------------------------------------------------------------------------
// Each joint carries three vertices at `shell` from its origin along its own axes, (D,0,0),
// (0,D,0), (0,0,D), in its object-space frame: model = parent model · [R·S | T] from the root
// (what skinning uses, so non-uniform scale and its shear are carried exactly). The error of a
// joint at a sample is the largest distance between a vertex under the reference pose and under
// the candidate pose; a clip's error is reported as the max and the 99th percentile over every
// joint at every sample. Everything in float64, from the float local transforms given. ACL's
// qvvf metric moves two or three vertices the same way (it composes scale per component instead
// of as a matrix); the units are the asset's.
struct VirtualVertexReport {
    std::size_t count = 0;         // joint-samples measured
    double max_error = 0;          // asset units (meters for glTF)
    double p99_error = 0;          // 99th percentile
    std::size_t worst_sample = 0;  // where max_error is
    std::size_t worst_joint = 0;
    std::size_t non_finite = 0;    // joint-samples whose candidate is NaN or infinite (error ∞)
    std::string summary() const;   // "max 1.2e-04, p99 4.1e-05 (sample 17, joint 3)"
};

class VirtualVertexMetric {
public:
    // parents: −1 for a root, parents[j] < j (anim::Skeleton::parents). Throws InvalidInput for a
    // shell distance that is not finite and > 0, or a parent out of order.
    VirtualVertexMetric(std::span<const int> parents, double shell);
    std::size_t joint_count() const { return parents_.size(); }
    double shell() const { return shell_; }
    // The three vertices of every joint of one pose (joint_count() local transforms), in object
    // space: out[3·j + a] for axis a. Throws InvalidInput for a pose of another size.
    void vertices(std::span<const anim::Transform> pose, std::span<glm::dvec3> out) const;
    // The error of joint j between two poses' vertices (from vertices()).
    static double joint_error(std::span<const glm::dvec3> reference, std::span<const glm::dvec3> candidate,
                              std::size_t j);
    // Poses sample after sample (samples × joint_count() transforms, sample-major). Throws
    // InvalidInput when the two differ in size or are not whole poses.
    VirtualVertexReport compare(std::span<const anim::Transform> reference,
                                std::span<const anim::Transform> candidate) const;

private:
    std::vector<int> parents_;
    double shell_ = 0;
};

// ---------------------------------------------------------------------------------------------
// quatvk::check: the animation and skinning metrics and their stated bounds (docs/accuracy.md).
// ---------------------------------------------------------------------------------------------
// Every GPU pose and skinned vertex is held to these: GPU jobs against sample_cpu / blend_cpu /
// skin_cpu on the same float inputs. NaN counts as ∞ (over every bound). Arrays of other sizes
// throw InvalidInput.
namespace check {

// The largest absolute difference of the 12 elements.
double matrix_difference(const Mat3x4& got, const Mat3x4& want);
// The matrix error of every pose bound: matrix_difference / max(1, largest |element| of want)
// (scale tracks and long chains make elements large; float rounding grows with them). The array
// form is the largest over the matrices.
double relative_matrix_error(const Mat3x4& got, const Mat3x4& want);
double relative_matrix_error(std::span<const Mat3x4> got, std::span<const Mat3x4> want);

// A pose against a reference, joint by joint: the largest of each quantity and its joint (an
// index into the arrays of anim::PoseBatch). Rotations by quatvk::angle_between in double.
struct PoseError {
    double angle = 0;        // rad, local rotations
    double translation = 0;  // distance, local translations
    double scale = 0;        // distance, local scales
    double model = 0;        // relative_matrix_error, model matrices
    double skinning = 0;     // relative_matrix_error, skinning matrices
    std::size_t angle_joint = 0, translation_joint = 0, scale_joint = 0, model_joint = 0, skinning_joint = 0;
};
// Throws InvalidInput where the two differ in layout (first_joint) or size.
PoseError compare_poses(const anim::PoseBatch& got, const anim::PoseBatch& want);

// What a pose may differ by: local rotation angle (rad), local translation and scale distance,
// model/skinning matrix element (relative_matrix_error, or × extent where stated).
struct PoseBounds {
    double angle = 0;
    double translation = 0;
    double matrix = 0;
};
// GPU sampling (sample(), SampleJob, PoseJob, LocalToModelJob) vs sample_cpu, float keys and
// compact keys (vs sample_cpu(decode)); BlendJob vs blend_cpu on the same sampled layers.
inline constexpr PoseBounds pose_bounds{1e-6, 1e-6, 1e-5};
// The same with a 60-level chain of 1200 joints: matrix rounding grows along the chain.
inline constexpr PoseBounds long_chain_bounds{1e-6, 1e-6, 2e-5};
// A crowd end to end (`crowd --verify`, `crowd --blend --verify`): joint positions, local
// translations and matrix elements (matrix_difference) × the crowd's extent (crowd_extent).
inline constexpr PoseBounds crowd_bounds{1e-6, 1e-5, 1e-5};
// Quantized keys (BuildOptions) vs the float reference, a skeleton `depth` levels deep:
// crowd_bounds plus src/anim/quantize.hpp's derivation, 2√3·step = 1.51e-4 rad per rotation and
// (2·1.51e-4 + 2.7e-5)·depth × extent for positions and matrix elements.
PoseBounds quantized_bounds(int depth);
// The extent of crowd_bounds: the largest joint distance from the origin over the model
// matrices' translations, at least 1.
double crowd_extent(std::span<const Mat3x4> model);

// Skinned vertices against a reference (SkinMeshJob vs skin_cpu): position distance relative to
// the reference's extent (vertex_extent), the angle between normals and between tangents
// (direction_error), and the w components, which must be the reference's.
struct SkinError {
    double position = 0;   // × extent
    double direction = 0;  // rad
    std::size_t position_vertex = 0, direction_vertex = 0;
    std::size_t w_mismatches = 0;  // vertices whose position, normal or tangent w differs
};
SkinError compare_skinned(std::span<const anim::SkinnedVertex> got, std::span<const anim::SkinnedVertex> want);
// The largest |coordinate| of the positions (the whole span: one instance's mesh, or several).
double vertex_extent(std::span<const anim::SkinnedVertex> vertices);
// quatvk::angle_between_directions, where zero directions (no tangents) are 0 from each other
// and 4 (beyond any angle) from any other; ∞ for a non-finite one.
double direction_error(const glm::dvec3& got, const glm::dvec3& want);

struct SkinBounds {
    double position = 0;   // × vertex_extent of the reference
    double direction = 0;  // rad, normals and tangents
};
inline constexpr SkinBounds skin_bounds{1e-6, 2e-6};

}  // namespace check

}  // namespace quatvk
