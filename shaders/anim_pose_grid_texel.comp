#version 450
// anim_pose_grid.comp with the resident read-only buffers read through uniform texel buffers
// (AnimationEngineOptions::texel_reads, where Context::texel_reads()). The same body:
// anim_grid.glsl (ANIM_GRID_TEXEL).
#extension GL_GOOGLE_include_directive : require
#define ANIM_GRID_TEXEL 1
#include "anim_grid.glsl"
