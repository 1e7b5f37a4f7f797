// `quatvk check`: whether 9 numbers (row-major) are a rotation matrix, and what is wrong if not.
#include "tools/commands.hpp"
#include "tools/rotation_io.hpp"

#include <iostream>
#include <memory>

namespace quatvk::tools {

namespace {

using namespace rotation_io;

struct CheckArgs {
    std::string tol = "1e-6";
    bool json = false;
    std::vector<std::string> numbers;
};

const char* kind_name(RotationDefect::Kind k) {
    using K = RotationDefect::Kind;
    switch (k) {
    case K::not_finite: return "not_finite";
    case K::column_not_unit: return "column_not_unit";
    case K::row_not_unit: return "row_not_unit";
    case K::columns_not_orthogonal: return "columns_not_orthogonal";
    case K::rows_not_orthogonal: return "rows_not_orthogonal";
    case K::mirror: return "mirror";
    case K::determinant_not_one: return "determinant_not_one";
    }
    return "unknown";
}

int run_check(const CheckArgs& a) {
    const double tol = option_number(a.tol, "--tol");
    if (!(tol > 0)) throw UsageError("--tol '" + a.tol + "' must be greater than 0");
    const std::vector<double> v = parse_numbers(a.numbers);
    expect_count(v, 9, "check");
    const RotationCheck c = check_rotation(matrix_from_rows(v.data()), tol);
    if (a.json) {
        FJson defects = FJson::array();
        for (const RotationDefect& d : c.defects) {
            FJson j = {{"kind", kind_name(d.kind)}, {"value", static_cast<float>(d.value)}, {"message", d.describe()}};
            if (d.index >= 0) j["index"] = d.index;
            if (d.other >= 0) j["other"] = d.other;
            defects.push_back(j);
        }
        std::cout << FJson{{"rotation", c.is_rotation()}, {"tol", static_cast<float>(tol)}, {"defects", defects}}.dump()
                  << "\n";
    } else if (c.is_rotation()) {
        std::cout << "rotation\n";
    } else {
        std::cout << "not a rotation:\n";
        for (const RotationDefect& d : c.defects) std::cout << "  " << d.describe() << "\n";
    }
    return c.is_rotation() ? 0 : 1;
}

}  // namespace

void add_check_command(CLI::App& app, Action& action) {
    auto chk = std::make_shared<CheckArgs>();
    auto k = app.add_subcommand("check", "Check whether 9 numbers (row-major) are a rotation matrix");
    k->add_option("--tol", chk->tol, "tolerance for each constraint (default 1e-6)");
    k->add_flag("--json", chk->json, "print JSON");
    k->add_option("numbers", chk->numbers, "nine numbers, row-major (after --)");
    k->callback([&action, chk] { action = [chk] { return run_check(*chk); }; });
}

}  // namespace quatvk::tools
