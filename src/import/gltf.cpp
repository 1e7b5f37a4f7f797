// glTF 2.0 import: turns a detail::Document (tinygltf's parse, copied out) into an Asset, checking
// every index, count and number on the way. See include/quatvk/gltf.hpp for the contract.
#include <quatvk/gltf.hpp>

#include "import/accessor.hpp"
#include "import/document.hpp"
#include "import/geometry.hpp"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace quatvk::gltf {

namespace detail {
namespace {

std::string node_name(int n) { return "node " + std::to_string(n); }

// Shortest text that reads back as the same float.
std::string float_text(float v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

bool all_finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

void expect_numbers(const Document& doc, int n, const char* field, const std::vector<double>& v,
                    std::size_t expected) {
    if (v.empty()) return;
    if (v.size() != expected)
        fail(doc.path, node_name(n) + " " + field + " has " + std::to_string(v.size()) + " numbers, expected " +
                           std::to_string(expected));
    if (!all_finite(v)) fail(doc.path, node_name(n) + " " + field + " is not finite (NaN or infinite)");
}

// A column-major glTF matrix as T·R·S (geometry.hpp), refused, named, unless it is one.
anim::Transform decompose(const Document& doc, int n, const std::vector<double>& m) {
    glm::dmat4 mat;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) mat[c][r] = m[std::size_t(c * 4 + r)];
    import::Decomposed d = import::decompose_affine(mat);
    if (!d.problem.empty()) fail(doc.path, node_name(n) + " matrix " + d.problem);
    return d.transform;
}

anim::Transform node_transform(const Document& doc, int n) {
    const Node& node = doc.nodes[std::size_t(n)];
    if (!node.matrix.empty()) {
        expect_numbers(doc, n, "matrix", node.matrix, 16);
        return decompose(doc, n, node.matrix);
    }
    expect_numbers(doc, n, "translation", node.translation, 3);
    expect_numbers(doc, n, "rotation", node.rotation, 4);
    expect_numbers(doc, n, "scale", node.scale, 3);
    anim::Transform t;
    if (!node.translation.empty())
        t.translation = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
    if (!node.scale.empty()) t.scale = glm::vec3(node.scale[0], node.scale[1], node.scale[2]);
    if (!node.rotation.empty()) {
        const auto& r = node.rotation;
        double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
        if (!(len > 1e-12)) fail(doc.path, node_name(n) + " rotation has zero length");
        t.rotation = glm::quat(float(r[3] / len), float(r[0] / len), float(r[1] / len), float(r[2] / len));
    }
    return t;
}

// Parent-before-child order: depth-first from each root in node order, children in file order.
void build_hierarchy(const Document& doc, Asset& asset) {
    const std::size_t n = doc.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t p = 0; p < n; ++p) {
        for (int c : doc.nodes[p].children) {
            if (c < 0 || std::size_t(c) >= n)
                fail(doc.path, node_name(int(p)) + " has child " + std::to_string(c) +
                                   ", which does not exist (the file has " + std::to_string(n) + " nodes)");
            if (std::size_t(c) == p)
                fail(doc.path, "cycle in the node hierarchy: " + node_name(c) + " is its own child");
            if (parent[std::size_t(c)] == int(p))
                fail(doc.path, node_name(int(p)) + " lists child " + std::to_string(c) + " twice");
            if (parent[std::size_t(c)] != -1)
                fail(doc.path, node_name(c) + " has two parents (nodes " + std::to_string(parent[std::size_t(c)]) +
                                   " and " + std::to_string(p) + ")");
            parent[std::size_t(c)] = int(p);
        }
    }
    asset.joint_of_node.assign(n, -1);
    asset.node_of_joint.clear();
    asset.node_of_joint.reserve(n);
    std::vector<int> stack;
    for (std::size_t root = 0; root < n; ++root) {
        if (parent[root] != -1) continue;
        stack.push_back(int(root));
        while (!stack.empty()) {
            int v = stack.back();
            stack.pop_back();
            asset.joint_of_node[std::size_t(v)] = int(asset.node_of_joint.size());
            asset.node_of_joint.push_back(v);
            const auto& ch = doc.nodes[std::size_t(v)].children;
            for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
        }
    }
    if (asset.node_of_joint.size() != n) {
        // Every node has at most one parent, so the unreached ones sit on parent cycles.
        std::size_t start = 0;
        while (asset.joint_of_node[start] != -1) ++start;
        std::vector<int> seen(n, -1), chain;
        int v = int(start);
        while (seen[std::size_t(v)] == -1) {
            seen[std::size_t(v)] = int(chain.size());
            chain.push_back(v);
            v = parent[std::size_t(v)];
        }
        std::vector<int> cycle(chain.begin() + seen[std::size_t(v)], chain.end());
        std::reverse(cycle.begin(), cycle.end());  // parent → child order
        std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
        std::string text;
        for (int c : cycle) text += std::to_string(c) + " → ";
        text += std::to_string(cycle.front());
        fail(doc.path, "cycle in the node hierarchy: nodes " + text);
    }

