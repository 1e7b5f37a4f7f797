// Animation as stages on the GPU: sample → blend → local-to-model → skin, each a job with its
// inputs and caller-visible outputs, recorded one after another into one submission (a Frame),
// as ozz-animation's SamplingJob, BlendingJob and LocalToModelJob are run one after another.
//
//   anim::AnimationEngine engine;  engine.upload(set);
//   // once: buffers for a layout of instances (their skeletons), reused every frame
//   anim::LocalPoses sampled = engine.make_local_poses(layers_layout);   // K × N instances
//   anim::LocalPoses blended = engine.make_local_poses(layout);          // N instances
//   anim::ModelPoses model = engine.make_model_poses(layout), skin = engine.make_model_poses(layout);
//   anim::Frame frame(engine);
//   // per frame:
//   frame.begin();
//   frame.add(anim::SampleJob{layer_instances, &sampled});
//   frame.add(anim::BlendJob{{layers}, {additive}, &blended});
//   frame.add(anim::LocalToModelJob{&blended, roots, &model});
//   frame.add(anim::SkinJob{&model, &skin});
//   frame.run();                                  // one submission; outputs readable on the host
//   skin.matrices()[skin.first_joint()[i] + j]    // or as VkBuffers (quatvk/vulkan.hpp)
//
// Each job's validate() returns a JobResult (no exception: the per-frame path need not throw);
// Frame::add validates and returns the same result, recording nothing when it fails. Between
// two jobs of a frame, the barrier that makes the first one's writes visible is recorded. A job
// may read what an earlier job of the same frame wrote, or what the caller wrote into a pose's
// host view before run() (for instance IK edits of `blended` between frames, or a caller-made
// pose as a blend layer).
//
// AnimationEngine::sample() is the one-call convenience: a PoseJob in a private frame (the fused
// sampler), whose results the stages reproduce bit for bit (tests/anim/test_jobs.cpp).
// Frames in flight: N Frames over one engine, each with its own pose buffers; each is finished
// by run(), submit() + wait()/ready(), or recorded into the caller's command buffer
// (vulkan::begin_frame / end_frame), and its begin() waits only for its own last submission.
// Threading: a Frame and the pose buffers it records into belong to their AnimationEngine; one
// thread at a time records a given Frame, and its engine is not changed (upload, use) meanwhile.
// Jobs are plain structs.

#pragma once

// The frame and its buffers, then every job: one header each.
#include <quatvk/anim_buffers.hpp>
#include <quatvk/anim_frame.hpp>
#include <quatvk/jobs/blend_job.hpp>
#include <quatvk/jobs/local_to_model_job.hpp>
#include <quatvk/jobs/pose_job.hpp>
#include <quatvk/jobs/sample_job.hpp>
#include <quatvk/jobs/skin_job.hpp>
#include <quatvk/jobs/skin_mesh_job.hpp>
