// The quatvk command line: main.cpp owns the CLI11 app and the error policy; each cmd_<name>.cpp
// adds one subcommand (the registry below), with the modules they share beside them (csv.hpp,
// rotation_io.hpp, batch_check.hpp, batch_files.hpp, crowd.hpp, verify_run.hpp, svg.hpp).
//
// Error policy (scripts depend on it): anything wrong with the input — a wrong count, text that
// is not a number, NaN/Inf, a zero quaternion, an unknown mode — is one line on stderr,
// "quatvk: <what is wrong>", and exit code 2. A failed check or comparison exits 1.
#pragma once

#include <CLI/CLI.hpp>

#include <quatvk/anim_build.hpp>
#include <quatvk/rotation.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace quatvk::tools {

// Thrown by a command for bad user input; main prints it and exits 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The command chosen on the command line; it returns the process exit code.
using Action = std::function<int()>;

// One function a command, each in its cmd_<command>.cpp; main.cpp adds them in this order (the
// order of `quatvk --help`).
void add_tour_command(CLI::App& app, Action& action);
void add_convert_command(CLI::App& app, Action& action);
void add_check_command(CLI::App& app, Action& action);
void add_plot_command(CLI::App& app, Action& action);
void add_interp_command(CLI::App& app, Action& action);
void add_devices_command(CLI::App& app, Action& action);
void add_batch_command(CLI::App& app, Action& action);
void add_crowd_command(CLI::App& app, Action& action);
void add_sample_command(CLI::App& app, Action& action);
void add_info_command(CLI::App& app, Action& action);
void add_build_command(CLI::App& app, Action& action);
void add_skin_command(CLI::App& app, Action& action);
void add_render_command(CLI::App& app, Action& action);
void add_view_command(CLI::App& app, Action& action);
void add_bench_command(CLI::App& app, Action& action);
void add_verify_command(CLI::App& app, Action& action);

// What `quatvk` with no arguments runs: the main job on its built-in default.
int run_default_job();

// Parses every string as a finite number; throws UsageError naming the bad one
// ("argument 3 'abc' is not a number", "argument 2 is NaN").
std::vector<double> parse_numbers(const std::vector<std::string>& args);
// A comma list of numbers given to `option` ("0,0.5, 1"), as floats; UsageError naming the option
// and the bad item ("--times: argument 2 'abc' is not a number").
std::vector<float> parse_time_list(const std::string& text, const char* option);
// Throws UsageError unless there are exactly `expected` numbers ("convert --from quat needs 4 numbers, got 3").
void expect_count(const std::vector<double>& numbers, std::size_t expected, const std::string& what);
// A rotation given as one argument: "x y z w" (or commas), or "REPR:numbers" in any of
// convert's representations (quat, matrix, axis-angle, rotvec, euler-SEQ), angles × unit.
// Throws UsageError naming `option` and the problem (rotation_io.cpp).
Quat<double> parse_rotation_argument(const std::string& text, double unit, const std::string& option);
// The comparison scene's rotations, as `render --scene compare` and `view` take them.
struct CompareArgs {
    std::string from = "0 0 0 1", to = "euler-ZYX:150,0,0", seq = "XYZ", preset;
    bool radians = false;  // angles of from/to in radians (default degrees)
};
void add_compare_options(CLI::App* command, CompareArgs& args);
struct CompareRotations {
    Quat<double> q1, q2;
    EulerSequence seq;
};
CompareRotations resolve_compare(const CompareArgs& args);  // UsageError naming the bad option
}  // namespace quatvk::tools
namespace quatvk::gltf { struct Asset; }
namespace quatvk::tools {
// A model file: .gltf/.glb (gltf::load), or FBX, BVH, Collada, .x, SMD, ... through the assimp
// importer where the CLI is built with it (else UsageError naming the `assimp export` conversion).
gltf::Asset load_model_file(const std::string& file);
// --compress [--error E] [--shell D] [--unit U] [--rate HZ] (compress_options.cpp): the options on a
// subcommand, and anim::CompressOptions from them for an asset (0: not given; the defaults 0.01 cm
// and 3 cm over the file's unit, which formats without one must give). Throws UsageError.
void add_compress_options(CLI::App* cmd, bool& compress, double& error, double& shell, double& unit, double& rate);
anim::CompressOptions compress_options(const gltf::Asset& asset, double error, double shell, double unit, double rate);
// The key formats of a model drawn with or without --compress (render, view).
anim::BuildOptions keys_of(const gltf::Asset& asset, bool compress, double error, double shell, double unit, double rate);
// A model file with at least one animation and animation index `animation` in range (UsageError).
gltf::Asset load_animated_model(const std::string& file, int animation);
}  // namespace quatvk::tools
namespace quatvk::anim { enum class SkinningMethod; }
namespace quatvk::tools {
// `render` and `view`'s --skinning: lbs or dqs (UsageError naming the option).
anim::SkinningMethod parse_skinning(const std::string& name);
// Shortest text that reads back as the same float (for round-tripping output).
std::string format_float(double value);
// (Writing CSV: tools/csv.hpp.)

}  // namespace quatvk::tools
