// What `quatvk` with no arguments runs: the main job on its built-in default, i.e.
// `quatvk crowd --verify` (a crowd sampled and posed on the GPU, checked against the CPU).
#include "tools/commands.hpp"

namespace quatvk::tools {

int run_crowd_default();  // cmd_crowd.cpp

int run_default_job() { return run_crowd_default(); }

}  // namespace quatvk::tools
