// Compact clips: the encoder (resampling, stripping, ranges, the bit-count search) and the CPU
// decoder. Format: shaders/shared.h ("Compact clips"); the GPU decoder: shaders/anim_compact.glsl.
//
// The search, per clip, on the first skeleton that can play it, measured by the virtual-vertex
// formula (math/virtual_vertex.hpp) through the hierarchy, at every sample:
//  1. each track, joint by joint, becomes the rest value, else one constant, else animated —
//     the first that keeps every joint within half the bound (the rest is the keys' budget);
//  2. per segment of 16 samples, every component starts at the bits a local estimate asks for
//     (its range, the joint's reach to its descendants' vertices) plus a margin, raised until the
//     segment is within 95 % of the bound; then, round after round, each component loses a bit
//     where every joint stays within it. Rounds share the bound between the joints of a chain
//     instead of giving it to the first one tried (ACL raises bits from a per-joint start; this
//     lowers them from a safe one, per component where ACL has one rate per track).
// A change re-poses only the changed joint's descendants (their reference and current model
// transforms are kept), which is what makes the search affordable.
#include "anim/compact.hpp"

#include <quatvk/compare.hpp>

#include "math/virtual_vertex.hpp"
#include "shared.h"  // shaders/shared.h: the format

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

namespace quatvk::anim::compact {

namespace {

constexpr std::uint32_t kSegment = QUATVK_COMPACT_SEGMENT;
constexpr std::uint32_t kMaxBits = QUATVK_COMPACT_MAX_BITS;
constexpr std::uint32_t kMaxSamples = 1u << 24;

std::uint32_t f2u(float f) { return std::bit_cast<std::uint32_t>(f); }
float u2f(std::uint32_t u) { return std::bit_cast<float>(u); }

// The decoder's arithmetic (anim_compact.glsl compact_component), float.
float decode_component(float clip_lo, float clip_extent, std::uint32_t min8, std::uint32_t ext8, std::uint32_t bits,
                       std::uint32_t code) {
    const float seg_lo = float(min8) * (1.0f / 255.0f), seg_extent = float(ext8) * (1.0f / 255.0f);
    const float f = (float(code) + 0.5f) * std::bit_cast<float>((127u - bits) << 23);  // · 2^−bits, exact
    return clip_lo + (seg_lo + seg_extent * f) * clip_extent;
}

// The bit counts a component may have (4-bit codes, shared.h), and steps between them.
std::uint32_t bits_of_code(std::uint32_t c) { return c < 14 ? c : c == 14 ? 16 : 19; }
std::uint32_t code_of_bits(std::uint32_t b) { return b < 14 ? b : b == 16 ? 14 : 15; }
std::uint32_t allowed_at_least(std::uint32_t b) { return b < 14 ? b : b <= 16 ? 16 : 19; }
std::uint32_t lower_bits(std::uint32_t b) { return b == 19 ? 16 : b == 16 ? 13 : b - 1; }
std::uint32_t higher_bits(std::uint32_t b) { return b < 13 ? b + 1 : b == 13 ? 16 : 19; }

// The stored components of a path: a rotation's three other than d, a vector's x, y, z.
std::uint32_t component(std::uint32_t path, std::uint32_t drop, std::uint32_t i) { return path == 0 && i >= drop ? i + 1 : i; }

// A rotation from its three stored components, component d rebuilt (≥ 0), as the shader does.
glm::vec4 rebuild_rotation(const glm::vec3& v, std::uint32_t drop) {
    const float big = std::sqrt(std::max(0.0f, 1.0f - glm::dot(v, v)));
    glm::vec4 q;
    for (std::uint32_t i = 0, c = 0; i < 4; ++i) q[int(i)] = i == drop ? big : v[int(c++)];
    return q;
}

// Word 1 of a segment entry above its 16 range bits: the bits per component and the drop index.
std::uint32_t pack_bits(const glm::uvec3& b, std::uint32_t drop) {
    return code_of_bits(b.x) | code_of_bits(b.y) << 4 | code_of_bits(b.z) << 8 | drop << 12;
}
void unpack_bits(std::uint32_t packed, glm::uvec3& b, std::uint32_t& drop) {
    b = glm::uvec3(bits_of_code(packed & 15u), bits_of_code((packed >> 4) & 15u), bits_of_code((packed >> 8) & 15u));
    drop = (packed >> 12) & 3u;
}

std::uint32_t read_bits(std::span<const std::uint32_t> w, std::uint64_t bit, std::uint32_t bits) {
    if (bits == 0) return 0;
    const std::size_t i = static_cast<std::size_t>(bit >> 5);
    const std::uint32_t s = static_cast<std::uint32_t>(bit & 31);
    std::uint64_t v = w[i];
    if (i + 1 < w.size()) v |= std::uint64_t(w[i + 1]) << 32;
    return static_cast<std::uint32_t>(v >> s) & ((1u << bits) - 1u);
}

void write_bits(std::vector<std::uint32_t>& w, std::uint64_t bit, std::uint32_t bits, std::uint32_t code) {
    for (std::uint32_t b = 0; b < bits; ++b, ++bit)
        if ((code >> b) & 1u) w[static_cast<std::size_t>(bit >> 5)] |= 1u << (bit & 31);
}

glm::vec4 path_value(const Transform& t, std::uint32_t path) {
    if (path == 0) return {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
    return {path == 1 ? t.translation : t.scale, 0.0f};
}
void set_path(Transform& t, std::uint32_t path, const glm::vec4& v) {
    if (path == 0) t.rotation = glm::quat(v.w, v.x, v.y, v.z);
    else if (path == 1) t.translation = glm::vec3(v);
    else t.scale = glm::vec3(v);
}

struct Header {
    std::uint32_t ranges = 0, animated = 0, segments = 0, records = 0;
    std::uint32_t entries() const { return records + 2 * segments; }
    std::uint32_t data_start() const { return entries() + 2 * segments * animated; }
};

Header header_of(std::span<const std::uint32_t> w) {
    if (w.size() < QUATVK_COMPACT_HEADER_WORDS) return {0, 0, 0, 0xffffffffu};
    return {w[0], w[1], w[2], w[3]};
}

// Words of a constant and of an animated track's clip range, by path.
std::uint32_t constant_words(std::uint32_t path) { return path == 0 ? 4 : 3; }
std::uint32_t range_words(std::uint32_t path) { return path == 0 ? 8 : 6; }

// A track being encoded: its samples, its kind and, when animated, its ranges and bits.
struct TrackCode {
    std::uint32_t joint = 0, path = 0;
    enum Kind { rest, constant, animated } kind = animated;
    glm::vec4 constant_value{0};
    glm::vec4 lo{0}, extent{0};  // the clip range (a rotation's four components)
    // Per segment: the dropped component and, per stored component, min8, ext8 and bits.
    std::vector<std::uint32_t> drop;
    std::vector<glm::uvec3> min8, ext8, bits;
};

}  // namespace

float sample_time(float start, float step, std::uint32_t k) {
    volatile float offset = static_cast<float>(k) * step;  // rounded on its own: never fused into the add
    return start + offset;
}

Sampled sample_uniform(const Skeleton& skeleton, const Clip& clip, double rate) {
    Sampled s;
    s.start = clip.start_time;
    const double duration = double(clip.end_time) - double(clip.start_time);
    // Its own keys where every track with more than one key is LINEAR on the same uniform times
    // (a one-key track is a constant whatever its interpolation).
    static const std::vector<float> none;
    const std::vector<float>* shared = nullptr;
    for (const Track& t : clip.tracks)
        if (!shared && t.times.size() > 1) shared = &t.times;
    const std::vector<float>& times = shared ? *shared : none;
    bool own = shared != nullptr;
    for (const Track& t : clip.tracks)
        own = own && (t.times.size() == 1 || (t.interpolation == Interpolation::linear && t.times == times));
    if (own && times.size() >= 2) {
        const double dt = (double(times.back()) - double(times.front())) / double(times.size() - 1);
        for (std::size_t k = 0; k < times.size() && own; ++k)
            own = std::abs(times[k] - (times.front() + dt * double(k))) <= 1e-3 * dt;
    }
    std::vector<float> at;
    if (own) {
        at = times;
    } else {
        const double n = duration > 0 ? std::round(duration * rate) + 1 : 1;
        if (!(n < kMaxSamples))
            throw InvalidInput("clip '" + clip.name + "': " + std::to_string(duration) + " s at " + std::to_string(rate) +
                               " Hz is over the compact format's 2^24 samples");
        at.resize(static_cast<std::size_t>(n));
        s.step = at.size() > 1 ? static_cast<float>(duration / double(at.size() - 1)) : 0.0f;
        for (std::size_t k = 0; k < at.size(); ++k) at[k] = sample_time(clip.start_time, s.step, static_cast<std::uint32_t>(k));
        s.resampled = true;
    }
    if (at.size() >= kMaxSamples)
        throw InvalidInput("clip '" + clip.name + "': " + std::to_string(at.size()) +
                           " samples, over the compact format's 2^24");
    s.samples = static_cast<std::uint32_t>(at.size());
    s.start = at.front();
    if (own) {  // played at sample_time(k), not the keys' own times: sampled there (floats apart)
        s.step = at.size() >= 2 ? static_cast<float>((double(at.back()) - double(at.front())) / double(at.size() - 1)) : 0.0f;
        for (std::size_t k = 0; k < at.size(); ++k) at[k] = sample_time(s.start, s.step, static_cast<std::uint32_t>(k));
    }
    AnimationSet one{{skeleton}, {clip}};
    std::vector<Instance> inst(at.size());
    for (std::size_t k = 0; k < at.size(); ++k) inst[k] = {0, 0, at[k], WrapMode::clamp};
    s.poses = sample_cpu(one, inst).local;
    return s;
}

namespace {

// The original curve halfway between the samples of S (n − 1 poses of every joint).
std::vector<Transform> sample_midpoints(const Skeleton& skeleton, const Clip& clip, const Sampled& S) {
    if (S.samples < 2) return {};
    AnimationSet one{{skeleton}, {clip}};
    std::vector<Instance> inst(S.samples - 1);
    for (std::uint32_t k = 0; k + 1 < S.samples; ++k)
        inst[k] = {0, 0, static_cast<float>(0.5 * (double(sample_time(S.start, S.step, k)) + double(sample_time(S.start, S.step, k + 1)))),
                   WrapMode::clamp};
    return sample_cpu(one, inst).local;
}

// The encoder's state over one clip: reference and current poses, model transforms, errors.
struct Search {
    const std::vector<int>& parents;
    std::size_t J, n;
    double shell;
    std::vector<std::vector<std::uint32_t>> descendants;  // joint itself first, then in order
    std::vector<quatvk::detail::AffineD> ref_model, local, model;
    std::vector<glm::dvec3> ref_vertices;
    std::vector<Transform> current;
    std::vector<double> error;