    anim::Skeleton& sk = asset.skeleton;
    sk.parents.resize(n);
    sk.rest_pose.resize(n);
    sk.joint_names.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        int node = asset.node_of_joint[j];
        int p = parent[std::size_t(node)];
        sk.parents[j] = p < 0 ? -1 : asset.joint_of_node[std::size_t(p)];
        sk.rest_pose[j] = node_transform(doc, node);
        sk.joint_names[j] = doc.nodes[std::size_t(node)].name;
    }
}

void read_skins(const Document& doc, Asset& asset, EncodingTally& tally) {
    const std::size_t n = doc.nodes.size();
    for (std::size_t i = 0; i < n; ++i) {
        int s = doc.nodes[i].skin;
        if (s != -1 && (s < 0 || std::size_t(s) >= doc.skins.size()))
            fail(doc.path, node_name(int(i)) + " refers to skin " + std::to_string(s) +
                               ", which does not exist (the file has " + std::to_string(doc.skins.size()) + ")");
    }
    asset.skin_count = doc.skins.size();
    if (doc.skins.empty()) return;
    std::vector<int> bound_by(n, -1);  // first skin that gave the node an inverse bind matrix
    std::vector<glm::mat4> ibm(n, glm::mat4(1.0f));
    std::map<std::pair<int, int>, int> conflicts;  // (first skin, later skin) → joints that differ
    for (std::size_t s = 0; s < doc.skins.size(); ++s) {
        const Skin& skin = doc.skins[s];
        const std::string who = "skin " + std::to_string(s);
        if (skin.joints.empty()) fail(doc.path, who + " has no joints");
        std::vector<float> m;
        if (skin.inverse_bind_matrices >= 0 || skin.inverse_bind_matrices < -1) {
            std::size_t count = accessor_count(doc, skin.inverse_bind_matrices, who + " inverseBindMatrices");
            if (count != skin.joints.size())
                fail(doc.path, who + " inverseBindMatrices accessor " + std::to_string(skin.inverse_bind_matrices) +
                                   " has count " + std::to_string(count) + ", expected one per joint (" +
                                   std::to_string(skin.joints.size()) + ")");
            m = read_accessor(doc, skin.inverse_bind_matrices, Semantic::inverse_bind_matrices, who + " inverseBindMatrices",
                              &tally);
            for (std::size_t k = 0; k < m.size(); ++k)
                if (!std::isfinite(m[k]))
                    fail(doc.path, who + " inverse bind matrix " + std::to_string(k / 16) + " is not finite");
        }
        for (std::size_t k = 0; k < skin.joints.size(); ++k) {
            int node = skin.joints[k];
            if (node < 0 || std::size_t(node) >= n)
                fail(doc.path, who + " joint " + std::to_string(k) + " is node " + std::to_string(node) +
                                   ", which does not exist (the file has " + std::to_string(n) + " nodes)");
            glm::mat4 mk(1.0f);
            if (!m.empty())
                for (int c = 0; c < 4; ++c)
                    for (int r = 0; r < 4; ++r) mk[c][r] = m[k * 16 + std::size_t(c * 4 + r)];
            int& first = bound_by[std::size_t(node)];
            if (first == -1) {
                first = int(s);
                ibm[std::size_t(node)] = mk;
            } else {
                const glm::mat4& old = ibm[std::size_t(node)];
                bool differ = false;
                for (int c = 0; c < 4; ++c)
                    for (int r = 0; r < 4; ++r)
                        if (std::abs(old[c][r] - mk[c][r]) > 1e-6f * std::max(1.0f, std::abs(old[c][r]))) differ = true;
                if (differ) ++conflicts[{first, int(s)}];
            }
        }
    }
    for (const auto& [skins, joints] : conflicts)
        asset.notes.push_back("skins " + std::to_string(skins.first) + " and " + std::to_string(skins.second) +
                              " give " + std::to_string(joints) +
                              " shared joint(s) different inverse bind matrices; using skin " +
                              std::to_string(skins.first) + "'s");
    auto& out = asset.skeleton.inverse_bind;
    out.resize(n);
    for (std::size_t j = 0; j < n; ++j) out[j] = ibm[std::size_t(asset.node_of_joint[j])];
}

