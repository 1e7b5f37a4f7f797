// Quantized keys on the CPU (src/anim/quantize.cpp, no device): hand-worked smallest-three codes,
// q ≡ −q, each component largest in turn, a fixed-seed random round trip within the derived bound
// (quantize.hpp: 2√3·step = 1.50e-4 rad), 16-bit vectors over a range, the 48-bit packing into
// words, and bytes per key of a built set.
#include "anim/set_access.hpp"
#include "anim/anim_test_util.hpp"
#include "anim/quantize.hpp"

#include <quatvk/anim_build.hpp>

#include <catch2/catch.hpp>

#include <cstdio>
#include <random>

using namespace anim_test;
namespace q = quatvk::anim::quantize;

namespace {

constexpr double kStep = 0.70710678118654752 / 16383;  // shared.h: (1/√2) / 16383

glm::quat as_quat(const glm::vec4& v) { return quat_xyzw(v.x, v.y, v.z, v.w); }
double key_angle(const glm::vec4& a, const glm::vec4& b) { return angle_between(as_quat(a), as_quat(b)); }

std::uint64_t bits_of(std::uint64_t largest, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    return largest | a << 2 | b << 17 | c << 32;
}

}  // namespace

TEST_CASE("quantize: hand-worked smallest-three keys", "[anim][quantize]") {
    // Identity: w largest (index 3), the others 0 = code 16383; decoded exactly.
    CHECK(q::encode_rotation({0, 0, 0, 1}) == bits_of(3, 16383, 16383, 16383));
    CHECK(q::decode_rotation(bits_of(3, 16383, 16383, 16383)) == glm::vec4(0, 0, 0, 1));
    // 90° about z: (0, 0, h, h), z and w tie; the first (z, index 2) is dropped, w = h is stored
    // as code 32766 (2·16383: the top of the range).
    const float h = std::sqrt(0.5f);
    CHECK(q::encode_rotation({0, 0, h, h}) == bits_of(2, 16383, 16383, 32766));
    CHECK(key_angle(q::decode_rotation(q::encode_rotation({0, 0, h, h})), {0, 0, h, h}) < 1e-6);
    // (−0.8, 0.36, 0.48, 0): x largest and negative, so −q is stored: (y, z, w) = (−0.36, −0.48, 0)
    // → codes round(−0.36/step) + 16383 = 8042, round(−0.48/step) + 16383 = 5262, 16383; decoded
    // (0.8000, −0.3600060, −0.4799936, 0): the components within step/2 = 2.2e-5.
    const glm::vec4 x_big(-0.8f, 0.36f, 0.48f, 0.0f);
    CHECK(q::encode_rotation(x_big) == bits_of(0, 8042, 5262, 16383));
    const glm::vec4 d = q::decode_rotation(bits_of(0, 8042, 5262, 16383));
    CHECK(d.y == Approx(-0.360005961).margin(1e-7));
    CHECK(d.z == Approx(-0.479993561).margin(1e-7));
    CHECK(d.w == 0.0f);
    CHECK(d.x == Approx(0.8).margin(1e-5));
    // q and −q are one rotation: the same 48 bits.
    for (const glm::vec4& v : {glm::vec4(0, 0, h, h), x_big, glm::vec4(0.1f, -0.7f, 0.1f, 0.7f)})
        CHECK(q::encode_rotation(v) == q::encode_rotation(-v));
    // The largest component at each index: its index in bits 0–1, the rest in index order.
    for (int largest = 0; largest < 4; ++largest) {
        glm::vec4 v(0.0f);
        v[largest] = 0.8f;
        v[(largest + 1) % 4] = 0.36f;
        v[(largest + 2) % 4] = -0.48f;
        const std::uint64_t bits = q::encode_rotation(v);
        INFO("largest component " << largest);
        CHECK((bits & 3u) == std::uint64_t(largest));
        const glm::vec4 back = q::decode_rotation(bits);
        CHECK(back[largest] == Approx(0.8).margin(2e-5));
        CHECK(key_angle(back, v) <= q::kRotationKeyErrorBound);
    }
    // Not unit: refused (anim::build normalizes first: Clip::build).
    CHECK_THROWS_AS(q::encode_rotation({0, 0, 0, 2}), quatvk::InvalidInput);
    CHECK_THROWS_AS(q::encode_rotation({0, 0, NAN, 1}), quatvk::InvalidInput);
}

TEST_CASE("quantize: random unit quaternions round trip within the derived bound (std::mt19937 seed 2027)",
          "[anim][quantize]") {
    // Bound (quantize.hpp): each stored component within step/2 = 2.16e-5, the dropped one ≥ 1/2,
    // so the rotation angle ≤ 2√3·step = 1.495e-4 rad (+1e-6 for float decoding). 200,000
    // quaternions uniform on the sphere (rejection from the cube, raw mt19937 words: portable).
    std::mt19937 rng(2027);
    auto uniform = [&] { return float(double(rng()) / 4294967296.0 * 2.0 - 1.0); };
    double worst = 0, sum = 0;
    std::size_t n = 0;
    while (n < 200000) {
        glm::vec4 v(uniform(), uniform(), uniform(), uniform());
        const float n2 = glm::dot(v, v);
        if (n2 > 1.0f || n2 < 1e-4f) continue;
        v /= std::sqrt(n2);
        const double e = key_angle(q::decode_rotation(q::encode_rotation(v)), v);
        worst = std::max(worst, e);
        sum += e;
        ++n;
    }
    std::printf("measured smallest-three 48-bit round trip (200000 random keys, seed 2027): max %.3g rad, "
                "mean %.3g rad, bound %.3g rad\n", worst, sum / double(n), q::kRotationKeyErrorBound);
    CHECK(worst <= q::kRotationKeyErrorBound);
    CHECK(worst >= 0.3 * q::kRotationKeyErrorBound);  // the bound is of the right order, not loose
}

