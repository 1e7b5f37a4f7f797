// `quatvk crowd`'s report (crowd.hpp): the GPU poses against the CPU reference, and what was
// measured as one JSON object or as text.
#include "tools/crowd.hpp"

#include "tools/measure.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

namespace quatvk::tools::crowd {

namespace {

glm::dvec3 position(const Mat3x4& m) { return {m.rows[0].w, m.rows[1].w, m.rows[2].w}; }

}  // namespace

Comparison compare(const PoseBatch& gpu, const PoseBatch& cpu) {
    Comparison c;
    c.extent = check::crowd_extent(cpu.model);
    // A NaN difference is over every bound (std::max alone would drop it).
    auto worst = [](double so_far, double d) { return std::isnan(d) ? HUGE_VAL : std::max(so_far, d); };
    for (std::size_t j = 0; j < cpu.model.size(); ++j) {
        c.angle = worst(c.angle, quatvk::angle_between(glm::dquat(gpu.local[j].rotation), glm::dquat(cpu.local[j].rotation)));
        c.translation = worst(c.translation, glm::distance(position(gpu.model[j]), position(cpu.model[j])));
        c.translation = worst(c.translation, glm::distance(gpu.local[j].translation, cpu.local[j].translation));
        c.matrix = worst(c.matrix, check::matrix_difference(gpu.model[j], cpu.model[j]));
    }
    return c;
}

void print_json(const CrowdArgs& a, const CrowdReport& r) {
    const GpuAnimationSet& built = r.set.built;
    const std::size_t keys = r.keys, bytes = r.bytes, float_bytes = r.set.float_bytes;
    const double total_joints = r.total_joints, call = r.call, fastest = r.fastest, jps = r.jps, cpu_time = r.tm.cpu_time;
    const int depth = r.depth;
    const bool compact = r.compact;
    const VirtualVertexReport& vv = r.vv;
    const Comparison& cmp = r.cmp;
    const std::string& device_name = r.tm.device_name;
    const HierarchyScheme effective = r.tm.effective;
    const std::unique_ptr<AnimationEngine>& engine = r.tm.engine;
    const std::unique_ptr<BlendedCrowd>& blended = r.tm.blended;
    const std::vector<double>& blended_seconds = r.tm.blended_seconds;
    nlohmann::json j = {{"instances", a.instances},
                        {"joints", a.joints},
                        {"depth", depth},
                        {"keys_per_second", a.keys_per_second},
                        {"device", a.device},
                        {"device_name", device_name},
                        {"calls", a.calls},
                        {"call_seconds_median", call},
                        {"call_seconds_fastest", fastest},
                        {"cpu_seconds_per_call", cpu_time},
                        {"joints_per_second", jps},
                        {"keys", a.keys},
                        {"trs", a.trs},
                        {"key_count", keys},
                        {"key_bytes", bytes},
                        {"key_bytes_float", float_bytes},
                        {"set", a.set},
                        {"compact", built.features().has_compact}};
    if (compact) j["virtual_vertex_vs_float"] = {{"max", vv.max_error}, {"p99", vv.p99_error}};
    if (engine) {
        j["scheme"] = std::string(hierarchy_scheme_name(effective));
        j["local_output"] = a.local;
    }
    if (blended) {
        j["blend"] = a.blend;
        j["additive"] = a.additive;
        j["blended_call_seconds_median"] = median(blended_seconds);
        j["blended_joints_per_second"] = total_joints / median(blended_seconds);
    }
    if (a.verify) {
        j["max_angle_vs_cpu"] = cmp.angle;
        j["max_translation_vs_cpu"] = cmp.translation;
        j["max_matrix_vs_cpu"] = cmp.matrix;
        j["extent"] = cmp.extent;
        j["tolerance"] = {{"angle", cmp.angle_tolerance()},
                          {"translation", cmp.translation_tolerance()},
                          {"matrix", cmp.matrix_tolerance()}};
        j["within_tolerance"] = cmp.within();
    }
    std::cout << j.dump() << "\n";
}

void print_text(const CrowdArgs& a, const BuildOptions& formats, const CrowdReport& r) {
    const GpuAnimationSet& built = r.set.built;
    const Crowd& crowd = r.set.crowd;
    const std::size_t keys = r.keys, bytes = r.bytes, float_bytes = r.set.float_bytes;
    const double total_joints = r.total_joints, call = r.call, fastest = r.fastest, jps = r.jps, cpu_time = r.tm.cpu_time;
    const int depth = r.depth;
    const bool compact = r.compact;
    const VirtualVertexReport& vv = r.vv;
    const Comparison& cmp = r.cmp;
    const std::string& device_name = r.tm.device_name;
    const HierarchyScheme effective = r.tm.effective;
    const std::unique_ptr<AnimationEngine>& engine = r.tm.engine;
    const std::unique_ptr<BlendedCrowd>& blended = r.tm.blended;
    const std::vector<double>& blended_seconds = r.tm.blended_seconds;
    if (!a.set.empty())
        std::printf("crowd: %lld instances over %s (%zu clip(s), %zu skeleton(s), depth %d), %.0f joints a call, random times\n",
                    a.instances, a.set.c_str(), built.clip_count(), built.skeleton_count(), depth, total_joints);
    else
        std::printf("crowd: %lld instances x %lld joints (%s skeleton, depth %d), %g keys/s, %zu clips, %s, random times\n",
                    a.instances, a.joints, a.shape.c_str(), depth, a.keys_per_second, crowd.set.clips.size(),
                    a.trs ? "rotation, translation and scale tracks on every joint" : "rotation tracks (+ root translation)");
    if (built.features().has_compact)
        std::printf("keys: compact (per track and segment bits, anim::CompressOptions): %zu bytes as built (float keys: %zu bytes)\n",
                    bytes, float_bytes);
    else
        std::printf("keys: %s (a rotation key %d bytes, a translation or scale key %d), %zu keys: %zu bytes as built "
                    "(tracks and grid blocks; float keys: %zu bytes)\n",
                    a.keys.c_str(), formats.rotations == RotationFormat::float32 ? 16 : 6,
                    formats.translations_scales == VectorFormat::float32 ? 16 : 6, keys, bytes, float_bytes);
    if (compact)
        std::printf("compact keys vs the float clips (the last batch): virtual-vertex error max %.3g, p99 %.3g\n",
                    vv.max_error, vv.p99_error);
    if (engine)
        std::printf("device: gpu, %s; hierarchy scheme %s; outputs: model matrices%s\n", device_name.c_str(),
                    std::string(hierarchy_scheme_name(effective)).c_str(), a.local ? " + local transforms" : "");
    else
        std::printf("device: cpu, %s\n", device_name.c_str());
    std::printf("whole call (validation, upload of instances, sampling, hierarchy, wait): median %.3f ms, "
                "fastest %.3f ms over %lld calls\n",
                call * 1e3, fastest * 1e3, a.calls);
    std::printf("joints per second: %.1f M (median call), %.1f M (fastest)\n", jps / 1e6,
                total_joints / fastest / 1e6);
    double load[1] = {0};
    const bool has_load = getloadavg(load, 1) == 1;
    std::printf("CPU time per call, all threads: %.3f ms", cpu_time * 1e3);
    if (has_load) std::printf(" (machine load average %.2f over %u cores)", load[0], std::thread::hardware_concurrency());
    std::printf("\n");
    if (blended)
        std::printf("blended (stages: sample %lld clip(s)%s per instance, blend, local-to-model), same run: "
                    "median %.3f ms, %.1f M joints per second (plain path above: %.1f M)\n",
                    a.blend, a.additive ? " + 1 additive" : "", median(blended_seconds) * 1e3,
                    total_joints / median(blended_seconds) / 1e6, jps / 1e6);
    if (a.verify)
        std::printf("%sGPU vs CPU reference: max rotation angle %.3g rad (tolerance %.3g), max translation %.3g "
                    "(tolerance %.3g), max matrix element %.3g (tolerance %.3g): %s\n",
                    blended ? "blended: " : "", cmp.angle, cmp.angle_tolerance(), cmp.translation, cmp.translation_tolerance(),
                    cmp.matrix, cmp.matrix_tolerance(), cmp.within() ? "within tolerance" : "OVER TOLERANCE");
}

}  // namespace quatvk::tools::crowd
