// The layout contract of a built set's arrays in one place: which ranges of the clip arrays each
// clip's records refer to (what the shaders read), and the check that every index the shaders
// follow stays inside its array. load() checks a file with it (a valid checksum may still be
// hostile), a ResidentSet any set it is given (the GPU must never read out of bounds), and the
// resident set's pages (a set over one binding, split by clips) are cut with it. Internal header.
#pragma once

#include <quatvk/anim_build.hpp>

#include "anim/compact.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace quatvk::anim::detail {

// The arrays clips refer to (the skeletons' arrays are shared by every clip).
enum class ClipArray : std::uint8_t { tracks, times, values, packed, grid_joints };
inline constexpr std::size_t kClipArrays = 5;
std::size_t array_size(const GpuAnimationSet& set, ClipArray a);  // elements
const char* array_name(ClipArray a);                               // "key values", ...

// Calls visit(array, first, count, what) for every range of clip c's records: its track table,
// each track's keys and values, a grid clip's shared times, dense blocks and joint records.
// `what` names the record ("track 4 keys", "grid record"). The track table must lie inside tracks
// (check_layout checks that first).
using ClipDataVisitor = std::function<void(ClipArray, std::uint64_t first, std::uint64_t count, const std::string& what)>;
void visit_clip_data(const GpuAnimationSet& set, std::size_t c, const ClipDataVisitor& visit);

// Throws InvalidInput "<who>: corrupt: …" where the arrays do not fit together, an index leaves
// its array, or a record has bits no shader reads.
// A compact clip's words and path bits (compact.hpp), and how many words it has (after
// compact::check, which throws InvalidInput for words that do not fit).
compact::View compact_view(const GpuAnimationSet& set, std::size_t c, std::vector<std::uint32_t>& paths);
std::uint64_t compact_words(const GpuAnimationSet& set, std::size_t c);

void check_layout(const GpuAnimationSet& set, const std::string& who);

}  // namespace quatvk::anim::detail
