// Quantized keys (anim::BuildOptions): the CPU encoder anim::build uses and the CPU decoder the
// tests use, bit-compatible with the shaders' decoder (shaders/anim_keys.glsl; the format is in
// shaders/shared.h, "Quantized keys"). Internal header.
//
// Error, derived: a 15-bit component over [−1/√2, 1/√2] has step δ = (1/√2)/16383 = 4.32e-5
// (√2/32766; 0 exact) and is rounded to within δ/2. The three stored components v = (a, b, c) move by at most ‖Δv‖ ≤ √3·δ/2;
// the dropped one, w = √(1 − ‖v‖²) ≥ 1/2, by Δw ≈ −v·Δv/w, so ‖Δq‖² ≤ ‖Δv‖²(1 + ‖v‖²/w²) =
// ‖Δv‖²/w² and ‖Δq‖ ≤ √3·δ (w ≥ 1/2). The rotation angle between unit q and q' is
// 4·asin(‖Δq‖/2) ≈ 2‖Δq‖ ≤ 2√3·δ = 1.50e-4 rad per key (kRotationKeyErrorBound), reached only for
// rotations near 120° whose largest component is 1/2; near identity (w ≈ 1) it is half that.
// A 16-bit component over a track's range [min, min + extent] is within extent/(2·65535).
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace quatvk::anim::quantize {

// Bound of the rotation angle between a unit key and its decoded 48-bit key, in radians (above),
// with a margin of 1e-6 for the float decoding.
inline constexpr double kRotationKeyErrorBound = 2 * 1.7320508075688772 * (0.70710678118654752 / 16383) + 1e-6;
inline constexpr std::size_t kKeyBytes = 6;  // every quantized key, rotation or vector

// The 48 bits of a unit quaternion (x, y, z, w) as "smallest three" (shared.h). Throws
// InvalidInput "not a unit quaternion" where |‖q‖² − 1| > 1e-5 or a component is not finite:
// anim::build normalizes (Clip::build) before it encodes, so this guards other callers.
std::uint64_t encode_rotation(const glm::vec4& q);
// The decoder of anim_keys.glsl on the CPU, the same float operations.
glm::vec4 decode_rotation(std::uint64_t bits);

// A track's range of values, per component: min and extent = max − min (both finite floats).
struct Range {
    glm::vec3 min{0.0f}, extent{0.0f};
};
// The range of `keys` vec3 values (three floats each); false where an extent overflows a float
// (then the track keeps float keys).
bool range_of(const float* values, std::size_t keys, Range& out);
std::uint64_t encode_vector(const glm::vec3& v, const Range& r);  // 16 bits per component
glm::vec3 decode_vector(std::uint64_t bits, const Range& r);

// 48-bit keys in 16-bit halves of 32-bit words (the Packed buffer): key bits at halves h, h+1, h+2.
void put_key(std::vector<std::uint32_t>& words, std::size_t half, std::uint64_t bits);
std::uint64_t get_key(const std::vector<std::uint32_t>& words, std::size_t half);
// Words that hold `keys` 48-bit keys from a word boundary.
inline std::size_t key_words(std::size_t keys) { return (3 * keys + 1) / 2; }

}  // namespace quatvk::anim::quantize