// The morph targets of a node's mesh: K, the same for every primitive, and mesh/node weights of K.
std::size_t morph_target_count(const Document& doc, std::size_t n) {
    const Node& node = doc.nodes[n];
    if (node.mesh < 0 || std::size_t(node.mesh) >= doc.meshes.size()) return 0;
    const Mesh& mesh = doc.meshes[std::size_t(node.mesh)];
    const std::string who = "mesh " + std::to_string(node.mesh);
    std::size_t k = mesh.primitives.empty() ? 0 : mesh.primitives.front().targets.size();
    for (std::size_t p = 1; p < mesh.primitives.size(); ++p)
        if (mesh.primitives[p].targets.size() != k)
            fail(doc.path, who + " primitive " + std::to_string(p) + " has " +
                               std::to_string(mesh.primitives[p].targets.size()) + " morph targets, primitive 0 has " +
                               std::to_string(k) + " (the primitives of a mesh must have the same count)");
    if (!mesh.weights.empty() && mesh.weights.size() != k)
        fail(doc.path, who + " has " + std::to_string(mesh.weights.size()) + " weights for " + std::to_string(k) +
                           " morph targets");
    if (!node.weights.empty() && node.weights.size() != k)
        fail(doc.path, node_name(int(n)) + " has " + std::to_string(node.weights.size()) + " weights for the " +
                           std::to_string(k) + " morph targets of " + who);
    return k;
}

// A Skeleton::MorphSlot per node whose mesh has morph targets, in node order.
void read_morph_slots(const Document& doc, Asset& asset) {
    for (std::size_t n = 0; n < doc.nodes.size(); ++n) {
        const std::size_t k = morph_target_count(doc, n);
        if (k == 0) continue;
        const Node& node = doc.nodes[n];
        const std::vector<double>& w =
            !node.weights.empty() ? node.weights : doc.meshes[std::size_t(node.mesh)].weights;
        anim::Skeleton::MorphSlot slot;
        slot.joint = asset.joint_of_node[n];
        slot.defaults.assign(k, 0.0f);
        for (std::size_t i = 0; i < w.size(); ++i) {
            if (!std::isfinite(w[i]))
                fail(doc.path, node_name(int(n)) + " default weight " + std::to_string(i) + " is not finite");
            slot.defaults[i] = static_cast<float>(w[i]);
        }
        asset.skeleton.morph_slots.push_back(std::move(slot));
    }
}

anim::Interpolation parse_interpolation(const Document& doc, const std::string& who, const std::string& s) {
    if (s == "LINEAR" || s.empty()) return anim::Interpolation::linear;
    if (s == "STEP") return anim::Interpolation::step;
    if (s == "CUBICSPLINE") return anim::Interpolation::cubic_spline;
    fail(doc.path, who + ": unknown interpolation '" + s + "' (expected LINEAR, STEP or CUBICSPLINE)");
}

void count_interpolation(AnimationSummary& sum, anim::Interpolation interp) {
    switch (interp) {
        case anim::Interpolation::step: ++sum.step_channels; break;
        case anim::Interpolation::linear: ++sum.linear_channels; break;
        case anim::Interpolation::cubic_spline: ++sum.cubic_spline_channels; break;
    }
}

// What a targeted channel animates: its path, its values per key (K for weights) and whether it
// is a morph weights channel (a WeightTrack, not a Track).
struct ChannelTarget {
    anim::TrackPath path;
    int comps = 0;
    bool weights = false;
};

