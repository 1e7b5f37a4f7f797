#version 450
// SkinMeshJob's shader, texel-buffer reads (anim_skin_mesh.glsl has the body).
#extension GL_GOOGLE_include_directive : require
#define QUATVK_TEXEL_READS 1
#include "anim_skin_mesh.glsl"
