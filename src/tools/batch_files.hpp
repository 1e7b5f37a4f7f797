// `batch --input/--output`: the user's own data as CSV (tools/csv.hpp: a header naming the
// columns, one row per element) or .f32 (raw little-endian floats in the same column order).
#pragma once

#include "tools/batch_check.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace quatvk::tools {

// Columns of one element, in file order (CSV header and .f32 layout alike).
std::vector<std::string> input_columns(GpuOp op);
std::vector<std::string> output_columns(GpuOp op);

enum class FileFormat { csv, f32 };
// By the file's extension; UsageError naming `option` unless .csv or .f32.
FileFormat format_of(const std::string& path, const char* option);

// Reads the batch from a CSV or .f32 file. Every refusal names the file and the row (1-based,
// after the header), column or size. Blank lines are skipped.
Inputs read_inputs(const std::string& path, GpuOp op);
// UsageError counting the elements the engine would not compute (quatvk::input_status), the first named.
void refuse_invalid(const std::string& path, GpuOp op, const Inputs& in);
// Writes the results as CSV (header output_columns, shortest round-trip floats) or .f32.
void write_outputs(const std::string& path, GpuOp op, const Outputs& o, std::size_t n);

}  // namespace quatvk::tools
