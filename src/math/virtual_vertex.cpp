// The virtual-vertex error (quatvk/compare.hpp): the one float64 implementation, used by the
// compressor (through math/virtual_vertex.hpp), `quatvk build --compress`, the tests, the bench
// and the peers.
#include <quatvk/compare.hpp>

#include "math/virtual_vertex.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace quatvk {


VirtualVertexMetric::VirtualVertexMetric(std::span<const int> parents, double shell)
    : parents_(parents.begin(), parents.end()), shell_(shell) {
    if (!(std::isfinite(shell) && shell > 0))
        throw InvalidInput("virtual-vertex shell distance must be finite and > 0 (got " + std::to_string(shell) + ")");
    for (std::size_t j = 0; j < parents_.size(); ++j)
        if (parents_[j] < -1 || parents_[j] >= static_cast<int>(j))
            throw InvalidInput("virtual-vertex metric: joint " + std::to_string(j) + " has parent " +
                               std::to_string(parents_[j]) + " (must be −1 or below the joint)");
}

void VirtualVertexMetric::vertices(std::span<const anim::Transform> pose, std::span<glm::dvec3> out) const {
    const std::size_t n = parents_.size();
    if (pose.size() != n || out.size() != 3 * n)
        throw InvalidInput("virtual-vertex metric: a pose of " + std::to_string(pose.size()) + " joints for a skeleton of " +
                           std::to_string(n));
    std::vector<detail::AffineD> model(n);
    for (std::size_t j = 0; j < n; ++j) {
        const detail::AffineD l = detail::local_affine(pose[j]);
        model[j] = parents_[j] < 0 ? l : detail::compose(model[static_cast<std::size_t>(parents_[j])], l);
        detail::joint_vertices(model[j], shell_, &out[3 * j]);
    }
}

double VirtualVertexMetric::joint_error(std::span<const glm::dvec3> reference, std::span<const glm::dvec3> candidate,
                                        std::size_t j) {
    return detail::vertex_error(&reference[3 * j], &candidate[3 * j]);
}

VirtualVertexReport VirtualVertexMetric::compare(std::span<const anim::Transform> reference,
                                                 std::span<const anim::Transform> candidate) const {
    const std::size_t n = parents_.size();
    if (reference.size() != candidate.size() || (n == 0 ? !reference.empty() : reference.size() % n != 0))
        throw InvalidInput("virtual-vertex metric: " + std::to_string(reference.size()) + " reference and " +
                           std::to_string(candidate.size()) + " candidate transforms are not the same whole poses of " +
                           std::to_string(n) + " joints");
    VirtualVertexReport r;
    if (n == 0) return r;
    const std::size_t samples = reference.size() / n;
    std::vector<glm::dvec3> a(3 * n), b(3 * n);
    std::vector<double> errors;
    errors.reserve(samples * n);
    for (std::size_t s = 0; s < samples; ++s) {
        vertices(reference.subspan(s * n, n), a);
        vertices(candidate.subspan(s * n, n), b);
        for (std::size_t j = 0; j < n; ++j) {
            const double e = joint_error(a, b, j);
            if (!std::isfinite(e)) ++r.non_finite;
            if (errors.empty() || e > r.max_error) {
                r.max_error = e;
                r.worst_sample = s;
                r.worst_joint = j;
            }
            errors.push_back(e);
        }
    }
    r.count = errors.size();
    if (errors.empty()) return r;  // no poses: nothing measured
    // The 99th percentile: the smallest error at least 99 % of the joint-samples do not exceed.
    const std::size_t k = std::min(errors.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * double(errors.size()))) - 1);
    std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(k), errors.end());
    r.p99_error = errors[k];
    return r;
}

std::string VirtualVertexReport::summary() const {
    char buf[200];
    std::snprintf(buf, sizeof buf, "max %.3g, p99 %.3g (sample %zu, joint %zu)%s", max_error, p99_error, worst_sample,
                  worst_joint, non_finite ? ", some not finite" : "");
    return buf;
}

}  // namespace quatvk
