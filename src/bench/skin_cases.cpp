// Skin cache cases (anim_jobs.hpp SkinMeshJob): a generated limb mesh (a tube around every bone
// of the generator's skeleton, 4 influences a vertex) skinned for many posed instances by LBS and
// DQS on the GPU beside the CPU reference (skin_cpu, one thread), and LBS with K = 0, 1, 4 and 8
// morph targets; all rows interleaved run by run. The skinning matrices are posed once (a PoseJob)
// before the timed runs: a timed GPU run is one Frame of one SkinMeshJob over every instance.
#include "bench/cases.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/mesh.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace quatvk::bench {
namespace {

using namespace quatvk::anim;

constexpr std::size_t kRings = 4, kSegments = 40;  // per bone: 160 vertices, 64 joints: 10240
constexpr float kRadius = 0.03f;
const std::size_t kTargetCounts[] = {0, 1, 4, 8};

// A tube of kRings × kSegments vertices around the bone from each joint's parent to the joint
// (the root: a short bone up +y), in the rest (bind) pose. Vertex influences: the joint and its
// next three ancestors (a root stands in for missing ones), weights 0.4 ± 0.3·t along the bone,
// 0.15, 0.05. `targets` morph targets of small position and normal deltas.
Mesh limb_mesh(const Skeleton& skeleton, std::size_t targets) {
    const std::size_t joints = skeleton.joint_count();
    std::vector<glm::vec3> at(joints);
    for (std::size_t j = 0; j < joints; ++j) at[j] = glm::vec3(glm::inverse(skeleton.inverse_bind[j])[3]);
    auto up = [&](std::uint32_t j) { return skeleton.parents[j] < 0 ? j : static_cast<std::uint32_t>(skeleton.parents[j]); };
    Mesh m;
    m.name = "bench limbs";
    m.skinned = true;
    for (std::uint32_t j = 0; j < joints; ++j) {
        const glm::vec3 from = skeleton.parents[j] < 0 ? at[j] - glm::vec3(0, 0.1f, 0) : at[up(j)];
        const glm::vec3 bone = at[j] - from;
        const glm::vec3 d = glm::length(bone) > 1e-6f ? glm::normalize(bone) : glm::vec3(0, 1, 0);
        const glm::vec3 u = glm::normalize(glm::cross(d, std::abs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
        const glm::vec3 w = glm::cross(d, u);
        const glm::uvec4 influence(j, up(j), up(up(j)), up(up(up(j))));
        const auto first = static_cast<std::uint32_t>(m.positions.size());
        for (std::size_t r = 0; r < kRings; ++r) {
            const float t = (float(r) + 0.5f) / float(kRings);
            for (std::size_t s = 0; s < kSegments; ++s) {
                const float a = 6.28318531f * float(s) / float(kSegments);
                const glm::vec3 radial = std::cos(a) * u + std::sin(a) * w;
                m.positions.push_back(from + t * bone + kRadius * radial);
                m.normals.push_back(radial);
                m.tangents.emplace_back(glm::cross(d, radial), 1.0f);
                m.joints.push_back(influence);
                m.weights.emplace_back(0.4f + 0.3f * t, 0.4f - 0.3f * t, 0.15f, 0.05f);
            }
        }
        for (std::uint32_t r = 0; r + 1 < kRings; ++r)
            for (std::uint32_t s = 0; s < kSegments; ++s) {
                const std::uint32_t a = first + r * kSegments + s, b = first + r * kSegments + (s + 1) % kSegments;
                m.indices.insert(m.indices.end(), {a, b, a + std::uint32_t(kSegments), b, b + std::uint32_t(kSegments),
                                                   a + std::uint32_t(kSegments)});
            }
    }
    for (std::size_t k = 0; k < targets; ++k) {
        MorphTarget t;
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            t.positions.push_back(m.normals[v] * (0.002f * float(1 + (v + k) % 3)));
            t.normals.push_back(glm::vec3(m.tangents[v]) * 0.1f);
        }
        m.targets.push_back(std::move(t));
        m.default_weights.push_back(0);
    }
    return m;
}

// Morph weights of every instance (instance-major), all nonzero (a zero weight is skipped).
std::vector<float> morph_weights(std::size_t targets, std::size_t instances) {
    std::vector<float> w(targets * instances);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.2f + 0.6f * float(i % 7) / 7.0f;
    return w;
}

// skin_cpu of every instance into `out` (instance k's vertices from k × vertex count).
void skin_all(const Mesh& mesh, const ModelPoses& skinning, std::span<const float> weights, SkinningMethod method,
              std::vector<SkinnedVertex>& out) {
    const std::size_t n = mesh.vertex_count(), k = mesh.targets.size();
    for (std::size_t i = 0; i < skinning.instances(); ++i) {
        const std::uint32_t first = skinning.first_joint()[i];
        const std::size_t joints = (i + 1 < skinning.instances() ? skinning.first_joint()[i + 1] : skinning.joints()) - first;
        skin_cpu(mesh, skinning.matrices().subspan(first, joints), k ? weights.subspan(i * k, k) : std::span<const float>(),
                 method, std::span<SkinnedVertex>(out).subspan(i * n, n));
    }
}

// Largest position distance between two outputs, relative to the reference's extent (its
// largest coordinate): quatvk::check::compare_skinned, as tests/anim/test_skin_gpu.cpp measures it.
double position_error(std::span<const SkinnedVertex> gpu, std::span<const SkinnedVertex> cpu) {
    return quatvk::check::compare_skinned(gpu, cpu).position;
}

struct SkinRow {
    Result result;
    std::function<double()> run;    // returns device seconds; the host clock times the call
    std::function<double()> error;  // of this run's output, called right after the last run
    std::vector<double> call, dispatch;
};

std::string targets_device(std::size_t k) {
    return "gpu " + std::to_string(k) + (k == 1 ? " target" : " targets");
}

const char* const kMorphFamily = "skin/lbs+morph";

// The set uploaded, then model poses of `layout` made on it (make_model_poses needs the set).
ModelPoses upload_and_make_poses(AnimationEngine& engine, const AnimationSet& set, std::span<const Instance> layout) {
    engine.upload(set);
    return engine.make_model_poses(layout);
}

// An engine over the set with the instances posed once (a PoseJob): the skinning matrices every
// timed run reads, and the frame the runs record into.
struct PosedEngine {
    AnimationEngine engine;
    ModelPoses model, skinning;
    Frame frame;

    PosedEngine(const Device& device, const AnimationEngineOptions& options, const AnimationSet& set,
                std::span<const Instance> layout)
        : engine(device, options), model(upload_and_make_poses(engine, set, layout)),
          skinning(engine.make_model_poses(layout)), frame(engine) {
        frame.begin();
        frame.add(PoseJob{layout, &model, &skinning}).throw_if_failed();
        frame.run();
    }
};

// The limb mesh with each of kTargetCounts morph targets, on the GPU, and its instances' weights.
struct TargetMeshes {
    std::map<std::size_t, Mesh> meshes;
    std::map<std::size_t, ResidentMesh> resident;
    std::map<std::size_t, std::vector<float>> weights;

    TargetMeshes(AnimationEngine& engine, const Skeleton& skeleton, std::size_t instances) {
        for (std::size_t k : kTargetCounts) {
            meshes[k] = limb_mesh(skeleton, k);
            resident[k] = engine.upload_mesh(meshes[k]);
            weights[k] = morph_weights(k, instances);
        }
    }
};

// run_skin's rows, over what they run on and write: the engine with texel reads and its meshes,
// the CPU reference, and the engine with storage-buffer reads.
struct SkinRows {
    std::size_t instances, n;
    PosedEngine& gpu;
    TargetMeshes& targets;
    SkinnedVertices& output;
    std::vector<SkinnedVertex>& cpu_out;
    std::vector<SkinnedVertex>& reference;
    PosedEngine& storage;
    const ResidentMesh& storage_mesh;
    SkinnedVertices& storage_output;

    SkinRow row(const std::string& family, const std::string& device_name, double bytes) const {
        SkinRow r;
        r.result.family = family;
        r.result.device = device_name;
        r.result.n = n;
        r.result.unit = "vertices";
        r.result.threads = device_name.rfind("gpu", 0) == 0 ? 0 : 1;
        r.result.bytes_per_item = bytes;
        r.result.error_unit = "x extent";
        return r;
    }
    // Bytes per vertex: the base vertex and its influences read (48 + 32), the vertex written
    // (48), and 48 per morph target read; the skinning matrices are shared by a whole instance.
    SkinRow gpu_row(const std::string& family, const std::string& device_name, std::size_t k, SkinningMethod method) const {
        SkinRow r = row(family, device_name, 128.0 + 48.0 * double(k));
        r.run = [this, k, method] {
            gpu.frame.begin();
            gpu.frame.add(SkinMeshJob{.mesh = &targets.resident[k], .skinning = &gpu.skinning, .first_instance = 0,
                                      .instances = instances, .weights = targets.weights[k], .method = method,
                                      .output = &output}).throw_if_failed();
            gpu.frame.run();
            return gpu.frame.device_seconds();
        };
        r.error = [this, k, method] {
            skin_all(targets.meshes[k], gpu.skinning, targets.weights[k], method, reference);
            return position_error(output.vertices().first(n), reference);
        };
        r.result.tolerance = quatvk::check::skin_bounds.position;  // relative to the extent
        return r;
    }
    SkinRow cpu_row(const std::string& family, SkinningMethod method) const {
        SkinRow r = row(family, "cpu reference", 128.0);
        r.run = [this, method, &mesh = targets.meshes.at(0)] {
            skin_all(mesh, gpu.skinning, {}, method, cpu_out);
            return 0.0;
        };
        r.result.note = "skin_cpu, one thread";
        return r;
    }
    SkinRow storage_row(const std::string& family, SkinningMethod method) const {
        SkinRow r = row(family, "gpu storage-buffer reads", 128.0);
        r.run = [this, method] {
            storage.frame.begin();
            storage.frame.add(SkinMeshJob{.mesh = &storage_mesh, .skinning = &storage.skinning, .first_instance = 0,
                                          .instances = instances, .method = method, .output = &storage_output}).throw_if_failed();
            storage.frame.run();
            return storage.frame.device_seconds();
        };
        r.error = [this, method, &mesh = targets.meshes.at(0)] {
            skin_all(mesh, storage.skinning, {}, method, reference);
            return position_error(storage_output.vertices().first(n), reference);
        };
        r.result.tolerance = quatvk::check::skin_bounds.position;
        r.result.note = "the skin shader's storage-buffer build (texel_reads off)";
        return r;
    }
    std::vector<SkinRow> all() const {
        std::vector<SkinRow> rows;
        rows.push_back(gpu_row("skin/lbs", "gpu", 0, SkinningMethod::lbs));
        rows.push_back(storage_row("skin/lbs", SkinningMethod::lbs));
        rows.push_back(cpu_row("skin/lbs", SkinningMethod::lbs));
        rows.push_back(gpu_row("skin/dqs", "gpu", 0, SkinningMethod::dqs));
        rows.push_back(storage_row("skin/dqs", SkinningMethod::dqs));
        rows.push_back(cpu_row("skin/dqs", SkinningMethod::dqs));
        for (std::size_t k : kTargetCounts) rows.push_back(gpu_row(kMorphFamily, targets_device(k), k, SkinningMethod::lbs));
        return rows;
    }
};

// Every row once a round, interleaved, after two warm-up rounds; the errors after the last.
// `output` is the GPU rows' (its rigid fallbacks go in the DQS row's note).
void measure(std::vector<SkinRow>& rows, int runs, const SkinnedVertices& output, Report& report) {
    for (int r = 0; r < runs + 2; ++r)
        for (SkinRow& s : rows) {
            double dev = 0;
            const double host = time_seconds([&] { dev = s.run(); });
            if (r < 2) continue;  // warm-up: the first jobs make the pipelines
            s.call.push_back(host);
            if (dev > 0) s.dispatch.push_back(dev);
            if (r == runs + 1 && s.error) {
                s.result.error = s.error();
                if (s.result.device == "gpu" && s.result.family == "skin/dqs")
                    s.result.note = "dual-quaternion skinning; " + std::to_string(output.rigid_fallbacks()) +
                                    " rigid fallbacks (vertices skinned by LBS)";
            }
        }
    for (SkinRow& s : rows) {
        s.result.call = stats(s.call);
        s.result.dispatch = stats(s.dispatch);
        report.results.push_back(s.result);
    }
}

}  // namespace

void run_skin(const Device& device, const Options& options, Report& report) {
    // Sized to keep the case short on a small lavapipe machine: every round runs every row once.
    const std::size_t instances = options.quick ? 8 : 32;
    const int runs = options.runs > 0 ? std::max(options.runs, 5) : options.quick ? 5 : 9;
    GeneratorOptions go;
    go.joints = 64;
    go.inverse_bind = true;
    const AnimationSet set{{generate_skeleton(go)}, {generate_clip(generate_skeleton(go), go, 1)}};
    std::vector<Instance> layout(instances);
    for (std::size_t i = 0; i < instances; ++i) layout[i] = {0, 0, go.duration * float(i) / float(instances), WrapMode::loop};

    PosedEngine gpu(device, {}, set, layout);
    TargetMeshes targets(gpu.engine, set.skeletons[0], instances);
    const Mesh& mesh = targets.meshes[0];
    const std::size_t n = instances * mesh.vertex_count();
    SkinnedVertices output = gpu.engine.make_skinned_vertices(n);
    std::vector<SkinnedVertex> cpu_out(n), reference(n);
    if (options.progress)
        options.progress("skin cache " + std::to_string(instances) + " x " + std::to_string(mesh.vertex_count()) +
                         " vertices: LBS, DQS, CPU reference, morph targets");

    // The same jobs with storage-buffer reads (AnimationEngineOptions::texel_reads off): the A/B
    // of the texel reads, on an engine of its own over the same device.
    AnimationEngineOptions storage_options;
    storage_options.texel_reads = false;
    PosedEngine storage(device, storage_options, set, layout);
    const ResidentMesh storage_mesh = storage.engine.upload_mesh(mesh);
    SkinnedVertices storage_output = storage.engine.make_skinned_vertices(n);
    const SkinRows make{instances, n, gpu, targets, output, cpu_out, reference, storage, storage_mesh, storage_output};
    std::vector<SkinRow> rows = make.all();  // their runs refer to `make`
    measure(rows, runs, output, report);
}

std::vector<Ratio> ratios(const Report& report) {
    std::vector<Ratio> out;
    const Result* lbs = nullptr;
    for (const Result& r : report.results)
        if (r.family == "skin/lbs" && r.device == "gpu") lbs = &r;
    if (!lbs) return out;
    const std::size_t n = lbs->n;
    const std::string at = " (" + std::to_string(n) + " vertices)";
    auto both = [&](const std::string& what, const Result* a, const Result* b) {
        if (!a || !b || !a->call.runs || !b->call.runs) return;
        out.push_back({what + ", whole call" + at, a->call.median / b->call.median});
        if (a->dispatch.runs && b->dispatch.runs)
            out.push_back({what + ", dispatch" + at, a->dispatch.median / b->dispatch.median});
    };
    const Result* dqs = report.find("skin/dqs", "gpu", n);
    both("skin GPU time DQS / LBS", dqs, lbs);
    if (const Result *a = report.find("skin/dqs", "cpu reference", n), *b = report.find("skin/lbs", "cpu reference", n);
        a && b)
        out.push_back({"skin CPU reference time DQS / LBS" + at, a->call.median / b->call.median});
    for (const char* family : {"skin/lbs", "skin/dqs"})
        if (const Result *g = report.find(family, "gpu", n), *c = report.find(family, "cpu reference", n); g && c)
            out.push_back({std::string(family) + " GPU speed / CPU reference (one thread)" + at,
                           c->call.median / g->call.median});
    for (const char* family : {"skin/lbs", "skin/dqs"})
        both(std::string(family) + " GPU time texel reads / storage-buffer reads", report.find(family, "gpu", n),
             report.find(family, "gpu storage-buffer reads", n));
    const Result* k0 = report.find(kMorphFamily, targets_device(0), n);
    for (std::size_t k : kTargetCounts)
        if (k > 0)
            both("skin LBS time with " + std::to_string(k) + (k == 1 ? " morph target" : " morph targets") + " / 0",
                 report.find(kMorphFamily, targets_device(k), n), k0);
    return out;
}

}  // namespace quatvk::bench
