// `quatvk crowd` (cmd_crowd.cpp): its arguments, what it samples and times, and its report
// (crowd_report.cpp: the GPU poses against the CPU reference, the JSON and text output).
// Internal to the command.
#pragma once

#include "tools/blended_crowd.hpp"
#include <quatvk/compare.hpp>  // quatvk::check: the bounds

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace quatvk::tools::crowd {

using namespace quatvk::anim;

struct CrowdArgs {
    long long instances = 1000;
    long long joints = 64;
    double keys_per_second = 30;
    std::string device = "gpu";
    std::string scheme = "auto";
    std::string shape = "limbs";
    long long calls = 100;
    std::uint32_t seed = 7;
    bool local = false;
    bool verify = false;
    bool json = false;
    long long blend = 0;    // clips blended per instance through the stages (0: the plain path only)
    bool additive = false;  // an additive layer on top
    std::string keys = "float";  // float, quantized-rotations, quantized (anim::BuildOptions)
    bool trs = false;            // JointMotion::full_trs: translation and scale tracks on every joint
    std::string set;             // --set FILE: the user's clips (.qvk, glTF, or through assimp)
    bool compress = false;       // --compress (with --set FILE of a model, or the generated crowd)
    double error = 0, shell = 0, unit = 0, rate = 30;
};

// What --verify measures (docs/accuracy.md): the angle between local rotations; the distance
// between joint positions (model translation) and local translations, and model matrix elements,
// both within bounds relative to the crowd's extent (check::crowd_extent). The bounds are
// quatvk::check's: crowd_bounds for float keys, quantized_bounds(depth) where quantized keys add
// their error to the float reference's.
struct Comparison {
    double angle = 0, translation = 0, matrix = 0, extent = 1;
    check::PoseBounds bounds = check::crowd_bounds;
    double angle_tolerance() const { return bounds.angle; }
    double translation_tolerance() const { return bounds.translation * extent; }
    double matrix_tolerance() const { return bounds.matrix * extent; }
    bool within() const {
        return angle <= angle_tolerance() && translation <= translation_tolerance() && matrix <= matrix_tolerance();
    }
};

// The largest differences of the GPU's poses from the CPU reference's, and the crowd's extent.
Comparison compare(const PoseBatch& gpu, const PoseBatch& cpu);

// What is sampled: the generated crowd, or the clips of --set FILE; the built set the GPU reads,
// and the CPU reference (the authored clips, or what a compact or loaded set holds: anim::decode).
struct CrowdSet {
    Crowd crowd;
    GpuAnimationSet built;
    std::size_t float_bytes = 0;
    AnimationSet authored;
};

// The timed calls, and the engines they ran on (kept for --verify).
struct Timings {
    std::vector<double> seconds, blended_seconds;
    double cpu_time = 0;  // CPU seconds per call, all threads
    std::unique_ptr<AnimationEngine> engine;
    std::unique_ptr<BlendedCrowd> blended;
    std::string device_name = "CPU reference (GLM, one thread)";
    HierarchyScheme effective;
};

// What run_crowd measured, for its report.
struct CrowdReport {
    const CrowdSet& set;
    const Timings& tm;
    std::size_t keys = 0, bytes = 0;
    double total_joints = 0, call = 0, fastest = 0, jps = 0;
    int depth = 0;
    bool compact = false;
    VirtualVertexReport vv{};
    Comparison cmp{};
};

void print_json(const CrowdArgs& a, const CrowdReport& r);
void print_text(const CrowdArgs& a, const BuildOptions& formats, const CrowdReport& r);

}  // namespace quatvk::tools::crowd
