#version 450
// Fast path of the "serial" scheme for grid clips: every track LINEAR and all tracks on one
// shared key-time array (what the generator makes, and what resampling exporters write). The key
// interval is found once per instance instead of once per track, and the key values of a grid
// clip are stored densely, key by key: values[first + (k·blocks + block)·table + joint], one block
// per path the clip animates (rotation, translation, scale, in that order). Same results as
// anim_pose_serial (the same k, u and the same expressions).
//
// Why so lean: on lavapipe every buffer access in a loop is a loop over the 8 lanes per
// component, and masked-off branches still run, so the cost is the number of loads and stores on
// the path, not the arithmetic.
#extension GL_GOOGLE_include_directive : require
#include "anim_grid.glsl"
