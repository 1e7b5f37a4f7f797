// `batch --input/--output` files (batch_files.hpp).
#include "tools/batch_files.hpp"

#include "tools/commands.hpp"
#include "tools/csv.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace quatvk::tools {

std::vector<std::string> input_columns(GpuOp op) {
    switch (op) {
        case GpuOp::interpolate: return {"ax", "ay", "az", "aw", "bx", "by", "bz", "bw", "t"};
        case GpuOp::compose: return {"ax", "ay", "az", "aw", "bx", "by", "bz", "bw"};
        case GpuOp::rotate: return {"qx", "qy", "qz", "qw", "px", "py", "pz"};
        default: return {"qx", "qy", "qz", "qw"};  // to-matrix, normalize
    }
}
std::vector<std::string> output_columns(GpuOp op) {
    switch (op) {
        case GpuOp::rotate: return {"x", "y", "z"};
        case GpuOp::to_matrix: return {"m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13", "m20", "m21", "m22", "m23"};
        default: return {"x", "y", "z", "w"};
    }
}
FileFormat format_of(const std::string& path, const char* option) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".csv") return FileFormat::csv;
    if (ext == ".f32") return FileFormat::f32;
    throw UsageError(std::string(option) + " " + path + ": the file must end in .csv or .f32");
}

namespace {

// The values of one element, in input_columns order, into `in` at element i.
void store_element(GpuOp op, const float* v, std::size_t i, Inputs& in) {
    in.a[i] = glm::quat(v[3], v[0], v[1], v[2]);  // glm::quat(w, x, y, z)
    if (op == GpuOp::interpolate || op == GpuOp::compose) in.b[i] = glm::quat(v[7], v[4], v[5], v[6]);
    if (op == GpuOp::interpolate) in.t[i] = v[8];
    if (op == GpuOp::rotate) in.p[i] = glm::vec3(v[4], v[5], v[6]);
}
void size_inputs(GpuOp op, std::size_t n, Inputs& in) {
    in.a.resize(n);
    if (op == GpuOp::interpolate || op == GpuOp::compose) in.b.resize(n);
    if (op == GpuOp::interpolate) in.t.resize(n);
    if (op == GpuOp::rotate) in.p.resize(n);
}

// Raw little-endian floats, `k` an element.
Inputs read_f32(const std::string& path, std::ifstream& f, GpuOp op, const std::vector<std::string>& columns) {
    const std::size_t k = columns.size();
    Inputs in;
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes.size() % (4 * k))
        throw UsageError("--input " + path + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of " +
                         std::to_string(k) + "-float elements (" + csv::joined(columns) + ", " + std::to_string(4 * k) +
                         " bytes each)");
    const std::size_t n = bytes.size() / (4 * k);
    size_inputs(op, n, in);
    std::vector<float> v(k);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t c = 0; c < k; ++c) {
            std::uint32_t w = 0;
            for (int b = 3; b >= 0; --b) w = (w << 8) | static_cast<unsigned char>(bytes[4 * (i * k + c) + std::size_t(b)]);
            std::memcpy(&v[c], &w, 4);  // little-endian on any host
        }
        store_element(op, v.data(), i, in);
    }
    return in;
}

// A header naming `columns`, then one row of them per element.
Inputs read_csv(const std::string& path, std::ifstream& f, GpuOp op, const std::vector<std::string>& columns) {
    const std::size_t k = columns.size();
    Inputs in;
    std::string header;
    if (!csv::read_header(f, header))
        throw UsageError("--input " + path + ": empty file (a CSV needs the header " + csv::joined(columns) + ")");
    if (csv::split_row(header) != columns)
        throw UsageError("--input " + path + ": line 1 must be the header '" + csv::joined(columns) + "' for --op " +
                         std::string(gpu_op_name(op)) + ", got '" + header.substr(0, 80) + "'");
    std::vector<std::vector<float>> rows;
    csv::for_each_row(f, [&](std::size_t line_no, const std::vector<std::string>& cells) {
        const std::string where = "--input " + path + ": row " + std::to_string(rows.size() + 1) + " (line " +
                                  std::to_string(line_no) + ")";
        if (cells.size() != k)
            throw UsageError(where + " has " + std::to_string(cells.size()) + " values, --op " +
                             std::string(gpu_op_name(op)) + " needs " + std::to_string(k) + " (" + csv::joined(columns) + ")");
        std::vector<float> v(k);
        for (std::size_t c = 0; c < k; ++c) {
            const std::string& cell = cells[c];
            double d = 0;
            if (!csv::parse_cell(cell, d))
                throw UsageError(where + ", column " + columns[c] + ": '" + cell.substr(0, 40) + "' is not a number");
            v[c] = static_cast<float>(d);
        }
        rows.push_back(std::move(v));
    });
    size_inputs(op, rows.size(), in);
    for (std::size_t i = 0; i < rows.size(); ++i) store_element(op, rows[i].data(), i, in);
    return in;
}