ChannelTarget channel_target(const Document& doc, const AnimationChannel& ch, const std::string& who) {
    anim::TrackPath path;
    int comps = 0;
    if (ch.target_path == "rotation") {
        path = anim::TrackPath::rotation;
        comps = 4;
    } else if (ch.target_path == "translation") {
        path = anim::TrackPath::translation;
        comps = 3;
    } else if (ch.target_path == "scale") {
        path = anim::TrackPath::scale;
        comps = 3;
    } else if (ch.target_path == "weights") {
        path = anim::TrackPath::rotation;  // unused: a WeightTrack
        comps = 0;                         // K: the target node's morph targets (below)
    } else {
        fail(doc.path, who + ": unknown target path '" + ch.target_path +
                           "' (expected rotation, translation, scale or weights)");
    }
    if (ch.target_node == -2) fail(doc.path, who + ": target node is not an index");
    if (ch.target_node < 0 || std::size_t(ch.target_node) >= doc.nodes.size())
        fail(doc.path, who + ": target node " + std::to_string(ch.target_node) +
                           " does not exist (the file has " + std::to_string(doc.nodes.size()) + " nodes)");
    const bool weights = ch.target_path == "weights";
    if (weights) {
        comps = int(morph_target_count(doc, std::size_t(ch.target_node)));
        if (comps == 0)
            fail(doc.path, who + ": weights channel of node " + std::to_string(ch.target_node) +
                               ", which has no mesh with morph targets");
    }
    return {path, comps, weights};
}

// The sampler's key count, its input and output counts checked against each other before
// anything is read.
std::size_t checked_key_count(const Document& doc, const AnimationSampler& smp, const std::string& swho,
                              anim::Interpolation interp, const ChannelTarget& target, int node) {
    std::size_t keys = accessor_count(doc, smp.input, swho + " input");
    std::size_t values = accessor_count(doc, smp.output, swho + " output");
    if (keys == 0) fail(doc.path, swho + " input accessor " + std::to_string(smp.input) + " has no keys");
    if (target.weights) {
        // One scalar per target per key (three per CUBICSPLINE key): the output's count says K.
        const std::size_t per_key = std::size_t(target.comps) * (interp == anim::Interpolation::cubic_spline ? 3 : 1);
        if (values != keys * per_key)
            fail(doc.path, swho + ": output accessor " + std::to_string(smp.output) + " has " +
                               std::to_string(values) + " weights for " + std::to_string(keys) + " " +
                               std::string(anim::interpolation_name(interp)) + " keys of node " +
                               std::to_string(node) + "'s " + std::to_string(target.comps) +
                               " morph targets (expected " + std::to_string(keys * per_key) + ")");
    } else if (interp == anim::Interpolation::cubic_spline) {
        if (values % 3 != 0 || values / 3 != keys)
            fail(doc.path, swho + ": CUBICSPLINE needs 3 output values per key (in-tangent, value, out-tangent): " +
                               std::to_string(keys) + " keys, " + std::to_string(values) + " output values");
    } else if (values != keys) {
        fail(doc.path, swho + ": " + std::string(anim::interpolation_name(interp)) + " needs one output value per key: " +
                           std::to_string(keys) + " keys, " + std::to_string(values) + " output values");
    }
    return keys;
}

// Key times: finite and strictly increasing.
std::vector<float> read_key_times(const Document& doc, const AnimationSampler& smp, const std::string& swho,
                                  EncodingTally& tally) {
    std::vector<float> times = read_accessor(doc, smp.input, Semantic::key_times, swho + " input", &tally);
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k]))
            fail(doc.path, swho + ": key time " + std::to_string(k) + " is not finite (NaN or infinite)");
        if (k > 0 && !(times[k] > times[k - 1]))
            fail(doc.path, swho + ": key times are not strictly increasing (key " + std::to_string(k) + " at " +
                               float_text(times[k]) + " s after key " + std::to_string(k - 1) + " at " +
                               float_text(times[k - 1]) + " s)");
    }
    return times;
}

// Morph weights of `keys` keys, all finite.
std::vector<float> read_weight_values(const Document& doc, const AnimationSampler& smp, const std::string& swho,
                                      std::size_t keys, EncodingTally& tally) {
    std::vector<float> values = read_accessor(doc, smp.output, Semantic::weights_output, swho + " output", &tally);
    for (std::size_t v = 0; v < values.size(); ++v)
        if (!std::isfinite(values[v]))
            fail(doc.path, swho + ": output accessor " + std::to_string(smp.output) + ": weight of key " +
                               std::to_string(v / (values.size() / keys)) + " is not finite (NaN or infinite)");
    return values;
}

