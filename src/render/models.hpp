// What `quatvk render` and `quatvk view` pose and skin on the GPU every frame: a glTF model, or
// the twist cylinder. The set is uploaded once and the meshes once into the skin cache
// (AnimationEngine::upload_mesh); each frame slot (frames in flight) has its own Frame, pose
// buffers and skinned vertices, so a slot is reused only once its last frame completed.
#pragma once

#include "render/renderer.hpp"
#include "render/scenes.hpp"

#include <quatvk/anim_jobs.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/gltf.hpp>

#include <memory>
#include <string>
#include <vector>

namespace quatvk::render {

// "LBS", "DQS": skinning_method_name in capitals, the panels' and pictures' labels.
std::string skinning_label(anim::SkinningMethod method);

// A glTF model: its bones, and its meshes drawn from the skin cache — skinned ones by the pose's
// skinning matrices (model space: the mesh node's own transform ignored, as the spec says),
// morphed ones by the clip's weights (sampled on the GPU by the pose job, read there by the skin
// job), unskinned morphed ones placed by their node (its matrix from the CPU reference, sample_cpu).
class PosedModel {
public:
    // Throws InvalidInput from the build or upload of the set or a mesh. `keys`: the set's key
    // formats (compact keys: what they do to the picture; set() is then what the set holds).
    PosedModel(Device& device, const gltf::Asset& asset, anim::SkinningMethod method, std::size_t slots,
               const anim::BuildOptions& keys = {});
    const anim::AnimationSet& set() const { return set_; }
    // Frame slot `slot`'s scene: clip `clip` at `time` seconds (clamped to the clip), framed for
    // the aspect and orbited; the ground grid and axis triads unless `plain`; labelled with the
    // clip, the time and the skinning method. The scene refers to this object: keep it.
    Scene scene(std::size_t slot, std::uint32_t clip, float time, float aspect, const Orbit& orbit, bool plain);

private:
    struct Slot {
        std::unique_ptr<anim::Frame> frame;
        anim::ModelPoses model, skinning;
        std::vector<anim::SkinnedVertices> outputs;  // one per mesh
        std::vector<anim::Instance> instances;
        std::unique_ptr<anim::MorphWeights> weights;  // where the skeleton has morph slots
    };
    const gltf::Asset& asset_;
    anim::SkinningMethod method_;
    anim::AnimationSet set_;
    std::unique_ptr<anim::AnimationEngine> engine_;
    std::vector<anim::ResidentMesh> meshes_;
    std::vector<Slot> slots_;
    std::vector<std::uint32_t> bone_ends_;
};

// The candy wrapper (anim::generate_twist_cylinder): the cylinder skinned by LBS (left, centred
// at x = −1) and DQS (right, x = +1), one pose, two skin jobs; seen head-on, orthographic, the
// cylinders (y from 0 to 2) centred, at least x ∈ [−2.2, 2.2] and y ∈ [−0.5, 2.5] in view.
// Labels: "LBS" / "DQS" centred above each panel (y = 2.25), the twist angle and time at the
// picture's top-left corner.
class TwistModel {
public:
    TwistModel(Device& device, std::size_t slots);
    const anim::TwistCylinder& cylinder() const { return cylinder_; }
    float duration() const { return cylinder_.clip.duration(); }
    // Frame slot `slot`'s scene at `time` seconds (clamped to the clip). Refers to this object.
    Scene scene(std::size_t slot, float time, float aspect, const Orbit& orbit);

private:
    struct Slot {
        std::unique_ptr<anim::Frame> frame;
        anim::ModelPoses model, skinning;
        anim::SkinnedVertices lbs, dqs;
        std::vector<anim::Instance> instances;
    };
    anim::TwistOptions options_;
    anim::TwistCylinder cylinder_;
    anim::AnimationSet set_;
    std::unique_ptr<anim::AnimationEngine> engine_;
    anim::ResidentMesh mesh_;
    std::vector<Slot> slots_;
};

}  // namespace quatvk::render