    Search(const std::vector<int>& p, const std::vector<Transform>& poses, double shell_distance)
        : parents(p), J(p.size()), n(J ? poses.size() / J : 0), shell(shell_distance), descendants(J),
          ref_model(poses.size()), local(poses.size()), model(poses.size()), ref_vertices(3 * poses.size()),
          current(poses), error(poses.size(), 0.0) {
        for (std::size_t j = 0; j < J; ++j) descendants[j].push_back(static_cast<std::uint32_t>(j));
        for (std::size_t d = 0; d < J; ++d)
            for (int a = parents[d]; a >= 0; a = parents[static_cast<std::size_t>(a)])
                descendants[static_cast<std::size_t>(a)].push_back(static_cast<std::uint32_t>(d));
        for (auto& list : descendants) std::sort(list.begin() + 1, list.end());
        for (std::size_t k = 0; k < n; ++k)
            for (std::size_t j = 0; j < J; ++j) {
                const std::size_t i = k * J + j;
                local[i] = quatvk::detail::local_affine(poses[i]);
                ref_model[i] = parents[j] < 0 ? local[i] : quatvk::detail::compose(ref_model[k * J + std::size_t(parents[j])], local[i]);
                quatvk::detail::joint_vertices(ref_model[i], shell, &ref_vertices[3 * i]);
            }
        model = ref_model;
    }
    // Joint j's current local transforms changed over samples [k0, k1): re-pose its descendants;
    // the largest error among them. With a `limit`, it stops at the first error over it (the
    // state is then half updated: restore() a save() from before).
    double repose(std::size_t j, std::size_t k0, std::size_t k1, double limit = INFINITY, std::size_t* stopped = nullptr) {
        double worst = 0;
        glm::dvec3 v[3];
        for (std::size_t k = k0; k < k1; ++k) {
            if (stopped) *stopped = k;
            local[k * J + j] = quatvk::detail::local_affine(current[k * J + j]);
            for (const std::uint32_t d : descendants[j]) {
                const std::size_t i = k * J + d;
                model[i] = parents[d] < 0 ? local[i] : quatvk::detail::compose(model[k * J + std::size_t(parents[d])], local[i]);
                quatvk::detail::joint_vertices(model[i], shell, v);
                error[i] = quatvk::detail::vertex_error(&ref_vertices[3 * i], v);
                worst = std::max(worst, error[i]);
                if (worst > limit) return worst;
            }
        }
        return worst;
    }
    // What repose(j, k0, k1) changes, copied and put back (cheaper than re-posing a rejected step).
    struct Saved {
        std::vector<quatvk::detail::AffineD> model;
        std::vector<double> error;
        std::vector<quatvk::detail::AffineD> local;
        std::vector<Transform> current;
    };
    void save(std::size_t j, std::size_t k0, std::size_t k1, Saved& s) const {
        s.model.clear(), s.error.clear(), s.local.clear(), s.current.clear();
        for (std::size_t k = k0; k < k1; ++k) {
            s.local.push_back(local[k * J + j]);
            s.current.push_back(current[k * J + j]);
            for (const std::uint32_t d : descendants[j]) {
                s.model.push_back(model[k * J + d]);
                s.error.push_back(error[k * J + d]);
            }
        }
    }
    void restore(std::size_t j, std::size_t k0, std::size_t k1, const Saved& s) {
        std::size_t a = 0, b = 0;
        for (std::size_t k = k0; k < k1; ++k, ++a) {
            local[k * J + j] = s.local[a];
            current[k * J + j] = s.current[a];
            for (const std::uint32_t d : descendants[j]) {
                model[k * J + d] = s.model[b];
                error[k * J + d] = s.error[b++];
            }
        }
    }
    // The largest joint error halfway between samples k and k + 1: the current poses
    // interpolated (slerp on the shortest path, lerp) against the reference there.
    double midpoint_error(std::size_t k, const std::vector<Transform>& mid_reference) const {
        double worst = 0;
        std::vector<quatvk::detail::AffineD> m(J), r(J);
        glm::dvec3 a[3], b[3];
        for (std::size_t j = 0; j < J; ++j) {
            const Transform& x = current[k * J + j];
            const Transform& y = current[(k + 1) * J + j];
            Transform mid = x;
            glm::dquat qa(x.rotation), qb(y.rotation);
            if (glm::dot(qa, qb) < 0) qb = -qb;
            mid.rotation = glm::quat(glm::slerp(qa, qb, 0.5));
            mid.translation = 0.5f * (x.translation + y.translation);
            mid.scale = 0.5f * (x.scale + y.scale);
            const quatvk::detail::AffineD l = quatvk::detail::local_affine(mid);
            const quatvk::detail::AffineD lr = quatvk::detail::local_affine(mid_reference[k * J + j]);
            m[j] = parents[j] < 0 ? l : quatvk::detail::compose(m[std::size_t(parents[j])], l);
            r[j] = parents[j] < 0 ? lr : quatvk::detail::compose(r[std::size_t(parents[j])], lr);
            quatvk::detail::joint_vertices(r[j], shell, a);
            quatvk::detail::joint_vertices(m[j], shell, b);
            worst = std::max(worst, quatvk::detail::vertex_error(a, b));
        }
        return worst;
    }
    double max_error(std::size_t k0, std::size_t k1) const {
        double worst = 0;
        for (std::size_t i = k0 * J; i < k1 * J; ++i) worst = std::max(worst, error[i]);
        return worst;
    }
    // How far joint j's descendants' vertices reach from its origin (for the local estimate).
    double reach(std::size_t j) const {
        double r = shell;
        for (std::size_t k = 0; k < n; ++k)
            for (const std::uint32_t d : descendants[j])
                for (int a = 0; a < 3; ++a)
                    r = std::max(r, glm::length(ref_vertices[3 * (k * J + d) + std::size_t(a)] - ref_model[k * J + j].t));
        return r;
    }
    double parent_scale(std::size_t j) const {  // largest axis length of the parent's frame
        if (parents[j] < 0) return 1;
        double s = 0;
        for (std::size_t k = 0; k < n; ++k)
            for (int a = 0; a < 3; ++a) s = std::max(s, glm::length(ref_model[k * J + std::size_t(parents[j])].m[a]));
        return std::max(s, 1e-30);
    }
};

// One clip being encoded: the samples, the search and the tracks that encode()'s steps share.
struct Encoder {
    const Skeleton& skeleton;
    const Clip& clip;
    const CompressOptions& o;
    ClipBuildReport& rep;
    const Sampled S;
    const std::size_t J, n;
    const std::uint32_t G;  // segments
    Search search;
    std::vector<TrackCode> tracks;     // in joint, path order
    std::vector<TrackCode*> animated;  // of tracks, in the same order
    std::vector<double> reach, pscale;  // per joint: Search::reach, Search::parent_scale

