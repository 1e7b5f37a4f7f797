// The animation and skinning tolerances the CLI asserts (`crowd --verify`, `verify`), as the
// docs/accuracy.md states them; the batch operations' are quatvk::gpu_tolerance.
// Measured on lavapipe (Mesa 22.3.6); a difference over one of them is a bug.
#pragma once

namespace quatvk::tools {

// Sampled poses, GPU vs sample_cpu (tests/anim/test_gpu_sampler.cpp; docs/accuracy.md "Animation").
constexpr double kPoseAngleTolerance = 1e-6;        // rad, local rotations (quatvk::angle_between)
constexpr double kPoseTranslationTolerance = 1e-6;  // local translations and scales
constexpr double kPoseMatrixTolerance = 1e-5;       // model/skinning matrix elements, relative to the
                                                    // matrix's largest element (at least 1)

// `crowd --verify`: joint positions, local translations and matrix elements relative to the
// crowd's extent (the largest joint distance from its root, at least 1).
constexpr double kCrowdTranslationTolerance = 1e-5;  // × extent
constexpr double kCrowdMatrixTolerance = 1e-5;       // × extent

// Quantized keys (src/anim/quantize.hpp's derivation): a local rotation 2√3·step = 1.51e-4 rad
// more per key (the interpolated ones within the larger of their keys'); a joint position moves by
// at most that angle times its distance to each of its ≤ depth ancestors (≤ 2·extent), plus
// √3/131070 of each ancestor's translation range (≤ 2·extent): (2·1.51e-4 + 2.7e-5)·depth·extent.
// Matrix elements: the same bound (the rotation parts' elements move by ≤ depth·1.51e-4, extent ≥ 1).
constexpr double kQuantizedAngleTolerance = 1.51e-4;  // rad, added to kPoseAngleTolerance
inline double quantized_position_tolerance(int depth) { return (2 * 1.51e-4 + 2.7e-5) * depth; }  // × extent

// Blending, GPU BlendJob vs blend_cpu on the same sampled layers (tests/anim/test_jobs.cpp).
constexpr double kBlendAngleTolerance = 1e-6;        // rad
constexpr double kBlendTranslationTolerance = 1e-6;  // translations and scales

// The skin cache, SkinMeshJob vs skin_cpu (tests/anim/test_skin_gpu.cpp; docs/accuracy.md "Skinning").
constexpr double kSkinPositionTolerance = 1e-6;   // relative to the mesh's extent
constexpr double kSkinDirectionTolerance = 2e-6;  // rad, normals and tangents

}  // namespace quatvk::tools
