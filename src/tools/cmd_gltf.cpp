#include "tools/commands.hpp"

namespace quatvk::tools {

void add_gltf_commands(CLI::App& /*app*/, Action& /*action*/) {}

}  // namespace quatvk::tools
