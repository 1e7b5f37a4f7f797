// anim::Frame: the jobs of one submission, each recorded by itself (quatvk/anim_jobs.hpp lists
// them; each job is its own header in quatvk/jobs/ and its own source in src/anim/). A job is any
// struct with `JobResult validate() const` and `JobResult record(FrameRecorder&) const`: Frame
// knows none of them by name.
#pragma once

#include <quatvk/anim_buffers.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/job.hpp>

#include <concepts>
#include <memory>

namespace quatvk::anim {

using quatvk::JobResult;  // quatvk/job.hpp

// The recording side of a Frame, which a job's record() uses (src/anim/engine_impl.hpp); only a
// Frame makes one.
class FrameRecorder;

template <class Job>
concept FrameJob = requires(const Job& job, FrameRecorder& recorder) {
    { job.validate() } -> std::same_as<JobResult>;
    { job.record(recorder) } -> std::same_as<JobResult>;
};

// The jobs of one submission, recorded in the order added. Reusable: begin() starts the next
// frame (waiting for the previous one), so nothing is allocated per frame once the jobs' small
// buffers (weights, masks, roots) are big enough.
class Frame {
public:
    explicit Frame(AnimationEngine& engine);
    ~Frame();
    // Movable (frames in flight in a std::vector); a moved-from Frame refuses every job.
    Frame(Frame&&) noexcept;
    Frame& operator=(Frame&&) noexcept;
    Frame(const Frame&) = delete;
    Frame& operator=(const Frame&) = delete;

    void begin();
    // Validates the job and records it (nothing when it fails); the result says what is wrong,
    // naming the job and the argument: also before begin() and for buffers of another engine.
    // Never throws for a bad job.
    template <FrameJob Job> JobResult add(const Job& job) {
        FrameRecorder* r = recorder();
        return r ? job.record(*r) : JobResult::failure("anim::Frame::add: a moved-from Frame");
    }
    // Three ways to finish a frame (Kompute's eval / evalAsync + evalAwait / record):
    void run();     // submits and waits; every output's host view is then current
    void submit();  // submits and returns at once (with semaphores: vulkan::submit_frame)
    void wait();    // after submit(): waits for it; the host views are then current
    bool ready();   // after submit(): whether it has finished (then as wait()), without waiting
    // or vulkan::begin_frame / end_frame: recorded into the caller's command buffer.
    // Frames in flight are several Frames (each with its own pose buffers) over one engine or
    // resident set; begin() of a frame still in flight waits for it first.
    double device_seconds() const;  // of the last run or wait (timestamps; 0 where the queue has none)

private:
    friend struct ::quatvk::detail::ImplAccess;
    FrameRecorder* recorder() { return impl_.get(); }
    std::unique_ptr<FrameRecorder> impl_;
};

}  // namespace quatvk::anim
