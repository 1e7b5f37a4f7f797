// The CLI's text in and out: numbers parsed from arguments, floats printed back. Apart from main.cpp so the fuzz harness of number parsing (tests/fuzz) links it.
#include "tools/commands.hpp"
#include "tools/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace quatvk::tools {

std::vector<double> parse_numbers(const std::vector<std::string>& args) {
    std::vector<double> out;
    out.reserve(args.size());
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& s = args[i];
        double v = 0;
        const char* first = s.data();
        const char* last = s.data() + s.size();
        if (!s.empty() && *first == '+') ++first;
        auto [ptr, ec] = std::from_chars(first, last, v);
        if (s.empty() || ec != std::errc() || ptr != last)
            throw UsageError("argument " + std::to_string(i + 1) + " '" + s + "' is not a number");
        if (std::isnan(v)) throw UsageError("argument " + std::to_string(i + 1) + " is NaN");
        if (std::isinf(v)) throw UsageError("argument " + std::to_string(i + 1) + " is infinite");
        out.push_back(v);
    }
    return out;
}

void expect_count(const std::vector<double>& numbers, std::size_t expected, const std::string& what) {
    if (numbers.size() != expected)
        throw UsageError(what + " needs " + std::to_string(expected) + " numbers, got " +
                         std::to_string(numbers.size()));
}

std::string format_float(double value) {
    // Shortest decimal text that parses back to the same float.
    float f = static_cast<float>(value);
    if (f == 0.0f) f = 0.0f;  // print -0 as 0
    char buf[64];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, f);
    (void)ec;
    return std::string(buf, ptr);
}

std::vector<float> parse_time_list(const std::string& text, const char* option) {
    std::vector<float> out;
    try {
        for (double v : parse_numbers(csv::split_list(text))) out.push_back(static_cast<float>(v));
    } catch (const UsageError& e) {
        throw UsageError(std::string(option) + ": " + e.what());
    }
    return out;
}

}  // namespace quatvk::tools
