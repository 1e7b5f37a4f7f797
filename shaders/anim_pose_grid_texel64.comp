#version 450
// anim_pose_grid64.comp (64-bit stores and parent re-reads) with the resident read-only buffers
// read through uniform texel buffers (AnimationEngineOptions::texel_reads). The same body:
// anim_grid.glsl (QUATVK_TEXEL_READS, QUATVK_INT64).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define QUATVK_INT64 1
#define QUATVK_TEXEL_READS 1
#include "anim_grid.glsl"
