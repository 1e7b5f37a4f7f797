// The assimp importer on real files: the models of Debian's assimp-testmodels
// (QUATVK_ASSIMP_MODELS) and the files of assimp_files.hpp, checked three ways:
//  1. BVH rotations against an independent double-precision reader (bvh_reference.hpp);
//  2. the direct route (quatvk::assimp::load) against the glTF route (`assimp export FILE
//     OUT.glb`, then quatvk::gltf::load): model-space poses of every joint both have;
//  3. info-level contents (joints, clips, durations, key counts) against what `assimp dump`
//     lists, and skinned vertices of both routes.
// Skipped, with a "SKIPPED: " warning, where the models or the assimp program are absent.
#include <quatvk/animation.hpp>
#include <quatvk/assimp.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

// GCC 12 at -O3 reports a false -Wrestrict in `"literal" + std::string&&` (GCC bug 105329),
// which assimp_files.hpp's collada_text has (`(j ? " Joint" : "Joint") + std::to_string(j)`).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "import/assimp/assimp_files.hpp"
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include "import/assimp/bvh_reference.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
namespace anim = quatvk::anim;
namespace gltf = quatvk::gltf;
namespace files = quatvk::test::assimp_files;

namespace {

const std::string models_dir = QUATVK_ASSIMP_MODELS;
const std::string assimp_program = QUATVK_ASSIMP_PROGRAM;

bool have_models() {
    if (!models_dir.empty() && fs::is_directory(models_dir)) return true;
    WARN("SKIPPED: the assimp test models (Debian package assimp-testmodels, /usr/share/assimp/models) are absent");
    return false;
}

bool have_program() {
    if (!assimp_program.empty() && fs::exists(assimp_program)) return true;
    WARN("SKIPPED: the assimp program (Debian package assimp-utils) is absent: no glTF route to compare with");
    return false;
}

std::string model(const std::string& relative) { return (fs::path(models_dir) / relative).string(); }

// A folder of this test process's own, removed at the end of the test.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name)
        : path(fs::temp_directory_path() / ("quatvk_assimp_models_" + std::to_string(::getpid()) + "_" + name)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// `assimp export in out.glb` into `dir`; the glTF route's file.
fs::path export_glb(const fs::path& in, const fs::path& dir) {
    const fs::path out = dir / (in.filename().string() + ".glb");
    const fs::path log = dir / (in.filename().string() + ".log");
    const std::string cmd = "'" + assimp_program + "' export '" + in.string() + "' '" + out.string() + "' > '" + log.string() + "' 2>&1";
    const int rc = std::system(cmd.c_str());
    INFO(cmd << "\n" << read_text(log));
    REQUIRE(rc == 0);
    REQUIRE(fs::exists(out));
    return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// |a − b| in units of the float spacing at the larger of |a| and |b| (0 when both are 0).
double float_ulps(double a, double b) {
    const float m = float(std::max(std::abs(a), std::abs(b)));
    if (m == 0) return std::abs(a - b) == 0 ? 0 : std::numeric_limits<double>::infinity();
    return std::abs(a - b) / (double(std::nextafter(m, std::numeric_limits<float>::infinity())) - double(m));
}

const anim::Track* find_track(const anim::Clip& clip, int joint, anim::TrackPath path) {
    for (const anim::Track& t : clip.tracks)
        if (t.joint == joint && t.path == path) return &t;
    return nullptr;
}

int find_joint(const gltf::Asset& a, const std::string& name) {
    const auto& n = a.skeleton.joint_names;
    const auto it = std::find(n.begin(), n.end(), name);
    return it == n.end() ? -1 : int(it - n.begin());
}

glm::dmat4 to_dmat4(const quatvk::Mat3x4& m) {
    glm::dmat4 out(1.0);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) out[c][r] = double(m.rows[r][c]);
    return out;
}

// The rotation part of an affine matrix: columns normalized (scale removed), a mirror turned into
// a rotation by negating (both routes alike), the nearest rotation (polar), as a quaternion.
quatvk::Quat<double> rotation_part(const glm::dmat4& m) {
    quatvk::Mat3<double> r;
    for (int c = 0; c < 3; ++c) r[c] = glm::normalize(glm::dvec3(m[c]));
    if (glm::determinant(r) < 0) r = -r;
    return quatvk::quat_from_matrix(quatvk::project_to_rotation(r));
}

// Sorted distinct key times of every track of the clip.
std::vector<float> key_times(const anim::Clip& clip) {
    std::vector<float> t;
    for (const anim::Track& tr : clip.tracks) t.insert(t.end(), tr.times.begin(), tr.times.end());
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    return t;
}

// The times to sample a clip at: at most `cap` of its key times `keys`, evenly chosen (first and
// last included), each followed (with `midpoints`) by the midpoint to the next key time.
std::vector<float> sample_times(const std::vector<float>& keys, std::size_t cap, bool midpoints) {
    std::vector<float> out;
    const std::size_t n = keys.size();
    const std::size_t m = std::min(n, cap);
    for (std::size_t i = 0; i < m; ++i) {
        const std::size_t k = m == 1 ? 0 : i * (n - 1) / (m - 1);
        out.push_back(keys[k]);
        if (midpoints && k + 1 < n) out.push_back(0.5f * (keys[k] + keys[k + 1]));
    }
    return out;
}

// The clip with each key time replaced by its index among the clip's key times (`keys`): the
// same keys and interpolation, on a time axis every route has exactly (integers in float).
anim::Clip by_key_index(const anim::Clip& clip, const std::vector<float>& keys, std::size_t joint_count) {
    std::vector<anim::Track> tracks = clip.tracks;
    for (anim::Track& t : tracks)
        for (float& time : t.times) time = float(std::lower_bound(keys.begin(), keys.end(), time) - keys.begin());
    return anim::Clip::build(clip.name, std::move(tracks), joint_count, clip.weight_tracks);
}

anim::PoseBatch sample(const gltf::Asset& a, std::size_t clip, const std::vector<float>& times) {
    const anim::AnimationSet set{{a.skeleton}, a.clips};
    std::vector<anim::Instance> inst;
    for (float t : times) inst.push_back({0, std::uint32_t(clip), t, anim::WrapMode::clamp});
    return anim::sample_cpu(set, inst);
}

// --- 2: the direct route against the glTF route ---------------------------------------------

struct RouteDifference {
    double angle = 0;        // rad: largest rotation angle between the routes' model rotations
    double translation = 0;  // largest model translation difference / extent
    double extent = 0;       // largest distance of a joint from the origin (direct route)
    double key_time = 0;     // largest difference between the routes' key times, in float ulps
    std::size_t joints = 0, times = 0, clips = 0;
    std::size_t helpers = 0;  // glTF-route joints that are FBX pivot helpers (not in the direct route)
    std::string worst;        // where `angle` is reached
};

// The clip's distinct key times in both routes: the largest difference of the k-th ones, in ulps.
double key_time_difference(const std::vector<float>& a, const std::vector<float>& b) {
    double worst = 0;
    for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) worst = std::max(worst, float_ulps(a[k], b[k]));
    return worst;
}

// Model-space poses of every joint both routes have, each route sampled at its own key times
// (at most 64 evenly chosen) and, unless `key_times_only`, at the midpoints to the next key.
// Key k of one route is matched with key k of the other; the key times themselves are compared
// apart (RouteDifference::key_time). Sampling both at one float time instead would measure how
// the routes round key times: BVH key times differ by one float ulp between the routes (assimp's
// glTF exporter divides in float, f / float(ticks per second); convert.cpp in double), and at
// t = 22 s one ulp (1.9e-6 s) is 2.3e-4 of a 120 Hz frame, which turns a fast toe by 2.4e-5 rad.
// So each clip is resampled on a time axis of key indices (by_key_index): key k at time k, the
// midpoint at k + 0.5, exact in float in both routes.
RouteDifference compare_routes(const gltf::Asset& direct, const gltf::Asset& via_gltf, bool key_times_only) {
    RouteDifference d;
    // Joints by name: every joint of the direct route must be in the glTF route; the glTF
    // route's extra joints must be FBX pivot helpers ("<joint>_$AssimpFbx$_<part>"), which the
    // direct route collapses into their joint.
    std::vector<std::pair<int, int>> pairs;  // direct joint, glTF joint
    for (std::size_t j = 0; j < direct.skeleton.joint_count(); ++j) {
        const std::string& name = direct.skeleton.joint_names[j];
        const int g = find_joint(via_gltf, name);
        INFO("direct-route joint '" << name << "'");
        CHECK(g >= 0);
        if (g >= 0) pairs.emplace_back(int(j), g);
    }
    for (const std::string& name : via_gltf.skeleton.joint_names)
        if (find_joint(direct, name) < 0) {
            INFO("glTF-route joint '" << name << "' is not in the direct route");
            CHECK(name.find("_$AssimpFbx$_") != std::string::npos);
            ++d.helpers;
        }
    d.joints = pairs.size();
    REQUIRE(direct.clips.size() == via_gltf.clips.size());
    d.clips = direct.clips.size();
    const glm::dmat4 root(direct.root_transform);
    for (std::size_t c = 0; c < direct.clips.size(); ++c) {
        const std::vector<float> keys_d = key_times(direct.clips[c]), keys_g = key_times(via_gltf.clips[c]);
        REQUIRE(keys_d.size() == keys_g.size());
        d.key_time = std::max(d.key_time, key_time_difference(keys_d, keys_g));
        std::vector<float> index(keys_d.size());
        for (std::size_t k = 0; k < index.size(); ++k) index[k] = float(k);
        const std::vector<float> times = sample_times(index, 64, !key_times_only);
        gltf::Asset di = direct, gi = via_gltf;
        di.clips = {by_key_index(direct.clips[c], keys_d, direct.skeleton.joint_count())};
        gi.clips = {by_key_index(via_gltf.clips[c], keys_g, via_gltf.skeleton.joint_count())};
        const anim::PoseBatch pd = sample(di, 0, times);
        const anim::PoseBatch pg = sample(gi, 0, times);
        d.times += times.size();
        for (std::size_t i = 0; i < times.size(); ++i)
            for (std::size_t j = 0; j < direct.skeleton.joint_count(); ++j)
                d.extent = std::max(d.extent, double(glm::length(glm::dvec3(to_dmat4(pd.model[pd.first_joint[i] + j])[3]))));
        for (std::size_t i = 0; i < times.size(); ++i)
            for (const auto& [jd, jg] : pairs) {
                const glm::dmat4 a = to_dmat4(pd.model[pd.first_joint[i] + std::size_t(jd)]);
                const glm::dmat4 b = root * to_dmat4(pg.model[pg.first_joint[i] + std::size_t(jg)]);
                const double angle = quatvk::angle_between(rotation_part(a), rotation_part(b));
                if (angle > d.angle) {
                    d.angle = angle;
                    std::ostringstream w;
                    w << "clip " << c << " key " << times[i] << " joint '" << direct.skeleton.joint_names[std::size_t(jd)] << "'";
                    d.worst = w.str();
                }
                d.translation = std::max(d.translation, glm::length(glm::dvec3(a[3]) - glm::dvec3(b[3])));
            }
    }
    d.translation /= std::max(d.extent, 1e-30);
    return d;
}

}  // namespace

