// The documents cannot drift from the code:
// - every C++ block of README.md and docs/ is a marked region of an examples/*.cpp program (which
//   the build compiles and ctest runs), byte for byte;
// - every command in a ```sh block of README.md and docs/ that starts with `build/quatvk` or
//   `quatvk` (or `xvfb-run -a build/quatvk`) runs, as a process, and exits as the text says: 0,
//   or the N of a trailing `# exit N`.
// Commands run from a scratch copy of the tree (docs/ and bench/ copied, the rest linked), so
// what they write never lands in the sources. Where a command needs what this machine lacks
// (../shared, a display, a Vulkan device) it is listed as not run here.
#include "tools/run_cli.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using quatvk::clitest::read_file;

const fs::path kSource = QUATVK_SOURCE_DIR;

std::vector<fs::path> documents() {
    std::vector<fs::path> files{kSource / "README.md"};
    if (fs::exists(kSource / "docs"))
        for (const auto& e : fs::recursive_directory_iterator(kSource / "docs"))
            if (e.is_regular_file() && e.path().extension() == ".md") files.push_back(e.path());
    std::sort(files.begin() + 1, files.end());
    return files;
}

struct Block {
    std::string info;      // the fence's info string: sh, cpp, text, ...
    std::string body;      // the lines between the fences, each with its '\n'
    std::string marker;    // the `<!-- example: PATH -->` line just before the fence, if any
    std::size_t line = 0;  // 1-based line of the opening fence
};

std::vector<Block> fenced_blocks(const std::string& text) {
    std::vector<Block> blocks;
    std::istringstream in(text);
    std::string line, previous;
    std::size_t n = 0;
    Block* open = nullptr;
    while (std::getline(in, line)) {
        ++n;
        if (line.rfind("```", 0) == 0) {
            if (open) {
                open = nullptr;
            } else {
                blocks.push_back({line.substr(3), "", "", n});
                const std::smatch m = [&] {
                    std::smatch s;
                    std::regex_match(previous, s, std::regex(R"(<!-- example: (\S+) -->)"));
                    return s;
                }();
                if (!m.empty()) blocks.back().marker = m[1].str();
                open = &blocks.back();
            }
        } else if (open) {
            open->body += line + "\n";
        }
        if (!line.empty()) previous = line;
    }
    return blocks;
}

// The lines between `// [readme]` and `// [/readme]` of an example program.
std::string readme_region(const fs::path& file) {
    std::istringstream in(read_file(file));
    std::string line, region;
    bool inside = false, found = false;
    while (std::getline(in, line)) {
        if (line == "// [readme]") {
            inside = found = true;
        } else if (line == "// [/readme]") {
            inside = false;
        } else if (inside) {
            region += line + "\n";
        }
    }
    return found ? region : std::string("(no // [readme] region in ") + file.string() + ")\n";
}

struct Command {
    std::string text;  // as shown (continuations joined)
    int exit_code = 0;
    std::size_t line = 0;
};

// Commands of one ```sh block: `\`-continued lines joined, a leading "$ " dropped.
std::vector<Command> commands_of(const Block& b) {
    std::vector<Command> out;
    std::istringstream in(b.body);
    std::string line, joined;
    std::size_t n = b.line, first = 0;
    while (std::getline(in, line)) {
        ++n;
        if (joined.empty()) first = n;
        if (!line.empty() && line.back() == '\\') {
            joined += line.substr(0, line.size() - 1);
            continue;
        }
        joined += line;
        std::string c = joined;
        joined.clear();
        if (c.rfind("$ ", 0) == 0) c = c.substr(2);
        static const std::regex quatvk_command(R"(^(xvfb-run -a )?(build/)?quatvk( .*)?$)");
        if (!std::regex_match(c, quatvk_command)) continue;
        Command cmd{c, 0, first};
        std::smatch m;
        if (std::regex_search(c, m, std::regex(R"(\s#\s*exit (\d+)\b.*$)"))) {
            cmd.exit_code = std::stoi(m[1].str());
            cmd.text = c.substr(0, std::size_t(m.position(0)));
        }
        out.push_back(cmd);
    }
    return out;
}

// The scratch tree: <scratch>/root looks like the source tree (entries linked, docs/ and bench/
// copied), with build/quatvk the program under test, and <scratch>/shared the real ../shared.
fs::path make_scratch_root() {
    const fs::path scratch = fs::temp_directory_path() / ("quatvk_docs_" + std::to_string(::getpid()));
    fs::remove_all(scratch);
    const fs::path root = scratch / "root";
    fs::create_directories(root / "build");
    for (const auto& e : fs::directory_iterator(kSource)) {
        const std::string name = e.path().filename().string();
        if (name == ".git" || name.rfind("build", 0) == 0) continue;
        if (name == "docs" || name == "bench") fs::copy(e.path(), root / name, fs::copy_options::recursive);
        else fs::create_directory_symlink(e.path(), root / name);
    }
    fs::create_symlink(QUATVK_CLI_PATH, root / "build" / "quatvk");
    if (fs::exists(kSource / ".." / "shared")) fs::create_directory_symlink(fs::canonical(kSource / ".." / "shared"), scratch / "shared");
    return root;
}

bool has_program(const std::string& name) {
    return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}
}  // namespace

