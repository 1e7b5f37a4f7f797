// interpolate_texel.comp with 64-bit result writes (devices with shaderInt64, as interpolate64).
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define QUATVK_INT64 1
#define QUATVK_TEXEL_READS 1
#include "interpolate.glsl"
