// A program outside quatvk that uses the optional importer (find_package(quatvk COMPONENTS
// assimp) or pkg-config quatvk-assimp): writes a two-frame BVH, loads it with quatvk::assimp::load
// and checks the joints and the Chest rotation of frame 1 against the Euler conversion in double.
// Exit 0 within 2e-7 rad, 1 over it or on an error; --corrupt checks against another angle, so the
// check can be seen to fail.
#include <quatvk/assimp.hpp>
#include <quatvk/rotation.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

int main(int argc, char** argv) {
    const bool corrupt = argc > 1 && std::strcmp(argv[1], "--corrupt") == 0;
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "quatvk_consumer_two_frames.bvh";
    std::ofstream(file) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
                           "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                           "  JOINT Chest\n  {\n    OFFSET 0 5 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                           "    End Site\n    {\n      OFFSET 0 3 0\n    }\n  }\n}\n"
                           "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
                           "0 0 0 0 0 0 0 0 0\n"
                           "1 2 3 10 20 30 40 -50 60\n";
    try {
        const quatvk::gltf::Asset asset = quatvk::assimp::load(file.string());
        const auto& names = asset.skeleton.joint_names;
        if (names.size() != 3 || names[0] != "Hips" || names[1] != "Chest" || names[2] != "EndSite_Chest") {
            std::printf("FAIL: joints are not Hips, Chest, EndSite_Chest (%zu joints)\n", names.size());
            return 1;
        }
        const quatvk::anim::Track* chest = nullptr;
        for (const auto& t : asset.clips.at(0).tracks)
            if (t.joint == 1 && t.path == quatvk::anim::TrackPath::rotation) chest = &t;
        if (!chest || chest->times.size() != 2) {
            std::puts("FAIL: no two-key rotation track on Chest");
            return 1;
        }
        const double d = std::numbers::pi / 180;
        const glm::dquat expected = quatvk::quat_from_euler(quatvk::EulerSequence::parse("ZXY"),
                                                            glm::dvec3(40 * d, (corrupt ? -49 : -50) * d, 60 * d));
        const float* v = &chest->values[4];
        const double e = quatvk::angle_between(glm::dquat(v[3], v[0], v[1], v[2]), expected);
        const bool ok = e <= 2e-7;
        std::printf("%s: quatvk::assimp::load read %s (%s): Chest at frame 1 is %.3g rad from ZXY(40,-50,60)\n",
                    ok ? "ok" : "FAIL", file.filename().c_str(), asset.format.c_str(), e);
        return ok ? 0 : 1;
    } catch (const quatvk::Error& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
