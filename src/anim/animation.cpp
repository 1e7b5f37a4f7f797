// The animation data model: names, 3×4 matrices, skeleton checks, clip validation, clip time.
#include <quatvk/animation.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace quatvk::anim {

std::string_view interpolation_name(Interpolation i) {
    switch (i) {
        case Interpolation::step: return "STEP";
        case Interpolation::linear: return "LINEAR";
        case Interpolation::cubic_spline: return "CUBICSPLINE";
    }
    return "?";
}

std::string_view path_name(TrackPath p) {
    switch (p) {
        case TrackPath::rotation: return "rotation";
        case TrackPath::translation: return "translation";
        case TrackPath::scale: return "scale";
    }
    return "?";
}

int components(TrackPath p) { return p == TrackPath::rotation ? 4 : 3; }

Mat3x4 to_mat3x4(const Transform& t) {
    // [R·S | T] with R from the CPU library (glm::mat3 is column-major: r[c][row]).
    const glm::mat3 r = matrix_from_quat(t.rotation);
    Mat3x4 m;
    for (int row = 0; row < 3; ++row)
        m.rows[row] = {r[0][row] * t.scale.x, r[1][row] * t.scale.y, r[2][row] * t.scale.z, t.translation[row]};
    return m;
}

Mat3x4 to_mat3x4(const glm::mat4& m) {
    Mat3x4 r;
    for (int row = 0; row < 3; ++row) r.rows[row] = {m[0][row], m[1][row], m[2][row], m[3][row]};
    return r;
}

Mat3x4 multiply(const Mat3x4& a, const Mat3x4& b) {
    // Row r of a·b = a_r0·b_0 + a_r1·b_1 + a_r2·b_2 + (0,0,0,a_r3): as compose() in the shader.
    Mat3x4 c;
    for (int r = 0; r < 3; ++r) {
        const glm::vec4& ar = a.rows[r];
        c.rows[r] = ar.x * b.rows[0] + ar.y * b.rows[1] + ar.z * b.rows[2] + glm::vec4(0, 0, 0, ar.w);
    }
    return c;
}

// ------------------------------------------------------------------------------------------------
// Skeleton
// ------------------------------------------------------------------------------------------------
int Skeleton::depth() const {
    std::vector<int> d(parents.size(), 1);
    int deepest = 0;
    for (std::size_t j = 0; j < parents.size(); ++j) {
        const int p = parents[j];
        if (p >= 0 && static_cast<std::size_t>(p) < j) d[j] = d[static_cast<std::size_t>(p)] + 1;
        deepest = std::max(deepest, d[j]);
    }
    return deepest;
}

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::quat& q) {
    return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

[[noreturn]] void joint_error(std::size_t j, const std::string& what) {
    throw InvalidInput("skeleton joint " + std::to_string(j) + ": " + what);
}

std::string num(double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
}

}  // namespace

void Skeleton::validate() const {
    const std::size_t n = parents.size();
    if (n == 0) throw InvalidInput("skeleton has no joints");
    if (rest_pose.size() != n)
        throw InvalidInput("skeleton has " + std::to_string(n) + " parents but " +
                           std::to_string(rest_pose.size()) + " rest transforms");
    if (!joint_names.empty() && joint_names.size() != n)
        throw InvalidInput("skeleton has " + std::to_string(n) + " joints but " +
                           std::to_string(joint_names.size()) + " names");
    if (!inverse_bind.empty() && inverse_bind.size() != n)
        throw InvalidInput("skeleton has " + std::to_string(n) + " joints but " +
                           std::to_string(inverse_bind.size()) + " inverse bind matrices");
    for (std::size_t j = 0; j < n; ++j) {
        const int p = parents[j];
        if (p < -1 || (p >= 0 && static_cast<std::size_t>(p) >= j))
            joint_error(j, "parent " + std::to_string(p) +
                               " is not a joint before it (joints must be parent-before-child)");
        const Transform& t = rest_pose[j];
        if (!finite(t.translation)) joint_error(j, "rest translation is not finite");
        if (!finite(t.scale)) joint_error(j, "rest scale is not finite");
        if (!finite(t.rotation)) joint_error(j, "rest rotation is not finite");
        if (glm::dot(t.rotation, t.rotation) < 1e-12f) joint_error(j, "rest rotation is zero");
        if (!inverse_bind.empty())
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (!std::isfinite(inverse_bind[j][c][r])) joint_error(j, "inverse bind matrix is not finite");
    }
    std::vector<char> has_slot(n, 0);
    for (std::size_t s = 0; s < morph_slots.size(); ++s) {
        const MorphSlot& m = morph_slots[s];
        const std::string who = "skeleton morph slot " + std::to_string(s) + " (joint " + std::to_string(m.joint) + ")";
        if (m.joint < 0 || static_cast<std::size_t>(m.joint) >= n)
            throw InvalidInput(who + ": joint out of range (the skeleton has " + std::to_string(n) + " joints)");
        if (has_slot[static_cast<std::size_t>(m.joint)]++) throw InvalidInput(who + ": the joint has another slot");
        if (m.defaults.empty()) throw InvalidInput(who + ": no weights (a slot has one per morph target)");
        for (float w : m.defaults)
            if (!std::isfinite(w)) throw InvalidInput(who + ": a default weight is not finite");
    }
}

