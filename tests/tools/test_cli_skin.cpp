// quatvk skin as a process: GPU and CPU agree on the shared CesiumMan, and bad arguments exit 2
// with one line.
#include "device_skip.hpp"
#include "tools/run_cli.hpp"

#include <catch2/catch.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <unistd.h>

namespace {

using quatvk::clitest::read_file;
using quatvk::clitest::run_cli;

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l)) out.push_back(l);
    return out;
}

std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
}

// GPU vs CPU skinning of the same pose (t = 0.8 s): positions relative to the model's extent,
// normals as the angle between directions (2·atan2(|a − b|, |a + b|)). Measured on CesiumMan
// (lavapipe): LBS 2.8e-7 and 5.8e-7 rad, DQS 8.2e-7 and 8.8e-7 rad (DQS's translation, from the
// dual part, carries the rounding of the skinning matrices' translations, larger than the mesh).
constexpr double kPositionTol = 2e-6;
constexpr double kDirectionTol = 2e-6;

}  // namespace

TEST_CASE("quatvk skin on the shared CesiumMan: gpu and cpu agree, lbs and dqs", "[tools][skin]") {
    const auto model = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf" / "CesiumMan" / "CesiumMan.glb";
    if (!std::filesystem::exists(model)) {
        WARN("skipped: " << model.string() << " is absent");
        return;
    }
    QUATVK_REQUIRE_DEVICE();
    const auto dir = std::filesystem::temp_directory_path();
    for (const char* method : {"lbs", "dqs"}) {
        INFO("method " << method);
        std::vector<std::string> csv[2];
        for (int d = 0; d < 2; ++d) {
            const std::string device = d ? "cpu" : "gpu";
            const auto out = dir / ("quatvk_skin_" + std::to_string(::getpid()) + "_" + method + "_" + device + ".csv");
            const auto r = run_cli({"skin", model.string(), "--time", "0.8", "--method", method, "--device", device, "--csv",
                                    out.string()});
            INFO("stderr: " << r.err);
            REQUIRE(r.exit_code == 0);
            CHECK(r.err.empty());
            CHECK(lines(r.out).size() == 1);
            CHECK_THAT(r.out, Catch::Contains("rigid fallbacks"));
            CHECK_THAT(r.out, Catch::Contains(std::string(method) + " on the " + device));
            csv[d] = lines(read_file(out));
            std::filesystem::remove(out);
        }
        REQUIRE(csv[0].size() == csv[1].size());
        REQUIRE(csv[0].size() > 1000);
        CHECK(csv[0][0] == "mesh,primitive,vertex,x,y,z,nx,ny,nz");
        double extent = 0, position = 0, direction = 0;
        std::vector<std::array<glm::dvec3, 4>> rows;
        for (std::size_t i = 1; i < csv[0].size(); ++i) {
            const auto g = fields(csv[0][i]), c = fields(csv[1][i]);
            REQUIRE(g.size() == 9);
            REQUIRE(c.size() == 9);
            CHECK(g[0] + g[1] + g[2] == c[0] + c[1] + c[2]);
            auto vec = [](const std::vector<std::string>& f, int first) {
                return glm::dvec3(std::strtod(f[std::size_t(first)].c_str(), nullptr), std::strtod(f[std::size_t(first) + 1].c_str(), nullptr),
                                  std::strtod(f[std::size_t(first) + 2].c_str(), nullptr));
            };
            rows.push_back({vec(g, 3), vec(c, 3), vec(g, 6), vec(c, 6)});
            const glm::dvec3 p = vec(c, 3);
            extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        }
        for (const auto& r : rows) {
            position = std::max(position, glm::distance(r[0], r[1]) / extent);
            direction = std::max(direction, quatvk::angle_between_directions(r[2], r[3]));
        }
        INFO("CesiumMan " << method << ": gpu vs cpu positions " << position << " of the extent, normals " << direction << " rad");
        CHECK(position <= kPositionTol);
        CHECK(direction <= kDirectionTol);
    }
}