TEST_CASE("docs: every C++ block in the README and docs is the marked region of an examples/ program, byte for byte", "[docs]") {
    int examples = 0;
    for (const fs::path& doc : documents()) {
        for (const Block& b : fenced_blocks(read_file(doc))) {
            if (b.info != "cpp" && b.info != "c++") continue;
            INFO(doc.string() << ":" << b.line);
            REQUIRE_FALSE(b.marker.empty());  // a C++ block must say which example it shows
            const fs::path file = kSource / b.marker;
            REQUIRE(fs::exists(file));
            // On a difference: copy the lines between // [readme] and // [/readme] of the file into the block.
            CHECK(b.body == readme_region(file));
            ++examples;
        }
    }
    CHECK(examples >= 4);  // the README's batch, crowd, frames in flight, GPU-driven input
}

namespace {

// Runs the commands of the documents that `pick` selects; see the file's comment.
void run_document_commands(bool (*pick)(const fs::path&)) {
    const fs::path root = make_scratch_root();
    const bool shared = fs::exists(root / ".." / "shared");
    const bool xvfb = has_program("xvfb-run");
#ifdef QUATVK_TEST_HAVE_ASSIMP  // the CLI reads FBX, BVH, ... (QUATVK_ASSIMP)
    const bool assimp_models = fs::exists("/usr/share/assimp/models");
#else
    const bool assimp_models = false;
#endif
    int ran = 0;
    std::vector<std::string> not_run;
    for (const fs::path& doc : documents()) {
        if (!pick(doc)) continue;
        for (const Block& b : fenced_blocks(read_file(doc))) {
            if (b.info != "sh" && b.info != "bash" && b.info != "shell") continue;
            for (const Command& c : commands_of(b)) {
                const std::string where = fs::relative(doc, kSource).string() + ":" + std::to_string(c.line);
                INFO(where << ": " << c.text);
                // A window that stays open until closed would hang the test: show it as ```text.
                if (c.text.find(" view") != std::string::npos) REQUIRE(c.text.find("--frames") != std::string::npos);
                if (c.text.find("../shared") != std::string::npos && !shared) {
                    not_run.push_back(where + " (no ../shared)");
                    continue;
                }
                if (c.text.find("/usr/share/assimp/") != std::string::npos && !assimp_models) {
                    not_run.push_back(where + " (no assimp importer, or no assimp-testmodels)");
                    continue;
                }
                if (c.text.rfind("xvfb-run", 0) == 0 && !xvfb) {
                    not_run.push_back(where + " (no xvfb-run)");
                    continue;
                }
                std::string shell = "cd " + quatvk::clitest::shell_quote(root.string()) + " && PATH=" +
                                    quatvk::clitest::shell_quote((root / "build").string()) + ":\"$PATH\" timeout 300 sh -c " +
                                    quatvk::clitest::shell_quote(c.text);
                const quatvk::clitest::CliRun r = quatvk::clitest::run_cli({"-c", shell}, {"QUATVK_VALIDATION=1"}, "/bin/sh");
                INFO("exit " << r.exit_code << "\nstdout: " << r.out.substr(0, 2000) << "\nstderr: " << r.err.substr(0, 2000));
                if (r.exit_code == 2 && r.err.find("no Vulkan") != std::string::npos && c.exit_code != 2) {
                    not_run.push_back(where + " (no Vulkan device)");
                    continue;
                }
                CHECK(r.exit_code == c.exit_code);
                CHECK(r.err.find("quatvk: vulkan ") == std::string::npos);  // no validation message
                ++ran;
            }
        }
    }
    fs::remove_all(root.parent_path());
    for (const std::string& n : not_run) WARN("not run here: " << n);
    if (ran == 0) WARN("skipped: no command of these documents could run here");
    CHECK(ran + int(not_run.size()) >= 3);
}

bool is_cli_reference(const fs::path& doc) { return doc == kSource / "docs" / "cli.md"; }

}  // namespace

// Two cases, so that each stays well inside ctest's time limit: the command-line reference has
// most of the commands (a quick bench and verify runs among them).
TEST_CASE("docs: every quatvk command in a sh block of docs/cli.md runs and exits as the text says", "[docs]") {
    run_document_commands(is_cli_reference);
}

TEST_CASE("docs: every quatvk command in a sh block of the README and the other docs runs and exits as the text says", "[docs]") {
    run_document_commands([](const fs::path& doc) { return !is_cli_reference(doc); });
}

TEST_CASE("docs: every relative link and picture in the README and docs points to a file of the repository", "[docs]") {
    int links = 0;
    // [text](target) and <img src="target">; web addresses and in-page anchors are not files.
    static const std::regex link(R"re(\]\(([^)\s]+)\)|<img src="([^"]+)")re");
    for (const fs::path& doc : documents()) {
        const std::string text = read_file(doc);
        for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
            std::string target = (*it)[1].matched ? (*it)[1].str() : (*it)[2].str();
            if (target.find("://") != std::string::npos || target.rfind('#', 0) == 0) continue;
            target = target.substr(0, target.find('#'));
            INFO(fs::relative(doc, kSource).string() << " links to " << target);
            CHECK(fs::exists(doc.parent_path() / target));
            ++links;
        }
    }
    CHECK(links >= 20);
}
