// CSV as the CLI reads and writes it: comma-separated cells trimmed of blanks, one row a line —
// the files of `batch --input/--output` (batch_files.cpp), the --csv output of `sample` and
// `skin`, and comma lists in options (--times 0,0.5,1). The commands build their rows; write_csv
// writes them in one piece.
#pragma once

#include <cstddef>
#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace quatvk::tools {

// Writes `text` to --csv OUT ("-": stdout) in one piece, so a failed command leaves no partial
// file; UsageError when it cannot be opened or written.
void write_csv(const std::string& out, const std::string& text);

namespace csv {

// `s` without the blanks (spaces, tabs; and a CR at the end) around it.
std::string trimmed(std::string s);
// The cells of one line, split at every comma, each trimmed ("a, b,,c" → a, b, "", c).
std::vector<std::string> split_row(const std::string& line);
// Cells joined by commas: a header line (without its newline).
std::string joined(const std::vector<std::string>& cells);
// A cell as a finite or infinite double ("+1", "-2.5e3", "inf", "nan"; from_chars' syntax);
// false when the whole cell is not a number.
bool parse_cell(const std::string& cell, double& value);

// Reading a file: its first line, trimmed (false for an empty stream); then each non-blank line
// after it, trimmed and split, with its 1-based line number (the header is line 1), as it is read.
bool read_header(std::istream& in, std::string& header);
void for_each_row(std::istream& in, const std::function<void(std::size_t line, const std::vector<std::string>& cells)>& row);

// A comma list of an option ("0, 0.5,1" → "0", "0.5", "1"; spaces dropped, empty items kept).
std::vector<std::string> split_list(const std::string& text);

}  // namespace csv

}  // namespace quatvk::tools
