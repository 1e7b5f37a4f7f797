// quatvk skin: a glTF file's skinned and morphed primitives at one time of an animation, through
// the skin cache (GPU, anim_jobs.hpp SkinMeshJob) or its CPU reference (skin_cpu), as CSV.
#include "tools/commands.hpp"
#include "tools/csv.hpp"

#include <quatvk/anim_jobs.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/mesh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace quatvk::tools {

namespace {

struct SkinOptions {
    std::string file;
    int animation = 0;
    double time = 0;
    std::string method = "lbs", device = "gpu", csv;
    bool compress = false;
    double error = 0, shell = 0, unit = 0, rate = 30;
};

// The skinned vertices of every primitive of the asset, one instance at time t.
struct Skinned {
    std::vector<std::vector<anim::SkinnedVertex>> meshes;
    std::size_t rigid_fallbacks = 0;
};

// Morph weights: those the animation gives the mesh's node at the time (its slot's defaults
// where no channel drives it), sampled with the pose.
Skinned skin_cpu_path(const gltf::Asset& asset, const anim::AnimationSet& set, const anim::Instance& instance,
                      anim::SkinningMethod method) {
    const anim::PoseBatch pose = anim::sample_cpu(set, {&instance, 1});
    Skinned s;
    for (const anim::Mesh& mesh : asset.meshes) {
        std::vector<anim::SkinnedVertex> out(mesh.vertex_count());
        std::span<const float> weights;
        if (!mesh.targets.empty())
            weights = std::span<const float>(pose.weights)
                          .subspan(pose.first_weight[0] + std::size_t(asset.skeleton.weight_offset(mesh.node_joint)),
                                   mesh.targets.size());
        s.rigid_fallbacks += anim::skin_cpu(mesh, pose.skinning, weights, method, out).rigid_fallbacks;
        s.meshes.push_back(std::move(out));
    }
    return s;
}

Skinned skin_gpu_path(const gltf::Asset& asset, const anim::GpuAnimationSet& set, const anim::Instance& instance,
                      anim::SkinningMethod method) {
    anim::AnimationEngine engine;
    engine.upload(set);
    anim::ModelPoses model = engine.make_model_poses({&instance, 1}), skinning = engine.make_model_poses({&instance, 1});
    anim::MorphWeights weights = engine.make_morph_weights({&instance, 1});
    std::vector<anim::ResidentMesh> resident;
    std::vector<anim::SkinnedVertices> outputs;
    for (const anim::Mesh& mesh : asset.meshes) {
        resident.push_back(engine.upload_mesh(mesh));
        outputs.push_back(engine.make_skinned_vertices(mesh.vertex_count()));
    }
    anim::Frame frame(engine);
    frame.begin();
    auto check = [](const JobResult& r) {
        if (!r) throw Error(r.message);
    };
    check(frame.add(anim::PoseJob{{&instance, 1}, &model, &skinning, nullptr, &weights}));
    for (std::size_t m = 0; m < resident.size(); ++m)
        check(frame.add(anim::SkinMeshJob{&resident[m], resident[m].skinned() ? &skinning : nullptr, 0, 1, {}, method,
                                          &outputs[m], nullptr, resident[m].targets() ? &weights : nullptr}));
    frame.run();
    Skinned s;
    for (const anim::SkinnedVertices& out : outputs) {
        s.meshes.emplace_back(out.vertices().begin(), out.vertices().end());
        s.rigid_fallbacks += out.rigid_fallbacks();
    }
    return s;
}

int run_skin(const SkinOptions& o) {
    if (o.device != "cpu" && o.device != "gpu")
        throw UsageError("--device: unknown device '" + o.device + "' (expected gpu or cpu)");
    anim::SkinningMethod method;
    try {
        method = anim::parse_skinning_method(o.method);
    } catch (const InvalidInput& e) {
        throw UsageError(std::string("--method: ") + e.what());
    }
    if (!std::isfinite(o.time)) throw UsageError("--time must be finite");
    const gltf::Asset asset = load_animated_model(o.file, o.animation);
    if (!o.compress && (o.error != 0 || o.shell != 0 || o.unit != 0)) throw UsageError("--error, --shell and --unit go with --compress");
    const anim::AnimationSet authored{{asset.skeleton}, asset.clips};
    anim::BuildOptions options;
    if (o.compress) options.compress = compress_options(asset, o.error, o.shell, o.unit, o.rate);
    const anim::GpuAnimationSet built = anim::build(authored, options);
    // With --compress the CPU reference is what the compact set holds (anim::decode).
    const anim::AnimationSet set = o.compress ? anim::decode(built) : authored;
    const anim::Instance instance{0, std::uint32_t(o.animation), float(o.time), anim::WrapMode::clamp};
    const Skinned s = o.device == "cpu" ? skin_cpu_path(asset, set, instance, method) : skin_gpu_path(asset, built, instance, method);
    // What compression moved: the skinned vertices of the compact keys against the float keys.
    double moved = 0;
    if (o.compress) {
        const Skinned f = skin_cpu_path(asset, authored, instance, method), c = skin_cpu_path(asset, set, instance, method);
        for (std::size_t m = 0; m < f.meshes.size(); ++m)
            for (std::size_t v = 0; v < f.meshes[m].size(); ++v)
                moved = std::max(moved, double(glm::distance(f.meshes[m][v].position, c.meshes[m][v].position)));
    }

    std::ostringstream out;
    out << "mesh,primitive,vertex,x,y,z,nx,ny,nz\n";
    std::size_t vertices = 0;
    for (std::size_t m = 0; m < asset.meshes.size(); ++m) {
        const anim::Mesh& mesh = asset.meshes[m];
        for (std::size_t v = 0; v < s.meshes[m].size(); ++v) {
            const anim::SkinnedVertex& x = s.meshes[m][v];
            out << mesh.mesh << ',' << mesh.primitive << ',' << v << ',' << format_float(x.position.x) << ','
                << format_float(x.position.y) << ',' << format_float(x.position.z);
            if (mesh.file_normals)
                out << ',' << format_float(x.normal.x) << ',' << format_float(x.normal.y) << ',' << format_float(x.normal.z);
            else
                out << ",,,";
            out << '\n';
        }
        vertices += s.meshes[m].size();
    }
    write_csv(o.csv, out.str());
    std::ostringstream summary;
    summary << o.file << ": " << asset.meshes.size() << " primitives, " << vertices << " vertices, animation "
            << o.animation << " at " << format_float(anim::clip_time(asset.clips[std::size_t(o.animation)], float(o.time),
                                                                     anim::WrapMode::clamp))
            << " s, " << anim::skinning_method_name(method) << " on the " << o.device << ", " << s.rigid_fallbacks
            << " rigid fallbacks (DQS vertices skinned by LBS)\n";
    if (o.compress) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "compact keys: skinned vertices within %.3g of the float keys' (bound %.3g at %.3g from each joint)\n",
                      moved, options.compress.error, options.compress.shell);
        summary << buf;
    }
    (o.csv == "-" ? std::cerr : std::cout) << summary.str() << std::flush;
    return 0;
}

}  // namespace

void add_skin_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<SkinOptions>();
    auto s = app.add_subcommand("skin", "Skin and morph a glTF file's primitives at one time of an animation "
                                        "(the skin cache) and write CSV: mesh,primitive,vertex,x,y,z,nx,ny,nz");
    s->add_option("file", o->file, ".gltf/.glb, or FBX, BVH, Collada, .x, SMD (through assimp)")->required();
    s->add_option("--animation", o->animation, "animation index, 0-based (default 0)");
    s->add_option("--time", o->time, "time in seconds (clamped to the clip)")->required();
    s->add_option("--method", o->method, "lbs (linear blend, default) or dqs (dual quaternions)");
    s->add_option("--device", o->device, "gpu (default: the skin cache, SkinMeshJob) or cpu (the reference, skin_cpu)");
    s->add_option("--csv", o->csv, "output file, - for stdout (the summary then goes to stderr)")->required();
    add_compress_options(s, o->compress, o->error, o->shell, o->unit, o->rate);
    s->callback([&action, o] { action = [o] { return run_skin(*o); }; });
}

}  // namespace quatvk::tools
