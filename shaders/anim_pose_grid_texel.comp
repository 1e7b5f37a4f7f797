#version 450
// anim_pose_grid.comp with the resident read-only buffers read through uniform texel buffers
// (AnimationEngineOptions::texel_reads, where Context::texel_reads()). The same body:
// anim_grid.glsl (QUATVK_TEXEL_READS).
#extension GL_GOOGLE_include_directive : require
#define QUATVK_TEXEL_READS 1
#include "anim_grid.glsl"
