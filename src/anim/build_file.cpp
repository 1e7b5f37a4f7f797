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

#include "anim/set_access.hpp"
#include "anim/set_layout.hpp"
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
    std::uint32_t joints, has_bind, weights;
};
struct ClipWords {
    float start, end;
    std::uint32_t min_joints, grid;
};

}  // namespace

void save(const GpuAnimationSet& set, const std::filesystem::path& file) {
    const detail::SetArrays& A = detail::arrays(set);
    Writer w;
    w.array(A.skeletons);
    w.array(A.joints);
    w.array(A.binds);
    w.array(A.levels);
    w.array(A.clips);
    w.array(A.tracks);
    w.array(A.times);
    w.array(A.values);
    w.array(A.grid_joints);
    w.array(A.packed);
    w.array(A.morph);
    w.array(A.morph_values);
    std::vector<SkeletonWords> sk;
    for (const auto& s : A.skeleton_summaries) sk.push_back({s.joints, s.has_bind ? 1u : 0u, s.weights});
    w.array(sk);
    std::vector<ClipWords> cl;
    for (const auto& c : A.clip_summaries) cl.push_back({c.start, c.end, c.min_joints, (c.grid ? 1u : 0u) | (c.compact ? 2u : 0u)});
    w.array(cl);
    w.array(A.level_width);
    const PipelineFeatures& f = A.features;
    const std::uint32_t flags = (f.has_bind ? 1u : 0u) | (f.has_step ? 2u : 0u) | (f.has_cubic ? 4u : 0u) |
                                (f.has_search ? 8u : 0u) | (f.has_scale ? 16u : 0u) | (f.scale_used ? 32u : 0u) |
                                (f.has_quantized ? 64u : 0u) | (f.quantized_rotations ? 128u : 0u) |
                                (f.quantized_vectors ? 256u : 0u) | (f.has_compact ? 512u : 0u) |
                                (f.has_float_grid ? 1024u : 0u);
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
    detail::SetArrays& A = detail::arrays(set);
    A.skeletons = r.array<glm::uvec4>("skeletons");
    A.joints = r.array<GpuJoint>("joints");
    A.binds = r.array<glm::vec4>("inverse binds");
    A.levels = r.array<std::uint32_t>("levels");
    A.clips = r.array<glm::uvec4>("clips");
    A.tracks = r.array<glm::uvec4>("tracks");
    A.times = r.array<float>("key times");
    A.values = r.array<glm::vec4>("key values");
    A.grid_joints = r.array<glm::uvec4>("grid records");
    A.packed = r.array<std::uint32_t>("quantized keys");
    A.morph = r.array<glm::uvec4>("morph records");
    A.morph_values = r.array<float>("morph values");
    for (const SkeletonWords& s : r.array<SkeletonWords>("skeleton summaries"))
        A.skeleton_summaries.push_back({s.joints, s.has_bind != 0, s.weights});
    for (const ClipWords& c : r.array<ClipWords>("clip summaries"))
    {
        if (c.grid > 3 || c.grid == 2) throw InvalidInput(file + ": corrupt: clip summary");
        A.clip_summaries.push_back({c.start, c.end, c.min_joints, (c.grid & 1u) != 0, (c.grid & 2u) != 0});
    }
    A.level_width = r.array<std::uint32_t>("level widths");
    const auto flags = r.value<std::uint32_t>("features");
    if (flags >> 11) throw InvalidInput(file + ": corrupt: unknown feature bits");
    A.features = {(flags & 1u) != 0, (flags & 2u) != 0, (flags & 4u) != 0, (flags & 8u) != 0,
                    (flags & 16u) != 0, (flags & 32u) != 0, r.value<std::uint32_t>("features"),
                    (flags & 64u) != 0, (flags & 128u) != 0, (flags & 256u) != 0, (flags & 512u) != 0,
                    (flags & 1024u) != 0};
    if (!r.done()) throw InvalidInput(file + ": corrupt: bytes after the last array");
    // The arrays must fit together (a checksum guards against damage, not against a hostile file).
    detail::check_layout(set, file);
    return set;
}

}  // namespace quatvk::anim