std::size_t Skeleton::weight_count() const {
    std::size_t n = 0;
    for (const MorphSlot& m : morph_slots) n += m.defaults.size();
    return n;
}

std::ptrdiff_t Skeleton::weight_offset(int joint) const {
    std::ptrdiff_t at = 0;
    for (const MorphSlot& m : morph_slots) {
        if (m.joint == joint) return at;
        at += static_cast<std::ptrdiff_t>(m.defaults.size());
    }
    return -1;
}

// ------------------------------------------------------------------------------------------------
// Clip
// ------------------------------------------------------------------------------------------------
namespace {
// Empty when the key times are usable: at least one, finite, strictly increasing.
std::string key_time_problem(const std::vector<float>& times) {
    if (times.empty()) return "no keys";
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k])) return "key " + std::to_string(k) + ": time is not finite";
        if (k > 0 && !(times[k] > times[k - 1]))
            return "key " + std::to_string(k) + ": time " + num(times[k]) + " is not greater than key " +
                   std::to_string(k - 1) + "'s time " + num(times[k - 1]) + " (key times must be strictly increasing)";
    }
    return {};
}
}  // namespace

Clip Clip::build(std::string name, std::vector<Track> tracks, std::size_t joint_count,
                 std::vector<WeightTrack> weight_tracks) {
    Clip clip;
    clip.name = std::move(name);
    auto fail = [&](std::size_t i, const Track& tr, const std::string& what) {
        throw InvalidInput("clip '" + clip.name + "': track " + std::to_string(i) + " (joint " +
                           std::to_string(tr.joint) + " " + std::string(path_name(tr.path)) + "): " + what);
    };
    std::vector<int> seen(joint_count * 3, -1);
    bool any = false;
    float start = 0, end = 0;
    auto extend = [&](const std::vector<float>& times) {  // the clip's range over every track
        start = any ? std::min(start, times.front()) : times.front();
        end = any ? std::max(end, times.back()) : times.back();
        any = true;
    };
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        Track& tr = tracks[i];
        if (tr.joint < 0 || static_cast<std::size_t>(tr.joint) >= joint_count)
            fail(i, tr, "joint index out of range (the skeleton has " + std::to_string(joint_count) + " joints)");
        const int p = static_cast<int>(tr.path);
        if (p < 0 || p > 2) fail(i, tr, "unknown path " + std::to_string(p));
        const int ip = static_cast<int>(tr.interpolation);
        if (ip < 0 || ip > 2) fail(i, tr, "unknown interpolation " + std::to_string(ip));
        int& slot = seen[static_cast<std::size_t>(tr.joint) * 3 + static_cast<std::size_t>(p)];
        if (slot >= 0) fail(i, tr, "the same joint and path as track " + std::to_string(slot));
        slot = static_cast<int>(i);
        const std::size_t keys = tr.times.size();
        if (std::string why = key_time_problem(tr.times); !why.empty()) fail(i, tr, why);
        const std::size_t comps = static_cast<std::size_t>(components(tr.path));
        const std::size_t per_key = tr.interpolation == Interpolation::cubic_spline ? 3 : 1;
        const std::size_t expected = keys * per_key * comps;
        if (tr.values.size() != expected)
            fail(i, tr, std::to_string(keys) + " keys of " + std::string(interpolation_name(tr.interpolation)) +
                            " " + std::string(path_name(tr.path)) + " need " + std::to_string(expected) +
                            " values, got " + std::to_string(tr.values.size()));
        for (std::size_t v = 0; v < tr.values.size(); ++v)
            if (!std::isfinite(tr.values[v]))
                fail(i, tr, "key " + std::to_string(v / (comps * per_key)) + ": value is not finite");
        if (tr.path == TrackPath::rotation) {
            // Files in the wild store keys off unit length (2e-4): normalize the values (for
            // CUBICSPLINE the middle element of each triple; tangents are kept as stored).
            for (std::size_t k = 0; k < keys; ++k) {
                float* q = tr.values.data() + (k * per_key + (per_key == 3 ? 1 : 0)) * 4;
                const double n2 = double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3];
                if (!(n2 > 1e-12)) fail(i, tr, "key " + std::to_string(k) + ": rotation is zero");
                const double inv = 1.0 / std::sqrt(n2);
                for (int c = 0; c < 4; ++c) q[c] = static_cast<float>(q[c] * inv);
            }
        }
        extend(tr.times);
    }
    std::vector<int> weighted(joint_count, -1);
    for (std::size_t i = 0; i < weight_tracks.size(); ++i) {
        const WeightTrack& tr = weight_tracks[i];
        auto wfail = [&](const std::string& what) {
            throw InvalidInput("clip '" + clip.name + "': weight track " + std::to_string(i) + " (joint " +
                               std::to_string(tr.joint) + "): " + what);
        };
        if (tr.joint < 0 || static_cast<std::size_t>(tr.joint) >= joint_count)
            wfail("joint index out of range (the skeleton has " + std::to_string(joint_count) + " joints)");
        int& slot = weighted[static_cast<std::size_t>(tr.joint)];
        if (slot >= 0) wfail("the same joint as weight track " + std::to_string(slot));
        slot = static_cast<int>(i);
        const int ip = static_cast<int>(tr.interpolation);
        if (ip < 0 || ip > 2) wfail("unknown interpolation " + std::to_string(ip));
        if (tr.targets == 0) wfail("no morph targets (K = 0)");
        if (std::string why = key_time_problem(tr.times); !why.empty()) wfail(why);
        const std::size_t per_key = (tr.interpolation == Interpolation::cubic_spline ? 3 : 1) * std::size_t(tr.targets);
        if (tr.values.size() != tr.times.size() * per_key)
            wfail(std::to_string(tr.times.size()) + " keys of " + std::string(interpolation_name(tr.interpolation)) +
                  " weights for " + std::to_string(tr.targets) + " targets need " +
                  std::to_string(tr.times.size() * per_key) + " values, got " + std::to_string(tr.values.size()));
        for (std::size_t v = 0; v < tr.values.size(); ++v)
            if (!std::isfinite(tr.values[v])) wfail("key " + std::to_string(v / per_key) + ": weight is not finite");
        extend(tr.times);
    }
    clip.tracks = std::move(tracks);
    clip.weight_tracks = std::move(weight_tracks);
    clip.start_time = start;
    clip.end_time = end;
    return clip;
}

float clip_time(const Clip& clip, float time, WrapMode wrap) {
    return clip_time(clip.start_time, clip.end_time, time, wrap);
}

float clip_time(float start, float end, float time, WrapMode wrap) {
    if (std::isnan(time)) throw InvalidInput("time is NaN");
    if (wrap == WrapMode::loop) {
        if (std::isinf(time)) throw InvalidInput("time is infinite (cannot loop it)");
        const float duration = end - start;
        if (!(duration > 0)) return start;
        float r = std::fmod(time - start, duration);
        if (r < 0) r += duration;
        return std::min(start + r, end);
    }
    return std::clamp(time, start, end);
}

}  // namespace quatvk::anim