// =============================================================================================
// 1. BVH rotations in double precision.
// =============================================================================================

TEST_CASE("BVH: the importer's rotations match the file's angles in double precision") {
    if (!have_models()) return;
    const auto t0 = std::chrono::steady_clock::now();
    struct File {
        const char* path;
        quatvk::test::BvhReadOptions options;
    };
    // Boxing_Toes.bvh says "Frames: 3069" and has 3070 frame lines (assimp ignores the last).
    const File bvh_files[] = {{"BVH/01_01.bvh", {}}, {"BVH/Boxing_Toes.bvh", {.allow_extra_frame_lines = true}}};
    // The bound: the keys are float, each component of a unit quaternion rounded by at
    // most 2^-25 (3e-8), which alone turns it by up to about 2·|Δq| = 1.2e-7 rad; measured:
    // 8.4e-8 rad on both files (printed below). assimp's own float rotations: up to 6.1e-7.
    constexpr double rotation_tolerance = 2e-7;
    // Key times f·frame_time in float: within one float ulp. (Not always the nearest float: the
    // direct route's times are f / assimp's ticks per second, 1 / float(Frame Time), in double;
    // the count of keys that are not the nearest float is printed.)
    constexpr double time_tolerance_ulps = 1;
    // Translations and OFFSETs: read as float by assimp (rounding 2^-24 relative to the value,
    // below 1e-7 of the extent); 1e-6 of the extent leaves room for the float arithmetic after.
    constexpr double translation_tolerance = 1e-6;
    for (const File& file : bvh_files) {
        const std::string path = model(file.path);
        INFO(path);
        const quatvk::test::BvhMotion ref = quatvk::test::read_bvh_reference(path, file.options);
        const gltf::Asset asset = quatvk::assimp::load(path);
        REQUIRE(asset.clips.size() == 1);
        const anim::Clip& clip = asset.clips.front();

        // The skeleton's extent: a bound on the distance of a joint from the origin over the
        // frames, the root's farthest position (or OFFSET) plus the longest OFFSET chain below it.
        std::vector<double> chain(std::size_t(ref.joint_count()), 0.0);
        double root_far = 0, longest = 0;
        for (int j = 0; j < ref.joint_count(); ++j) {
            const auto& o = ref.offsets[std::size_t(j)];
            const int parent = ref.parents[std::size_t(j)];
            if (parent >= 0) {
                chain[std::size_t(j)] = chain[std::size_t(parent)] + std::hypot(o[0], o[1], o[2]);
                longest = std::max(longest, chain[std::size_t(j)]);
            } else {
                root_far = std::max(root_far, std::hypot(o[0], o[1], o[2]));
                if (ref.has_position(j))
                    for (const auto& p : ref.positions[std::size_t(j)]) root_far = std::max(root_far, std::hypot(p[0], p[1], p[2]));
            }
        }
        const double extent = root_far + longest;
        REQUIRE(extent > 0);

        double max_angle = 0, max_time = 0, max_position = 0, max_offset = 0;
        std::size_t times_not_nearest = 0;
        auto check_time = [&](float time, int f, bool count) {
            const double exact = f * ref.frame_time;
            max_time = std::max(max_time, float_ulps(time, exact));
            if (count) times_not_nearest += time != float(exact);
        };
        std::string worst;
        int rotation_tracks = 0;
        for (int j = 0; j < ref.joint_count(); ++j) {
            const std::string& name = ref.names[std::size_t(j)];
            INFO("joint '" << name << "'");
            const int aj = find_joint(asset, name);
            REQUIRE(aj >= 0);
            // The hierarchy and the rest translations (OFFSET).
            const int rp = ref.parents[std::size_t(j)];
            const int ap = asset.skeleton.parents[std::size_t(aj)];
            if (rp < 0)
                CHECK(ap == -1);
            else
                CHECK((ap >= 0 && asset.skeleton.joint_names[std::size_t(ap)] == ref.names[std::size_t(rp)]));
            const glm::vec3 rest = asset.skeleton.rest_pose[std::size_t(aj)].translation;
            for (int c = 0; c < 3; ++c)
                max_offset = std::max(max_offset, std::abs(double(rest[c]) - ref.offsets[std::size_t(j)][std::size_t(c)]) / extent);

            if (ref.has_rotation(j)) {
                ++rotation_tracks;
                const anim::Track* rt = find_track(clip, aj, anim::TrackPath::rotation);
                REQUIRE(rt);
                REQUIRE(rt->times.size() == std::size_t(ref.frames));
                for (int f = 0; f < ref.frames; ++f) {
                    const float* v = &rt->values[std::size_t(f) * 4];
                    const quatvk::Quat<double> q(v[3], v[0], v[1], v[2]);
                    const double a = quatvk::angle_between(q, ref.rotations[std::size_t(j)][std::size_t(f)]);
                    if (a > max_angle) {
                        max_angle = a;
                        worst = name + " frame " + std::to_string(f);
                    }
                    check_time(rt->times[std::size_t(f)], f, rotation_tracks == 1);
                }
            }
            if (ref.has_position(j)) {
                const anim::Track* tt = find_track(clip, aj, anim::TrackPath::translation);
                REQUIRE(tt);
                REQUIRE(tt->times.size() == std::size_t(ref.frames));
                for (int f = 0; f < ref.frames; ++f) {
                    for (int c = 0; c < 3; ++c)
                        max_position = std::max(max_position, std::abs(double(tt->values[std::size_t(f) * 3 + std::size_t(c)]) -
                                                                       ref.positions[std::size_t(j)][std::size_t(f)][std::size_t(c)]) /
                                                                  extent);
                    check_time(tt->times[std::size_t(f)], f, false);
                }
            }
        }
        std::printf("BVH %-20s %2d joints, %2d rotation tracks x %d frames: max rotation error %.3g rad (%s), "
                    "key times within %.3g float ulp (%zu of %d not the nearest float), root translation %.3g, OFFSET %.3g "
                    "(of the extent %.4g)\n",
                    fs::path(path).filename().c_str(), ref.joint_count(), rotation_tracks, ref.frames, max_angle, worst.c_str(),
                    max_time, times_not_nearest, ref.frames, max_position, max_offset, extent);
        CHECK(rotation_tracks > 0);
        CHECK(max_angle <= rotation_tolerance);
        CHECK(max_time <= time_tolerance_ulps);
        CHECK(max_position <= translation_tolerance);
        CHECK(max_offset <= translation_tolerance);
    }
    std::printf("BVH double-precision check: %.2f s\n", seconds_since(t0));
}