// Rotation, translation or scale values: finite, and rotation keys (not their tangents) of non-zero length.
std::vector<float> read_track_values(const Document& doc, const AnimationSampler& smp, const std::string& swho,
                                     anim::TrackPath path, int comps, anim::Interpolation interp,
                                     EncodingTally& tally) {
    const Semantic output = path == anim::TrackPath::rotation      ? Semantic::rotation_output
                            : path == anim::TrackPath::translation ? Semantic::translation_output
                                                                   : Semantic::scale_output;
    std::vector<float> values = read_accessor(doc, smp.output, output, swho + " output", &tally);
    const std::size_t per_key = interp == anim::Interpolation::cubic_spline ? 3 : 1;
    for (std::size_t e = 0; e < values.size() / std::size_t(comps); ++e) {
        const float* v = &values[e * std::size_t(comps)];
        const std::size_t key = e / per_key;
        for (int c = 0; c < comps; ++c)
            if (!std::isfinite(v[c]))
                fail(doc.path, swho + ": output value of key " + std::to_string(key) + " is not finite (NaN or infinite)");
        if (path == anim::TrackPath::rotation && e % per_key == per_key / 2) {
            double len2 = double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2] + double(v[3]) * v[3];
            if (!(len2 > 1e-12))
                fail(doc.path, swho + ": rotation key " + std::to_string(key) + " has zero length");
        }
    }
    return values;
}

// A channel's interpolation and key count in the summary; `first` when it is the animation's first channel read.
void count_channel(AnimationSummary& sum, anim::Interpolation interp, std::size_t keys, bool first) {
    count_interpolation(sum, interp);
    sum.min_keys = first ? keys : std::min(sum.min_keys, keys);
    sum.max_keys = std::max(sum.max_keys, keys);
}

void read_animation(const Document& doc, std::size_t a, Asset& asset, EncodingTally& tally) {
    const Animation& anim_in = doc.animations[a];
    const std::string aname = "animation " + std::to_string(a);
    AnimationSummary sum;
    sum.name = anim_in.name;
    std::vector<anim::Track> tracks;
    std::vector<anim::WeightTrack> weight_tracks;
    int untargeted = 0;
    std::map<std::pair<int, int>, std::size_t> targeted;  // (node, path) → channel

    for (std::size_t ci = 0; ci < anim_in.channels.size(); ++ci) {
        const AnimationChannel& ch = anim_in.channels[ci];
        const std::string who = aname + " channel " + std::to_string(ci);
        if (ch.sampler == -2) fail(doc.path, who + ": sampler is missing or not an index");
        if (ch.sampler < 0 || std::size_t(ch.sampler) >= anim_in.samplers.size())
            fail(doc.path, who + ": sampler " + std::to_string(ch.sampler) + " does not exist (the animation has " +
                               std::to_string(anim_in.samplers.size()) + ")");
        if (ch.target_node == -1 || ch.target_path == "pointer") {
            ++untargeted;  // no target node (KHR_animation_pointer and other extensions): ignored
            continue;
        }
        const ChannelTarget target = channel_target(doc, ch, who);
        auto [it, fresh] = targeted.emplace(std::pair{ch.target_node, target.weights ? 3 : int(target.path)}, ci);
        if (!fresh)
            fail(doc.path, who + ": channels " + std::to_string(it->second) + " and " + std::to_string(ci) +
                               " both animate node " + std::to_string(ch.target_node) + " " + ch.target_path);

        const AnimationSampler& smp = anim_in.samplers[std::size_t(ch.sampler)];
        const std::string swho = who + " (sampler " + std::to_string(ch.sampler) + ")";
        anim::Interpolation interp = parse_interpolation(doc, swho, smp.interpolation);
        const std::size_t keys = checked_key_count(doc, smp, swho, interp, target, ch.target_node);

        anim::Track t;
        t.joint = asset.joint_of_node[std::size_t(ch.target_node)];
        t.path = target.path;
        t.interpolation = interp;
        t.source_channel = int(ci);
        t.times = read_key_times(doc, smp, swho, tally);
        const bool first = tracks.empty() && weight_tracks.empty();
        if (target.weights) {
            anim::WeightTrack w;
            w.joint = t.joint;
            w.targets = std::uint32_t(target.comps);
            w.interpolation = interp;
            w.source_channel = int(ci);
            w.times = std::move(t.times);
            w.values = read_weight_values(doc, smp, swho, keys, tally);
            ++sum.weights_channels;
            count_channel(sum, interp, keys, first);
            weight_tracks.push_back(std::move(w));
            continue;
        }
        t.values = read_track_values(doc, smp, swho, target.path, target.comps, interp, tally);
        switch (target.path) {
            case anim::TrackPath::rotation: ++sum.rotation_channels; break;
            case anim::TrackPath::translation: ++sum.translation_channels; break;
            case anim::TrackPath::scale: ++sum.scale_channels; break;
        }
        count_channel(sum, interp, keys, first);
        tracks.push_back(std::move(t));
    }
    sum.ignored_channels = untargeted;
    if (untargeted)
        asset.notes.push_back(aname + ": " + std::to_string(untargeted) +
                              " channel(s) without a target node ignored (extension targets are not imported)");

    std::string clip_name = anim_in.name.empty() ? aname : anim_in.name;
    try {
        asset.clips.push_back(
            anim::Clip::build(clip_name, std::move(tracks), asset.skeleton.joint_count(), std::move(weight_tracks)));
    } catch (const Error& e) {
        fail(doc.path, aname + ": " + e.what());
    }
    sum.start_time = asset.clips.back().start_time;
    sum.end_time = asset.clips.back().end_time;
    asset.animations.push_back(std::move(sum));
}

}  // namespace
}  // namespace detail

