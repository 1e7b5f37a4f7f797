// What a compute shader's SPIR-V declares of its interface, read from the module itself: which
// bindings of set 0 it declares and uses and of what kind, their block names, and its
// push-constant block's size. A pipeline's descriptor-set layout and push range come from here, and a dispatch is
// checked against it, so binding counts and kinds are written once: in the shader.
// Internal header.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace quatvk::gpu {

struct ShaderInterface {
    static constexpr std::uint32_t kMaxBindings = 32;
    std::uint32_t declared = 0;        // bit i: binding i is declared
    std::uint32_t bindings = 0;        // bit i: binding i is statically used (what must be bound)
    std::uint32_t texel_bindings = 0;  // bit i: used binding i is a uniform texel buffer (else a storage buffer)
    std::uint32_t push_constant_bytes = 0;
    std::array<std::string, kMaxBindings> names;  // the block's (or texel buffer's) name, for messages
};

// Throws quatvk::Error for a module that is not SPIR-V, a descriptor set other than 0, a binding
// ≥ kMaxBindings or of a kind quatvk does not bind (images, samplers, uniform blocks).
ShaderInterface reflect(std::span<const std::uint32_t> spirv, const char* shader);

}  // namespace quatvk::gpu
