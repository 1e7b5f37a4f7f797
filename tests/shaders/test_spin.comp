#version 450
// A host's long-running compute pass in the fault tests: every invocation spins until the host
// writes a non-zero `release` (coherent, re-read every iteration). llvmpipe ends any loop after
// 65,535 iterations, so the length comes from the dispatch's size (65535 × 2 groups of 64:
// about 4 minutes on lavapipe with 2 cores), which also bounds it: a failing test cannot hang
// the machine. Invocations that saw the release count themselves in `released`.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) coherent volatile buffer Flag { uint release; uint released; } flag;
void main() {
    uint i = 0u;
    while (i < 65535u && flag.release == 0u) ++i;
    if (flag.release != 0u) atomicAdd(flag.released, 1u);
}
