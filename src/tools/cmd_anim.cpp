#include "tools/commands.hpp"

namespace quatvk::tools {

void add_anim_commands(CLI::App& /*app*/, Action& /*action*/) {}

}  // namespace quatvk::tools