namespace detail {

// JOINTS_0/WEIGHTS_0 and, where present, JOINTS_1/WEIGHTS_1 of `count` vertices: joints through
// the skin to our joint indices; weights finite, ≥ 0, with a positive sum.
void read_influences(const Document& doc, const std::string& who, const Primitive& prim, const Skin& skin,
                     std::size_t count, const Asset& asset, EncodingTally& tally, anim::Mesh& out) {
    if ((prim.joints1 >= 0) != (prim.weights1 >= 0))
        fail(doc.path, who + " has " + (prim.joints1 >= 0 ? "JOINTS_1 without WEIGHTS_1" : "WEIGHTS_1 without JOINTS_1"));
    const int sets = prim.joints1 >= 0 ? 2 : 1;
    std::vector<float> jt[2], wt[2];
    const int ja[2] = {prim.joints, prim.joints1}, wa[2] = {prim.weights, prim.weights1};
    for (int s = 0; s < sets; ++s) {
        const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
        for (auto [a, name] : {std::pair{ja[s], jn}, std::pair{wa[s], wn}})
            if (accessor_count(doc, a, who + " " + name) != count)
                fail(doc.path, who + " " + name + " accessor " + std::to_string(a) + " has another count than POSITION (" +
                                   std::to_string(count) + ")");
        jt[s] = read_accessor(doc, ja[s], Semantic::joints, who + " " + jn, &tally);
        wt[s] = read_accessor(doc, wa[s], Semantic::weights, who + " " + wn, &tally);
    }
    for (std::size_t i = 0; i < count; ++i) {
        float sum = 0;
        for (int s = 0; s < sets; ++s) {
            glm::uvec4 j;
            glm::vec4 w;
            for (int k = 0; k < 4; ++k) {
                const std::size_t e = 4 * i + std::size_t(k);
                const std::size_t sj = std::size_t(jt[s][e]);
                if (sj >= skin.joints.size())
                    fail(doc.path, who + " JOINTS_" + std::to_string(s) + " accessor " + std::to_string(ja[s]) + ": vertex " +
                                       std::to_string(i) + " names skin joint " + std::to_string(sj) + " (the skin has " +
                                       std::to_string(skin.joints.size()) + ")");
                j[k] = std::uint32_t(asset.joint_of_node[std::size_t(skin.joints[sj])]);
                w[k] = wt[s][e];
                if (!std::isfinite(w[k]) || w[k] < 0)
                    fail(doc.path, who + " WEIGHTS_" + std::to_string(s) + " accessor " + std::to_string(wa[s]) +
                                       ": vertex " + std::to_string(i) + " has a weight that is negative or not finite");
                sum += w[k];
            }
            (s == 0 ? out.joints : out.joints1).push_back(j);
            (s == 0 ? out.weights : out.weights1).push_back(w);
        }
        if (!(sum > 0))
            fail(doc.path, who + " WEIGHTS_0 accessor " + std::to_string(wa[0]) + (sets == 2 ? " (with WEIGHTS_1)" : "") +
                               ": the weights of vertex " + std::to_string(i) + " sum to 0");
    }
}

// Skinned or morphed triangle primitives: every attribute bounds-checked (accessor.cpp), joint
// indices mapped through the node's skin to our joints, vertex indices checked against the
// vertices, influence weights and deltas checked, each refusal naming its accessor.
void read_meshes(const Document& doc, Asset& asset, EncodingTally& tally) {
    std::size_t plain = 0, other_modes = 0;
    for (std::size_t n = 0; n < doc.nodes.size(); ++n) {
        const Node& node = doc.nodes[n];
        if (node.mesh == -1) continue;
        if (node.mesh < 0 || std::size_t(node.mesh) >= doc.meshes.size())
            fail(doc.path, node_name(int(n)) + " refers to mesh " + std::to_string(node.mesh) + ", which does not exist");
        const Mesh& mesh = doc.meshes[std::size_t(node.mesh)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& prim = mesh.primitives[p];
            const std::string who = "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p);
            const bool skinned = node.skin >= 0 && prim.joints >= 0 && prim.weights >= 0;
            if (prim.position < 0 || (!skinned && prim.targets.empty())) {
                ++plain;
                continue;
            }
            if (prim.mode != 4) {
                ++other_modes;
                continue;
            }
            anim::Mesh out;
            out.name = mesh.name;
            out.mesh = node.mesh;
            out.primitive = int(p);
            out.node_joint = asset.joint_of_node[n];
            out.skinned = skinned;
            const std::vector<float> pos = read_accessor(doc, prim.position, Semantic::position, who + " POSITION", &tally);
            const std::size_t count = pos.size() / 3;
            if (count >= (std::size_t(1) << 24)) fail(doc.path, who + " has over 2^24 vertices");
            auto same_count = [&](int accessor, const std::string& what) {
                if (accessor_count(doc, accessor, who + " " + what) != count)
                    fail(doc.path, who + " " + what + " accessor " + std::to_string(accessor) +
                                       " has another count than POSITION (" + std::to_string(count) + ")");
            };
            auto read = [&](int accessor, Semantic semantic, const std::string& what) {
                if (accessor < 0) return std::vector<float>{};
                same_count(accessor, what);
                return read_accessor(doc, accessor, semantic, who + " " + what, &tally);
            };
            auto vec3s = [&](const std::vector<float>& v, int accessor, const std::string& what) {
                std::vector<glm::vec3> r;
                r.reserve(v.size() / 3);
                for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
                    if (!std::isfinite(v[i] + v[i + 1] + v[i + 2]))
                        fail(doc.path, who + " " + what + " accessor " + std::to_string(accessor) + ": vertex " +
                                           std::to_string(i / 3) + " is not finite");
                    r.emplace_back(v[i], v[i + 1], v[i + 2]);
                }
                return r;
            };
            out.positions = vec3s(pos, prim.position, "POSITION");
            const std::vector<float> nrm = read(prim.normal, Semantic::normal, "NORMAL");
            const std::vector<float> tan = read(prim.tangent, Semantic::tangent, "TANGENT");
            const std::vector<float> uv = read(prim.texcoord, Semantic::texcoord, "TEXCOORD_0");
            out.normals = vec3s(nrm, prim.normal, "NORMAL");
            out.file_normals = !out.normals.empty();
            for (std::size_t i = 0; i + 3 < tan.size(); i += 4) out.tangents.emplace_back(tan[i], tan[i + 1], tan[i + 2], tan[i + 3]);
            for (std::size_t i = 0; i + 1 < uv.size(); i += 2) out.texcoords.emplace_back(uv[i], uv[i + 1]);
            if (skinned) read_influences(doc, who, prim, doc.skins[std::size_t(node.skin)], count, asset, tally, out);
            for (std::size_t k = 0; k < prim.targets.size(); ++k) {
                const Primitive::Target& t = prim.targets[k];
                const std::string tw = "target " + std::to_string(k) + " ";
                anim::MorphTarget target;
                target.positions = vec3s(read(t.position, Semantic::morph_position, tw + "POSITION"), t.position, tw + "POSITION");
                target.normals = vec3s(read(t.normal, Semantic::morph_normal, tw + "NORMAL"), t.normal, tw + "NORMAL");
                target.tangents = vec3s(read(t.tangent, Semantic::morph_tangent, tw + "TANGENT"), t.tangent, tw + "TANGENT");
                out.targets.push_back(std::move(target));
            }
            for (const anim::Skeleton::MorphSlot& m : asset.skeleton.morph_slots)  // its node's (read_morph_slots)
                if (!out.targets.empty() && m.joint == out.node_joint) out.default_weights = m.defaults;
            std::vector<float> idx;
            if (prim.indices >= 0)
                idx = read_accessor(doc, prim.indices, Semantic::indices, who + " indices", &tally);
            else
                for (std::size_t i = 0; i < count; ++i) idx.push_back(float(i));
            if (idx.size() % 3) fail(doc.path, who + " indices: " + std::to_string(idx.size()) + " is not a whole number of triangles");
            for (float f : idx) {
                if (f >= float(count)) fail(doc.path, who + " index " + std::to_string(std::size_t(f)) + " is out of range (" +
                                                      std::to_string(count) + " vertices)");
                out.indices.push_back(std::uint32_t(f));
            }
            if (out.normals.empty()) import::set_face_normals(out);  // per face, from the triangles
            asset.meshes.push_back(std::move(out));
        }
    }
    if (plain) asset.notes.push_back(std::to_string(plain) + " mesh primitive(s) without a skin or morph targets ignored");
    if (other_modes) asset.notes.push_back(std::to_string(other_modes) + " skinned or morphed primitive(s) not of triangles ignored");
}

}  // namespace detail

