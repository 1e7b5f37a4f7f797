#include "import/assimp/bvh.hpp"

#include <quatvk/rotation.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace quatvk::assimp::detail {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InvalidInput(path + ": " + what); }

// Whitespace-separated words with their line numbers.
struct Words {
    std::vector<std::string> word;
    std::vector<std::size_t> line;
    std::size_t at = 0;
    bool done() const { return at >= word.size(); }
    std::size_t line_here() const { return at < line.size() ? line[at] : (line.empty() ? 0 : line.back()); }
};

double number(const std::string& path, std::size_t line, const std::string& w, const std::string& what) {
    double v = 0;
    const char* end = w.data() + w.size();
    const auto r = std::from_chars(w.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        fail(path, "line " + std::to_string(line) + ": " + what + " '" + w + "' is not a finite number");
    return v;
}

// The hierarchy as words, read up to MOTION; `line_no` is left on the MOTION line for the frame reader.
Words read_hierarchy_words(std::istream& in, const std::string& path, std::size_t& line_no) {
    std::string text_line;
    Words w;
    bool motion = false;
    while (!motion && std::getline(in, text_line)) {
        ++line_no;
        std::istringstream ls(text_line);
        std::string word;
        while (ls >> word) {
            if (word == "MOTION") {
                motion = true;
                break;
            }
            w.word.push_back(word);
            w.line.push_back(line_no);
        }
    }
    if (!motion) fail(path, "no MOTION section");
    return w;
}

// Joints and their channels from the hierarchy's words, into `m`.
void parse_hierarchy(const std::string& path, Words& w, BvhMotion& m) {
    auto next = [&](const char* what) -> const std::string& {
        if (w.done()) fail(path, std::string("the hierarchy ends where ") + what + " was expected");
        return w.word[w.at++];
    };
    if (next("HIERARCHY") != "HIERARCHY") fail(path, "line " + std::to_string(w.line[0]) + ": the file does not start with HIERARCHY");
    std::vector<int> open;  // joints whose '}' is still to come
    while (!w.done()) {
        const std::size_t line = w.line_here();
        const std::string kw = next("a keyword");
        if (kw == "ROOT" || kw == "JOINT") {
            if (kw == "JOINT" && open.empty()) fail(path, "line " + std::to_string(line) + ": JOINT outside ROOT");
            m.joints.push_back({next("a joint name"), {}, {}});
            if (next("{") != "{") fail(path, "line " + std::to_string(line) + ": '{' expected after " + kw + " " + m.joints.back().name);
            open.push_back(int(m.joints.size() - 1));
        } else if (kw == "End") {
            if (open.empty() || next("Site") != "Site") fail(path, "line " + std::to_string(line) + ": 'End Site' expected");
            m.joints.push_back({"EndSite_" + m.joints[std::size_t(open.back())].name, {}, {}});
            if (next("{") != "{") fail(path, "line " + std::to_string(line) + ": '{' expected after End Site");
            open.push_back(int(m.joints.size() - 1));
        } else if (kw == "OFFSET") {
            for (int i = 0; i < 3; ++i) number(path, line, next("an OFFSET value"), "OFFSET value");
        } else if (kw == "CHANNELS") {
            if (open.empty()) fail(path, "line " + std::to_string(line) + ": CHANNELS outside a joint");
            const double count = number(path, line, next("a channel count"), "channel count");
            if (count < 0 || count > 6 || count != std::floor(count))
                fail(path, "line " + std::to_string(line) + ": a channel count of " + w.word[w.at - 1] + " (0 to 6 expected)");
            BvhJoint& j = m.joints[std::size_t(open.back())];
            for (int c = 0; c < int(count); ++c) {
                const std::string ch = next("a channel name");
                if (ch.size() == 9 && ch.substr(1) == "rotation" && ch[0] >= 'X' && ch[0] <= 'Z') {
                    j.rotation_axes.push_back(ch[0] - 'X');
                    j.rotation_columns.push_back(m.channels);
                } else if (!(ch.size() == 9 && ch.substr(1) == "position" && ch[0] >= 'X' && ch[0] <= 'Z')) {
                    fail(path, "line " + std::to_string(line) + ": unknown channel '" + ch + "' of joint " + j.name);
                }
                ++m.channels;
            }
        } else if (kw == "}") {
            if (open.empty()) fail(path, "line " + std::to_string(line) + ": '}' without a joint");
            open.pop_back();
        } else {
            fail(path, "line " + std::to_string(line) + ": unexpected '" + kw + "' in the hierarchy");
        }
    }
    if (!open.empty()) fail(path, "the hierarchy's joint " + m.joints[std::size_t(open.back())].name + " is not closed");
    if (m.joints.empty()) fail(path, "the hierarchy has no ROOT");
}

// "Frames: N", "Frame Time: T", then one line of `channels` values per frame, into `m`.
void read_frames(std::istream& in, const std::string& path, std::size_t& line_no, BvhMotion& m) {
    auto header = [&](const std::string& label) {
        std::string l;
        while (std::getline(in, l)) {
            ++line_no;
            if (l.find_first_not_of(" \t\r") != std::string::npos) break;
        }
        const std::size_t at = l.find(label);
        if (at == std::string::npos) fail(path, "line " + std::to_string(line_no) + ": '" + label + "' expected");
        std::istringstream ls(l.substr(at + label.size()));
        std::string v;
        ls >> v;
        return number(path, line_no, v, label);
    };
    const double frames = header("Frames:");
    if (frames < 0 || frames != std::floor(frames) || frames > 1e8) fail(path, "line " + std::to_string(line_no) + ": a frame count of " + std::to_string(frames));
    m.frames = std::size_t(frames);
    const double frame_time = header("Frame Time:");
    m.frame_time = frame_time;
    if (!(frame_time > 0)) fail(path, "line " + std::to_string(line_no) + ": a frame time of " + std::to_string(frame_time) + " s (positive expected)");
    m.values.reserve(m.frames * m.channels);
    std::size_t frame = 0;
    std::string text_line;
    while (std::getline(in, text_line)) {
        ++line_no;
        std::istringstream ls(text_line);
        std::vector<std::string> values;
        for (std::string v; ls >> v;) values.push_back(v);
        if (values.empty()) continue;
        if (values.size() != m.channels)
            fail(path, "line " + std::to_string(line_no) + " (frame " + std::to_string(frame) + ") has " + std::to_string(values.size()) +
                           " values, but the CHANNELS declare " + std::to_string(m.channels));
        for (std::size_t c = 0; c < values.size(); ++c) {
            const double v = number(path, line_no, values[c], "frame " + std::to_string(frame) + " value " + std::to_string(c));
            if (frame < m.frames) m.values.push_back(v);
        }
        if (frame >= m.frames) ++m.extra_lines;
        ++frame;
    }
    if (frame < m.frames)
        fail(path, "the file declares " + std::to_string(m.frames) + " frames (Frames:) but has " + std::to_string(frame) + " frame lines");
}

}  // namespace