    Encoder(const Skeleton& sk, const Clip& c, const CompressOptions& options, ClipBuildReport& report)
        : skeleton(sk), clip(c), o(options), rep(report), S(sample_uniform(sk, c, options.rate)), J(sk.joint_count()),
          n(S.samples), G(static_cast<std::uint32_t>((n + kSegment - 1) / kSegment)), search(sk.parents, S.poses, options.shell) {
        for (const Track& t : clip.tracks) {
            TrackCode code;
            code.joint = static_cast<std::uint32_t>(t.joint);
            code.path = static_cast<std::uint32_t>(t.path);
            tracks.push_back(std::move(code));
        }
        std::sort(tracks.begin(), tracks.end(), [](const TrackCode& a, const TrackCode& b) {
            return a.joint != b.joint ? a.joint < b.joint : a.path < b.path;
        });
    }

    glm::vec4 raw(const TrackCode& t, std::size_t k) const { return path_value(S.poses[k * J + t.joint], t.path); }
    // The value as stored: a rotation of the sign that makes its segment's dropped component ≥ 0.
    glm::vec4 stored(const TrackCode& t, std::size_t k) const {
        glm::vec4 v = raw(t, k);
        if (t.path == 0 && v[int(t.drop[k / kSegment])] < 0) v = -v;
        return v;
    }
    void set_all(const TrackCode& t, const glm::vec4& v) {
        for (std::size_t k = 0; k < n; ++k) set_path(search.current[k * J + t.joint], t.path, v);
    }

