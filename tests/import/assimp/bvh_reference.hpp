// Test helper: an independent BVH (Biovision hierarchy) text reader, the double-precision
// reference the assimp importer's BVH results are compared against. It does not use assimp.
//
// It reads HIERARCHY (ROOT / JOINT / End Site, OFFSET, CHANNELS in their order) and MOTION
// (Frames, Frame Time, every frame line) and computes, per joint and frame, in double:
//  - the local rotation: the rotation channels in the order listed, e.g. "Zrotation Xrotation
//    Yrotation" is R = Rz(a0)·Rx(a1)·Ry(a2) acting on column vectors, i.e. the intrinsic sequence
//    "ZXY" of quatvk::quat_from_euler, angles in degrees converted to radians (one or two rotation
//    channels: the same product of quatvk::quat_from_axis_angle);
//  - the local translation of joints with position channels (each present X/Y/Z position channel
//    replaces that component of OFFSET; a joint without position channels has no positions).
// Joints are listed depth first, in file order (ROOT, its JOINTs, ...); an End Site is a joint
// named "EndSite_<parent name>" (assimp's name) with an OFFSET and no channels.
// Anything malformed (unknown keyword or channel, a missing brace, a frame line with the wrong
// number of values, fewer or more frame lines than "Frames:", a non-finite number, ...) throws
// std::runtime_error naming the file and line. The one exception, opted into with
// BvhReadOptions::allow_extra_frame_lines: well-formed frame lines after the first "Frames:" ones
// are counted (extra_frame_lines) and otherwise ignored, as assimp does. Boxing_Toes.bvh of
// assimp's test models needs it: "Frames: 3069" and 3070 frame lines.
#pragma once

#include <quatvk/rotation.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace quatvk::test {

struct BvhMotion {
    // Per joint (depth-first file order; End Sites included):
    std::vector<std::string> names;
    std::vector<int> parents;                          // -1 for a ROOT
    std::vector<bool> end_site;                        // "End Site" blocks
    std::vector<std::array<double, 3>> offsets;        // OFFSET x y z
    std::vector<std::vector<std::string>> channels;    // CHANNELS, as written, in order
    std::vector<int> first_column;                     // column of channels[j][0] in a frame line
    std::vector<std::string> rotation_sequence;        // e.g. "ZXY" (intrinsic); "" if none
    int channel_count = 0;                             // values per frame line

    int frames = 0;                                    // "Frames:"
    double frame_time = 0;                             // seconds ("Frame Time:")
    int extra_frame_lines = 0;                         // lines after the last frame (ignored)

    // values[f][c]: the raw numbers of frame line f.
    std::vector<std::vector<double>> values;
    // rotations[j][f]: local rotation of joint j at frame f; empty for joints without rotation
    // channels.
    std::vector<std::vector<quatvk::Quat<double>>> rotations;
    // positions[j][f]: local translation of joint j at frame f; empty for joints without
    // position channels.
    std::vector<std::vector<std::array<double, 3>>> positions;

    int joint_count() const { return static_cast<int>(names.size()); }
    bool has_rotation(int j) const { return !rotations[static_cast<std::size_t>(j)].empty(); }
    bool has_position(int j) const { return !positions[static_cast<std::size_t>(j)].empty(); }
    // Index of the joint named `name`, or -1.
    int find(std::string_view name) const {
        for (std::size_t j = 0; j < names.size(); ++j)
            if (names[j] == name) return static_cast<int>(j);
        return -1;
    }
};

struct BvhReadOptions {
    // Accept (and ignore) well-formed frame lines beyond "Frames:" instead of throwing.
    bool allow_extra_frame_lines = false;
};

