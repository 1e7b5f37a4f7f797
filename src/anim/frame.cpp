// Frame (quatvk/anim_frame.hpp): the pose buffers the jobs read and write, the checks every job
// shares, and the three ways a frame is finished. Each job's validation and recording is in its
// own file (sample_job.cpp, pose_job.cpp, blend_job.cpp, local_to_model_job.cpp, skin_job.cpp,
// skin_mesh_job.cpp); nothing here names a job.
#include <quatvk/anim_frame.hpp>

#include "anim/engine_impl.hpp"
#include "anim/instance_check.hpp"
#include "gpu/impl_access.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace quatvk::anim {

namespace detail {

JobResult fail(const std::string& job, const std::string& why) { return JobResult::failure(job + ": " + why); }

constexpr std::uint32_t kSlotSkeleton = ~0u;  // a slot layout's skeleton: the GPU's choice

std::unique_ptr<PoseBuffer> make_buffer(AnimationEngine::Impl& e, std::span<const Instance> layout, std::size_t slots,
                                        bool matrices) {
    if (!e.set) throw InvalidInput("pose buffers: nothing uploaded: call AnimationEngine::upload or use first");
    auto b = std::make_unique<PoseBuffer>(e);
    const std::size_t n = slots ? slots : layout.size();
    b->slots = slots != 0;
    b->first_joint.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!b->slots && layout[i].skeleton >= e.set->skeleton_info.size())
            throw InvalidInput("pose buffers: instance " + std::to_string(i) + ": skeleton " +
                               std::to_string(layout[i].skeleton) + " out of range (" +
                               std::to_string(e.set->skeleton_info.size()) + " skeletons)");
        b->first_joint.push_back(static_cast<std::uint32_t>(b->joints));
        b->skeletons.push_back(b->slots ? kSlotSkeleton : layout[i].skeleton);
        b->joints += b->slots ? e.set->max_joints : e.set->skeleton_info[layout[i].skeleton].joints;
    }
    const std::size_t bytes = b->joints * kJointBytes;
    if (bytes > e.ctx.limits().maxStorageBufferRange || b->joints >= (std::size_t(1) << 31))
        throw InvalidInput("pose buffers: " + std::to_string(b->joints) + " joints (" + std::to_string(bytes) +
                           " bytes) are more than one storage binding of this device covers (" +
                           std::to_string(e.ctx.limits().maxStorageBufferRange) + "): split the batch");
    b->data.resize(bytes);
    b->records.resize(std::max<std::size_t>(1, n) * sizeof(glm::uvec4));
    auto* r = b->records.as<glm::uvec4>();
    for (std::size_t i = 0; i < n; ++i) r[i] = glm::uvec4(b->skeletons[i], 0, 0, b->first_joint[i]);
    // Identity transforms (rotation, translation, scale) or matrices (rows) until something
    // writes them: never garbage, and a skin job reading unwritten matrices sees rigid ones.
    auto* v = b->data.as<glm::vec4>();
    const glm::vec4 rows[3] = {matrices ? glm::vec4(1, 0, 0, 0) : glm::vec4(0, 0, 0, 1),
                               matrices ? glm::vec4(0, 1, 0, 0) : glm::vec4(0),
                               matrices ? glm::vec4(0, 0, 1, 0) : glm::vec4(1, 1, 1, 0)};
    for (std::size_t j = 0; j < b->joints; ++j)
        for (int r = 0; r < 3; ++r) v[3 * j + std::size_t(r)] = rows[r];
    return b;
}

JobResult check_pose(const std::string& job, const char* what, const PoseBuffer* p, bool slots) {
    if (!p) return fail(job, std::string(what) + " is missing (null, or a pose buffer made by default)");
    if (p->set_id != p->engine->set->id)
        return fail(job, std::string(what) + " was made before the engine's last upload() or use(): make it again");
    if (p->slots != slots)
        return fail(job, std::string(what) + (slots ? " is not a slot layout (make_model_slots): GPU-driven input "
                                                      "writes instance i at i × the largest skeleton's joints"
                                                    : " is a slot layout (make_model_slots), whose skeletons only "
                                                      "the GPU knows: only a GPU-driven PoseJob writes it"));
    return {};
}

void per_instance_groups(std::size_t n, std::uint32_t& gx, std::uint32_t& gy) {
    const std::size_t groups = std::max<std::size_t>(1, (n + QUATVK_STAGE_LOCAL_SIZE - 1) / QUATVK_STAGE_LOCAL_SIZE);
    gx = static_cast<std::uint32_t>(std::min<std::size_t>(groups, QUATVK_MAX_GROUPS));
    gy = static_cast<std::uint32_t>((groups + gx - 1) / gx);
}

}  // namespace detail