    // 1. Rest, constant or animated; false where a range is over a float (rep.note says so).
    bool classify_tracks() {
        for (TrackCode& t : tracks)
            if (!classify(t)) return false;
        return true;
    }
    bool classify(TrackCode& t) {
        const double class_target = 0.5 * o.error;
        glm::vec4 rv = path_value(skeleton.rest_pose[t.joint], t.path);
        if (t.path == 0) rv /= std::sqrt(glm::dot(rv, rv));
        bool exact = true;  // every sample the rest value itself (a one-key track of the rest, often): nothing moves
        for (std::size_t k = 0; k < n && exact; ++k) exact = raw(t, k) == rv;
        if (exact) {
            t.kind = TrackCode::rest;
            return true;
        }
        // A try stops at the first sample over the bound; `touched` samples are re-posed back.
        std::size_t touched = 0, stop = 0;
        set_all(t, rv);
        if (search.repose(t.joint, 0, n, class_target, &stop) <= class_target) {
            t.kind = TrackCode::rest;
            return true;
        }
        touched = stop + 1;
        glm::vec4 c = raw(t, n / 2);  // a rotation: the middle sample, exact in four floats
        if (t.path != 0) {
            glm::vec4 lo(INFINITY), hi(-INFINITY);
            for (std::size_t k = 0; k < n; ++k) {
                lo = glm::min(lo, raw(t, k));
                hi = glm::max(hi, raw(t, k));
            }
            c = glm::vec4(glm::vec3((lo + hi) * 0.5f), 0.0f);
        }
        t.constant_value = c;
        set_all(t, c);
        if (search.repose(t.joint, 0, n, class_target, &stop) <= class_target) {
            t.kind = TrackCode::constant;
            return true;
        }
        touched = std::max(touched, stop + 1);
        t.kind = TrackCode::animated;
        for (std::size_t k = 0; k < n; ++k) set_path(search.current[k * J + t.joint], t.path, raw(t, k));
        search.repose(t.joint, 0, touched);
        choose_drops(t);
        return set_clip_range(t);
    }
    // Per segment, the dropped component: the one farthest from 0 at every sample.
    void choose_drops(TrackCode& t) const {
        t.drop.assign(G, 0u);
        for (std::uint32_t g = 0; t.path == 0 && g < G; ++g) {
            float best = -1;
            for (std::uint32_t d = 0; d < 4; ++d) {
                float m = INFINITY;
                for (std::size_t k = std::size_t(g) * kSegment; k < std::min<std::size_t>(n, (g + 1) * std::size_t(kSegment)); ++k)
                    m = std::min(m, std::abs(raw(t, k)[int(d)]));
                if (m > best) best = m, t.drop[g] = d;
            }
        }
    }
    bool set_clip_range(TrackCode& t) {
        glm::vec4 lo(INFINITY), hi(-INFINITY);
        for (std::size_t k = 0; k < n; ++k) {
            lo = glm::min(lo, stored(t, k));
            hi = glm::max(hi, stored(t, k));
        }
        t.lo = lo;
        t.extent = hi - lo;
        for (int c4 = 0; c4 < 4; ++c4)  // lo + extent must reach hi in float
            while (t.lo[c4] + t.extent[c4] < hi[c4]) t.extent[c4] = std::nextafter(t.extent[c4], INFINITY);
        if (!std::isfinite(t.extent.x + t.extent.y + t.extent.z + t.extent.w)) {
            rep.note = "joint " + std::to_string(t.joint) + " " + std::string(path_name(TrackPath(t.path))) + ": range over a float";
            return false;
        }
        return true;
    }