namespace bvh_detail {

struct Token {
    std::string text;
    int line = 0;
};

[[noreturn]] inline void fail(const std::filesystem::path& path, int line, const std::string& what) {
    throw std::runtime_error("BVH reference: " + path.string() + ":" + std::to_string(line) + ": " + what);
}

// A finite decimal number ("-1.5", ".0083333", "+2", "1e-3"), the whole token.
inline double parse_number(const std::filesystem::path& path, int line, std::string_view text) {
    std::string_view s = text;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty() || s.front() == '+' || s.front() == 'n' || s.front() == 'N' || s.front() == 'i' ||
        s.front() == 'I')
        fail(path, line, "not a number: '" + std::string(text) + "'");
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
        fail(path, line, "not a finite number: '" + std::string(text) + "'");
    return v;
}

inline std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\v' ||
                                   line[i] == '\f'))
            ++i;
        std::size_t k = i;
        while (k < line.size() && !(line[k] == ' ' || line[k] == '\t' || line[k] == '\r' || line[k] == '\v' ||
                                    line[k] == '\f'))
            ++k;
        if (k > i) out.push_back(line.substr(i, k - i));
        i = k;
    }
    return out;
}

class Parser {
public:
    Parser(const std::filesystem::path& path, std::vector<Token> tokens) : path_(path), tokens_(std::move(tokens)) {}

    bool at_end() const { return pos_ >= tokens_.size(); }
    int line() const { return at_end() ? (tokens_.empty() ? 1 : tokens_.back().line) : tokens_[pos_].line; }
    const std::string& peek() const {
        static const std::string none;
        return at_end() ? none : tokens_[pos_].text;
    }
    std::string next(const char* what) {
        if (at_end()) fail(path_, line(), std::string("unexpected end of file, expected ") + what);
        return tokens_[pos_++].text;
    }
    void expect(std::string_view word) {
        const int l = line();
        const std::string t = next(std::string(word).c_str());
        if (t != word) fail(path_, l, "expected '" + std::string(word) + "', found '" + t + "'");
    }
    double number() {
        const int l = line();
        return parse_number(path_, l, next("a number"));
    }

    void joint(BvhMotion& m, const std::string& name, int parent, bool end_site) {
        const int me = static_cast<int>(m.names.size());
        m.names.push_back(name);
        m.parents.push_back(parent);
        m.end_site.push_back(end_site);
        m.offsets.push_back({0, 0, 0});
        m.channels.emplace_back();
        m.first_column.push_back(m.channel_count);
        m.rotation_sequence.emplace_back();
        const auto u = static_cast<std::size_t>(me);
        expect("{");
        bool have_offset = false, have_channels = false;
        for (;;) {
            const int l = line();
            const std::string t = next("'}'");
            if (t == "}") break;
            if (t == "OFFSET") {
                if (have_offset) fail(path_, l, "second OFFSET in joint '" + name + "'");
                have_offset = true;
                for (double& c : m.offsets[u]) c = number();
            } else if (t == "CHANNELS") {
                if (end_site) fail(path_, l, "CHANNELS in an End Site");
                if (have_channels) fail(path_, l, "second CHANNELS in joint '" + name + "'");
                have_channels = true;
                const double n = number();
                if (n < 0 || n > 6 || n != std::floor(n))
                    fail(path_, l, "bad channel count in joint '" + name + "'");
                std::string seen;
                for (int c = 0; c < static_cast<int>(n); ++c) {
                    const int cl = line();
                    const std::string ch = next("a channel name");
                    if (ch.size() != 9 || (ch.compare(1, 8, "position") != 0 && ch.compare(1, 8, "rotation") != 0) ||
                        (ch[0] != 'X' && ch[0] != 'Y' && ch[0] != 'Z'))
                        fail(path_, cl, "unknown channel '" + ch + "' in joint '" + name + "'");
                    for (const std::string& prev : m.channels[u])
                        if (prev == ch) fail(path_, cl, "channel '" + ch + "' twice in joint '" + name + "'");
                    m.channels[u].push_back(ch);
                    if (ch[1] == 'r') m.rotation_sequence[u] += ch[0];
                }
                m.channel_count += static_cast<int>(n);
            } else if (t == "JOINT") {
                if (end_site) fail(path_, l, "JOINT inside an End Site");
                if (!have_offset) fail(path_, l, "joint '" + name + "' has no OFFSET before its children");
                const std::string child = next("a joint name");
                if (child == "{" || child == "}") fail(path_, l, "JOINT without a name");
                joint(m, child, me, false);
            } else if (t == "End") {
                if (end_site) fail(path_, l, "End Site inside an End Site");
                expect("Site");
                joint(m, "EndSite_" + name, me, true);
            } else {
                fail(path_, l, "unexpected '" + t + "' in joint '" + name + "'");
            }
        }
        if (!have_offset) fail(path_, line(), "joint '" + name + "' has no OFFSET");
    }

private:
    std::filesystem::path path_;
    std::vector<Token> tokens_;
    std::size_t pos_ = 0;
};