namespace detail {
namespace {

// Required extensions: the spec lets a loader read a file only if it supports every one. These
// two change how the data quatvk reads is stored, and are read; the others here concern only
// textures and materials, which quatvk never reads, so supporting them is leaving them alone.
bool supported_required(const std::string& e) {
    static const char* read[] = {"KHR_mesh_quantization", "EXT_meshopt_compression"};
    static const char* not_read[] = {"KHR_texture_transform", "KHR_texture_basisu", "EXT_texture_webp",
                                     "EXT_texture_avif", "KHR_materials_"};
    for (const char* r : read)
        if (e == r) return true;
    for (const char* n : not_read)
        if (e.rfind(n, 0) == 0) return true;
    return false;
}

// Used (not required) extensions that change the meaning of something quatvk reads: a note each.
void note_used_extensions(const Document& doc, Asset& asset) {
    bool texcoords = false;
    for (const auto& m : asset.meshes) texcoords |= !m.texcoords.empty();
    for (const std::string& e : doc.extensions_used) {
        if (e == "KHR_texture_transform" && texcoords)
            asset.notes.push_back("KHR_texture_transform: texture coordinates are as stored; the materials' transforms "
                                  "(gltfpack's dequantization of them among others) are not applied");
        else if (e == "EXT_mesh_gpu_instancing")
            asset.notes.push_back("EXT_mesh_gpu_instancing: a mesh's instances are not imported, only its node");
        else if (e == "KHR_draco_mesh_compression")
            asset.notes.push_back("KHR_draco_mesh_compression: primitives are read from their uncompressed accessors");
    }
}

EncodingSummary summarize(const Document& doc, const EncodingTally& tally) {
    EncodingSummary out;
    out.extensions_used = doc.extensions_used;
    out.extensions_required = doc.extensions_required;
    out.quantized = tally.quantized;
    out.sparse_accessors = tally.sparse;
    for (const BufferView& v : doc.buffer_views)
        if (v.compressed)
            ++out.meshopt_views[v.meshopt.mode + (v.meshopt.filter == "NONE" ? "" : " " + v.meshopt.filter)];
    return out;
}

}  // namespace
}  // namespace detail

Asset load(const std::string& path) {
    detail::Document doc = detail::read_document(path);
    Asset asset;
    asset.path = path;
    for (const std::string& e : doc.extensions_required)
        if (!detail::supported_required(e))
            detail::fail(path, "requires extension " + e + ", which quatvk does not support");
    detail::decode_compressed_views(doc);
    detail::EncodingTally tally;
    detail::build_hierarchy(doc, asset);
    detail::read_skins(doc, asset, tally);
    try {
        asset.skeleton.validate();
    } catch (const Error& e) {
        detail::fail(path, e.what());
    }
    detail::read_morph_slots(doc, asset);
    try {
        asset.skeleton.validate();
    } catch (const Error& e) {
        detail::fail(path, e.what());
    }
    for (std::size_t a = 0; a < doc.animations.size(); ++a) detail::read_animation(doc, a, asset, tally);
    detail::read_meshes(doc, asset, tally);
    detail::note_used_extensions(doc, asset);
    asset.encodings = detail::summarize(doc, tally);
    return asset;
}

}  // namespace quatvk::gltf