    // The decoded value of an animated track at sample k with its segment's codes.
    glm::vec4 quantize(const TrackCode& t, std::uint32_t g, std::size_t k, glm::uvec3* codes) const {
        const glm::vec4 v = stored(t, k);
        glm::vec3 d;
        for (std::uint32_t i = 0; i < 3; ++i) {
            const int c = int(component(t.path, t.drop[g], i));
            const std::uint32_t b = t.bits[g][int(i)];
            std::uint32_t code = 0;
            const double seg_lo = t.min8[g][int(i)] / 255.0, seg_ext = t.ext8[g][int(i)] / 255.0;
            if (b > 0 && seg_ext > 0 && t.extent[c] > 0) {  // the cell the value is in
                const double norm = (double(v[c]) - double(t.lo[c])) / double(t.extent[c]);
                const double q = std::floor((norm - seg_lo) / seg_ext * double(1u << b));
                code = static_cast<std::uint32_t>(std::clamp(q, 0.0, double((1u << b) - 1u)));
            }
            if (codes) (*codes)[int(i)] = code;
            d[int(i)] = decode_component(t.lo[c], t.extent[c], t.min8[g][int(i)], t.ext8[g][int(i)], b, code);
        }
        return t.path == 0 ? rebuild_rotation(d, t.drop[g]) : glm::vec4(d, 0.0f);
    }
    double apply(const TrackCode& t, std::uint32_t g, std::size_t k0, std::size_t k1) {
        for (std::size_t k = k0; k < k1; ++k) set_path(search.current[k * J + t.joint], t.path, quantize(t, g, k, nullptr));
        return search.repose(t.joint, k0, k1);
    }

    // 2. Bits per segment. Every segment within the bound at its samples; then halfway between
    // samples, where the decoded keys' interpolation may stray further (a fast turn): a segment
    // next to a midpoint over 97 % of the bound is searched again for less. (The final
    // measurement, anim::build's, is against the original curve with sample_cpu.) False where a
    // segment's search fails (rep.note says so).
    bool search_bits() {
        for (TrackCode& t : tracks)
            if (t.kind == TrackCode::animated) animated.push_back(&t);
        reach.assign(J, 0);
        pscale.assign(J, 1);
        for (TrackCode* t : animated) {
            if (reach[t->joint] == 0) reach[t->joint] = search.reach(t->joint);
            pscale[t->joint] = search.parent_scale(t->joint);
        }
        for (TrackCode* t : animated) {
            t->min8.assign(G, glm::uvec3(0));
            t->ext8.assign(G, glm::uvec3(0));
            t->bits.assign(G, glm::uvec3(0));
        }
        std::vector<double> seg_target(G, 0.95 * o.error);
        for (std::uint32_t g = 0; g < G; ++g)
            if (!search_segment(g, seg_target[g])) return false;
        const std::vector<Transform> mid_reference = sample_midpoints(skeleton, clip, S);
        for (int pass = 0; pass < 6; ++pass) {
            std::vector<char> redo(G, 0);
            for (std::size_t k = 0; k + 1 < n; ++k)
                if (search.midpoint_error(k, mid_reference) > 0.97 * o.error) redo[k / kSegment] = redo[(k + 1) / kSegment] = 1;
            bool any = false;
            for (std::uint32_t g = 0; g < G; ++g)
                if (redo[g]) {
                    any = true;
                    seg_target[g] *= 0.7;
                    if (!search_segment(g, seg_target[g])) return false;
                }
            if (!any) break;
        }
        return true;
    }
    // One segment's ranges and bits within `seg_target` at its samples; false where even the
    // most bits a component has do not reach it (rep.note says so).
    bool search_segment(std::uint32_t g, double seg_target) {
        const std::size_t k0 = std::size_t(g) * kSegment, k1 = std::min<std::size_t>(n, k0 + kSegment);
        estimate_bits(g, k0, k1, seg_target);
        if (!raise_bits_until_within(g, k0, k1, seg_target)) return false;
        lower_bits_while_within(g, k0, k1, seg_target);
        return true;
    }
    // Every component's segment range, and the bits a local estimate asks for plus a margin.
    void estimate_bits(std::uint32_t g, std::size_t k0, std::size_t k1, double seg_target) {
        for (TrackCode* t : animated) {
            for (std::uint32_t i = 0; i < 3; ++i) {
                const int c = int(component(t->path, t->drop[g], i));
                double lo = 1, hi = 0;
                for (std::size_t k = k0; k < k1; ++k) {
                    const double norm = t->extent[c] > 0 ? (double(stored(*t, k)[c]) - t->lo[c]) / t->extent[c] : 0.0;
                    lo = std::min(lo, norm);
                    hi = std::max(hi, norm);
                }
                const std::uint32_t m8 = static_cast<std::uint32_t>(std::clamp(std::floor(lo * 255.0), 0.0, 255.0));
                const std::uint32_t x8 = static_cast<std::uint32_t>(std::clamp(std::ceil(hi * 255.0), double(m8), 255.0)) - m8;
                t->min8[g][int(i)] = m8;
                t->ext8[g][int(i)] = x8;
                // The local estimate: a component's rounding moves the joint's vertices by about
                // its error times the reach (rotations) or the parent's scale (translations).
                const double span = x8 / 255.0 * t->extent[c];
                const double allowed = t->path == 1 ? seg_target / (std::sqrt(3.0) * pscale[t->joint])
                                                    : seg_target / (4 * std::sqrt(3.0) * reach[t->joint]);
                std::uint32_t b = 0;
                if (span > 0) b = static_cast<std::uint32_t>(std::ceil(std::log2(span / (2 * allowed) + 1))) + 2;
                t->bits[g][int(i)] = allowed_at_least(std::min(b, kMaxBits));
            }
        }
    }
    // Every component raised a step until the segment is within the bound; false (rep.note)
    // where all are at the most bits.
    bool raise_bits_until_within(std::uint32_t g, std::size_t k0, std::size_t k1, double seg_target) {
        for (;;) {
            double worst = 0;
            for (TrackCode* t : animated) worst = std::max(worst, apply(*t, g, k0, k1));
            worst = std::max(worst, search.max_error(k0, k1));
            if (worst <= seg_target) return true;
            bool raised = false;
            for (TrackCode* t : animated)
                for (int c = 0; c < 3; ++c)
                    if (t->bits[g][c] < kMaxBits && t->ext8[g][c] > 0) {
                        t->bits[g][c] = higher_bits(t->bits[g][c]);
                        raised = true;
                    }
            if (!raised) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "%.3g over the bound at %u bits a component (samples %zu-%zu)", worst,
                              kMaxBits, k0, k1 - 1);
                rep.note = buf;
                return false;
            }
        }
    }
    // Round after round, each component loses a bit where every joint stays within the bound,
    // a rejected step undone from a copy of what it re-posed.
    void lower_bits_while_within(std::uint32_t g, std::size_t k0, std::size_t k1, double seg_target) {
        Search::Saved saved;
        for (bool changed = true; changed;) {
            changed = false;
            for (auto it = animated.rbegin(); it != animated.rend(); ++it) {
                TrackCode& t = **it;
                for (int c = 0; c < 3; ++c) {
                    const std::uint32_t was = t.bits[g][c];
                    if (was == 0) continue;
                    search.save(t.joint, k0, k1, saved);
                    t.bits[g][c] = lower_bits(was);
                    for (std::size_t k = k0; k < k1; ++k) set_path(search.current[k * J + t.joint], t.path, quantize(t, g, k, nullptr));
                    if (search.repose(t.joint, k0, k1, seg_target) <= seg_target) {
                        changed = true;
                    } else {
                        t.bits[g][c] = was;
                        search.restore(t.joint, k0, k1, saved);
                    }
                }
            }
        }
    }

