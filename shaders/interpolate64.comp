// interpolate.comp with 64-bit buffer accesses, for devices with shaderInt64 (the engine picks
// it where Context::shader_int64() is set; EngineOptions::int64_access = false forces the other).
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define QUATVK_INT64 1
#include "interpolate.glsl"
