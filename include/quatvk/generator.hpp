// Procedural skeletons, clips and crowds: what the default `quatvk crowd`, the benchmark and the
// tests use instead of files. Deterministic: the same options give the same data on every machine
// (own integer generator, no std::*_distribution).
// Threading: pure functions of their options; any thread, at the same time.

#pragma once

#include <quatvk/animation.hpp>
#include <quatvk/mesh.hpp>

#include <cstdint>
#include <vector>

namespace quatvk::anim {

// Shape of a generated joint tree (both parent-before-child):
//  - limbs: chains of 1–6 joints (a spine, arms, fingers), each chain's first joint attached to a
//    random earlier joint, numbered depth-first, so most joints directly follow their parent, as
//    in real rigs (about 70 % here; depth 10–20 for 64 joints);
//  - random: each joint's parent uniform among the joints before it (a random recursive tree:
//    depth about e·ln J, shallow, parents rarely adjacent).
enum class TreeShape { limbs, random };

// Which tracks generate_clip makes.
enum class JointMotion {
    rotations,  // every joint a rotation track, joint 0 a translation track too
    full_trs,   // every joint rotation, translation and scale tracks (scales in [0.9, 1.1])
};

struct GeneratorOptions {
    std::size_t joints = 64;       // joints of the skeleton (≥ 1)
    float keys_per_second = 30;    // key rate of every track (uniform key times, > 0)
    float duration = 2.0f;         // clip length in seconds; the last key equals the first (loops)
    std::uint32_t seed = 1;
    bool inverse_bind = false;     // add inverse bind matrices (inverse of the rest model pose)
    TreeShape shape = TreeShape::limbs;
    JointMotion motion = JointMotion::rotations;
};

// A tree of options.joints joints rooted at joint 0 (options.shape), rest translations 0.05–0.3
// long, small rest rotations, unit scale.
Skeleton generate_skeleton(const GeneratorOptions& options);

// A looping clip on `skeleton`: every joint gets a LINEAR rotation track (a smooth random motion,
// sums of sines of up to 0.6 rad per axis around the rest rotation), joint 0 a LINEAR translation
// track; scale keeps the rest value. With JointMotion::full_trs every joint also gets LINEAR
// translation and scale tracks: the rest translation plus up to 10 % of the bone's length per
// axis (joint 0: the root's motion above), scale 1 ± up to 0.1 per axis, sines of the clip's
// period as the rotations (the rotation tracks are the same as without). clip_seed varies the motion.
Clip generate_clip(const Skeleton& skeleton, const GeneratorOptions& options, std::uint32_t clip_seed);

struct CrowdOptions {
    std::size_t instances = 1000;
    GeneratorOptions character;  // one skeleton
    std::size_t clips = 4;       // distinct clips the instances choose from
    std::uint32_t seed = 7;      // instance clips, times and wrap modes
};

// The default crowd: one skeleton, `clips` clips, and instances at random times in
// [−0.5·duration, 1.5·duration], every other instance looping (the rest clamp).
struct Crowd {
    AnimationSet set;
    std::vector<Instance> instances;
};
Crowd generate_crowd(const CrowdOptions& options);

// New random times (and clips) for the instances of a crowd, as a game would each frame.
void randomize_times(Crowd& crowd, std::uint32_t seed);

// The candy wrapper: a twisted cylinder, what linear blend skinning collapses and dual-quaternion
// skinning keeps round. An open tube of `radius` along +y from y = 0 to `height`, `rings` rings
// (odd: one at mid-height) of `segments` vertices; joint 0 at the origin, joint 1 its child at
// (0, height/2, 0); vertex weights by height, joint 1's y / height (the middle ring 50/50). The
// clip ("twist", LINEAR, two keys) turns joint 1 about +y from 0 at t = 0 to `twist` radians at
// t = `duration`: the angle at t is twist·t/duration (< π: one slerp, no sign flip). At angle θ
// the middle ring's radius is radius·|cos(θ/2)| under LBS and `radius` under DQS.
struct TwistOptions {
    float radius = 0.5f, height = 2.0f;
    std::size_t rings = 9, segments = 32;
    float twist = 2.96705973f;  // 170°
    float duration = 2.0f;
};
struct TwistCylinder {
    Skeleton skeleton;  // inverse bind matrices: the rest pose's inverse
    Clip clip;
    Mesh mesh;          // skinned, normals and tangents radial/around, indices three per triangle
    std::size_t middle_ring_first = 0;  // the middle ring's vertices: [first, first + segments)
};
// Throws InvalidInput for an even or < 3 ring count, < 3 segments, a non-positive or non-finite
// size or duration, or a twist outside [0, π).
TwistCylinder generate_twist_cylinder(const TwistOptions& options = {});

}  // namespace quatvk::anim
