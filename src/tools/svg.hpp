// Charts as SVG files, for `quatvk plot` and `quatvk bench --plot`: polylines over x (linear or
// logarithmic axes), horizontal reference lines (a ceiling), a legend. Plain text, no library.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace quatvk::tools {

struct ChartSeries {
    std::string name, color;
    std::vector<double> x, y;  // NaN or a missing value (y on a log axis ≤ 0) breaks the line
    bool dashed = false;       // drawn over another curve
    bool markers = false;      // a dot at every point (for series of few points)
    std::vector<std::string> labels;  // empty, or a text beside each point's marker
    bool points_only = false;         // markers without a line (a scatter: the order means nothing)
};
struct ChartLine {  // a horizontal line across the plot at y, e.g. a bandwidth ceiling
    std::string name, color;
    double y = 0;
};
struct Chart {
    std::string title, x_label, y_label;
    bool log_x = false, log_y = false;
    std::vector<ChartSeries> series;
    std::vector<ChartLine> lines;
};

std::string svg_chart(const Chart& chart);

// Writes a whole file; throws UsageError naming the path when it cannot.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace quatvk::tools
