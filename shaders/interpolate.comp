// out[i] = MODE(a[i], b[i], t[i] or one t), 32-bit buffer accesses: see interpolate.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "interpolate.glsl"
