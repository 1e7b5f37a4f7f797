// What `quatvk` with no arguments runs: the main job on its built-in default.
#include "tools/commands.hpp"

namespace quatvk::tools {

int run_tour();  // cmd_math.cpp: the examples of the lecture notes, computed

int run_default_job() { return run_tour(); }

}  // namespace quatvk::tools
