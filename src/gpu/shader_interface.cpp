// SPIR-V reflection of a compute shader's bindings and push constants (shader_interface.hpp): one
// pass over the module's instructions (SPIR-V 1.0–1.6 §2.3 physical layout), keeping the
// decorations, names and types it needs.
#include "gpu/shader_interface.hpp"

#include <quatvk/rotation.hpp>  // quatvk::Error

#include <algorithm>
#include <map>
#include <vector>

namespace quatvk::gpu {

namespace {

// Opcodes, decorations and storage classes used here (SPIR-V specification, §3).
enum : std::uint32_t {
    kOpName = 5, kOpTypeInt = 21, kOpTypeFloat = 22, kOpTypeVector = 23, kOpTypeMatrix = 24, kOpTypeImage = 25, kOpTypeSampledImage = 27,
    kOpTypeArray = 28, kOpTypeStruct = 30, kOpTypePointer = 32, kOpConstant = 43, kOpSpecConstant = 50,
    kOpVariable = 59, kOpFunctionCall = 57, kOpLoad = 61, kOpStore = 62, kOpCopyMemory = 63, kOpAccessChain = 65,
    kOpInBoundsAccessChain = 66, kOpPtrAccessChain = 67, kOpArrayLength = 68, kOpAtomicLoad = 227,
    kOpAtomicStore = 228, kOpAtomicXor = 242,
    kOpDecorate = 71, kOpMemberDecorate = 72,
    kDecorationArrayStride = 6, kDecorationBinding = 33, kDecorationDescriptorSet = 34,
    kDecorationOffset = 35,
    kStorageUniformConstant = 0, kStoragePushConstant = 9, kStorageStorageBuffer = 12,
    kDimBuffer = 5
};

struct Type {
    std::uint32_t op = 0;
    std::vector<std::uint32_t> operands;  // the instruction's words after its result id
};

struct Module {
    std::map<std::uint32_t, Type> types;
    std::map<std::uint32_t, std::uint32_t> constants;  // 32-bit OpConstant values
    std::map<std::uint32_t, std::string> names;
    std::map<std::uint32_t, std::uint32_t> binding, set, array_stride;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> member_offset;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> variables;  // (pointer type, id), interface ones
    // Ids the functions take as pointers (loads, stores, access chains, atomics, call arguments):
    // a descriptor among them is statically used, which is what Vulkan requires to be bound.
    std::vector<std::uint32_t> pointers_used;
    bool used(std::uint32_t id) const { return std::find(pointers_used.begin(), pointers_used.end(), id) != pointers_used.end(); }

