#version 450
// Hierarchy scheme "serial": one invocation per instance walks its joints in parent-before-child
// order, so a parent is always posed before its children and no barrier is needed. Eight
// instances share a workgroup (lavapipe's SIMD width); with one skeleton every lane runs the same
// joint at the same time.
#extension GL_GOOGLE_include_directive : require
#include "anim_serial.glsl"
