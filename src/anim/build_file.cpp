// The .qvk file of a built animation set (anim::save / anim::load): a fixed header, then every
// array of GpuAnimationSet as a 64-bit element count and its bytes, little-endian.
//
//   offset  0  "QVKANIM\0"            8 bytes
//           8  format version         u32 (gpu_animation_format_version)
//          12  element-size check     u32 (sizeof GpuJoint, so a build with another layout is refused)
//          16  payload bytes          u64
//          24  FNV-1a 64 of payload   u64
//          32  payload
#include <quatvk/anim_build.hpp>

#include "anim/quantize.hpp"  // key_words
#include "shared.h"           // shaders/shared.h: the track descriptor bits

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace quatvk::anim {

namespace {

static_assert(std::endian::native == std::endian::little, "the .qvk format is written in host order: little-endian");

constexpr char kMagic[8] = {'Q', 'V', 'K', 'A', 'N', 'I', 'M', '\0'};
constexpr std::size_t kHeaderBytes = 32;

std::uint64_t fnv1a(const std::string& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return h;
}

class Writer {
public:
    template <class T> void value(const T& v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
    template <class T> void array(const std::vector<T>& v) {
        value(static_cast<std::uint64_t>(v.size()));
        if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    const std::string& bytes() const { return bytes_; }

private:
    std::string bytes_;
};

class Reader {
public:
    Reader(const std::string& bytes, std::size_t offset, std::string file) : bytes_(bytes), at_(offset), file_(std::move(file)) {}
    template <class T> T value(const char* what) {
        T v;
        need(sizeof v, what);
        std::memcpy(&v, bytes_.data() + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    template <class T> std::vector<T> array(const char* what) {
        const auto n = value<std::uint64_t>(what);
        if (n > (bytes_.size() - at_) / sizeof(T))
            throw InvalidInput(file_ + ": corrupt: " + what + " claims " + std::to_string(n) + " elements, more than the file holds");
        std::vector<T> v(static_cast<std::size_t>(n));
        if (n) std::memcpy(v.data(), bytes_.data() + at_, v.size() * sizeof(T));
        at_ += v.size() * sizeof(T);
        return v;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    void need(std::size_t n, const char* what) {
        if (bytes_.size() - at_ < n) throw InvalidInput(file_ + ": truncated in " + what);
    }
    const std::string& bytes_;
    std::size_t at_;
    std::string file_;
};

// The summaries as plain words (no padding bytes in the file).
struct SkeletonWords {
    std::uint32_t joints, has_bind;
};
struct ClipWords {
    float start, end;
    std::uint32_t min_joints, grid;
};

// Every index the shaders follow stays inside its array: a file with a valid checksum may still
// be hostile, and the GPU must never read out of bounds.
void check_indices(const GpuAnimationSet& set, const std::string& file) {
    auto bad = [&](const std::string& what) { throw InvalidInput(file + ": corrupt: " + what); };
    auto within = [](std::uint64_t first, std::uint64_t count, std::uint64_t size) {
        return first <= size && count <= size - first;
    };
    std::uint64_t joint0 = 0;
    for (std::size_t s = 0; s < set.skeleton_summaries.size(); ++s) {
        const glm::uvec4 a = set.skeletons[2 * s], b = set.skeletons[2 * s + 1];
        const std::uint32_t n = set.skeleton_summaries[s].joints;
        if (a.x != joint0 || a.y != n) bad("skeleton " + std::to_string(s) + " joint range");
        if (!within(a.z, std::uint64_t(a.w) + 1 + n, set.levels.size()) || a.w > n || set.level_width.size() < a.w)
            bad("skeleton " + std::to_string(s) + " levels");
        for (std::uint32_t k = 0; k <= a.w; ++k)
            if (set.levels[a.z + k] > n) bad("skeleton " + std::to_string(s) + " level starts");
        for (std::uint32_t k = 0; k < n; ++k)
            if (set.levels[a.z + a.w + 1 + k] >= n) bad("skeleton " + std::to_string(s) + " level order");
        const bool has_bind = b.x != QUATVK_NO_BIND;
        if (has_bind != set.skeleton_summaries[s].has_bind || (has_bind && !within(3ull * b.x, 3ull * n, set.binds.size())))
            bad("skeleton " + std::to_string(s) + " inverse binds");
        for (std::uint32_t k = 0; k < n; ++k) {
            const GpuJoint& j = set.joints[joint0 + k];
            const float parent = j.translation.w;
            if (!(parent >= -1.0f && parent < float(k)) || float(j.info.x) != parent)
                bad("skeleton " + std::to_string(s) + " joint " + std::to_string(k) + " parent");
        }
        joint0 += n;
    }
    for (std::size_t c = 0; c < set.clip_summaries.size(); ++c) {
        const glm::uvec4 a = set.clips[2 * c], g = set.clips[2 * c + 1];
        const auto& summary = set.clip_summaries[c];
        if (a.y != summary.min_joints || !within(a.x, 3ull * a.y, set.tracks.size()) || (a.z & ~7u))
            bad("clip " + std::to_string(c) + " track table");
        for (std::uint32_t d = 0; d < 3 * a.y; ++d) {
            const glm::uvec4 t = set.tracks[a.x + d];
            const std::uint32_t keys = t.z & QUATVK_TRACK_KEY_MASK, flags = t.z >> QUATVK_TRACK_FLAGS_SHIFT;
            if (keys == 0) continue;
            const std::uint32_t interp = flags & QUATVK_TRACK_INTERPOLATION_MASK;
            const bool quantized = (flags & QUATVK_TRACK_QUANTIZED) != 0;
            // A quantized track: its keys (and a vector's range) in packed, and never CUBICSPLINE;
            // a shader compiled without the decoder (features) would read it as float keys.
            const std::uint64_t range = d % 3 == 0 ? 0 : QUATVK_QUANT_RANGE_WORDS;
            const bool in_bounds =
                quantized ? interp != QUATVK_INTERPOLATION_CUBIC && set.features.has_quantized &&
                                within(t.y, range + quantize::key_words(keys), set.packed.size())
                          : within(t.y, std::uint64_t(keys) * (interp == QUATVK_INTERPOLATION_CUBIC ? 3 : 1), set.values.size());
            if (interp > QUATVK_INTERPOLATION_CUBIC || !within(t.x, keys, set.times.size()) || !in_bounds)
                bad("clip " + std::to_string(c) + " track " + std::to_string(d) + " keys");
        }
        if (summary.grid) {
            // The blocks as the grid shader reads them for the set's formats (anim_grid.glsl).
            const std::uint32_t qmask =
                (set.features.quantized_rotations ? 1u : 0u) | (set.features.quantized_vectors ? 6u : 0u);
            const std::uint64_t blocks = static_cast<std::uint64_t>(std::popcount(a.z & ~qmask));
            const std::uint64_t qblocks = static_cast<std::uint64_t>(std::popcount(a.z & qmask));
            const std::uint64_t ranges = static_cast<std::uint64_t>(std::popcount(a.z & qmask & 6u));
            const std::uint64_t packed_words =
                qblocks == 0 ? 0 : QUATVK_QUANT_RANGE_WORDS * ranges * a.y + quantize::key_words(g.y * qblocks * a.y);
            if (g.y == 0 || !within(g.x, g.y, set.times.size()) || !within(g.z, g.y * blocks * a.y, set.values.size()) ||
                !within(a.w, packed_words, set.packed.size()) || (ranges && (a.w % 2)) ||
                !within(g.w, set.joints.size(), set.grid_joints.size()))
                bad("clip " + std::to_string(c) + " grid record");
            std::size_t k = 0;  // records follow the joints, skeleton after skeleton
            for (const auto& sk : set.skeleton_summaries)
                for (std::uint32_t local = 0; local < sk.joints; ++local, ++k) {
                    const std::uint32_t w = set.grid_joints[g.w + k].w;
                    if ((w & QUATVK_TRACK_KEY_MASK) > local)  // parent + 1 ≤ local
                        bad("clip " + std::to_string(c) + " grid joint " + std::to_string(k) + " parent");
                    // The paths it reads: the clip's, and none past the table (block indices stay inside).
                    const std::uint32_t paths = w >> QUATVK_TRACK_FLAGS_SHIFT;
                    if ((paths & ~a.z) || (local >= a.y && paths))
                        bad("clip " + std::to_string(c) + " grid joint " + std::to_string(k) + " paths");
                }
        }
    }
}

}  // namespace

void save(const GpuAnimationSet& set, const std::filesystem::path& file) {
    Writer w;
    w.array(set.skeletons);
    w.array(set.joints);
    w.array(set.binds);
    w.array(set.levels);
    w.array(set.clips);
    w.array(set.tracks);
    w.array(set.times);
    w.array(set.values);
    w.array(set.grid_joints);
    w.array(set.packed);
    std::vector<SkeletonWords> sk;
    for (const auto& s : set.skeleton_summaries) sk.push_back({s.joints, s.has_bind ? 1u : 0u});
    w.array(sk);
    std::vector<ClipWords> cl;
    for (const auto& c : set.clip_summaries) cl.push_back({c.start, c.end, c.min_joints, c.grid ? 1u : 0u});
    w.array(cl);
    w.array(set.level_width);
    const PipelineFeatures& f = set.features;
    const std::uint32_t flags = (f.has_bind ? 1u : 0u) | (f.has_step ? 2u : 0u) | (f.has_cubic ? 4u : 0u) |
                                (f.has_search ? 8u : 0u) | (f.has_scale ? 16u : 0u) | (f.scale_used ? 32u : 0u) |
                                (f.has_quantized ? 64u : 0u) | (f.quantized_rotations ? 128u : 0u) |
                                (f.quantized_vectors ? 256u : 0u);
    w.value(flags);
    w.value(f.slerp_terms);

    const std::string& payload = w.bytes();
    Writer header;
    for (char c : kMagic) header.value(c);
    header.value(gpu_animation_format_version);
    header.value(static_cast<std::uint32_t>(sizeof(GpuJoint)));
    header.value(static_cast<std::uint64_t>(payload.size()));
    header.value(fnv1a(payload));
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(file.string() + ": cannot open for writing");
    out.write(header.bytes().data(), static_cast<std::streamsize>(header.bytes().size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.close();
    if (!out) throw Error(file.string() + ": write failed");
}

bool is_gpu_animation_file(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    char magic[sizeof kMagic] = {};
    return in.read(magic, sizeof magic) && std::memcmp(magic, kMagic, sizeof kMagic) == 0;
}

GpuAnimationSet load(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InvalidInput(file + ": cannot open file");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        throw InvalidInput(file + ": not a quatvk animation file (no QVKANIM header; build one with quatvk build)");
    Reader h(bytes, sizeof kMagic, file);
    const auto version = h.value<std::uint32_t>("the header");
    if (version != gpu_animation_format_version)
        throw InvalidInput(file + ": format version " + std::to_string(version) + ", this quatvk reads version " +
                           std::to_string(gpu_animation_format_version) + ": rebuild it with quatvk build");
    const auto joint_bytes = h.value<std::uint32_t>("the header");
    if (joint_bytes != sizeof(GpuJoint))
        throw InvalidInput(file + ": written with " + std::to_string(joint_bytes) + "-byte joint records, expected " +
                           std::to_string(sizeof(GpuJoint)));
    const auto payload_bytes = h.value<std::uint64_t>("the header");
    const auto checksum = h.value<std::uint64_t>("the header");
    if (bytes.size() - kHeaderBytes != payload_bytes)
        throw InvalidInput(file + ": truncated or padded: " + std::to_string(bytes.size() - kHeaderBytes) +
                           " payload bytes, the header says " + std::to_string(payload_bytes));
    if (fnv1a(bytes.substr(kHeaderBytes)) != checksum) throw InvalidInput(file + ": corrupt (checksum mismatch)");

    Reader r(bytes, kHeaderBytes, file);
    GpuAnimationSet set;
    set.skeletons = r.array<glm::uvec4>("skeletons");
    set.joints = r.array<GpuJoint>("joints");
    set.binds = r.array<glm::vec4>("inverse binds");
    set.levels = r.array<std::uint32_t>("levels");
    set.clips = r.array<glm::uvec4>("clips");
    set.tracks = r.array<glm::uvec4>("tracks");
    set.times = r.array<float>("key times");
    set.values = r.array<glm::vec4>("key values");
    set.grid_joints = r.array<glm::uvec4>("grid records");
    set.packed = r.array<std::uint32_t>("quantized keys");
    for (const SkeletonWords& s : r.array<SkeletonWords>("skeleton summaries"))
        set.skeleton_summaries.push_back({s.joints, s.has_bind != 0});
    for (const ClipWords& c : r.array<ClipWords>("clip summaries"))
        set.clip_summaries.push_back({c.start, c.end, c.min_joints, c.grid != 0});
    set.level_width = r.array<std::uint32_t>("level widths");
    const auto flags = r.value<std::uint32_t>("features");
    if (flags >> 9) throw InvalidInput(file + ": corrupt: unknown feature bits");
    set.features = {(flags & 1u) != 0, (flags & 2u) != 0, (flags & 4u) != 0, (flags & 8u) != 0,
                    (flags & 16u) != 0, (flags & 32u) != 0, r.value<std::uint32_t>("features"),
                    (flags & 64u) != 0, (flags & 128u) != 0, (flags & 256u) != 0};
    if (!r.done()) throw InvalidInput(file + ": corrupt: bytes after the last array");
    // The arrays must fit together (a checksum guards against damage, not against a hostile file).
    if (set.skeletons.size() != 2 * set.skeleton_summaries.size() || set.clips.size() != 2 * set.clip_summaries.size())
        throw InvalidInput(file + ": corrupt: skeleton or clip records do not match their summaries");
    std::size_t joints = 0;
    for (const auto& s : set.skeleton_summaries) joints += s.joints;
    if (joints != set.joints.size() || set.features.slerp_terms < 1 || set.features.slerp_terms > 8)
        throw InvalidInput(file + ": corrupt: joint counts or features out of range");
    check_indices(set, file);
    return set;
}

}  // namespace quatvk::anim
