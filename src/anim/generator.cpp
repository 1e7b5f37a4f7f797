// Procedural skeletons, clips and crowds (see quatvk/generator.hpp).
#include <quatvk/generator.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <numbers>

namespace quatvk::anim {

namespace {

// SplitMix64: small, fast, the same on every platform.
struct Rng {
    std::uint64_t state;
    explicit Rng(std::uint64_t seed) : state(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }
};

// Intrinsic XYZ: Rot(x, a) · Rot(y, b) · Rot(z, c), from the CPU library.
glm::dquat quat_from_euler_xyz(double a, double b, double c) {
    static const EulerSequence xyz = EulerSequence::parse("XYZ");
    return quat_from_euler(xyz, glm::dvec3(a, b, c));
}

void check(const GeneratorOptions& o) {
    if (o.joints == 0) throw InvalidInput("generator: a skeleton needs at least one joint");
    if (!(o.keys_per_second > 0) || !std::isfinite(o.keys_per_second))
        throw InvalidInput("generator: keys per second must be a positive number");
    if (!(o.duration > 0) || !std::isfinite(o.duration))
        throw InvalidInput("generator: duration must be a positive number");
}

}  // namespace

Skeleton generate_skeleton(const GeneratorOptions& o) {
    check(o);
    Rng rng(o.seed);
    Skeleton s;
    s.parents.resize(o.joints);
    s.rest_pose.resize(o.joints);
    s.joint_names.resize(o.joints);
    std::vector<glm::dmat4> model(o.joints);
    s.parents[0] = -1;
    if (o.shape == TreeShape::random) {
        for (std::size_t j = 1; j < o.joints; ++j) s.parents[j] = static_cast<int>(rng.below(j));
    } else {
        for (std::size_t j = 1; j < o.joints;) {
            const int attach = static_cast<int>(rng.below(j));
            const std::size_t length = 1 + rng.below(6);
            for (std::size_t l = 0; l < length && j < o.joints; ++l, ++j)
                s.parents[j] = l == 0 ? attach : static_cast<int>(j) - 1;
        }
    }
    for (std::size_t j = 0; j < o.joints; ++j) {
        s.joint_names[j] = "joint" + std::to_string(j);
        Transform& t = s.rest_pose[j];
        if (j > 0) {
            const double len = rng.uniform(0.05, 0.3);
            const double az = rng.uniform(0, 2 * std::numbers::pi), el = rng.uniform(-1, 1);
            const double r = std::sqrt(1 - el * el);
            t.translation = glm::vec3(glm::dvec3(r * std::cos(az), r * std::sin(az), el) * len);
        }
        const glm::dquat q =
            quat_from_euler_xyz(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
        t.rotation = glm::quat(q);
        const glm::dmat4 local = glm::translate(glm::dmat4(1), glm::dvec3(t.translation)) * glm::mat4_cast(glm::dquat(t.rotation));
        model[j] = s.parents[j] < 0 ? local : model[static_cast<std::size_t>(s.parents[j])] * local;
    }
    if (o.inverse_bind) {
        s.inverse_bind.resize(o.joints);
        for (std::size_t j = 0; j < o.joints; ++j) s.inverse_bind[j] = glm::mat4(glm::inverse(model[j]));
    }
    return s;
}

Clip generate_clip(const Skeleton& skeleton, const GeneratorOptions& o, std::uint32_t clip_seed) {
    check(o);
    Rng rng((static_cast<std::uint64_t>(o.seed) << 32) ^ clip_seed ^ 0xC11Bu);
    const std::size_t intervals =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(o.duration * o.keys_per_second)));
    const std::size_t keys = intervals + 1;
    const double dt = static_cast<double>(o.duration) / static_cast<double>(intervals);
    std::vector<float> times(keys);
    for (std::size_t k = 0; k < keys; ++k) times[k] = static_cast<float>(static_cast<double>(k) * dt);
    times.back() = o.duration;
    const double w = 2 * std::numbers::pi / o.duration;

