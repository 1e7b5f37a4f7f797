// What the renderer poses and skins on the GPU (models.hpp).
#include "render/models.hpp"

#include <quatvk/animation.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace quatvk::render {

std::string skinning_label(anim::SkinningMethod method) {
    std::string s(anim::skinning_method_name(method));
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

namespace {
constexpr anim::Instance kLayout{0, 0, 0, anim::WrapMode::clamp};  // one instance of skeleton 0
}  // namespace

PosedModel::PosedModel(Device& device, const gltf::Asset& asset, anim::SkinningMethod method, std::size_t slots,
                       const anim::BuildOptions& keys)
    : asset_(asset), method_(method), set_{{asset.skeleton}, asset.clips} {
    engine_ = std::make_unique<anim::AnimationEngine>(device);
    const anim::GpuAnimationSet built = anim::build(set_, keys);
    if (keys.compress.enabled) set_ = anim::decode(built);  // the CPU side frames what the GPU draws
    engine_->upload(built);
    for (const anim::Mesh& m : asset.meshes) meshes_.push_back(engine_->upload_mesh(m));
    for (std::size_t k = 0; k < slots; ++k) {
        Slot s{std::make_unique<anim::Frame>(*engine_), engine_->make_model_poses({&kLayout, 1}),
               engine_->make_model_poses({&kLayout, 1}), {}, {}, {}};
        for (const anim::Mesh& m : asset.meshes) s.outputs.push_back(engine_->make_skinned_vertices(m.vertex_count()));
        if (asset.skeleton.weight_count() > 0)
            s.weights = std::make_unique<anim::MorphWeights>(engine_->make_morph_weights({&kLayout, 1}));
        slots_.push_back(std::move(s));
    }
    bone_ends_ = bone_ends(asset.skeleton);
}

Scene PosedModel::scene(std::size_t slot, std::uint32_t clip, float time, float aspect, const Orbit& orbit, bool plain) {
    Slot& s = slots_.at(slot);
    s.instances = {{0, clip, time, anim::WrapMode::clamp}};
    // The CPU reference frames the picture and places the unskinned morphed meshes.
    const anim::PoseBatch cpu = anim::sample_cpu(set_, s.instances);
    const std::vector<glm::vec3> points = framing_points(cpu, asset_.meshes);
    Scene scene;
    scene.view_projection = frame_points(points, aspect, orbit);
    if (!plain) add_grid_and_triads(scene, std::span(points).first(cpu.model.size()));
    scene.pose_frame = s.frame.get();
    scene.pose = {.instances = s.instances, .model = &s.model, .skinning = &s.skinning, .weights = s.weights.get()};
    scene.bone_ends = bone_ends_;
    const anim::Skeleton& skeleton = set_.skeletons[0];
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
        const anim::Mesh& mesh = asset_.meshes[m];
        // The sampled weights where the mesh's node has a slot, else the mesh's defaults.
        const bool sampled = !mesh.targets.empty() && mesh.node_joint >= 0 && skeleton.weight_offset(mesh.node_joint) >= 0;
        scene.skin_jobs.push_back({.mesh = &meshes_[m],
                                   .skinning = mesh.skinned ? &s.skinning : nullptr,
                                   .method = method_,
                                   .output = &s.outputs[m],
                                   .sampled_weights = sampled ? s.weights.get() : nullptr});
        VertexMesh v;
        v.skinned = &s.outputs[m];
        v.indices = mesh.indices;
        if (!mesh.skinned && mesh.node_joint >= 0) v.model = cpu.model[std::size_t(mesh.node_joint)];
        scene.vertex_meshes.push_back(v);
    }
    // The clip's name (else its index), the time, the skinning method where meshes are skinned.
    const std::string& name = set_.clips.at(clip).name;
    const bool skinned = std::any_of(asset_.meshes.begin(), asset_.meshes.end(), [](const anim::Mesh& m) { return m.skinned; });
    char label[192];
    if (name.empty()) std::snprintf(label, sizeof label, "animation %u, %.2f s", clip, double(time));
    else std::snprintf(label, sizeof label, "'%s', %.2f s", name.c_str(), double(time));
    std::string text = label;
    if (skinned) {
        text += ", ";
        text += skinning_label(method_);
    }
    scene.labels.push_back({text, glm::vec3(0.01f, 0.04f, 0.0f), Label::Anchor::picture});
    return scene;
}

TwistModel::TwistModel(Device& device, std::size_t slots) : cylinder_(anim::generate_twist_cylinder(options_)) {
    set_ = {{cylinder_.skeleton}, {cylinder_.clip}};
    engine_ = std::make_unique<anim::AnimationEngine>(device);
    engine_->upload(set_);
    mesh_ = engine_->upload_mesh(cylinder_.mesh);
    const std::size_t n = cylinder_.mesh.vertex_count();
    for (std::size_t k = 0; k < slots; ++k)
        slots_.push_back({std::make_unique<anim::Frame>(*engine_), engine_->make_model_poses({&kLayout, 1}),
                          engine_->make_model_poses({&kLayout, 1}), engine_->make_skinned_vertices(n),
                          engine_->make_skinned_vertices(n), {}});
}

Scene TwistModel::scene(std::size_t slot, float time, float aspect, const Orbit& orbit) {
    Slot& s = slots_.at(slot);
    const float t = anim::clip_time(cylinder_.clip, time, anim::WrapMode::clamp);
    s.instances = {{0, 0, t, anim::WrapMode::clamp}};
    Scene scene;
    scene.pose_frame = s.frame.get();
    scene.pose = {s.instances, &s.model, &s.skinning};
    struct Panel {
        anim::SkinningMethod method;
        anim::SkinnedVertices* out;
        float x;
        glm::vec3 color;
    };
    for (const Panel& p : {Panel{anim::SkinningMethod::lbs, &s.lbs, -1.0f, {0.85f, 0.50f, 0.25f}},
                           Panel{anim::SkinningMethod::dqs, &s.dqs, 1.0f, {0.25f, 0.50f, 0.80f}}}) {
        scene.skin_jobs.push_back({.mesh = &mesh_, .skinning = &s.skinning, .method = p.method, .output = p.out});
        VertexMesh v;
        v.skinned = p.out;
        v.indices = cylinder_.mesh.indices;
        v.model.rows[0].w = p.x;
        v.color = glm::vec4(p.color, 1.0f);
        scene.vertex_meshes.push_back(v);
        scene.labels.push_back({skinning_label(p.method), glm::vec3(p.x, 2.25f, 0.0f), Label::Anchor::world, Label::Align::centre});
    }
    // The generator's contract: the angle grows linearly from 0 to `twist` over the clip.
    const double degrees = double(options_.twist) * double(t / duration()) * 180.0 / std::numbers::pi;
    char label[96];
    std::snprintf(label, sizeof label, "twist %.1f deg, t = %.2f s", degrees, double(t));
    scene.labels.push_back({label, glm::vec3(0.01f, 0.04f, 0.0f), Label::Anchor::picture});
    float half_w = 2.2f, half_h = 1.5f;
    if (half_w / half_h < aspect) half_w = half_h * aspect; else half_h = half_w / aspect;
    const float zoom = std::exp(-0.1f * orbit.zoom);
    scene.view_projection = glm::orthoRH_ZO(-half_w * zoom, half_w * zoom, -half_h * zoom, half_h * zoom, 0.1f, 40.0f) *
                            orbit_view(glm::vec3(0.0f, 1.0f, 0.0f), 12.0f, orbit);
    return scene;
}

}  // namespace quatvk::render
