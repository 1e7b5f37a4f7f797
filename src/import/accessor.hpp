// Internal to src/import: the bounds-checked glTF accessor reader.
//
// Every index, offset, stride and count is checked before a byte is read, with overflow-safe
// arithmetic: an accessor must lie inside its bufferView and the bufferView inside its buffer.
// Sparse accessors and accessors without a bufferView (all zeros) are supported.
#pragma once

#include "import/document.hpp"

#include <initializer_list>
#include <string>
#include <vector>

namespace quatvk::gltf::detail {

struct AccessorRequest {
    int components = 1;  // 1 SCALAR, 3 VEC3, 4 VEC4, 16 MAT4
    // Allowed component types; integer types are read as normalized values
    // (BYTE max(c/127, −1), UNSIGNED_BYTE c/255, SHORT max(c/32767, −1), UNSIGNED_SHORT c/65535)
    // and must be marked normalized in the file.
    std::initializer_list<int> component_types = {component_float};
    // Integer components as their values (joint indices, vertex indices): not normalized in the file.
    bool integers = false;
};

// Reads accessor `index` as count × components floats. `what` names it in errors, e.g.
// "animation 0 channel 2 output"; the message is "<path>: <what> accessor 5: <problem>".
std::vector<float> read_accessor(const Document& doc, int index, const AccessorRequest& req,
                                 const std::string& what);

// The accessor's element count (after checking that the index exists).
std::size_t accessor_count(const Document& doc, int index, const std::string& what);

std::string component_type_name(int component_type);

}  // namespace quatvk::gltf::detail
