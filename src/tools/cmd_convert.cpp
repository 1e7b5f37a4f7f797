// `quatvk convert`: a rotation from one representation into another.
#include "tools/commands.hpp"
#include "tools/rotation_io.hpp"

#include <iostream>
#include <memory>

namespace quatvk::tools {

namespace {

using namespace rotation_io;

struct ConvertArgs {
    std::string from, to;
    bool degrees = false, json = false;
    std::vector<std::string> numbers;
};

int run_convert(const ConvertArgs& a) {
    const Repr from = parse_repr(a.from, "--from");
    const Repr to = parse_repr(a.to, "--to");
    const std::vector<double> v = parse_numbers(a.numbers);
    expect_count(v, from.count(), "convert --from " + a.from);
    const double unit = a.degrees ? kDegree : 1.0;
    const Written w = write_rotation(to, read_rotation(from, v, unit), unit);
    if (w.gimbal_locked) warn_gimbal_lock(to.seq, "");
    if (a.json) {
        FJson j = {{"from", a.from}, {"to", a.to}, {"degrees", a.degrees}, {"result", json_rows(w.rows)}};
        if (to.kind == Repr::Kind::euler) j["gimbal_locked"] = w.gimbal_locked;
        std::cout << j.dump() << "\n";
    } else {
        for (const auto& row : w.rows) std::cout << join(row) << "\n";
    }
    return 0;
}

}  // namespace

void add_convert_command(CLI::App& app, Action& action) {
    const char* reprs = "quat (x y z w), matrix (9, row-major), axis-angle (ux uy uz angle), rotvec (3), euler-SEQ (3)";
    auto conv = std::make_shared<ConvertArgs>();
    auto c = app.add_subcommand("convert", "Convert a rotation between representations");
    c->add_option("--from", conv->from, std::string("input representation: ") + reprs)->required();
    c->add_option("--to", conv->to, "output representation (same names)")->required();
    c->add_flag("--degrees", conv->degrees, "angles in degrees (input and output)");
    c->add_flag("--json", conv->json, "print JSON");
    c->add_option("numbers", conv->numbers, "the input numbers (after --)");
    c->callback([&action, conv] { action = [conv] { return run_convert(*conv); }; });
}

}  // namespace quatvk::tools
