#include "tools/svg.hpp"

#include "tools/commands.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace quatvk::tools {
namespace {

// Text for a tick label: short, and readable on a log axis (1e+06, 0.25, 120).
std::string tick_text(double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
}

// XML-safe text (names come from the program, but a model's file name may hold '&' or '<').
std::string escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '"') out += "&quot;";
        else out += c;
    }
    return out;
}

// A point drawn on the chart's axes: finite, and > 0 on a log axis.
bool usable_point(const Chart& chart, double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!chart.log_x || x > 0) && (!chart.log_y || y > 0);
}

// The axes' ranges (of log10 on a log axis).
struct Ranges {
    double xlo, xhi, ylo, yhi;
};

Ranges ranges_of(const Chart& chart) {
    auto fx = [&](double x) { return chart.log_x ? std::log10(x) : x; };
    auto fy = [&](double y) { return chart.log_y ? std::log10(y) : y; };
    auto usable = [&](double x, double y) { return usable_point(chart, x, y); };
    // Ranges over every point and line; linear y axes start at 0 (rates and angles are ≥ 0 here
    // or the data says otherwise).
    double xlo = INFINITY, xhi = -INFINITY, ylo = chart.log_y ? INFINITY : 0, yhi = chart.log_y ? -INFINITY : 0;
    for (const ChartSeries& s : chart.series)
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
            if (usable(s.x[i], s.y[i])) {
                xlo = std::min(xlo, fx(s.x[i])), xhi = std::max(xhi, fx(s.x[i]));
                ylo = std::min(ylo, fy(s.y[i])), yhi = std::max(yhi, fy(s.y[i]));
            }
    for (const ChartLine& l : chart.lines)
        if (!chart.log_y || l.y > 0) ylo = std::min(ylo, fy(l.y)), yhi = std::max(yhi, fy(l.y));
    if (!(xhi > xlo)) xlo = std::isfinite(xlo) ? xlo - 1 : 0, xhi = xlo + 2;
    if (!(yhi - ylo > 1e-12)) ylo = std::isfinite(ylo) ? ylo : 0, yhi = ylo + 1;
    if (chart.log_y) ylo = std::floor(ylo), yhi = std::ceil(yhi);  // whole decades
    if (chart.log_x) xlo = std::floor(xlo), xhi = std::ceil(xhi);
    return {xlo, xhi, ylo, yhi};
}

}  // namespace

std::string svg_chart(const Chart& chart) {
    const double W = 820, H = 460, left = 76, right = 290, top = 40, bottom = 52;
    auto fx = [&](double x) { return chart.log_x ? std::log10(x) : x; };
    auto fy = [&](double y) { return chart.log_y ? std::log10(y) : y; };
    auto usable = [&](double x, double y) { return usable_point(chart, x, y); };
    const Ranges r = ranges_of(chart);
    const double xlo = r.xlo, xhi = r.xhi, ylo = r.ylo, yhi = r.yhi;
    const double pw = W - left - right, ph = H - top - bottom;
    auto X = [&](double x) { return left + (fx(x) - xlo) / (xhi - xlo) * pw; };
    auto Y = [&](double y) { return top + (yhi - fy(y)) / (yhi - ylo) * ph; };
    auto unX = [&](double u) { return chart.log_x ? std::pow(10.0, u) : u; };
    auto unY = [&](double u) { return chart.log_y ? std::pow(10.0, u) : u; };
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(2);
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
      << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    o << "<text x=\"" << left << "\" y=\"24\" font-size=\"15\">" << escaped(chart.title) << "</text>\n";
    o << "<g stroke=\"#888\" stroke-width=\"1\">\n";
    o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph << "\"/>\n";
    o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left << "\" y2=\"" << top << "\"/>\n</g>\n";
    // Ticks: every decade on a log axis, quarters on a linear one.
    const int xt = chart.log_x ? int(xhi - xlo) : 4, yt = chart.log_y ? int(yhi - ylo) : 4;
    for (int k = 0; k <= xt; ++k) {
        const double u = xlo + (xhi - xlo) * k / xt;
        o << "<text x=\"" << left + pw * k / xt << "\" y=\"" << top + ph + 18 << "\" text-anchor=\"middle\">"
          << tick_text(unX(u)) << "</text>\n";
    }
    for (int k = 0; k <= yt; ++k) {
        const double u = ylo + (yhi - ylo) * k / yt;
        const double y = top + ph - ph * k / yt;
        o << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\"" << y
          << "\" stroke=\"#eee\"/>\n";
        o << "<text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << tick_text(unY(u))
          << "</text>\n";
    }
    o << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 10 << "\" text-anchor=\"middle\">" << escaped(chart.x_label)
      << "</text>\n";
    o << "<text x=\"16\" y=\"" << top + ph / 2 << "\" transform=\"rotate(-90 16 " << top + ph / 2
      << ")\" text-anchor=\"middle\">" << escaped(chart.y_label) << "</text>\n";
    std::size_t legend = 0;
    auto legend_entry = [&](const std::string& name, const std::string& color, bool dashed) {
        const double ly = top + 16 + 20.0 * double(legend++);
        o << "<line x1=\"" << W - right + 16 << "\" y1=\"" << ly - 4 << "\" x2=\"" << W - right + 40 << "\" y2=\"" << ly - 4
          << "\" stroke=\"" << color << "\" stroke-width=\"3\"" << (dashed ? " stroke-dasharray=\"6 5\"" : "") << "/>\n";
        o << "<text x=\"" << W - right + 46 << "\" y=\"" << ly << "\">" << escaped(name) << "</text>\n";
    };
    for (const ChartLine& l : chart.lines) {
        if (chart.log_y && l.y <= 0) continue;
        o << "<line data-line=\"" << escaped(l.name) << "\" x1=\"" << left << "\" y1=\"" << Y(l.y) << "\" x2=\""
          << left + pw << "\" y2=\"" << Y(l.y) << "\" stroke=\"" << l.color
          << "\" stroke-width=\"1.5\" stroke-dasharray=\"3 3\"/>\n";
        legend_entry(l.name, l.color, true);
    }
    for (const ChartSeries& s : chart.series) {
        std::string points;
        auto flush = [&] {
            if (!points.empty() && !s.points_only)
                o << "<polyline data-series=\"" << escaped(s.name) << "\" fill=\"none\" stroke=\"" << s.color
                  << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"6 5\"" : "") << " points=\"" << points
                  << "\"/>\n";
            points.clear();
        };
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
            if (!usable(s.x[i], s.y[i])) {
                flush();
                continue;
            }
            std::ostringstream pt;
            pt.setf(std::ios::fixed);
            pt.precision(2);
            pt << X(s.x[i]) << "," << Y(s.y[i]) << " ";
            points += pt.str();
            if (s.markers || s.points_only)
                o << "<circle data-series=\"" << escaped(s.name) << "\" cx=\"" << X(s.x[i]) << "\" cy=\"" << Y(s.y[i])
                  << "\" r=\"3\" fill=\"" << s.color << "\"/>\n";
            if (i < s.labels.size())
                o << "<text x=\"" << X(s.x[i]) + 5 << "\" y=\"" << Y(s.y[i]) - 5 << "\" font-size=\"10\" fill=\"" << s.color
                  << "\">" << escaped(s.labels[i]) << "</text>\n";
        }
        flush();
        legend_entry(s.name, s.color, s.dashed);
    }
    o << "</svg>\n";
    return o.str();
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw UsageError("cannot write " + path.string());
}

}  // namespace quatvk::tools
