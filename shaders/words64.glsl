// A vec4 (or uvec4) as two 64-bit words, the same bits: how the 64-bit shader variants
// (interpolate64.comp, anim_pose_grid64.comp; devices with shaderInt64) move 16 bytes in two
// buffer accesses instead of four (on lavapipe each access is a loop over the lanes). The
// including shader enables GL_EXT_shader_explicit_arithmetic_types_int64.
#ifndef QUATVK_WORDS64_GLSL
#define QUATVK_WORDS64_GLSL

vec4 vec4_from_words(u64vec2 v) { return vec4(uintBitsToFloat(unpack32(v.x)), uintBitsToFloat(unpack32(v.y))); }
u64vec2 words_from_vec4(vec4 v) { return u64vec2(pack64(floatBitsToUint(v.xy)), pack64(floatBitsToUint(v.zw))); }
uvec4 uvec4_from_words(u64vec2 v) { return uvec4(unpack32(v.x), unpack32(v.y)); }

#endif
