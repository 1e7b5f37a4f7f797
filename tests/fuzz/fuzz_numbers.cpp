// libFuzzer harness: the CLI's number and rotation parsing (src/tools/text.cpp, rotation_io.cpp) on
// arbitrary text, as typed after `quatvk convert --` or given to --from / --to, and the message
// policy: a refusal is a UsageError (or quatvk::Error) whose printable_line() text is one line of
// printable UTF-8 of at most ~400 characters.
#include "tools/commands.hpp"

#include <cstring>
#include <string>

namespace {

void check_message(const std::string& what) {
    const std::string line = quatvk::printable_line(what);
    if (line.find('\n') != std::string::npos || line.size() > 420) __builtin_trap();
    for (unsigned char c : line)
        if (c < 0x20 || c == 0x7f) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quatvk::tools;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        (void)parse_numbers({text});
    } catch (const UsageError& e) {
        check_message(e.what());
    }
    for (double unit : {1.0, 0.017453292519943295}) {
        try {
            (void)parse_rotation_argument(text, unit, "--from");
        } catch (const UsageError& e) {
            check_message(e.what());
        } catch (const quatvk::Error& e) {
            check_message(e.what());
        }
    }
    return 0;
}
