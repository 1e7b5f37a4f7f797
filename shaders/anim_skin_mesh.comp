#version 450
// SkinMeshJob's shader, storage-buffer reads (anim_skin_mesh.glsl has the body).
#extension GL_GOOGLE_include_directive : require
#include "anim_skin_mesh.glsl"
