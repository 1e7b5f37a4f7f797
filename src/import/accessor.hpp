// Internal to src/import: the bounds-checked glTF accessor reader.
//
// Every index, offset, stride and count is checked before a byte is read, with overflow-safe
// arithmetic: an accessor must lie inside its bufferView and the bufferView inside its buffer.
// Sparse accessors and accessors without a bufferView (all zeros) are supported.
#pragma once

#include "import/document.hpp"

#include <map>
#include <string>
#include <vector>

namespace quatvk::gltf::detail {

// What an accessor holds. Its semantic decides its element type and the encodings it may use:
// glTF 2.0's tables, widened by KHR_mesh_quantization for mesh attributes and morph deltas.
enum class Semantic {
    position, normal, tangent, texcoord, joints, weights, indices,          // mesh attributes
    morph_position, morph_normal, morph_tangent, morph_texcoord,           // morph target deltas
    key_times, translation_output, rotation_output, scale_output, weights_output,  // animation
    inverse_bind_matrices,
};

// One allowed storage: a componentType, normalized or not.
struct Encoding {
    int component_type;
    bool normalized;
};

struct SemanticRule {
    const char* name;     // "POSITION", "rotation output", ...
    int components;       // 1 SCALAR, 2 VEC2, 3 VEC3, 4 VEC4, 16 MAT4
    bool integers;        // values as integers (joint and vertex indices), never normalized
    std::vector<Encoding> encodings;
};

// The one table of which semantic takes which encodings (accessor.cpp).
const SemanticRule& rule(Semantic semantic);

// The encodings a file used, counted per accessor read, for `quatvk info`: "POSITION
// UNSIGNED_SHORT" or "NORMAL normalized BYTE" → how many accessors. FLOAT and index types
// (JOINTS, indices) are not counted: they are not quantized.
struct EncodingTally {
    std::map<std::string, std::size_t> quantized;
    std::size_t sparse = 0;  // sparse accessors read
};

// Reads accessor `index` as count × components floats. Integer components are read as their
// values (exact in a float below 2^24) unless normalized, then as the spec's normalized reading:
// BYTE max(c/127, −1), UNSIGNED_BYTE c/255, SHORT max(c/32767, −1), UNSIGNED_SHORT c/65535.
// Quantized values are not undone here: the transforms the spec applies do that (a skinned
// mesh's inverse bind matrices, a node's transform). `what` names it in errors, e.g.
// "animation 0 channel 2 output"; the message is "<path>: <what> accessor 5: <problem>".
std::vector<float> read_accessor(const Document& doc, int index, Semantic semantic, const std::string& what,
                                 EncodingTally* tally = nullptr);

// The accessor's element count (after checking that the index exists).
std::size_t accessor_count(const Document& doc, int index, const std::string& what);

std::string component_type_name(int component_type);

}  // namespace quatvk::gltf::detail