    std::vector<Track> tracks;
    tracks.reserve(skeleton.joint_count() + 1);
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
        Track tr;
        tr.joint = static_cast<int>(j);
        tr.path = TrackPath::rotation;
        tr.interpolation = Interpolation::linear;
        tr.times = times;
        tr.values.resize(keys * 4);
        double amp[3], harmonic[3], phase[3];
        for (int a = 0; a < 3; ++a) {
            amp[a] = rng.uniform(0.05, 0.6);
            harmonic[a] = static_cast<double>(1 + rng.below(3));
            phase[a] = rng.uniform(0, 2 * std::numbers::pi);
        }
        const glm::dquat rest(skeleton.rest_pose[j].rotation);
        for (std::size_t k = 0; k < keys; ++k) {
            const double t = static_cast<double>(k) * dt;
            double e[3];
            for (int a = 0; a < 3; ++a) e[a] = amp[a] * std::sin(harmonic[a] * w * t + phase[a]);
            glm::dquat q = rest * quat_from_euler_xyz(e[0], e[1], e[2]);
            if (k == keys - 1) q = rest * quat_from_euler_xyz(amp[0] * std::sin(phase[0]),
                                                              amp[1] * std::sin(phase[1]),
                                                              amp[2] * std::sin(phase[2]));
            tr.values[k * 4 + 0] = static_cast<float>(q.x);
            tr.values[k * 4 + 1] = static_cast<float>(q.y);
            tr.values[k * 4 + 2] = static_cast<float>(q.z);
            tr.values[k * 4 + 3] = static_cast<float>(q.w);
        }
        tracks.push_back(std::move(tr));
    }
    {
        Track tr;
        tr.joint = 0;
        tr.path = TrackPath::translation;
        tr.interpolation = Interpolation::linear;
        tr.times = times;
        tr.values.resize(keys * 3);
        const double bob = rng.uniform(0.02, 0.1), sway = rng.uniform(0.02, 0.2), ph = rng.uniform(0, 6.28);
        for (std::size_t k = 0; k < keys; ++k) {
            const double t = k == keys - 1 ? 0.0 : static_cast<double>(k) * dt;
            tr.values[k * 3 + 0] = static_cast<float>(sway * std::sin(w * t + ph));
            tr.values[k * 3 + 1] = static_cast<float>(1.0 + bob * std::sin(2 * w * t));
            tr.values[k * 3 + 2] = static_cast<float>(0.3 * std::sin(w * t));
        }
        tracks.push_back(std::move(tr));
    }
    if (o.motion == JointMotion::full_trs) {
        // Its own generator, so that the rotation tracks above stay those of JointMotion::rotations.
        Rng trs((static_cast<std::uint64_t>(o.seed) << 32) ^ clip_seed ^ 0x7A5Cu);
        // One smooth looping offset per axis: amp · sin(harmonic · ω t + phase), ending where it starts.
        auto vector_track = [&](int joint, TrackPath path, glm::dvec3 base, double amp_max) {
            Track tr;
            tr.joint = joint;
            tr.path = path;
            tr.interpolation = Interpolation::linear;
            tr.times = times;
            tr.values.resize(keys * 3);
            double amp[3], harmonic[3], phase[3];
            for (int a = 0; a < 3; ++a) {
                amp[a] = trs.uniform(0.2, 1.0) * amp_max;
                harmonic[a] = static_cast<double>(1 + trs.below(3));
                phase[a] = trs.uniform(0, 2 * std::numbers::pi);
            }
            for (std::size_t k = 0; k < keys; ++k) {
                const double t = k == keys - 1 ? 0.0 : static_cast<double>(k) * dt;
                for (int a = 0; a < 3; ++a)
                    tr.values[k * 3 + static_cast<std::size_t>(a)] =
                        static_cast<float>(base[a] + amp[a] * std::sin(harmonic[a] * w * t + phase[a]));
            }
            return tr;
        };
        for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
            const int jj = static_cast<int>(j);
            const glm::dvec3 rest(skeleton.rest_pose[j].translation);
            if (j > 0) tracks.push_back(vector_track(jj, TrackPath::translation, rest, 0.1 * glm::length(rest)));
            tracks.push_back(vector_track(jj, TrackPath::scale, glm::dvec3(1.0), 0.1));
        }
    }
    return Clip::build("generated" + std::to_string(clip_seed), std::move(tracks), skeleton.joint_count());
}

