// Runs the built quatvk CLI (QUATVK_CLI_PATH) as a process and captures stdout, stderr and the
// exit code, for the CLI tests of every part. Header-only; POSIX (std::system + temp files).
//
//   const quatvk::clitest::CliRun r = quatvk::clitest::run_cli({"convert", "--from", "quat", ...});
//   CHECK(r.exit_code == 0); CHECK(r.out == "...\n"); CHECK(r.err.empty());
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quatvk::clitest {

struct CliRun {
    int exit_code = -1;  // -1 when the process did not exit normally (killed by a signal)
    std::string out, err;
    // Lines of stderr, without the final newline (the error policy wants exactly one).
    std::size_t err_lines() const {
        std::size_t n = 0;
        for (char c : err) n += c == '\n';
        return n;
    }
};

inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// Runs `QUATVK_CLI_PATH args...` with stdin from /dev/null and optional extra environment
// assignments (e.g. {"QUATVK_DEVICE=cpu"}), each argument shell-quoted.
inline CliRun run_cli(const std::vector<std::string>& args, const std::vector<std::string>& env = {},
                      const std::string& program = QUATVK_CLI_PATH) {
    static int counter = 0;
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    const std::string stem = "quatvk_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    const std::filesystem::path out = dir / (stem + ".out"), err = dir / (stem + ".err");
    // Appended piece by piece: `"literal" + std::string` trips GCC 12's false -Wrestrict.
    std::string cmd;
    for (const std::string& e : env) {
        cmd += "export ";
        cmd += shell_quote(e);  // a quoted NAME=value is still an assignment for export
        cmd += "; ";
    }
    cmd += shell_quote(program);
    for (const std::string& a : args) {
        cmd += ' ';
        cmd += shell_quote(a);
    }
    cmd += " </dev/null >";
    cmd += shell_quote(out.string());
    cmd += " 2>";
    cmd += shell_quote(err.string());
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    r.out = read_file(out);
    r.err = read_file(err);
    std::error_code ec;
    std::filesystem::remove(out, ec);
    std::filesystem::remove(err, ec);
    return r;
}

// Splits on whitespace and parses every token as a number (for comparing printed results).
inline std::vector<double> numbers_of(const std::string& text) {
    std::vector<double> v;
    std::istringstream in(text);
    std::string tok;
    while (in >> tok) v.push_back(std::strtod(tok.c_str(), nullptr));
    return v;
}

}  // namespace quatvk::clitest