// =============================================================================================
// 2. The direct route and the glTF route.
// =============================================================================================

TEST_CASE("the direct route and the glTF route (assimp export) agree") {
    if (!have_models() || !have_program()) return;
    const auto t0 = std::chrono::steady_clock::now();
    TempDir dir("routes");
    struct File {
        std::string path;
        bool key_times_only = false;
    };
    std::vector<File> list;
    // BVH/01_03.bvh (another CMU clip like 01_01) is left out: its export alone takes 2.5 s.
    for (const char* f : {"BVH/01_01.bvh", "BVH/Boxing_Toes.bvh", "FBX/animation_with_skeleton.fbx", "FBX/huesitos.fbx",
                          "X/BCN_Epileptic.X", "Collada/anims_with_full_rotations_between_keys.DAE", "SMD/WusonSMD.smd"})
        list.push_back({model(f)});
    // The leg's Knee has pivot helpers: the glTF route keeps them as nodes, each interpolated on
    // its own; the direct route collapses them and resamples their product at the union of their
    // key times (convert.cpp, resampled_tracks), exact there but not between keys (at the
    // midpoints the model translations differ by up to 1.9e-3 of the extent). So: key times
    // only.
    list.push_back({files::ascii_fbx_skinned(dir.path).string(), true});
    list.push_back({files::collada_skinned(dir.path, 10).string()});
    list.push_back({files::smd_animated(dir.path).string()});

    // Rotations: both routes sample float keys in float; 1e-6 rad is a few float roundings per
    // joint of a chain. Translations: the same relative to the skeleton's extent. The largest
    // are the BVH files' (8.5e-7 rad on 01_01.bvh at these samples; 1.02e-6 rad over all its
    // 2752 frames), where the routes' rotation keys differ by up to 6.1e-7 rad per joint: the
    // glTF route carries assimp's rotations, built in float, the direct route rotations computed
    // from the file's angles in double (test 1: within 8.4e-8 rad of them).
    constexpr double angle_tolerance = 1e-6;
    constexpr double translation_tolerance = 1e-6;
    // Key times: the same, or (BVH) one float ulp apart, as said at compare_routes.
    constexpr double key_time_tolerance_ulps = 1;
    for (const File& f : list) {
        INFO(f.path);
        const auto t1 = std::chrono::steady_clock::now();
        const fs::path glb = export_glb(f.path, dir.path);
        const gltf::Asset direct = quatvk::assimp::load(f.path);
        const gltf::Asset via_gltf = gltf::load(glb.string());
        const RouteDifference d = compare_routes(direct, via_gltf, f.key_times_only);
        std::printf("routes %-44s %3zu joints (+%zu pivot helpers), %zu clip(s), %4zu times%s: max rotation %.3g rad (%s), "
                    "translation %.3g of the extent %.4g, key times within %.3g ulp  [%.2f s]\n",
                    fs::path(f.path).filename().c_str(), d.joints, d.helpers, d.clips, d.times, f.key_times_only ? " (keys only)" : "",
                    d.angle, d.worst.c_str(), d.translation, d.extent, d.key_time, seconds_since(t1));
        CHECK(d.angle <= angle_tolerance);
        CHECK(d.translation <= translation_tolerance);
        CHECK(d.key_time <= key_time_tolerance_ulps);
    }
    std::printf("direct vs glTF route: %.2f s\n", seconds_since(t0));
}