Crowd generate_crowd(const CrowdOptions& o) {
    if (o.clips == 0) throw InvalidInput("generator: a crowd needs at least one clip");
    Crowd crowd;
    crowd.set.skeletons.push_back(generate_skeleton(o.character));
    for (std::size_t c = 0; c < o.clips; ++c)
        crowd.set.clips.push_back(generate_clip(crowd.set.skeletons[0], o.character, static_cast<std::uint32_t>(c)));
    crowd.instances.resize(o.instances);
    randomize_times(crowd, o.seed);
    return crowd;
}

void randomize_times(Crowd& crowd, std::uint32_t seed) {
    Rng rng(0xC40D0000ull + seed);
    const std::size_t clips = crowd.set.clips.size();
    for (std::size_t i = 0; i < crowd.instances.size(); ++i) {
        Instance& in = crowd.instances[i];
        in.skeleton = 0;
        in.clip = static_cast<std::uint32_t>(rng.below(clips));
        const Clip& c = crowd.set.clips[in.clip];
        in.time = static_cast<float>(rng.uniform(c.start_time - 0.5 * c.duration(), c.end_time + 0.5 * c.duration()));
        in.wrap = (i % 2 == 0) ? WrapMode::loop : WrapMode::clamp;
    }
}

TwistCylinder generate_twist_cylinder(const TwistOptions& o) {
    const auto finite_positive = [](float v) { return std::isfinite(v) && v > 0; };
    if (o.rings < 3 || o.rings % 2 == 0) throw InvalidInput("twist cylinder: the ring count must be odd and at least 3");
    if (o.segments < 3) throw InvalidInput("twist cylinder: at least 3 segments a ring");
    if (!finite_positive(o.radius) || !finite_positive(o.height) || !finite_positive(o.duration))
        throw InvalidInput("twist cylinder: radius, height and duration must be positive numbers");
    if (!(o.twist >= 0 && o.twist < std::numbers::pi_v<float>))
        throw InvalidInput("twist cylinder: the twist must be in [0, pi) radians");
    TwistCylinder out;
    Skeleton& s = out.skeleton;
    s.joint_names = {"base", "twist"};
    s.parents = {-1, 0};
    s.rest_pose = {Transform(), Transform(glm::quat(1, 0, 0, 0), glm::vec3(0, 0.5f * o.height, 0))};
    s.inverse_bind = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0, -0.5f * o.height, 0))};
    const float half = 0.5f * o.twist;
    Track twist;
    twist.joint = 1;
    twist.path = TrackPath::rotation;
    twist.interpolation = Interpolation::linear;
    twist.times = {0.0f, o.duration};
    twist.values = {0, 0, 0, 1, 0, std::sin(half), 0, std::cos(half)};
    out.clip = Clip::build("twist", {twist}, 2);

    Mesh& m = out.mesh;
    m.name = "twist cylinder";
    m.skinned = true;
    m.file_normals = true;  // given here, not derived from the triangles
    const std::size_t n = o.segments;
    for (std::size_t r = 0; r < o.rings; ++r) {
        const float h = float(r) / float(o.rings - 1);  // joint 1's weight
        for (std::size_t k = 0; k < n; ++k) {
            const double phi = 2.0 * std::numbers::pi * double(k) / double(n);
            const float c = float(std::cos(phi)), sn = float(std::sin(phi));
            m.positions.emplace_back(o.radius * c, h * o.height, o.radius * sn);
            m.normals.emplace_back(c, 0.0f, sn);
            m.tangents.emplace_back(-sn, 0.0f, c, 1.0f);
            m.joints.emplace_back(0, 1, 0, 0);
            m.weights.emplace_back(1.0f - h, h, 0.0f, 0.0f);
        }
    }
    for (std::size_t r = 0; r + 1 < o.rings; ++r)
        for (std::size_t k = 0; k < n; ++k) {
            const auto at = [n](std::size_t ring, std::size_t seg) { return std::uint32_t(ring * n + seg % n); };
            for (std::uint32_t i : {at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r, k), at(r + 1, k + 1), at(r + 1, k)})
                m.indices.push_back(i);
        }
    out.middle_ring_first = (o.rings / 2) * n;
    return out;
}

}  // namespace quatvk::anim