TEST_CASE("quatvk skin: bad arguments exit 2 with one line", "[tools][skin]") {
    const auto missing = run_cli({"skin", "/nonexistent/model.glb", "--time", "0", "--csv", "-"});
    CHECK(missing.exit_code == 2);
    CHECK(missing.err_lines() == 1);
    CHECK_THAT(missing.err, Catch::StartsWith("quatvk: "));
    CHECK(missing.out.empty());
    const auto method = run_cli({"skin", "/nonexistent/model.glb", "--time", "0", "--method", "slerp", "--csv", "-"});
    CHECK(method.exit_code == 2);
    CHECK(method.err_lines() == 1);
    CHECK_THAT(method.err, Catch::Contains("--method: unknown skinning method 'slerp' (known: lbs, dqs)"));
    const auto device = run_cli({"skin", "/nonexistent/model.glb", "--time", "0", "--device", "tpu", "--csv", "-"});
    CHECK(device.exit_code == 2);
    CHECK(device.err_lines() == 1);
    CHECK_THAT(device.err, Catch::Contains("--device: unknown device 'tpu'"));
    const auto no_time = run_cli({"skin", "/nonexistent/model.glb", "--csv", "-"});
    CHECK(no_time.exit_code == 2);
    CHECK(no_time.err_lines() == 1);
}

// The three morph models against their float64 reference_vertices.csv (animation 0 at 0.5 s,
// morphed in the mesh's local space; SimpleMorph has no normals, its nx..nz are empty): the worst
// position error relative to the diagonal of the references' bounding box, and the worst normal
// angle (2·atan2(|a − b|, |a + b|) of unit vectors). The shared README measures 1.4e-8 and 3.9e-8
// rad for a float32 emulation; 1e-6 each allows the float rounding of sampling and morphing.
TEST_CASE("quatvk skin on the shared morph models matches reference_vertices.csv (cpu and gpu)", "[tools][skin][morph]") {
    const auto shared = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf";
    if (!std::filesystem::is_directory(shared)) {
        WARN("skipped: " << shared.string() << " is absent");
        return;
    }
    const auto dir = std::filesystem::temp_directory_path();
    for (const std::string device : {"cpu", "gpu"})
    for (const auto& [model, file] : {std::pair{"AnimatedMorphCube", "AnimatedMorphCube.glb"},
                                      std::pair{"SimpleMorph", "SimpleMorph.gltf"},
                                      std::pair{"MorphStressTest", "MorphStressTest.glb"}}) {
        if (device == "gpu") QUATVK_REQUIRE_DEVICE();
        INFO(model << " --device " << device);
        const auto out = dir / ("quatvk_skin_morph_" + std::to_string(::getpid()) + ".csv");
        const auto r = run_cli({"skin", (shared / model / file).string(), "--time", "0.5", "--device", device, "--csv",
                                out.string()});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        const auto got = lines(read_file(out));
        std::filesystem::remove(out);
        const auto ref = lines(read_file(shared / model / "reference_vertices.csv"));
        REQUIRE(got.size() == ref.size());
        CHECK(got[0] == ref[0]);
        glm::dvec3 lo(1e300), hi(-1e300);
        for (std::size_t i = 1; i < ref.size(); ++i) {
            const auto b = fields(ref[i]);
            const glm::dvec3 p(std::stod(b[3]), std::stod(b[4]), std::stod(b[5]));
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const double extent = glm::length(hi - lo);
        double worst_position = 0, worst_normal = 0;
        for (std::size_t i = 1; i < ref.size(); ++i) {
            const auto a = fields(got[i]), b = fields(ref[i]);
            REQUIRE(a.size() == b.size());
            for (int k = 0; k < 3; ++k) REQUIRE(a[std::size_t(k)] == b[std::size_t(k)]);  // mesh, primitive, vertex
            const glm::dvec3 pa(std::stod(a[3]), std::stod(a[4]), std::stod(a[5]));
            const glm::dvec3 pb(std::stod(b[3]), std::stod(b[4]), std::stod(b[5]));
            worst_position = std::max(worst_position, glm::length(pa - pb) / extent);
            REQUIRE(a[6].empty() == b[6].empty());
            if (b[6].empty()) continue;
            const glm::dvec3 na(std::stod(a[6]), std::stod(a[7]), std::stod(a[8]));
            const glm::dvec3 nb(std::stod(b[6]), std::stod(b[7]), std::stod(b[8]));
            worst_normal = std::max(worst_normal, quatvk::angle_between_directions(na, nb));
        }
        WARN("reference_vertices.csv " << model << " (" << device << "): " << ref.size() - 1 << " vertices, position "
                                       << worst_position << " of the extent, normal " << worst_normal << " rad");
        CHECK(worst_position <= 1e-6);
        CHECK(worst_normal <= 1e-6);
    }
}