TEST_CASE("quantize: 16-bit vectors over the track's range, 48-bit keys in words", "[anim][quantize]") {
    const std::vector<float> values = {-1, 0, 2, 3, 0, 2.5f, 1, 0, 2};
    q::Range r;
    REQUIRE(q::range_of(values.data(), 3, r));
    CHECK(r.min == glm::vec3(-1, 0, 2));
    CHECK(r.extent == glm::vec3(4, 0, 0.5f));
    // Ends exact; the middle within extent / 131070; a constant component (extent 0) is its min.
    CHECK(q::encode_vector({-1, 0, 2}, r) == 0u);
    CHECK(q::encode_vector({3, 0, 2.5f}, r) == (65535ull | 65535ull << 32));
    CHECK(q::decode_vector(q::encode_vector({3, 0, 2.5f}, r), r) == glm::vec3(3, 0, 2.5f));
    const glm::vec3 mid = q::decode_vector(q::encode_vector({1, 0, 2}, r), r);
    CHECK(std::abs(mid.x - 1.0f) <= 4.0 / 131070 + 1e-7);
    CHECK(mid.y == 0.0f);
    const std::vector<float> huge = {-3e38f, 0, 0, 3e38f, 0, 0};
    CHECK_FALSE(q::range_of(huge.data(), 2, r));  // the extent overflows: that track stays float

    // Three keys of 48 bits in 16-bit halves: key k at half 3k, the second straddling words 1–2.
    std::vector<std::uint32_t> words(q::key_words(3), 0u);
    CHECK(words.size() == 5);  // 9 halves
    const std::uint64_t k0 = 0x111122223333ull, k1 = 0x444455556666ull, k2 = 0x7777888899aaull;
    q::put_key(words, 0, k0);
    q::put_key(words, 3, k1);
    q::put_key(words, 6, k2);
    CHECK(words[0] == 0x22223333u);
    CHECK(words[1] == 0x66661111u);
    CHECK(words[2] == 0x44445555u);
    CHECK(q::get_key(words, 0) == k0);
    CHECK(q::get_key(words, 3) == k1);
    CHECK(q::get_key(words, 6) == k2);
}

TEST_CASE("quantize: bytes per key of a built default crowd, float against quantized", "[anim][quantize][build]") {
    CrowdOptions co;
    co.instances = 1;
    const AnimationSet set = generate_crowd(co).set;  // 4 clips × (64 rotation tracks + 1 translation), 61 keys
    const GpuAnimationSet f = build(set);
    const GpuAnimationSet r = build(set, {RotationFormat::smallest_three_48, VectorFormat::float32, {}});
    const GpuAnimationSet v = build(set, {RotationFormat::smallest_three_48, VectorFormat::range_16, {}});
    const std::size_t keys = 61, tracks = 64;
    // Float: 16 bytes per key, once per track and once in the grid blocks (a block per path
    // holds every joint of the table: the translation block 64 per key for the root's track).
    CHECK(detail::arrays(f).values.size() == 4 * ((tracks + 1) * keys + keys * 2 * tracks));
    CHECK(detail::arrays(f).packed.empty());
    // Rotations quantized: per track ⌈61·3/2⌉ = 92 words (6.03 bytes per key), the grid block
    // 61·64 keys × 6 bytes; the root's translation keys stay float (its track and the grid block).
    CHECK(detail::arrays(r).packed.size() == 4 * (tracks * q::key_words(keys) + q::key_words(keys * tracks)));
    CHECK(q::key_words(keys * tracks) * 4 == keys * tracks * 6);
    CHECK(detail::arrays(r).values.size() == 4 * (keys + keys * tracks));
    // Everything quantized: the translation's range (6 words) per track and per grid block joint.
    CHECK(detail::arrays(v).values.empty());
    // Per clip: 65 tracks' keys, the translation track's range, the grid's 64 translation ranges
    // (the table holds every joint) and its two blocks of 61 × 64 keys.
    CHECK(detail::arrays(v).packed.size() == 4 * ((tracks + 1) * q::key_words(keys) + 6 + 6 * tracks + q::key_words(keys * 2 * tracks)));
    std::printf("measured bytes of the default crowd's keys (4 clips, 64 joints, 61 keys): float %zu, "
                "rotations quantized %zu, all quantized %zu\n",
                (detail::arrays(f).values.size() * 16 + detail::arrays(f).packed.size() * 4), (detail::arrays(r).values.size() * 16 + detail::arrays(r).packed.size() * 4),
                (detail::arrays(v).values.size() * 16 + detail::arrays(v).packed.size() * 4));
    CHECK(detail::arrays(r).features.has_quantized);
    CHECK(detail::arrays(r).features.quantized_rotations);
    CHECK_FALSE(detail::arrays(r).features.quantized_vectors);
    CHECK(detail::arrays(r).clip_summaries[0].grid);
    CHECK(detail::arrays(v).clip_summaries[0].grid);
    CHECK_FALSE(detail::arrays(f).features.has_quantized);
}
