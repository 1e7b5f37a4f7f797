// quatvk::anim::ResidentSet: a built animation set uploaded once to a Device, immutable, shared by
// every engine (frame slot) that samples it.
//
//   Device device;
//   ResidentSet set(device, build(animations));  // upload once: buffers and pipelines
//   AnimationEngine engine(set);                 // or several engines over it, on several threads
//   Frame f0(engine), f1(engine), f2(engine);    // frames in flight: their pose buffers only
//
// A ResidentSet is a handle with shared ownership: copies refer to the same device buffers, which
// live until the last copy and the last engine sampling them are gone. The pipelines that sample
// it are made once for it and shared too, so an engine added over it creates no pipeline for the
// variants already in use.
//
// Threading: immutable after construction; any number of engines, on any threads, may sample it
// at the same time (its pipeline cache is guarded). Construction itself is one thread's.
#pragma once

#include <quatvk/anim_build.hpp>
#include <quatvk/device.hpp>

#include <cstddef>
#include <memory>

namespace quatvk::anim {

struct ResidentSetOptions {
    // Most bytes one of the set's buffers may have (each is one binding); 0: maxStorageBufferRange
    // (128 MiB on lavapipe). A set whose clip data (key values, times, tracks, quantized keys,
    // grid records) passes it is split by clips into pages that each fit, sampled page by page:
    // the set is bounded by device memory, not by one binding. Refused with quatvk::InvalidInput
    // naming it: one clip, or the skeletons' joint records, over the limit. A small value lets
    // tests exercise the split.
    std::size_t max_set_buffer_bytes = 0;
    // The grid and serial paths read the set through uniform texel buffers where the device
    // supports them and the set fits maxTexelBufferElements (same bits; measured faster on
    // lavapipe, docs/speed.md). false: storage buffers.
    bool texel_reads = true;
};

class ResidentSet {
public:
    // Uploads a built set (anim_build.hpp: built once, or loaded from a .qvk file) as it is.
    // Throws InvalidInput when an array is larger than one binding may cover, or Error when the
    // device runs out of memory.
    ResidentSet(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options = {});
    // = ResidentSet(device, build(set), options): validates as build() does.
    ResidentSet(const Device& device, const AnimationSet& set, const ResidentSetOptions& options = {});

    std::size_t device_bytes() const;  // the set's buffers on the device, counted once however many engines share it
    std::size_t skeleton_count() const;
    std::size_t clip_count() const;
    // How many pages the clips were split into (1 unless the set's clip data passes one binding).
    std::size_t pages() const;
    Device device() const;

    struct Impl;

private:
    explicit ResidentSet(std::shared_ptr<Impl> impl);
    friend class AnimationEngine;
    std::shared_ptr<Impl> impl_;
};

}  // namespace quatvk::anim
