#version 450
// anim_pose_grid.comp with 64-bit buffer accesses, for devices with shaderInt64 (the engine picks
// it where Context::shader_int64() is set). The same body: anim_grid.glsl.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define QUATVK_INT64 1
#include "anim_grid.glsl"
