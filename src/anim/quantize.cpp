// Quantized keys: encoder and CPU decoder (see quantize.hpp; the format: shaders/shared.h).
#include "anim/quantize.hpp"

#include <quatvk/rotation.hpp>  // InvalidInput

#include "shared.h"  // shaders/shared.h: QUATVK_QUANT_*

#include <algorithm>
#include <cmath>
#include <limits>

namespace quatvk::anim::quantize {

namespace {

constexpr double kRotZero = QUATVK_QUANT_ROTATION_ZERO, kRotRange = QUATVK_QUANT_ROTATION_RANGE;
constexpr double kVecMax = QUATVK_QUANT_VECTOR_MAX;

std::uint64_t code(double v, double lo, double step, double max) {
    return static_cast<std::uint64_t>(std::clamp(std::nearbyint((v - lo) / step), 0.0, max));
}

}  // namespace

std::uint64_t encode_rotation(const glm::vec4& q) {
    const double n2 = double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z + double(q.w) * q.w;
    if (!(std::abs(n2 - 1.0) <= 1e-5)) throw InvalidInput("not a unit quaternion (squared norm " + std::to_string(n2) + ")");
    int largest = 0;
    for (int i = 1; i < 4; ++i)
        if (std::abs(q[i]) > std::abs(q[largest])) largest = i;
    const double sign = q[largest] < 0 ? -1.0 : 1.0;  // the dropped component made positive: q ≡ −q
    const double step = kRotRange / kRotZero;
    std::uint64_t bits = static_cast<std::uint64_t>(largest);
    for (int i = 0, slot = 0; i < 4; ++i) {
        if (i == largest) continue;
        bits |= code(sign * q[i], -kRotRange, step, 2 * kRotZero) << (slot == 0 ? 2 : slot == 1 ? 17 : 32);
        ++slot;
    }
    return bits;
}

glm::vec4 decode_rotation(std::uint64_t bits) {
    // As anim_decode_rotation48: float step and offset, then the dropped component.
    const float step = static_cast<float>(kRotRange / kRotZero);
    const glm::vec3 codes(glm::uvec3((bits >> 2) & 0x7fffu, (bits >> 17) & 0x7fffu, (bits >> 32) & 0x7fffu));
    const glm::vec3 c = (codes - static_cast<float>(kRotZero)) * step;
    const float big = std::sqrt(std::max(0.0f, 1.0f - glm::dot(c, c)));
    switch (bits & 3u) {
        case 0: return {big, c.x, c.y, c.z};
        case 1: return {c.x, big, c.y, c.z};
        case 2: return {c.x, c.y, big, c.z};
        default: return {c.x, c.y, c.z, big};
    }
}

bool range_of(const float* values, std::size_t keys, Range& out) {
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (std::size_t k = 0; k < keys; ++k) {
        const glm::vec3 v(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    out.min = lo;
    out.extent = hi - lo;
    return std::isfinite(out.extent.x) && std::isfinite(out.extent.y) && std::isfinite(out.extent.z);
}

std::uint64_t encode_vector(const glm::vec3& v, const Range& r) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 3; ++i)
        if (r.extent[i] > 0) bits |= code(v[i], r.min[i], double(r.extent[i]) / kVecMax, kVecMax) << (16 * i);
    return bits;
}

glm::vec3 decode_vector(std::uint64_t bits, const Range& r) {
    // As anim_decode_vector48: min + code · (extent · (1/65535)), in float.
    const glm::vec3 c(float(bits & 0xffffu), float((bits >> 16) & 0xffffu), float((bits >> 32) & 0xffffu));
    return r.min + c * (r.extent * static_cast<float>(1.0 / kVecMax));
}

void put_key(std::vector<std::uint32_t>& words, std::size_t half, std::uint64_t bits) {
    for (std::size_t i = 0; i < 3; ++i) {
        const std::size_t h = half + i;
        const std::uint32_t shift = (h & 1u) * 16u;
        std::uint32_t& w = words.at(h / 2);
        w = (w & ~(0xffffu << shift)) | (static_cast<std::uint32_t>((bits >> (16 * i)) & 0xffffu) << shift);
    }
}

std::uint64_t get_key(const std::vector<std::uint32_t>& words, std::size_t half) {
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        const std::size_t h = half + i;
        bits |= static_cast<std::uint64_t>((words.at(h / 2) >> ((h & 1u) * 16u)) & 0xffffu) << (16 * i);
    }
    return bits;
}

}  // namespace quatvk::anim::quantize
