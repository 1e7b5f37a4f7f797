// `quatvk interp`: one quaternion into another by an interpolation mode, at t or in N steps with
// the angle travelled from the start.
#include "tools/commands.hpp"
#include "tools/rotation_io.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

namespace quatvk::tools {

namespace {

using namespace rotation_io;

struct InterpArgs {
    std::string mode, t, steps, seq;
    bool degrees = false, json = false;
    std::vector<std::string> numbers;
};

int run_interp(const InterpArgs& a) {
    const InterpMode mode = parse_mode(a.mode);
    if (a.t.empty() == a.steps.empty())
        throw UsageError(a.t.empty() ? "interp needs --t T or --steps N" : "interp takes --t or --steps, not both");
    if (!a.seq.empty() && mode != InterpMode::euler_lerp) throw UsageError("--seq is only used with --mode euler-lerp");
    if (a.seq.empty() && mode == InterpMode::euler_lerp) throw UsageError("--mode euler-lerp needs --seq SEQ (e.g. --seq ZYX)");
    const std::vector<double> v = parse_numbers(a.numbers);
    expect_count(v, 8, "interp");
    Interpolator in{mode, unit_quat(make_quat(v[0], v[1], v[2], v[3]), "quaternion 1"),
                    unit_quat(make_quat(v[4], v[5], v[6], v[7]), "quaternion 2"), std::nullopt};
    if (mode == InterpMode::euler_lerp) {
        in.seq = EulerSequence::parse(a.seq);
        const EulerAngles<double> e1 = euler_from_quat(*in.seq, in.q1), e2 = euler_from_quat(*in.seq, in.q2);
        if (e1.gimbal_locked) warn_gimbal_lock(*in.seq, " (quaternion 1)");
        if (e2.gimbal_locked) warn_gimbal_lock(*in.seq, " (quaternion 2)");
        in.e1 = e1.angles;
        in.e2 = e2.angles;
    }
    const double unit = a.degrees ? kDegree : 1.0;

    if (!a.t.empty()) {
        const double t = option_number(a.t, "--t");
        const std::vector<double> r = in.at(t).first;
        if (a.json) {
            std::vector<std::vector<double>> rows;
            if (in.is_matrix())
                for (int i = 0; i < 3; ++i) rows.push_back({r[3 * i], r[3 * i + 1], r[3 * i + 2]});
            else
                rows = {r};
            std::cout << FJson{{"mode", std::string(mode_name(mode))}, {"t", static_cast<float>(t)}, {"result", json_rows(rows)}}.dump()
                      << "\n";
        } else if (in.is_matrix()) {
            for (int i = 0; i < 3; ++i) std::cout << join({r[3 * i], r[3 * i + 1], r[3 * i + 2]}) << "\n";
        } else {
            std::cout << join(r) << "\n";
        }
        return 0;
    }

    double steps_value = option_number(a.steps, "--steps");
    if (steps_value != std::floor(steps_value) || steps_value < 1 || steps_value > 1e6)
        throw UsageError("--steps '" + a.steps + "' must be a whole number from 1 to 1000000");
    const int steps = static_cast<int>(steps_value);
    const std::optional<Q> start = in.at(0.0).second;
    FJson rows = FJson::array();
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        const auto [numbers, rot] = in.at(t);
        // Angle travelled from the start, as a rotation (q and −q alike); NaN where the mode's
        // result is no rotation at all.
        const double angle = (rot && start) ? angle_between(*start, *rot) / unit : std::nan("");
        if (a.json) {
            rows.push_back({{"t", static_cast<float>(t)}, {"result", json_numbers(numbers)},
                            {"angle", std::isnan(angle) ? FJson(nullptr) : FJson(static_cast<float>(angle))}});
        } else {
            std::cout << format_float(t) << " " << join(numbers) << " " << format_float(angle) << "\n";
        }
    }
    if (a.json) std::cout << FJson{{"mode", std::string(mode_name(mode))}, {"degrees", a.degrees}, {"steps", rows}}.dump() << "\n";
    return 0;
}

}  // namespace

void add_interp_command(CLI::App& app, Action& action) {
    auto ip = std::make_shared<InterpArgs>();
    auto i = app.add_subcommand("interp", "Interpolate between two quaternions (x y z w each)");
    i->add_option("--mode", ip->mode, "lerp, nlerp, slerp, matrix-lerp, matrix-power, euler-lerp")->required();
    i->add_option("--t", ip->t, "interpolation parameter (any finite number; 0..1 interpolates)");
    i->add_option("--steps", ip->steps, "print N+1 rows for t = 0..1 with the angle travelled from the start");
    i->add_option("--seq", ip->seq, "Euler sequence for euler-lerp (e.g. ZYX, zyx)");
    i->add_flag("--degrees", ip->degrees, "print the travelled angle in degrees");
    i->add_flag("--json", ip->json, "print JSON");
    i->add_option("numbers", ip->numbers, "x1 y1 z1 w1 x2 y2 z2 w2 (after --)");
    i->callback([&action, ip] { action = [ip] { return run_interp(*ip); }; });
}

}  // namespace quatvk::tools