using detail::PoseBuffer;
using detail::make_buffer;

// ---------------------------------------------------------------------------------------------
// Pose buffers
// ---------------------------------------------------------------------------------------------
PoseLayout::PoseLayout() = default;
PoseLayout::~PoseLayout() = default;
PoseLayout::PoseLayout(PoseLayout&&) noexcept = default;
PoseLayout& PoseLayout::operator=(PoseLayout&&) noexcept = default;
std::size_t PoseLayout::instances() const { return buffer_ ? buffer_->skeletons.size() : 0; }
std::span<const std::uint32_t> PoseLayout::skeletons() const {
    return buffer_ ? std::span<const std::uint32_t>(buffer_->skeletons) : std::span<const std::uint32_t>();
}

namespace {
std::span<const std::uint32_t> first_of(const PoseBuffer* b) {
    return b ? std::span<const std::uint32_t>(b->first_joint) : std::span<const std::uint32_t>();
}
}  // namespace

std::size_t LocalPoses::joints() const { return detail::buffer_of(this) ? detail::buffer_of(this)->joints : 0; }
std::size_t ModelPoses::joints() const { return detail::buffer_of(this) ? detail::buffer_of(this)->joints : 0; }
std::span<const std::uint32_t> LocalPoses::first_joint() const { return first_of(detail::buffer_of(this)); }
std::span<const std::uint32_t> ModelPoses::first_joint() const { return first_of(detail::buffer_of(this)); }

std::span<Transform> LocalPoses::transforms() {
    const PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<Transform>(b->data.as<Transform>(), b->joints) : std::span<Transform>();
}
std::span<const Transform> LocalPoses::transforms() const {
    const PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<const Transform>(b->data.as<Transform>(), b->joints)
                   : std::span<const Transform>();
}
std::span<Mat3x4> ModelPoses::matrices() {
    const PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<Mat3x4>(b->data.as<Mat3x4>(), b->joints) : std::span<Mat3x4>();
}
std::span<const Mat3x4> ModelPoses::matrices() const {
    const PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<const Mat3x4>(b->data.as<Mat3x4>(), b->joints) : std::span<const Mat3x4>();
}

LocalPoses AnimationEngine::make_local_poses(std::span<const Instance> layout) {
    LocalPoses p;
    p.buffer_ = make_buffer(*impl_, layout, 0, false);
    return p;
}
ModelPoses AnimationEngine::make_model_poses(std::span<const Instance> layout) {
    ModelPoses p;
    p.buffer_ = make_buffer(*impl_, layout, 0, true);
    return p;
}
ModelPoses AnimationEngine::make_model_slots(std::size_t capacity) {
    if (capacity == 0) throw InvalidInput("make_model_slots: capacity 0 (at least one slot)");
    ModelPoses p;
    p.buffer_ = make_buffer(*impl_, {}, capacity, true);
    return p;
}
LocalPoses AnimationEngine::make_local_slots(std::size_t capacity) {
    if (capacity == 0) throw InvalidInput("make_local_slots: capacity 0 (at least one slot)");
    LocalPoses p;
    p.buffer_ = make_buffer(*impl_, {}, capacity, false);
    return p;
}

// ---------------------------------------------------------------------------------------------
// Frame
// ---------------------------------------------------------------------------------------------
Frame::Frame(AnimationEngine& engine)
    : impl_(std::make_unique<FrameRecorder>(::quatvk::detail::ImplAccess::of(engine))) {}
Frame::~Frame() = default;
Frame::Frame(Frame&&) noexcept = default;
Frame& Frame::operator=(Frame&&) noexcept = default;

namespace {
FrameRecorder& live(const std::unique_ptr<FrameRecorder>& impl) {
    if (!impl) throw InvalidInput("anim::Frame: used after it was moved from");
    return *impl;
}
}  // namespace

double Frame::device_seconds() const { return impl_ ? impl_->device_seconds : 0.0; }

void Frame::begin() {
    FrameRecorder& f = live(impl_);
    f.own.begin();  // waits for the previous run of this frame
    f.start(f.own);
}

void Frame::run() {
    submit();
    wait();
}

void Frame::submit() { live(impl_).submit({}); }

void Frame::wait() {
    FrameRecorder& f = live(impl_);
    if (!f.own.pending()) return;  // nothing in flight (or already waited for)
    f.own.wait();
    f.device_seconds = f.own.device_seconds();
}

bool Frame::ready() {
    FrameRecorder& f = live(impl_);
    if (!f.own.pending()) return true;
    if (!f.own.poll()) return false;
    f.device_seconds = f.own.device_seconds();
    return true;
}

}  // namespace quatvk::anim