    // 3. The words; false where they are over 2^31 (rep.note says so).
    bool write_words(Encoded& out) {
        Header h;
        std::uint32_t constant_total = 0, range_total = 0;
        for (const TrackCode& t : tracks) {
            if (t.kind == TrackCode::constant) constant_total += constant_words(t.path);
            if (t.kind == TrackCode::animated) ++h.animated, range_total += range_words(t.path);
        }
        h.segments = G;
        h.records = (QUATVK_COMPACT_HEADER_WORDS + constant_total + range_total + 1) & ~1u;
        std::vector<std::uint32_t> seg_first(G), seg_bps(G);
        std::uint64_t word = h.data_start();
        for (std::uint32_t g = 0; g < G; ++g) {
            std::uint32_t bps = 0;
            for (TrackCode* t : animated) bps += t->bits[g].x + t->bits[g].y + t->bits[g].z;
            const std::size_t len = std::min<std::size_t>(n - std::size_t(g) * kSegment, kSegment);
            seg_first[g] = static_cast<std::uint32_t>(word);
            seg_bps[g] = bps;
            word += (std::uint64_t(bps) * len + 31) / 32;
        }
        word += QUATVK_COMPACT_PAD_WORDS;
        if (word >= (std::uint64_t(1) << 31)) {
            rep.note = "over 2^31 words";
            return false;
        }
        std::vector<std::uint32_t>& w = out.words;
        w.assign(static_cast<std::size_t>(word), 0u);
        h.ranges = QUATVK_COMPACT_HEADER_WORDS + constant_total;
        w[0] = h.ranges;
        w[1] = h.animated;
        w[2] = h.segments;
        w[3] = h.records;
        write_tracks(out, constant_total);
        for (std::uint32_t g = 0; g < G; ++g) write_segment(w, h, g, seg_first[g], seg_bps[g]);
        return true;
    }
    // The constants, then the animated tracks' clip ranges; the paths table and the track counts.
    void write_tracks(Encoded& out, std::uint32_t constant_total) {
        std::vector<std::uint32_t>& w = out.words;
        std::uint32_t cw = QUATVK_COMPACT_HEADER_WORDS, rw = QUATVK_COMPACT_HEADER_WORDS + constant_total;
        for (const TrackCode& t : tracks) {
            const std::uint32_t j = t.joint, p = t.path;
            if (t.kind == TrackCode::rest) {
                ++rep.default_tracks;
                continue;
            }
            out.paths[j] |= kHasTrack << p;
            if (t.kind == TrackCode::constant) {
                ++rep.constant_tracks;
                for (std::uint32_t c = 0; c < constant_words(p); ++c) w[cw++] = f2u(t.constant_value[int(c)]);
                continue;
            }
            ++rep.animated_tracks;
            out.paths[j] |= kAnimated << p;
            const std::uint32_t comps = range_words(p) / 2;
            for (std::uint32_t c = 0; c < comps; ++c) {
                w[rw + c] = f2u(t.lo[int(c)]);
                w[rw + comps + c] = f2u(t.extent[int(c)]);
            }
            rw += 2 * comps;
        }
    }
    // Segment g's record, its animated tracks' entries and their codes, sample by sample.
    void write_segment(std::vector<std::uint32_t>& w, const Header& h, std::uint32_t g, std::uint32_t first, std::uint32_t bps) const {
        w[h.records + 2 * g] = first;
        w[h.records + 2 * g + 1] = bps;
        const std::size_t k0 = std::size_t(g) * kSegment, k1 = std::min<std::size_t>(n, k0 + kSegment);
        std::uint64_t offset = 0;  // within a sample
        for (std::size_t a = 0; a < animated.size(); ++a) {
            const TrackCode& t = *animated[a];
            const glm::uvec3 m = t.min8[g], x = t.ext8[g], b = t.bits[g];
            const std::size_t e = h.entries() + 2 * (std::size_t(g) * h.animated + a);
            w[e] = m.x | m.y << 8 | m.z << 16 | x.x << 24;
            w[e + 1] = x.y | x.z << 8 | pack_bits(b, t.drop[g]) << 16;
            for (std::size_t k = k0; k < k1; ++k) {
                glm::uvec3 codes;
                quantize(t, g, k, &codes);
                std::uint64_t at = std::uint64_t(first) * 32 + std::uint64_t(k - k0) * bps + offset;
                for (int c = 0; c < 3; ++c) {
                    write_bits(w, at, b[c], codes[c]);
                    at += b[c];
                }
            }
            offset += b.x + b.y + b.z;
        }
    }
};

}  // namespace

