// EXT_meshopt_compression: compressed bufferViews decoded by Debian's libmeshoptimizer, never by
// hand. Each compressed view is decoded into a buffer of its own and then reads like any other
// view, so the accessor reader (accessor.cpp) has no compressed case.
#include "import/document.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <string>
#include <vector>

namespace quatvk::gltf::detail {

namespace {

// No codec of the extension expands its input more than this (the vertex codec's densest block,
// all-zero deltas, is 2 header bits per 16 bytes: 64×; the index codecs need at least a byte per
// triangle or index). A larger claim is a hostile count, refused before allocating for it.
constexpr std::size_t max_expansion = 256;

std::string view_name(std::size_t v, const MeshoptView& m) {
    return "bufferView " + std::to_string(v) + " (EXT_meshopt_compression, mode " + m.mode +
           (m.filter == "NONE" ? "" : ", filter " + m.filter) + ")";
}

void check_layout(const Document& doc, const std::string& who, const MeshoptView& m) {
    const std::string& path = doc.path;
    const std::string stride = "byteStride " + std::to_string(m.byte_stride);
    if (!m.valid_numbers)
        fail(path, who + ": byteLength, byteStride and count must be present as non-negative integers");
    if (m.mode == "ATTRIBUTES") {
        if (m.byte_stride == 0 || m.byte_stride % 4 != 0 || m.byte_stride > 256)
            fail(path, who + ": " + stride + " must be a multiple of 4 between 4 and 256");
    } else if (m.mode == "TRIANGLES" || m.mode == "INDICES") {
        if (m.byte_stride != 2 && m.byte_stride != 4) fail(path, who + ": " + stride + " must be 2 or 4");
        if (m.mode == "TRIANGLES" && m.count % 3 != 0)
            fail(path, who + ": count " + std::to_string(m.count) + " is not a whole number of triangles");
    } else {
        fail(path, who + ": unknown mode (expected ATTRIBUTES, TRIANGLES or INDICES)");
    }
    if (m.filter != "NONE") {
        if (m.mode != "ATTRIBUTES") fail(path, who + ": filters apply to mode ATTRIBUTES only");
        if (m.filter == "OCTAHEDRAL") {
            if (m.byte_stride != 4 && m.byte_stride != 8) fail(path, who + ": " + stride + " must be 4 or 8");
        } else if (m.filter == "QUATERNION") {
            if (m.byte_stride != 8) fail(path, who + ": " + stride + " must be 8");
        } else if (m.filter != "EXPONENTIAL") {
            fail(path, who + ": unknown filter (expected NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL)");
        }
    }
}

}  // namespace

void decode_compressed_views(Document& doc) {
    const std::string& path = doc.path;
    std::size_t file_bytes = 0, decoded_bytes = 0;
    for (const auto& b : doc.buffers) file_bytes += b.size();
    const std::size_t original_buffers = doc.buffers.size();
    for (std::size_t v = 0; v < doc.buffer_views.size(); ++v) {
        BufferView& view = doc.buffer_views[v];
        if (!view.compressed) continue;
        const MeshoptView& m = view.meshopt;
        const std::string who = view_name(v, m);
        check_layout(doc, who, m);

        // The compressed stream: inside a buffer that holds data.
        if (m.buffer < 0 || std::size_t(m.buffer) >= original_buffers)
            fail(path, who + ": buffer " + std::to_string(m.buffer) + " does not exist (the file has " +
                           std::to_string(original_buffers) + ")");
        const auto& source = doc.buffers[std::size_t(m.buffer)];
        if (m.byte_length > source.size() || m.byte_offset > source.size() - m.byte_length)
            fail(path, who + ": the compressed stream (byteOffset " + std::to_string(m.byte_offset) + ", byteLength " +
                           std::to_string(m.byte_length) + ") runs past the end of buffer " + std::to_string(m.buffer) +
                           " (" + std::to_string(source.size()) + " bytes)");

        // The decoded data: count × byteStride bytes, inside the view, the view inside its buffer.
        if (m.count > view.byte_length / m.byte_stride)
            fail(path, who + ": count " + std::to_string(m.count) + " × byteStride " + std::to_string(m.byte_stride) +
                           " does not fit in the bufferView's byteLength " + std::to_string(view.byte_length));
        if (view.buffer < 0 || std::size_t(view.buffer) >= original_buffers)
            fail(path, who + " refers to buffer " + std::to_string(view.buffer) + ", which does not exist (the file has " +
                           std::to_string(original_buffers) + ")");
        const std::size_t fallback = doc.fallback_byte_length.size() > std::size_t(view.buffer)
                                         ? doc.fallback_byte_length[std::size_t(view.buffer)]
                                         : 0;
        const std::size_t target_size = std::max(fallback, doc.buffers[std::size_t(view.buffer)].size());
        if (view.byte_length > target_size || view.byte_offset > target_size - view.byte_length)
            fail(path, who + ": byteOffset " + std::to_string(view.byte_offset) + " and byteLength " +
                           std::to_string(view.byte_length) + " run past the end of buffer " + std::to_string(view.buffer) +
                           " (" + std::to_string(target_size) + " bytes)");
        const std::size_t size = m.count * m.byte_stride;
        if (size / max_expansion > m.byte_length || (decoded_bytes += size) / max_expansion > file_bytes)
            fail(path, who + ": " + std::to_string(size) + " decoded bytes from a " + std::to_string(m.byte_length) +
                           "-byte stream is more than any meshopt codec expands");

        // Only what the stream decodes to is allocated (a hostile byteLength costs nothing); the
        // view then ends there, so an accessor past count × byteStride is refused as out of range.
        std::vector<unsigned char> out(size, 0);
        const unsigned char* in = source.data() + m.byte_offset;
        int rc = 0;
        const char* decoder = "";
        if (m.mode == "ATTRIBUTES") {
            decoder = "meshopt_decodeVertexBuffer";
            rc = meshopt_decodeVertexBuffer(out.data(), m.count, m.byte_stride, in, m.byte_length);
        } else if (m.mode == "TRIANGLES") {
            decoder = "meshopt_decodeIndexBuffer";
            rc = meshopt_decodeIndexBuffer(out.data(), m.count, m.byte_stride, in, m.byte_length);
        } else {
            decoder = "meshopt_decodeIndexSequence";
            rc = meshopt_decodeIndexSequence(out.data(), m.count, m.byte_stride, in, m.byte_length);
        }
        if (rc != 0)
            fail(path, who + ": the compressed stream is corrupt or truncated (" + decoder + " returned " +
                           std::to_string(rc) + ")");
        if (m.filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), m.count, m.byte_stride);
        if (m.filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), m.count, m.byte_stride);
        if (m.filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), m.count, m.byte_stride);

        doc.buffers.push_back(std::move(out));
        view.byte_length = size;
        view.buffer = int(doc.buffers.size() - 1);
        view.byte_offset = 0;  // an ordinary view over its decoded bytes now (compressed stays true, for info)
    }
}

}  // namespace quatvk::gltf::detail
