// `quatvk plot`: SVG charts (tools/svg.hpp) and a CSV of interpolating one rotation into another:
// the angle travelled per mode, the lerped quaternion's norm and the lerped matrix's determinant.
#include "tools/commands.hpp"
#include "tools/rotation_io.hpp"
#include "tools/svg.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace quatvk::tools {

namespace {

using namespace rotation_io;

// Shortest text that reads back as the same double ("nan" where undefined).
std::string format_double(double v) {
    if (std::isnan(v)) return "nan";
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    (void)ec;
    return std::string(buf, end);
}

struct PlotArgs {
    std::string from, to, seq = "XYZ", out;
    int steps = 64;
    bool degrees = false;
};

// A curve of the plot command: y at t = i / steps; NaN where undefined (drawn as a gap).
struct Series {
    std::string name, color;
    bool dashed = false;  // drawn over another curve (lerp's angle is nlerp's)
    std::vector<double> y;
};

// One chart over t in [0, 1] (tools/svg.hpp).
std::string svg_chart(const std::string& title, const std::string& y_label, const std::vector<Series>& series) {
    Chart chart{title, "t", y_label, false, false, {}, {}};
    for (const Series& s : series) {
        ChartSeries c{s.name, s.color, {}, s.y, s.dashed, false, {}, false};
        for (std::size_t i = 0; i < s.y.size(); ++i) c.x.push_back(double(i) / double(s.y.size() - 1));
        chart.series.push_back(std::move(c));
    }
    return tools::svg_chart(chart);
}

// The notes' lessons as charts: the angle travelled from the start against t for every mode
// (slerp's and the matrix power's are straight lines), and what the raw lerps lose: the norm
// of the lerped quaternion and the determinant of the lerped matrix (the object shrinks).
int run_plot(const PlotArgs& a) {
    const double unit = a.degrees ? kDegree : 1.0;
    const Q q1 = parse_rotation_argument(a.from, unit, "--from"), q2 = parse_rotation_argument(a.to, unit, "--to");
    if (a.steps < 2 || a.steps > 100000) throw UsageError("--steps must be between 2 and 100000");
    if (a.out.empty()) throw UsageError("-o DIR: the folder to write the charts into");
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (!std::filesystem::is_directory(a.out)) throw UsageError("-o " + a.out + ": cannot create the folder");
    EulerSequence seq;
    try {
        seq = EulerSequence::parse(a.seq);
    } catch (const InvalidInput& e) {
        throw UsageError(std::string("--seq: ") + e.what());
    }
    const struct {
        InterpMode mode;
        const char* color;
    } modes[] = {{InterpMode::lerp, "#d62728"},       {InterpMode::nlerp, "#ff7f0e"},
                 {InterpMode::slerp, "#2ca02c"},      {InterpMode::matrix_lerp, "#9467bd"},
                 {InterpMode::matrix_power, "#1f77b4"}, {InterpMode::euler_lerp, "#8c564b"}};
    std::vector<Series> angles;
    std::ostringstream csv;
    csv << "t";
    for (const auto& m : modes) csv << "," << mode_name(m.mode);
    csv << ",lerp_norm,matrix_lerp_det\n";
    std::vector<std::vector<double>> columns(8);
    for (const auto& m : modes) {
        Interpolator in{m.mode, q1, q2, std::nullopt};
        if (m.mode == InterpMode::euler_lerp) {
            in.seq = seq;
            in.e1 = euler_from_quat(seq, q1).angles;
            in.e2 = euler_from_quat(seq, q2).angles;
        }
        Series s{std::string(mode_name(m.mode)) + (m.mode == InterpMode::euler_lerp ? " " + seq.name() : ""), m.color,
                 m.mode == InterpMode::lerp || m.mode == InterpMode::matrix_power, {}};
        const std::optional<Q> start = in.at(0.0).second;
        for (int i = 0; i <= a.steps; ++i) {
            const std::optional<Q> r = in.at(double(i) / a.steps).second;
            s.y.push_back(r && start ? angle_between(*start, *r) / unit : std::nan(""));
        }
        angles.push_back(std::move(s));
    }
    Series norm{"|lerp(q1, q2, t)|", "#d62728", false, {}}, det{"det((1-t) R1 + t R2)", "#9467bd", false, {}};
    for (int i = 0; i <= a.steps; ++i) {
        const double t = double(i) / a.steps;
        norm.y.push_back(quatvk::norm(lerp(q1, q2, t)));
        det.y.push_back(glm::determinant(matrix_lerp(matrix_from_quat(q1), matrix_from_quat(q2), t)));
    }
    for (int i = 0; i <= a.steps; ++i) {
        csv << format_double(double(i) / a.steps);
        for (const Series& s : angles) csv << "," << format_double(s.y[std::size_t(i)]);
        csv << "," << format_double(norm.y[std::size_t(i)]) << "," << format_double(det.y[std::size_t(i)]) << "\n";
    }
    const std::string unit_name = a.degrees ? "degrees" : "rad";
    const std::filesystem::path dir(a.out);
    write_text_file(dir / "angle.svg", svg_chart("Angle travelled from the start against t, per mode",
                                                 "angle (" + unit_name + ")", angles));
    write_text_file(dir / "norm.svg", svg_chart("What the raw lerps lose: the quaternion's norm, the matrix's determinant",
                                                "norm / determinant", {norm, det}));
    write_text_file(dir / "plot.csv", csv.str());
    std::cout << "wrote " << (dir / "angle.svg").string() << ", " << (dir / "norm.svg").string() << ", "
              << (dir / "plot.csv").string() << "\n";
    return 0;
}

}  // namespace

void add_plot_command(CLI::App& app, Action& action) {
    auto pa = std::make_shared<PlotArgs>();
    auto pl = app.add_subcommand("plot", "Write SVG charts of interpolating one rotation into another: the angle "
                                         "travelled per mode, the lerped quaternion's norm and matrix's determinant");
    pl->add_option("--from", pa->from, "the start: \"x y z w\", or REPR:numbers (e.g. euler-ZYX:30,0,45)")->required();
    pl->add_option("--to", pa->to, "the end, in the same forms")->required();
    pl->add_option("--seq", pa->seq, "Euler sequence of the euler-lerp curve (default XYZ)");
    pl->add_option("--steps", pa->steps, "samples of t in [0, 1] (default 64)");
    pl->add_flag("--degrees", pa->degrees, "angles in degrees (input and charts)");
    pl->add_option("-o,--output", pa->out, "folder for angle.svg, norm.svg and plot.csv")->required();
    pl->callback([&action, pa] { action = [pa] { return run_plot(*pa); }; });
}

}  // namespace quatvk::tools
