// Compact clips (anim::CompressOptions): the encoder anim::build calls, and the CPU decoder that
// anim::decode and the encoder's own measurement use — the same float operations as the
// shaders' decoder (shaders/anim_compact.glsl). The format is in shaders/shared.h ("Compact
// clips"). Internal header.
#pragma once

#include <quatvk/anim_build.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace quatvk::anim::compact {

// The grid record's path bits of a compact clip's joint (shared.h): bit p has a track, bit 3 + p
// animated.
inline constexpr std::uint32_t kHasTrack = 1u, kAnimated = 8u;

// One clip's words, as they follow word P (P even) in the set's packed keys, and what the clip
// records and grid joint records hold.
struct Encoded {
    std::vector<std::uint32_t> words;  // empty: the clip keeps float keys (report.note says why)
    std::vector<std::uint32_t> paths;  // per joint of the track table: path bits (above)
    float start = 0;
    float step = 0;  // seconds between samples (0 for a single sample): sample_time()
    std::uint32_t samples = 0;
    ClipBuildReport report;
};

// The time of sample k: start + k · step in float, two roundings, no fused multiply-add — the
// shader computes the same floats (anim_compact.glsl, `precise`), so the GPU and the CPU
// reference (anim::decode's key times) find the same key interval and weight.
float sample_time(float start, float step, std::uint32_t k);

// The samples of `clip` for compression: its own keys where they are LINEAR on shared uniform
// times, else n = round(duration · rate) + 1 samples over [start, end]. Local poses of every
// skeleton joint, sample-major.
struct Sampled {
    std::uint32_t samples = 0;
    float start = 0;
    float step = 0;
    bool resampled = false;
    std::vector<Transform> poses;
};
Sampled sample_uniform(const Skeleton& skeleton, const Clip& clip, double rate);

// The clip's own keys (where uniform) are kept as they are: played at sample_time(k) instead of
// their own times, a difference of float roundings that the measurement includes.
// Encodes a built clip (Clip::build) for `skeleton` (it can play the clip), its track table of
// `table` joints. Throws InvalidInput for a clip over the format's 2^24 samples.
Encoded encode(const Skeleton& skeleton, const Clip& clip, std::uint32_t table, const CompressOptions& options);

// A compact clip's words (from P) read back: the `table` joints' local transforms at sample k,
// joints without a track left as `out` has them (the caller's rest values). Throws InvalidInput
// "corrupt: …" where the words do not hold what the header and paths say.
struct View {
    std::span<const std::uint32_t> words;  // from P to the end of the packed keys
    std::span<const std::uint32_t> paths;  // per joint of the table
    std::uint32_t samples = 0;
};
void check(const View& v, const std::string& who);  // every read decode_sample() makes stays inside
void decode_sample(const View& v, std::uint32_t k, std::span<Transform> out);
std::size_t word_count(const View& v);  // the clip's words, padding included (after check)

}  // namespace quatvk::anim::compact

namespace quatvk::anim::compact {
// A compact clip as float keys: LINEAR tracks on its samples (sample_time), one key for a
// constant track, no track for a stripped one, each key decoded as decode_sample() decodes it.
// `end` is the clip's end time (the summary's). The CPU reference of a compact clip.
Clip to_clip(const View& v, float start, float step, float end);
}  // namespace quatvk::anim::compact
