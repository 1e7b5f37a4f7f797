// Shared by the GPU tests: an engine or a visible skip, validation bookkeeping, seeded inputs.
#pragma once

#include "device_skip.hpp"

#include <quatvk/compare.hpp>
#include <quatvk/engine.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace quatvk::test {

inline bool validation_requested() {
    const char* v = std::getenv("QUATVK_VALIDATION");
    return v && *v && std::strcmp(v, "0") != 0;
}

// Records the process-wide validation counters; check() (after the engine is destroyed, so
// leaks reported at vkDestroyDevice count) expects no new message.
class ValidationWatch {
public:
    ValidationWatch() : start_(validation_counts()) {}
    void check() const {
        ValidationCounts now = validation_counts();
        INFO("validation errors " << now.errors - start_.errors << ", warnings " << now.warnings - start_.warnings
                                  << " (messages on stderr)");
        CHECK(now.total() == start_.total());
    }

private:
    ValidationCounts start_;
};

inline std::unique_ptr<Engine> make_engine(EngineOptions options = {}) {
    auto engine = std::make_unique<Engine>(options);
    // With QUATVK_VALIDATION=1 (ctest sets it) the layer must really be on where it is installed.
    if (validation_requested() && !engine->validation_enabled())
        WARN("QUATVK_VALIDATION=1 but the validation layer is not installed: not validating");
    return engine;
}

// Uniformly distributed unit quaternions (normalized 4D Gaussians), fixed seed.
inline std::vector<glm::quat> random_quats(std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    std::vector<glm::quat> out(n);
    for (auto& q : out) {
        double x = g(rng), y = g(rng), z = g(rng), w = g(rng);
        double s = 1.0 / std::sqrt(x * x + y * y + z * z + w * w);
        q = glm::quat(static_cast<float>(w * s), static_cast<float>(x * s), static_cast<float>(y * s),
                      static_cast<float>(z * s));
    }
    return out;
}

inline std::vector<float> random_floats(std::size_t n, std::uint32_t seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<float> out(n);
    for (auto& v : out) v = u(rng);
    return out;
}

inline std::vector<glm::vec3> random_points(std::size_t n, std::uint32_t seed, float scale = 1.0f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-scale, scale);
    std::vector<glm::vec3> out(n);
    for (auto& p : out) p = glm::vec3(u(rng), u(rng), u(rng));
    return out;
}

// b[i] rotated from a[i] by a tiny angle (nearly parallel inputs).
inline std::vector<glm::quat> nearby(const std::vector<glm::quat>& a, std::uint32_t seed, double max_angle) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0, max_angle);
    std::vector<glm::quat> out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        glm::dvec3 axis(g(rng), g(rng), g(rng));
        axis = glm::normalize(axis);
        double angle = u(rng);
        glm::dquat d = glm::angleAxis(angle, axis);
        glm::dquat r = glm::dquat(a[i]) * d;
        out[i] = glm::quat(r);
    }
    return out;
}

}  // namespace quatvk::test