    // Bytes of a push-constant member of type `id` as laid out by its decorations.
    std::uint32_t size_of(std::uint32_t id, const char* shader) const {
        const auto it = types.find(id);
        if (it == types.end()) throw Error(std::string("shader ") + shader + ": push constant of an unknown type");
        const Type& t = it->second;
        switch (t.op) {
        case kOpTypeInt:
        case kOpTypeFloat: return t.operands.at(0) / 8;
        case kOpTypeVector:
        case kOpTypeMatrix: return t.operands.at(1) * size_of(t.operands.at(0), shader);
        case kOpTypeArray: {
            const auto stride = array_stride.find(id);
            const std::uint32_t each = stride != array_stride.end() ? stride->second : size_of(t.operands.at(0), shader);
            const auto length = constants.find(t.operands.at(1));
            if (length == constants.end()) throw Error(std::string("shader ") + shader + ": push array of unknown length");
            return length->second * each;
        }
        case kOpTypeStruct: {
            std::uint32_t end = 0;
            for (std::uint32_t m = 0; m < t.operands.size(); ++m) {
                const auto off = member_offset.find({id, m});
                const std::uint32_t offset = off != member_offset.end() ? off->second : end;
                end = std::max(end, offset + size_of(t.operands[m], shader));
            }
            return end;
        }
        default: throw Error(std::string("shader ") + shader + ": push constant of a type quatvk does not lay out");
        }
    }
};

Module parse(std::span<const std::uint32_t> code, const char* shader) {
    if (code.size() < 5 || code[0] != 0x07230203u) throw Error(std::string("shader ") + shader + ": not SPIR-V");
    Module m;
    for (std::size_t at = 5; at < code.size();) {
        const std::uint32_t op = code[at] & 0xFFFFu, count = code[at] >> 16;
        if (count == 0 || at + count > code.size())
            throw Error(std::string("shader ") + shader + ": truncated SPIR-V instruction");
        const std::span<const std::uint32_t> w = code.subspan(at + 1, count - 1);
        switch (op) {
        case kOpName: m.names[w[0]] = reinterpret_cast<const char*>(w.data() + 1); break;
        case kOpDecorate:
            if (w.size() >= 3 && w[1] == kDecorationBinding) m.binding[w[0]] = w[2];
            if (w.size() >= 3 && w[1] == kDecorationDescriptorSet) m.set[w[0]] = w[2];
            if (w.size() >= 3 && w[1] == kDecorationArrayStride) m.array_stride[w[0]] = w[2];
            break;
        case kOpMemberDecorate:
            if (w.size() >= 4 && w[2] == kDecorationOffset) m.member_offset[{w[0], w[1]}] = w[3];
            break;
        case kOpConstant:
        case kOpSpecConstant:  // an array length: its default (quatvk's push blocks have none)
            if (w.size() >= 3) m.constants[w[1]] = w[2];
            break;
        case kOpVariable: m.variables.emplace_back(w[0], w[1]); break;
        case kOpLoad: case kOpAccessChain: case kOpInBoundsAccessChain: case kOpPtrAccessChain: case kOpArrayLength:
            if (w.size() >= 3) m.pointers_used.push_back(w[2]);
            break;
        case kOpStore: m.pointers_used.push_back(w[0]); break;
        case kOpCopyMemory: m.pointers_used.insert(m.pointers_used.end(), w.begin(), w.begin() + 2); break;
        case kOpFunctionCall:
            if (w.size() > 3) m.pointers_used.insert(m.pointers_used.end(), w.begin() + 3, w.end());
            break;
        case kOpTypeInt: case kOpTypeFloat: case kOpTypeVector: case kOpTypeMatrix: case kOpTypeImage:
        case kOpTypeSampledImage: case kOpTypeArray: case kOpTypeStruct: case kOpTypePointer:
            m.types[w[0]] = Type{op, std::vector<std::uint32_t>(w.begin() + 1, w.end())};
            break;
        default:
            if (op >= kOpAtomicLoad && op <= kOpAtomicXor && w.size() >= 3)
                m.pointers_used.push_back(op == kOpAtomicStore ? w[0] : w[2]);
            break;
        }
        at += count;
    }
    return m;
}

}  // namespace

ShaderInterface reflect(std::span<const std::uint32_t> code, const char* shader) {
    const Module m = parse(code, shader);
    ShaderInterface out;
    for (const auto& [pointer_type, id] : m.variables) {
        const auto p = m.types.find(pointer_type);
        if (p == m.types.end() || p->second.op != kOpTypePointer) continue;
        const std::uint32_t storage = p->second.operands.at(0), pointee = p->second.operands.at(1);
        if (storage == kStoragePushConstant) {
            out.push_constant_bytes = m.size_of(pointee, shader);
            continue;
        }
        const auto b = m.binding.find(id);
        if (b == m.binding.end()) continue;  // not a descriptor (inputs, workgroup memory)
        const std::string where = std::string("shader ") + shader + ": binding " + std::to_string(b->second);
        if (const auto s = m.set.find(id); s != m.set.end() && s->second != 0)
            throw Error(where + " is in descriptor set " + std::to_string(s->second) + " (quatvk binds set 0 only)");
        if (b->second >= ShaderInterface::kMaxBindings) throw Error(where + " is past the 32 bindings quatvk binds");
        const auto pt = m.types.find(pointee);
        if (pt == m.types.end()) throw Error(where + " has a type quatvk does not read");
        const Type* t = &pt->second;
        if (t->op == kOpTypeSampledImage) {  // GLSL's samplerBuffer: the image inside
            const auto image = m.types.find(t->operands.at(0));
            if (image == m.types.end()) throw Error(where + " has a type quatvk does not read");
            t = &image->second;
        }
        bool texel = false;
        if (storage == kStorageUniformConstant && t->op == kOpTypeImage && t->operands.at(1) == kDimBuffer &&
            t->operands.at(5) == 1)
            texel = true;  // a uniform texel buffer (sampled image of dimension Buffer)
        else if (storage != kStorageStorageBuffer)
            throw Error(where + " is neither a storage buffer nor a uniform texel buffer");
        const std::uint32_t bit = 1u << b->second;
        out.declared |= bit;
        // A declaration the code never touches (the storage-buffer twin of a texel read, a
        // binding one variant does not read) is not part of the layout.
        if (!m.used(id)) continue;
        // Two used declarations of one binding (views of one buffer as 32- and 64-bit words)
        // are one binding, of one kind.
        if ((out.bindings & bit) && ((out.texel_bindings & bit) != 0) != texel)
            throw Error(where + " is used as a storage buffer and as a texel buffer");
        if (out.bindings & bit) continue;
        out.bindings |= bit;
        if (texel) out.texel_bindings |= bit;
        const auto name = m.names.find(texel ? id : pointee);
        out.names[b->second] = name != m.names.end() && !name->second.empty() ? name->second : "binding " + std::to_string(b->second);
    }
    return out;
}

}  // namespace quatvk::gpu
