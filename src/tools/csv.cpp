// CSV as the CLI reads and writes it (csv.hpp).
#include "tools/csv.hpp"

#include "tools/commands.hpp"

#include <charconv>
#include <fstream>
#include <iostream>

namespace quatvk::tools {

void write_csv(const std::string& out, const std::string& text) {
    if (out == "-") {
        std::cout << text << std::flush;
        return;
    }
    std::ofstream f(out, std::ios::binary | std::ios::trunc);
    if (!f) throw UsageError("--csv " + out + ": cannot open for writing");
    f << text;
    f.close();
    if (!f) throw UsageError("--csv " + out + ": write failed");
}

namespace csv {

std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
    std::size_t i = 0;
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    return s.substr(i);
}

std::vector<std::string> split_row(const std::string& line) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        out.push_back(trimmed(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) return out;
        start = comma + 1;
    }
}

std::string joined(const std::vector<std::string>& cells) {
    std::string out;
    for (const std::string& c : cells) out += (out.empty() ? "" : ",") + c;
    return out;
}

bool parse_cell(const std::string& cell, double& value) {
    const char* first = cell.data() + (!cell.empty() && cell[0] == '+' ? 1 : 0);
    auto [ptr, ec] = std::from_chars(first, cell.data() + cell.size(), value);
    return !cell.empty() && ec == std::errc() && ptr == cell.data() + cell.size();
}

bool read_header(std::istream& in, std::string& header) {
    if (!std::getline(in, header)) return false;
    header = trimmed(header);
    return true;
}

void for_each_row(std::istream& in, const std::function<void(std::size_t line, const std::vector<std::string>& cells)>& row) {
    std::string line;
    std::size_t line_no = 1;
    while (std::getline(in, line)) {
        ++line_no;
        line = trimmed(line);
        if (line.empty()) continue;
        row(line_no, split_row(line));
    }
}

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : text) {
        if (c == ',') {
            parts.push_back(cur);
            cur.clear();
        } else if (c != ' ') {
            cur += c;
        }
    }
    parts.push_back(cur);
    return parts;
}

}  // namespace csv

}  // namespace quatvk::tools