// An element the engine would not compute (the engine's own test, quatvk::input_status): a
// quaternion that is zero or not finite, or a t, point or translation that is not finite.
bool usable_element(GpuOp op, const Inputs& in, std::size_t i) {
    const bool two_quats = op == GpuOp::interpolate || op == GpuOp::compose;
    const bool vector = (op == GpuOp::rotate || op == GpuOp::to_matrix) && i < in.p.size();  // to-matrix: maybe none
    return input_status(in.a[i]) == InputStatus::ok && (!two_quats || input_status(in.b[i]) == InputStatus::ok) &&
           (op != GpuOp::interpolate || input_status(glm::vec4(in.t[i])) == InputStatus::ok) &&
           (!vector || input_status(glm::vec4(in.p[i], 0.0f)) == InputStatus::ok);
}

}  // namespace

Inputs read_inputs(const std::string& path, GpuOp op) {
    const std::vector<std::string> columns = input_columns(op);
    std::ifstream f(path, std::ios::binary);
    if (!f) throw UsageError("--input " + path + ": cannot open the file");
    if (format_of(path, "--input") == FileFormat::f32) return read_f32(path, f, op, columns);
    return read_csv(path, f, op, columns);
}

void refuse_invalid(const std::string& path, GpuOp op, const Inputs& in) {
    std::size_t count = 0, first = 0;
    for (std::size_t i = 0; i < in.a.size(); ++i)
        if (!usable_element(op, in, i)) first = count++ == 0 ? i : first;
    if (count == 0) return;
    const bool rows = format_of(path, "--input") == FileFormat::csv;
    throw UsageError("--input " + path + ": " + std::to_string(count) + " invalid element" + (count > 1 ? "s" : "") +
                     " (a zero, NaN or infinite quaternion, t, point or translation), the first at " +
                     (rows ? "row " + std::to_string(first + 1) : "element " + std::to_string(first) + " (0-based)"));
}

// Writes the results as CSV (header output_columns, shortest round-trip floats) or .f32.
void write_outputs(const std::string& path, GpuOp op, const Outputs& o, std::size_t n) {
    const FileFormat format = format_of(path, "--output");
    std::vector<float> v;
    v.reserve(n * output_columns(op).size());
    for (std::size_t i = 0; i < n; ++i) {
        if (op == GpuOp::rotate) {
            v.insert(v.end(), {o.p[i].x, o.p[i].y, o.p[i].z});
        } else if (op == GpuOp::to_matrix) {
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c) v.push_back(o.m[i].rows[r][c]);
        } else {
            v.insert(v.end(), {o.q[i].x, o.q[i].y, o.q[i].z, o.q[i].w});
        }
    }
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (format == FileFormat::f32) {
        for (float x : v) {
            std::uint32_t w = 0;
            std::memcpy(&w, &x, 4);
            const char b[4] = {char(w & 0xff), char((w >> 8) & 0xff), char((w >> 16) & 0xff), char(w >> 24)};
            f.write(b, 4);
        }
    } else {
        const std::size_t k = output_columns(op).size();
        f << csv::joined(output_columns(op)) << "\n";
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t c = 0; c < k; ++c) f << format_float(v[i * k + c]) << (c + 1 < k ? "," : "\n");
    }
    f.close();
    if (!f) throw UsageError("--output " + path + ": cannot write the file");
}

}  // namespace quatvk::tools
