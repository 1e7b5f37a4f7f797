// interpolate.comp with its inputs read through uniform texel buffers (Context::texel_reads):
// the engine's default where the device has them, see interpolate.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#define QUATVK_TEXEL_READS 1
#include "interpolate.glsl"
