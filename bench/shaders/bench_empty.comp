#version 450
// One workgroup that does nothing: a compute dispatch's floor on the driver (quatvk bench: the
// fixed cost of a call beside an empty submit, which wakes no compute worker).
layout(local_size_x = 1) in;
layout(std430, binding = 0) writeonly buffer Unused { uint unused[]; };
void main() {}