Encoded encode(const Skeleton& skeleton, const Clip& clip, std::uint32_t table, const CompressOptions& o) {
    Encoded out;
    Encoder e(skeleton, clip, o, out.report);
    out.samples = e.S.samples;
    out.start = e.S.start;
    out.step = e.S.step;
    out.paths.assign(table, 0u);
    ClipBuildReport& rep = out.report;
    rep.samples = e.S.samples;
    rep.rate = e.S.step > 0 ? 1.0 / double(e.S.step) : 0.0;
    rep.resampled = e.S.resampled;
    rep.joints = static_cast<std::uint32_t>(e.J);
    if (e.classify_tracks() && e.search_bits() && e.write_words(out)) rep.compact = true;
    return out;
}

void check(const View& v, const std::string& who) {
    auto bad = [&](const std::string& what) { throw InvalidInput(who + ": corrupt: compact clip " + what); };
    const Header h = header_of(v.words);
    if (h.records == 0xffffffffu) bad("header");
    const std::uint64_t size = v.words.size();
    if (v.samples == 0 || v.samples >= kMaxSamples) bad("sample count");
    const std::uint64_t G = (std::uint64_t(v.samples) + kSegment - 1) / kSegment;
    if (h.segments != G) bad("header");
    std::uint64_t animated = 0, constant_total = 0, range_total = 0;
    std::vector<std::uint32_t> animated_paths;
    for (const std::uint32_t p : v.paths) {
        if (p & ~0x3fu) bad("joint paths");
        for (std::uint32_t k = 0; k < 3; ++k) {
            if (!((p >> k) & 1u)) {
                if ((p >> (3 + k)) & 1u) bad("joint paths");
                continue;
            }
            if ((p >> (3 + k)) & 1u) {
                ++animated, range_total += range_words(k);
                animated_paths.push_back(k);
            } else {
                constant_total += constant_words(k);
            }
        }
    }
    if (animated != h.animated || h.ranges != QUATVK_COMPACT_HEADER_WORDS + constant_total) bad("track counts");
    if (h.records != ((QUATVK_COMPACT_HEADER_WORDS + constant_total + range_total + 1) & ~std::uint64_t(1)) ||
        std::uint64_t(h.records) + 2 * G * (1 + animated) > size)
        bad("record offset");
    // Every segment's data, at its bits per sample, after the last and inside the words.
    std::uint64_t expect = h.data_start();
    for (std::uint64_t g = 0; g < G; ++g) {
        const std::uint32_t first = v.words[h.records + 2 * g], bps = v.words[h.records + 2 * g + 1];
        std::uint64_t sum = 0;
        for (std::uint32_t a = 0; a < h.animated; ++a) {
            const std::uint32_t e0 = v.words[h.entries() + 2 * (g * h.animated + a)];
            const std::uint32_t e1 = v.words[h.entries() + 2 * (g * h.animated + a) + 1];
            glm::uvec3 b;
            std::uint32_t drop;
            unpack_bits(e1 >> 16, b, drop);
            if (drop > (animated_paths[a] == 0 ? 3u : 0u)) bad("bits");
            const std::uint32_t m[3] = {e0 & 255u, (e0 >> 8) & 255u, (e0 >> 16) & 255u};
            const std::uint32_t x[3] = {e0 >> 24, e1 & 255u, (e1 >> 8) & 255u};
            for (int c = 0; c < 3; ++c)
                if (m[c] + x[c] > 255u) bad("segment range");
            sum += b.x + b.y + b.z;
        }
        const std::uint64_t len = std::min<std::uint64_t>(v.samples - g * kSegment, kSegment);
        if (first != expect || bps != sum) bad("segment " + std::to_string(g));
        expect += (sum * len + 31) / 32;
    }
    if (expect + QUATVK_COMPACT_PAD_WORDS > size) bad("data");
    for (std::uint64_t i = QUATVK_COMPACT_HEADER_WORDS; i < QUATVK_COMPACT_HEADER_WORDS + constant_total; ++i)
        if (!std::isfinite(u2f(v.words[i]))) bad("constant");
    std::uint64_t r = QUATVK_COMPACT_HEADER_WORDS + constant_total;
    for (const std::uint32_t p : animated_paths) {
        const std::uint32_t comps = range_words(p) / 2;
        for (std::uint32_t c = 0; c < 2 * comps; ++c) {
            const float f = u2f(v.words[r + c]);
            if (!std::isfinite(f) || (c >= comps && f < 0)) bad("range");
        }
        r += 2 * comps;
    }
}