// =============================================================================================
// 3. Info-level contents, and skinned vertices of both routes.
// =============================================================================================

namespace {

// "rotation 2752 keys x31, translation 1 keys x30, ...": the clip's tracks by path and key count.
std::string track_histogram(const anim::Clip& clip) {
    std::map<std::pair<int, std::size_t>, int> h;
    for (const anim::Track& t : clip.tracks) ++h[{int(t.path), t.times.size()}];
    std::ostringstream s;
    for (const auto& [k, n] : h) s << anim::path_name(anim::TrackPath(k.first)) << " " << k.second << " keys x" << n << ", ";
    return s.str();
}

struct Histogram {
    anim::TrackPath path;
    std::size_t keys;
    int tracks;
};
std::string track_histogram(std::vector<Histogram> h) {
    std::sort(h.begin(), h.end(), [](const Histogram& a, const Histogram& b) {
        return std::pair(int(a.path), a.keys) < std::pair(int(b.path), b.keys);
    });
    std::ostringstream s;
    for (const Histogram& e : h) s << anim::path_name(e.path) << " " << e.keys << " keys x" << e.tracks << ", ";
    return s.str();
}

// `h` for each of translation, rotation and scale.
std::vector<Histogram> trs(std::initializer_list<std::pair<std::size_t, int>> h) {
    std::vector<Histogram> out;
    for (anim::TrackPath p : {anim::TrackPath::translation, anim::TrackPath::rotation, anim::TrackPath::scale})
        for (const auto& [keys, tracks] : h) out.push_back({p, keys, tracks});
    return out;
}

struct SkinDifference {
    double max = 0;     // largest |direct − root_transform · glTF route| of a skinned position
    double extent = 0;  // largest |position| of the direct route's skinned vertices
    std::size_t vertices = 0;         // compared (all meshes, all times)
    std::size_t over_four = 0;        // skipped: more than 4 influences in the direct route
    std::size_t bounding_boxes = 0;   // meshes of other vertex counts: bounding boxes compared
};

// Skinned vertices (LBS) of every mesh at the first, middle and last key of clip 0, each route at
// its own key (by_key_index, as in compare_routes). Meshes pair by index (both routes list them
// in node order); assimp's glTF exporter keeps 4 influences a vertex (the direct route up to 8):
// vertices with more are not compared.
SkinDifference compare_skinning(const gltf::Asset& direct, const gltf::Asset& via_gltf) {
    SkinDifference d;
    REQUIRE(direct.meshes.size() == via_gltf.meshes.size());
    if (direct.meshes.empty()) return d;
    REQUIRE(!direct.clips.empty());
    REQUIRE(!via_gltf.clips.empty());
    const std::vector<float> keys_d = key_times(direct.clips[0]), keys_g = key_times(via_gltf.clips[0]);
    REQUIRE(keys_d.size() == keys_g.size());
    gltf::Asset di = direct, gi = via_gltf;
    di.clips = {by_key_index(direct.clips[0], keys_d, direct.skeleton.joint_count())};
    gi.clips = {by_key_index(via_gltf.clips[0], keys_g, via_gltf.skeleton.joint_count())};
    const std::size_t n = keys_d.size();
    const std::vector<float> times = {0.0f, float(n / 2), float(n - 1)};
    const anim::PoseBatch pd = sample(di, 0, times), pg = sample(gi, 0, times);
    const glm::dmat4 root(direct.root_transform);
    struct Box {
        glm::dvec3 lo{std::numeric_limits<double>::max()}, hi{-std::numeric_limits<double>::max()};
        void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    };
    for (std::size_t i = 0; i < times.size(); ++i)
        for (std::size_t m = 0; m < direct.meshes.size(); ++m) {
            const anim::Mesh& md = direct.meshes[m];
            const anim::Mesh& mg = via_gltf.meshes[m];
            INFO("mesh " << m << " '" << md.name << "'");
            CHECK(md.name == mg.name);
            std::vector<anim::SkinnedVertex> vd(md.vertex_count()), vg(mg.vertex_count());
            anim::skin_cpu(md, std::span(pd.skinning).subspan(pd.first_joint[i], direct.skeleton.joint_count()), {},
                           anim::SkinningMethod::lbs, vd);
            anim::skin_cpu(mg, std::span(pg.skinning).subspan(pg.first_joint[i], via_gltf.skeleton.joint_count()), {},
                           anim::SkinningMethod::lbs, vg);
            auto gltf_position = [&](std::size_t v) { return glm::dvec3(root * glm::dvec4(glm::dvec3(glm::vec3(vg[v].position)), 1.0)); };
            for (const anim::SkinnedVertex& v : vd) d.extent = std::max(d.extent, glm::length(glm::dvec3(glm::vec3(v.position))));
            if (vd.size() != vg.size()) {  // not seen with assimp 5.2.5: its exporter joins vertices as the direct route does
                Box bd, bg;
                for (std::size_t v = 0; v < vd.size(); ++v) bd.add(glm::dvec3(glm::vec3(vd[v].position)));
                for (std::size_t v = 0; v < vg.size(); ++v) bg.add(gltf_position(v));
                d.max = std::max({d.max, glm::length(bd.lo - bg.lo), glm::length(bd.hi - bg.hi)});
                ++d.bounding_boxes;
                continue;
            }
            for (std::size_t v = 0; v < vd.size(); ++v) {
                int influences = 0;
                for (int k = 0; k < 4; ++k) influences += md.weights[v][k] > 0;
                for (int k = 0; k < 4 && !md.weights1.empty(); ++k) influences += md.weights1[v][k] > 0;
                if (influences > 4) {
                    ++d.over_four;
                    continue;
                }
                d.max = std::max(d.max, glm::length(glm::dvec3(glm::vec3(vd[v].position)) - gltf_position(v)));
                ++d.vertices;
            }
        }
    d.max /= std::max(d.extent, 1e-30);
    return d;
}

}  // namespace