BvhMotion read_bvh(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open the file");
    BvhMotion m;
    std::size_t line_no = 0;
    Words w = read_hierarchy_words(in, path, line_no);
    parse_hierarchy(path, w, m);
    read_frames(in, path, line_no, m);
    return m;
}

void apply_bvh_rotations(const BvhMotion& motion, gltf::Asset& asset) {
    if (asset.clips.empty()) return;
    anim::Clip& clip = asset.clips.front();
    std::unordered_map<std::string, int> joint_of;
    for (std::size_t j = 0; j < asset.skeleton.joint_names.size(); ++j) joint_of.emplace(asset.skeleton.joint_names[j], int(j));
    std::unordered_map<int, anim::Track*> rotation_of;
    for (anim::Track& t : clip.tracks)
        if (t.path == anim::TrackPath::rotation) rotation_of[t.joint] = &t;
    const double degree = std::numbers::pi / 180.0;
    for (const BvhJoint& j : motion.joints) {
        if (j.rotation_axes.empty()) continue;
        const auto found = joint_of.find(j.name);
        const auto track = found == joint_of.end() ? rotation_of.end() : rotation_of.find(found->second);
        if (track == rotation_of.end())
            throw InvalidInput(asset.path + ": joint " + j.name + " has rotation channels, but assimp gave it no rotation track");
        anim::Track& t = *track->second;
        if (t.times.size() != motion.frames)
            throw InvalidInput(asset.path + ": joint " + j.name + " has " + std::to_string(t.times.size()) + " rotation keys for " +
                               std::to_string(motion.frames) + " frames");
        std::string seq;
        for (int a : j.rotation_axes) seq += char('X' + a);
        for (std::size_t f = 0; f < motion.frames; ++f) {
            const double* row = &motion.values[f * motion.channels];
            Quat<double> q(1, 0, 0, 0);
            if (j.rotation_axes.size() == 3 && j.rotation_axes[0] != j.rotation_axes[1] && j.rotation_axes[1] != j.rotation_axes[2]) {
                const Vec3<double> angles(row[j.rotation_columns[0]] * degree, row[j.rotation_columns[1]] * degree,
                                          row[j.rotation_columns[2]] * degree);
                q = quat_from_euler(EulerSequence::parse(seq), angles);
            } else {  // fewer (or repeated) axes: the same intrinsic product, one axis at a time
                for (std::size_t c = 0; c < j.rotation_axes.size(); ++c) {
                    Vec3<double> axis(0);
                    axis[j.rotation_axes[c]] = 1;
                    q = hamilton(q, quat_from_axis_angle(axis, row[j.rotation_columns[c]] * degree));
                }
            }
            float* v = &t.values[f * 4];
            v[0] = float(q.x), v[1] = float(q.y), v[2] = float(q.z), v[3] = float(q.w);
        }
    }
    if (motion.frames < 2) return;
    for (anim::Track& t : clip.tracks)
        if (t.times.size() == motion.frames)
            for (std::size_t f = 0; f < motion.frames; ++f) t.times[f] = float(double(f) * motion.frame_time);
    for (anim::WeightTrack& t : clip.weight_tracks)
        if (t.times.size() == motion.frames)
            for (std::size_t f = 0; f < motion.frames; ++f) t.times[f] = float(double(f) * motion.frame_time);
    clip.start_time = 0;
    clip.end_time = float(double(motion.frames - 1) * motion.frame_time);
    gltf::AnimationSummary& sum = asset.animations.front();
    sum.start_time = clip.start_time;
    sum.end_time = clip.end_time;
}

}  // namespace quatvk::assimp::detail
