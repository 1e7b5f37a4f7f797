// quatvk::check (quatvk/compare.hpp): the pose and skinned-vertex metrics behind the stated
// animation and skinning bounds, written once for the tests, the examples, `quatvk verify`, the
// bench and the CLI.
#include <quatvk/compare.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace quatvk::check {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Keeps the larger error and where it is; NaN counts as ∞.
void keep_worst(double error, std::size_t index, double& worst, std::size_t& where) {
    if (std::isnan(error)) error = kInfinity;
    if (error > worst) {
        worst = error;
        where = index;
    }
}

void same_size(std::size_t got, std::size_t want, const char* what) {
    if (got != want)
        throw InvalidInput(std::string("check: ") + what + " sizes differ (" + std::to_string(got) + " against " +
                           std::to_string(want) + ")");
}

}  // namespace

double matrix_difference(const Mat3x4& got, const Mat3x4& want) {
    double d = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) {
            const double e = std::abs(double(got.rows[r][c]) - double(want.rows[r][c]));
            if (std::isnan(e)) return kInfinity;
            d = std::max(d, e);
        }
    return d;
}

double relative_matrix_error(const Mat3x4& got, const Mat3x4& want) {
    double magnitude = 1;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) magnitude = std::max(magnitude, std::abs(double(want.rows[r][c])));
    return matrix_difference(got, want) / magnitude;
}

double relative_matrix_error(std::span<const Mat3x4> got, std::span<const Mat3x4> want) {
    same_size(got.size(), want.size(), "matrix array");
    double worst = 0;
    std::size_t where = 0;
    for (std::size_t i = 0; i < got.size(); ++i) keep_worst(relative_matrix_error(got[i], want[i]), i, worst, where);
    return worst;
}

PoseError compare_poses(const anim::PoseBatch& got, const anim::PoseBatch& want) {
    if (got.first_joint != want.first_joint) throw InvalidInput("check: the poses differ in layout (first_joint)");
    same_size(got.local.size(), want.local.size(), "local transform");
    same_size(got.model.size(), want.model.size(), "model matrix");
    same_size(got.skinning.size(), want.skinning.size(), "skinning matrix");
    PoseError e;
    for (std::size_t j = 0; j < want.local.size(); ++j) {
        const anim::Transform &g = got.local[j], &w = want.local[j];
        keep_worst(angle_between(glm::dquat(g.rotation), glm::dquat(w.rotation)), j, e.angle, e.angle_joint);
        keep_worst(double(glm::distance(g.translation, w.translation)), j, e.translation, e.translation_joint);
        keep_worst(double(glm::distance(g.scale, w.scale)), j, e.scale, e.scale_joint);
    }
    for (std::size_t j = 0; j < want.model.size(); ++j)
        keep_worst(relative_matrix_error(got.model[j], want.model[j]), j, e.model, e.model_joint);
    for (std::size_t j = 0; j < want.skinning.size(); ++j)
        keep_worst(relative_matrix_error(got.skinning[j], want.skinning[j]), j, e.skinning, e.skinning_joint);
    return e;
}

PoseBounds quantized_bounds(int depth) {
    constexpr double rotation = 1.51e-4;                    // rad a key: 2√3·step (quantize.hpp)
    const double position = (2 * rotation + 2.7e-5) * depth;  // × extent
    return {pose_bounds.angle + rotation, crowd_bounds.translation + position, crowd_bounds.matrix + position};
}

double crowd_extent(std::span<const Mat3x4> model) {
    double extent = 1;
    for (const Mat3x4& m : model) extent = std::max(extent, glm::length(glm::dvec3(m.rows[0].w, m.rows[1].w, m.rows[2].w)));
    return extent;
}

double vertex_extent(std::span<const anim::SkinnedVertex> vertices) {
    double extent = 0;
    for (const anim::SkinnedVertex& v : vertices)
        for (int k = 0; k < 3; ++k) extent = std::max(extent, double(std::abs(v.position[k])));
    return extent;
}

double direction_error(const glm::dvec3& got, const glm::dvec3& want) {
    const double a = glm::length(got), b = glm::length(want);
    if (!std::isfinite(a) || !std::isfinite(b)) return kInfinity;
    if (a == 0 || b == 0) return a == b ? 0 : 4;
    return angle_between_directions(got, want);
}

SkinError compare_skinned(std::span<const anim::SkinnedVertex> got, std::span<const anim::SkinnedVertex> want) {
    same_size(got.size(), want.size(), "skinned vertex");
    const double extent = vertex_extent(want);
    SkinError e;
    for (std::size_t v = 0; v < want.size(); ++v) {
        const anim::SkinnedVertex &g = got[v], &w = want[v];
        const double distance = glm::distance(glm::dvec3(g.position), glm::dvec3(w.position));
        keep_worst(extent > 0 ? distance / extent : distance, v, e.position, e.position_vertex);
        keep_worst(direction_error(glm::dvec3(g.normal), glm::dvec3(w.normal)), v, e.direction, e.direction_vertex);
        keep_worst(direction_error(glm::dvec3(g.tangent), glm::dvec3(w.tangent)), v, e.direction, e.direction_vertex);
        e.w_mismatches += g.position.w != w.position.w || g.normal.w != w.normal.w || g.tangent.w != w.tangent.w;
    }
    return e;
}

}  // namespace quatvk::check
