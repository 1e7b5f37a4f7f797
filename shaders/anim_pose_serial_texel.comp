#version 450
// anim_pose_serial.comp with the resident read-only buffers (track descriptors, key times and
// values, rest joints, inverse binds, quantized keys) read through uniform texel buffers
// (AnimationEngineOptions::texel_reads, anim_sample.glsl's QUATVK_TEXEL_READS). Same results.
#extension GL_GOOGLE_include_directive : require
#define QUATVK_TEXEL_READS 1
#include "anim_serial.glsl"
