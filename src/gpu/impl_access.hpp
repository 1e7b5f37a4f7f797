// The pimpl of a public engine, for quatvk's own code that extends it in another file (the
// Vulkan interop functions of quatvk/vulkan.hpp). Internal header.
#pragma once

#include <quatvk/device.hpp>

namespace quatvk::detail {

struct ImplAccess {
    template <class Engine> static auto& of(Engine& engine) { return *engine.impl_; }
    template <class Engine> static const auto& of(const Engine& engine) { return *engine.impl_; }
    // The buffer behind an anim::LocalPoses / ModelPoses (null for a default-made one).
    template <class Poses> static auto* pose(const Poses& poses) { return poses.buffer_.get(); }
    // The recorder of an anim::Frame (null for a moved-from one).
    template <class Frame> static auto* frame(Frame& frame) { return frame.impl_.get(); }
};

}  // namespace quatvk::detail
