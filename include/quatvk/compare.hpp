// How far GPU results are from a reference: the CPU library in float, or float64.
//
//   quatvk::CompareReport r = quatvk::compare(gpu_out, cpu_out);
//   r.max_error, r.p999_error  // radians of rotation angle for quaternions (q ≡ −q)
//   r.max_ulp, r.worst_index
//
// and float64 twins of every engine operation on the same float inputs (reference_*), computed
// with the CPU library in double precision.
// Threading: pure functions; call them from any number of threads.

#pragma once

#include <quatvk/animation.hpp>
#include <quatvk/engine.hpp>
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

}  // namespace quatvk