// Local rotation of rotation channels `seq` (e.g. "ZXY") with angles in degrees.
inline quatvk::Quat<double> rotation(const std::string& seq, const double* degrees) {
    constexpr double to_rad = std::numbers::pi / 180.0;
    if (seq.size() == 3 && seq[0] != seq[1] && seq[1] != seq[2])
        return quatvk::quat_from_euler<double>(quatvk::EulerSequence::parse(seq),
                                               quatvk::Vec3<double>{degrees[0] * to_rad, degrees[1] * to_rad,
                                                                    degrees[2] * to_rad});
    // One or two rotation channels: the same intrinsic product, R = R_0 · R_1.
    quatvk::Quat<double> q(1.0, 0.0, 0.0, 0.0);  // glm order w, x, y, z
    for (std::size_t i = 0; i < seq.size(); ++i) {
        quatvk::Vec3<double> axis{0.0, 0.0, 0.0};
        axis[seq[i] - 'X'] = 1.0;
        q = quatvk::hamilton(q, quatvk::quat_from_axis_angle(axis, degrees[i] * to_rad));
    }
    return q;
}

}  // namespace bvh_detail

inline BvhMotion read_bvh_reference(const std::filesystem::path& path, const BvhReadOptions& options = {}) {
    using bvh_detail::fail;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("BVH reference: cannot open " + path.string());
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();

    // Lines (LF or CRLF).
    std::vector<std::string_view> lines;
    for (std::size_t i = 0; i <= text.size();) {
        std::size_t e = text.find('\n', i);
        if (e == std::string::npos) e = text.size();
        lines.push_back(std::string_view(text).substr(i, e - i));
        i = e + 1;
    }

    // The hierarchy: tokens up to the line that starts with MOTION.
    std::vector<bvh_detail::Token> tokens;
    std::size_t motion_line = lines.size();
    for (std::size_t l = 0; l < lines.size(); ++l) {
        const auto words = bvh_detail::split(lines[l]);
        if (!words.empty() && words[0] == "MOTION") {
            if (words.size() != 1) fail(path, static_cast<int>(l + 1), "text after MOTION");
            motion_line = l;
            break;
        }
        for (auto w : words) tokens.push_back({std::string(w), static_cast<int>(l + 1)});
    }
    if (motion_line == lines.size()) fail(path, static_cast<int>(lines.size()), "no MOTION section");

    BvhMotion m;
    bvh_detail::Parser p(path, std::move(tokens));
    p.expect("HIERARCHY");
    if (p.peek() != "ROOT") fail(path, p.line(), "expected ROOT, found '" + p.peek() + "'");
    while (!p.at_end()) {
        const int l = p.line();
        const std::string t = p.next("ROOT");
        if (t != "ROOT") fail(path, l, "expected ROOT or MOTION, found '" + t + "'");
        const std::string name = p.next("a joint name");
        if (name == "{" || name == "}") fail(path, l, "ROOT without a name");
        p.joint(m, name, -1, false);
    }
    for (std::size_t a = 0; a < m.names.size(); ++a)
        for (std::size_t b = a + 1; b < m.names.size(); ++b)
            if (m.names[a] == m.names[b]) fail(path, 1, "two joints named '" + m.names[a] + "'");

    // MOTION: "Frames: N", "Frame Time: t", then N frame lines.
    std::size_t l = motion_line + 1;
    auto next_nonblank = [&]() {
        while (l < lines.size() && bvh_detail::split(lines[l]).empty()) ++l;
        if (l >= lines.size()) fail(path, static_cast<int>(lines.size()), "unexpected end of file in MOTION");
        return bvh_detail::split(lines[l]);
    };
    {
        auto w = next_nonblank();
        const int ln = static_cast<int>(l + 1);
        if (w.size() == 1 && w[0].starts_with("Frames:") && w[0].size() > 7) w = {"Frames:", w[0].substr(7)};
        if (w.size() != 2 || w[0] != "Frames:") fail(path, ln, "expected 'Frames: N'");
        const double n = bvh_detail::parse_number(path, ln, w[1]);
        if (n < 0 || n != std::floor(n) || n > 1e8) fail(path, ln, "bad frame count");
        m.frames = static_cast<int>(n);
        ++l;
    }
    {
        auto w = next_nonblank();
        const int ln = static_cast<int>(l + 1);
        if (w.size() == 2 && w[0] == "Frame" && w[1].starts_with("Time:") && w[1].size() > 5)
            w = {"Frame", "Time:", w[1].substr(5)};
        if (w.size() != 3 || w[0] != "Frame" || w[1] != "Time:") fail(path, ln, "expected 'Frame Time: t'");
        m.frame_time = bvh_detail::parse_number(path, ln, w[2]);
        if (!(m.frame_time > 0)) fail(path, ln, "Frame Time must be positive");
        ++l;
    }
    m.values.reserve(static_cast<std::size_t>(m.frames));
    for (; l < lines.size(); ++l) {
        const auto w = bvh_detail::split(lines[l]);
        if (w.empty()) continue;
        const int ln = static_cast<int>(l + 1);
        const bool extra = static_cast<int>(m.values.size()) == m.frames;
        if (extra && !options.allow_extra_frame_lines)
            fail(path, ln, "more frame lines than Frames: " + std::to_string(m.frames));
        if (static_cast<int>(w.size()) != m.channel_count)
            fail(path, ln, "frame line has " + std::to_string(w.size()) + " values, expected " +
                               std::to_string(m.channel_count));
        std::vector<double> row(w.size());
        for (std::size_t c = 0; c < w.size(); ++c) row[c] = bvh_detail::parse_number(path, ln, w[c]);
        if (extra)
            ++m.extra_frame_lines;
        else
            m.values.push_back(std::move(row));
    }
    if (static_cast<int>(m.values.size()) != m.frames)
        fail(path, static_cast<int>(lines.size()),
             std::to_string(m.values.size()) + " frame lines, Frames: says " + std::to_string(m.frames));

    // Per joint and frame: rotation (double, quatvk's Euler conversion) and position.
    const std::size_t joints = m.names.size();
    m.rotations.assign(joints, {});
    m.positions.assign(joints, {});
    for (std::size_t j = 0; j < joints; ++j) {
        const auto& ch = m.channels[j];
        const bool has_rot = !m.rotation_sequence[j].empty();
        const bool has_pos = ch.size() > m.rotation_sequence[j].size();
        if (has_rot) m.rotations[j].reserve(static_cast<std::size_t>(m.frames));
        if (has_pos) m.positions[j].reserve(static_cast<std::size_t>(m.frames));
        for (const auto& row : m.values) {
            double angles[3] = {0, 0, 0};
            std::array<double, 3> pos = m.offsets[j];
            int r = 0;
            for (std::size_t c = 0; c < ch.size(); ++c) {
                const double v = row[static_cast<std::size_t>(m.first_column[j]) + c];
                if (ch[c][1] == 'r')
                    angles[r++] = v;
                else
                    pos[static_cast<std::size_t>(ch[c][0] - 'X')] = v;
            }
            if (has_rot) m.rotations[j].push_back(bvh_detail::rotation(m.rotation_sequence[j], angles));
            if (has_pos) m.positions[j].push_back(pos);
        }
    }
    return m;
}

}  // namespace quatvk::test