TEST_CASE("real files: info-level contents") {
    if (!have_models()) return;
    const auto t0 = std::chrono::steady_clock::now();
    TempDir dir("info");
    // Without the assimp program the info checks still run; only the skinning comparison is left
    // out (said, but not as a skip: the test did check something).
    const bool glTF_route = !assimp_program.empty() && fs::exists(assimp_program);
    if (!glTF_route) WARN("the skinning comparison with the glTF route is left out: the assimp program (assimp-utils) is absent");
    using P = anim::TrackPath;
    struct Expected {
        std::string path;
        std::size_t joints;
        std::string clip;
        double start, end;  // seconds
        std::vector<Histogram> tracks;
        std::size_t meshes;  // skinned meshes
    };
    // Real files: from `assimp dump FILE out.xml -s` (assimp 5.2.5): its <Node> count (no FBX
    // pivot helpers in these), <Animation name duration tick_cnt>, and each <NodeAnim>'s
    // Position/Rotation/ScalingKeyList num (each list a track of the direct route); meshes with a
    // <BoneList>. End = last key time / tick_cnt. An SMD animation without a name is "animation 0".
    // The BVH tick rate is 1 / Frame Time in float: 120.000477 (01_01), 100.0000022 (Boxing_Toes).
    // The collada file's <float_array> key inputs run from 0.033333 to 11.966667 s.
    std::vector<Expected> expected = {
        {model("BVH/01_01.bvh"), 38, "Motion", 0, 2751 / 120.000477,
         {{P::translation, 1, 30}, {P::translation, 2752, 1}, {P::rotation, 2752, 31}, {P::scale, 1, 31}}, 1},
        {model("BVH/Boxing_Toes.bvh"), 26, "Motion", 0, 3068 / 100.0000022,
         {{P::translation, 1, 20}, {P::translation, 3069, 1}, {P::rotation, 3069, 21}, {P::scale, 1, 21}}, 1},
        {model("FBX/animation_with_skeleton.fbx"), 21, "Armature|ArmatureAction", 0, 20 / 24.0, trs({{2, 14}, {14, 1}}), 1},
        {model("FBX/huesitos.fbx"), 16, "Armature|Action", 0, 39 / 25.0, trs({{2, 2}, {11, 1}, {21, 1}, {32, 1}, {40, 5}}), 1},
        {model("X/BCN_Epileptic.X"), 58, "Epileptisch", 0, 15840 / 4800.0,
         {{P::translation, 1, 56}, {P::translation, 100, 1}, {P::rotation, 1, 41}, {P::rotation, 80, 1}, {P::rotation, 100, 15},
          {P::scale, 1, 57}},
         3},
        {model("Collada/anims_with_full_rotations_between_keys.DAE"), 129, "animation", 0.033333, 11.966667, trs({{5, 64}}), 0},
        {model("SMD/WusonSMD.smd"), 2, "animation 0", 0, 0, trs({{1, 1}}), 1},
        // The written files, as assimp_files.hpp describes them: the leg's 5 Knee pivot helpers
        // collapse (RootNode, Hip, Knee, Ankle, Leg), the helpers' channel resampled at 0, 1, 2 s.
        {files::ascii_fbx_skinned(dir.path).string(), 5, "Walk", 0, 2, trs({{3, 2}}), 1},
        {files::collada_skinned(dir.path, 10).string(), 12, "animation", 0, 1, trs({{3, 2}}), 1},
        {files::smd_animated(dir.path).string(), 4, "animation 0", 0, 4 / 25.0,
         {{P::translation, 5, 3}, {P::rotation, 5, 3}, {P::scale, 1, 3}}, 1},
    };
    // Clip start and end: key times in float, within one float ulp of the expected seconds.
    constexpr double time_tolerance_ulps = 1;
    // Skinned positions: float LBS of float matrices on both routes, within 1e-5 of the mesh's
    // extent (the bound; measured: at most 2.8e-7, printed).
    constexpr double skin_tolerance = 1e-5;
    for (const Expected& e : expected) {
        INFO(e.path);
        const gltf::Asset a = quatvk::assimp::load(e.path);
        CHECK(a.skeleton.joint_count() == e.joints);
        REQUIRE(a.clips.size() == 1);
        const anim::Clip& clip = a.clips.front();
        CHECK(clip.name == e.clip);
        CHECK(float_ulps(clip.start_time, e.start) <= time_tolerance_ulps);
        CHECK(float_ulps(clip.end_time, e.end) <= time_tolerance_ulps);
        CHECK(track_histogram(clip) == track_histogram(e.tracks));
        CHECK(a.meshes.size() == e.meshes);
        CHECK(a.skin_count == e.meshes);
        for (const anim::Mesh& m : a.meshes) CHECK(m.skinned);
        if (!glTF_route) continue;
        const gltf::Asset g = gltf::load(export_glb(e.path, dir.path).string());
        const SkinDifference s = compare_skinning(a, g);
        std::printf("info %-44s %3zu joints, clip '%s' %.7g..%.7g s, %zu tracks; skinned at 3 keys: %zu vertices (%zu with > 4 "
                    "influences skipped, %zu meshes by bounding box) within %.3g of the extent %.4g\n",
                    fs::path(e.path).filename().c_str(), a.skeleton.joint_count(), clip.name.c_str(), double(clip.start_time),
                    double(clip.end_time), clip.tracks.size(), s.vertices, s.over_four, s.bounding_boxes, s.max, s.extent);
        CHECK(s.max <= skin_tolerance);
    }
    std::printf("info-level contents: %.2f s\n", seconds_since(t0));
}
