// The library's access to a built set's private arrays (quatvk/anim_build.hpp): the builder,
// load/save, the layout check and ResidentSet, and the white-box tests. Internal header.
#pragma once

#include <quatvk/anim_build.hpp>

namespace quatvk::anim::detail {

struct GpuSetAccess {
    using Arrays = GpuAnimationSet::Arrays;
    static Arrays& of(GpuAnimationSet& set) { return set.a_; }
    static const Arrays& of(const GpuAnimationSet& set) { return set.a_; }
};
using SetArrays = GpuSetAccess::Arrays;
inline SetArrays& arrays(GpuAnimationSet& set) { return GpuSetAccess::of(set); }
inline const SetArrays& arrays(const GpuAnimationSet& set) { return GpuSetAccess::of(set); }

}  // namespace quatvk::anim::detail