std::size_t word_count(const View& v) {
    const Header h = header_of(v.words);
    const std::uint32_t last = h.segments - 1;
    const std::uint64_t len = v.samples - std::uint64_t(last) * kSegment;
    return static_cast<std::size_t>(v.words[h.records + 2 * last] +
                                    (std::uint64_t(v.words[h.records + 2 * last + 1]) * len + 31) / 32 +
                                    QUATVK_COMPACT_PAD_WORDS);
}

void decode_sample(const View& v, std::uint32_t k, std::span<Transform> out) {
    const Header h = header_of(v.words);
    const std::uint32_t g = k / kSegment;
    const std::uint64_t first = v.words[h.records + 2 * g], bps = v.words[h.records + 2 * g + 1];
    std::uint64_t bit = first * 32 + std::uint64_t(k % kSegment) * bps;
    std::uint32_t cw = QUATVK_COMPACT_HEADER_WORDS, ai = 0, rw = cw;
    for (std::size_t j = 0; j < v.paths.size(); ++j)  // the ranges follow the constants
        for (std::uint32_t p = 0; p < 3; ++p)
            if (((v.paths[j] >> p) & kHasTrack) && !((v.paths[j] >> p) & kAnimated)) rw += constant_words(p);
    for (std::size_t j = 0; j < v.paths.size(); ++j) {
        for (std::uint32_t p = 0; p < 3; ++p) {
            const std::uint32_t paths = v.paths[j];
            if (!((paths >> p) & kHasTrack)) continue;
            glm::vec4 value(0.0f);
            if (!((paths >> p) & kAnimated)) {
                for (std::uint32_t c = 0; c < constant_words(p); ++c) value[int(c)] = u2f(v.words[cw++]);
            } else {
                const std::size_t e = h.entries() + 2 * (std::size_t(g) * h.animated + ai);
                const std::uint32_t e0 = v.words[e], e1 = v.words[e + 1];
                const std::uint32_t m[3] = {e0 & 255u, (e0 >> 8) & 255u, (e0 >> 16) & 255u};
                const std::uint32_t x[3] = {e0 >> 24, e1 & 255u, (e1 >> 8) & 255u};
                glm::uvec3 b;
                std::uint32_t drop;
                unpack_bits(e1 >> 16, b, drop);
                const std::uint32_t comps = range_words(p) / 2;
                glm::vec3 d;
                for (std::uint32_t i = 0; i < 3; ++i) {
                    const std::uint32_t c = component(p, drop, i);
                    const std::uint32_t code = read_bits(v.words, bit, b[int(i)]);
                    bit += b[int(i)];
                    d[int(i)] = decode_component(u2f(v.words[rw + c]), u2f(v.words[rw + comps + c]), m[i], x[i], b[int(i)], code);
                }
                rw += 2 * comps;
                ++ai;
                value = p == 0 ? rebuild_rotation(d, drop) : glm::vec4(d, 0.0f);
            }
            set_path(out[j], p, value);
        }
    }
}

}  // namespace quatvk::anim::compact

namespace quatvk::anim::compact {

Clip to_clip(const View& v, float start, float step, float end) {
    const std::size_t table = v.paths.size();
    std::vector<Track> tracks;
    std::vector<std::size_t> index(3 * table, SIZE_MAX);
    for (std::size_t j = 0; j < table; ++j)
        for (std::uint32_t p = 0; p < 3; ++p)
            if ((v.paths[j] >> p) & kHasTrack) {
                index[3 * j + p] = tracks.size();
                Track t;
                t.joint = static_cast<int>(j);
                t.path = static_cast<TrackPath>(p);
                tracks.push_back(std::move(t));
            }
    std::vector<Transform> pose(table);
    for (std::uint32_t k = 0; k < v.samples; ++k) {
        decode_sample(v, k, pose);
        const float time = sample_time(start, step, k);
        for (std::size_t j = 0; j < table; ++j)
            for (std::uint32_t p = 0; p < 3; ++p) {
                if (index[3 * j + p] == SIZE_MAX) continue;
                Track& t = tracks[index[3 * j + p]];
                const bool animated = (v.paths[j] >> p) & kAnimated;
                if (!animated && !t.times.empty()) continue;  // a constant: one key
                t.times.push_back(animated ? time : start);
                const glm::vec4 x = path_value(pose[j], p);
                t.values.insert(t.values.end(), {x.x, x.y, x.z});
                if (p == 0) t.values.push_back(x.w);
            }
    }
    Clip c;
    c.tracks = std::move(tracks);
    c.start_time = start;
    c.end_time = end;
    return c;
}

}  // namespace quatvk::anim::compact
