// Internal to src/import: the parts of a glTF file the importer uses, copied out of tinygltf's
// Model so that only one translation unit (tinygltf_reader.cpp) includes tiny_gltf.h, and so the
// bounds-checked accessor reader can be tested without tinygltf.
//
// Nothing here is validated yet: indices may be out of range, counts may be huge, buffers short.
// The accessor reader (accessor.hpp) and the asset builder (gltf.cpp) check every field before use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>
#include <utility>

namespace quatvk::gltf::detail {

// glTF componentType codes.
enum ComponentType : int {
    component_byte = 5120,
    component_unsigned_byte = 5121,
    component_short = 5122,
    component_unsigned_short = 5123,
    component_unsigned_int = 5125,
    component_float = 5126,
};

// EXT_meshopt_compression on a bufferView: where the compressed stream lies and how it decodes
// into the view's own (buffer, byte_offset, byte_length), which point into the fallback buffer.
struct MeshoptView {
    int buffer = -1;  // −2: present but not an index
    std::size_t byte_offset = 0;
    std::size_t byte_length = 0;
    std::size_t byte_stride = 0;
    std::size_t count = 0;
    std::string mode;    // ATTRIBUTES, TRIANGLES or INDICES (anything else is refused)
    std::string filter;  // NONE (when absent), OCTAHEDRAL, QUATERNION or EXPONENTIAL
    bool valid_numbers = true;  // false: a number field was missing, negative or not an integer
};

struct BufferView {
    int buffer = -1;
    std::size_t byte_offset = 0;
    std::size_t byte_length = 0;
    std::size_t byte_stride = 0;  // 0: tightly packed
    bool compressed = false;      // carries EXT_meshopt_compression (meshopt below); after decoding,
                                  // buffer and byte_offset point at the decoded bytes
    MeshoptView meshopt;
};

struct SparseAccessor {
    bool present = false;
    std::size_t count = 0;
    int indices_view = -1;
    std::size_t indices_offset = 0;
    int indices_component_type = 0;
    int values_view = -1;
    std::size_t values_offset = 0;
};

struct Accessor {
    int buffer_view = -1;  // −1: all zeros (plus sparse substitutions)
    std::size_t byte_offset = 0;
    int component_type = 0;
    int components = 0;  // 1 SCALAR, 2 VEC2, 3 VEC3, 4 VEC4, 4 MAT2, 9 MAT3, 16 MAT4
    std::string type_name;  // "SCALAR", "VEC4", "MAT4", ...
    bool normalized = false;
    std::size_t count = 0;
    SparseAccessor sparse;
};

struct Node {
    std::string name;
    std::vector<int> children;
    std::vector<double> matrix;       // empty or 16 numbers, column-major
    std::vector<double> translation;  // empty or 3
    std::vector<double> rotation;     // empty or 4 (x, y, z, w)
    std::vector<double> scale;        // empty or 3
    int skin = -1;
    int mesh = -1;
    std::vector<double> weights;  // morph-target default weights (empty: the mesh's)
};

struct Primitive {
    int mode = 4;  // 4 TRIANGLES
    int indices = -1;
    // Accessors of the attributes the importer reads (−1: absent).
    int position = -1, normal = -1, tangent = -1, texcoord = -1, joints = -1, weights = -1;
    int joints1 = -1, weights1 = -1;  // JOINTS_1, WEIGHTS_1: influences 4–7
    std::vector<std::pair<std::string, int>> attributes;  // every attribute, for the encoding summary
    struct Target {
        int position = -1, normal = -1, tangent = -1;  // delta accessors (−1: absent)
    };
    std::vector<Target> targets;  // morph targets
};
struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
    std::vector<double> weights;  // morph-target default weights (empty: zeros)
};

struct Skin {
    std::string name;
    std::vector<int> joints;
    int inverse_bind_matrices = -1;  // accessor, −1: identity matrices
};

struct AnimationSampler {
    int input = -1;
    int output = -1;
    std::string interpolation;  // as written in the file ("LINEAR" when absent)
};

struct AnimationChannel {
    int sampler = -1;
    int target_node = -1;
    std::string target_path;
};

struct Animation {
    std::string name;
    std::vector<AnimationChannel> channels;
    std::vector<AnimationSampler> samplers;
};

struct Document {
    std::string path;  // as given to load(), the prefix of every error message
    std::vector<std::vector<unsigned char>> buffers;
    // Per buffer: its declared byteLength if it is an EXT_meshopt_compression fallback
    // ("fallback": true), else 0. A fallback without a uri holds no data (buffers[i] is empty):
    // only compressed views may point into it, and they are decoded into buffers of their own.
    std::vector<std::size_t> fallback_byte_length;
    std::vector<BufferView> buffer_views;
    std::vector<Accessor> accessors;
    std::vector<Node> nodes;
    std::vector<Skin> skins;
    std::vector<Mesh> meshes;
    std::vector<Animation> animations;
    std::vector<std::string> extensions_used, extensions_required;
};

// Reads a .gltf (JSON, external or data-URI buffers) or .glb file through tinygltf; the format is
// chosen by the file's first bytes, not its name. Images are not decoded. Throws InvalidInput
// "<path>: ..." when the file cannot be read or parsed (missing, truncated, not glTF, a buffer
// that is missing or shorter than its byteLength).
Document read_document(const std::string& path);

// Decodes every EXT_meshopt_compression bufferView with libmeshoptimizer (meshopt.cpp): each
// becomes an uncompressed view over a buffer of its own, so that the accessor reader needs no
// special case. Refuses, naming the bufferView, a stream that does not decode, a mode, filter or
// stride the extension does not allow, and ranges outside their buffers.
void decode_compressed_views(Document& doc);

// Throws quatvk::InvalidInput("<path>: <what>").
[[noreturn]] void fail(const std::string& path, const std::string& what);

}  // namespace quatvk::gltf::detail
