// Test helper: builds small glTF files by hand (JSON + one binary buffer) and writes them as
// .gltf with a base64 data URI, .gltf with an external .bin, or .glb.
#pragma once

#include <quatvk/gltf.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace quatvk::test {

// The message of the quatvk::InvalidInput that gltf::load(path) throws, or "(loaded without error)".
inline std::string load_error(const std::string& path) {
    try {
        gltf::load(path);
    } catch (const InvalidInput& e) {
        return e.what();
    }
    return "(loaded without error)";
}

inline std::string base64(const std::vector<unsigned char>& in) {
    static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        unsigned v = unsigned(in[i]) << 16 | unsigned(in[i + 1]) << 8 | in[i + 2];
        out += tbl[v >> 18 & 63];
        out += tbl[v >> 12 & 63];
        out += tbl[v >> 6 & 63];
        out += tbl[v & 63];
    }
    if (i + 1 == in.size()) {
        unsigned v = unsigned(in[i]) << 16;
        out += tbl[v >> 18 & 63];
        out += tbl[v >> 12 & 63];
        out += "==";
    } else if (i + 2 == in.size()) {
        unsigned v = unsigned(in[i]) << 16 | unsigned(in[i + 1]) << 8;
        out += tbl[v >> 18 & 63];
        out += tbl[v >> 12 & 63];
        out += tbl[v >> 6 & 63];
        out += '=';
    }
    return out;
}

// A fresh directory for this test process's files, removed when the process exits.
inline std::filesystem::path temp_dir() {
    struct Dir {
        std::filesystem::path path;
        Dir() : path(std::filesystem::temp_directory_path() / ("quatvk_gltf_test_" + std::to_string(::getpid()))) {
            std::filesystem::create_directories(path);
        }
        ~Dir() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static Dir dir;
    return dir.path;
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}
inline void write_text(const std::filesystem::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

struct GltfWriter {
    nlohmann::json j = {{"asset", {{"version", "2.0"}}}};
    std::vector<unsigned char> bin;
    long long buffer_byte_length = -1;  // ≥ 0: written as the buffer's byteLength instead of the true size
    nlohmann::json extra_buffers = nlohmann::json::array();  // buffers 1, 2, … as given (e.g. meshopt fallbacks)

    GltfWriter() {
        j["nodes"] = nlohmann::json::array();
        j["accessors"] = nlohmann::json::array();
        j["bufferViews"] = nlohmann::json::array();
    }

    // Appends raw bytes (4-byte aligned) and a bufferView over them; returns the view index.
    int add_view(const void* data, std::size_t size, std::size_t stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        std::size_t offset = bin.size();
        const auto* p = static_cast<const unsigned char*>(data);
        bin.insert(bin.end(), p, p + size);
        nlohmann::json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}};
        if (stride) v["byteStride"] = stride;
        j["bufferViews"].push_back(v);
        return int(j["bufferViews"].size()) - 1;
    }
    int add_accessor(int view, int component_type, std::size_t count, const std::string& type,
                     bool normalized = false, std::size_t byte_offset = 0) {
        nlohmann::json a = {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
        if (byte_offset) a["byteOffset"] = byte_offset;
        if (normalized) a["normalized"] = true;
        j["accessors"].push_back(a);
        return int(j["accessors"].size()) - 1;
    }
    int add_floats(const std::vector<float>& v, const std::string& type) {
        std::size_t n = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
        int view = add_view(v.data(), v.size() * sizeof(float));
        return add_accessor(view, 5126, v.size() / n, type);
    }
    template <class T>
    int add_ints(const std::vector<T>& v, int component_type, const std::string& type, bool normalized = true) {
        std::size_t n = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : 4;
        int view = add_view(v.data(), v.size() * sizeof(T));
        return add_accessor(view, component_type, v.size() / n, type, normalized);
    }
    int add_node(nlohmann::json node = nlohmann::json::object()) {
        j["nodes"].push_back(node);
        return int(j["nodes"].size()) - 1;
    }
    // One animation with one channel per entry of `channels`: {node, path, input, output, interpolation}.
    struct Channel {
        int node;
        std::string path;
        int input, output;
        std::string interpolation = "LINEAR";
    };
    void add_animation(const std::vector<Channel>& channels, const std::string& name = "") {
        nlohmann::json a = {{"channels", nlohmann::json::array()}, {"samplers", nlohmann::json::array()}};
        if (!name.empty()) a["name"] = name;
        for (const auto& c : channels) {
            a["samplers"].push_back({{"input", c.input}, {"output", c.output}, {"interpolation", c.interpolation}});
            a["channels"].push_back(
                {{"sampler", a["samplers"].size() - 1}, {"target", {{"node", c.node}, {"path", c.path}}}});
        }
        j["animations"].push_back(a);
    }

    std::vector<unsigned char> padded_bin() const {
        auto b = bin;
        while (b.size() % 4) b.push_back(0);
        if (b.empty()) b.assign(4, 0);
        return b;
    }
    nlohmann::json with_buffer(nlohmann::json buffer) const {
        nlohmann::json out = j;
        buffer["byteLength"] = buffer_byte_length >= 0 ? std::size_t(buffer_byte_length) : padded_bin().size();
        out["buffers"] = nlohmann::json::array({buffer});
        for (const auto& b : extra_buffers) out["buffers"].push_back(b);
        return out;
    }
    std::string gltf_text_data_uri() const {
        return with_buffer({{"uri", "data:application/octet-stream;base64," + base64(padded_bin())}}).dump();
    }
    // Writes <dir>/<name> (.gltf, buffer embedded as a data URI).
    std::string write_gltf(const std::string& name) const {
        auto p = temp_dir() / name;
        write_text(p, gltf_text_data_uri());
        return p.string();
    }
    // Writes <dir>/<name> and <dir>/<bin_name>.
    std::string write_gltf_with_bin(const std::string& name, const std::string& bin_name) const {
        auto p = temp_dir() / name;
        write_text(p, with_buffer({{"uri", bin_name}}).dump());
        write_bytes(temp_dir() / bin_name, padded_bin());
        return p.string();
    }
    std::vector<unsigned char> glb_bytes() const {
        std::string json = with_buffer(nlohmann::json::object()).dump();
        while (json.size() % 4) json += ' ';
        auto b = padded_bin();
        std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
        out.reserve(28 + json.size() + b.size());
        auto u32 = [&](std::uint32_t v) {
            for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
        };
        u32(2);
        u32(std::uint32_t(12 + 8 + json.size() + 8 + b.size()));
        u32(std::uint32_t(json.size()));
        u32(0x4E4F534A);
        out.insert(out.end(), json.begin(), json.end());
        u32(std::uint32_t(b.size()));
        u32(0x004E4942);
        out.insert(out.end(), b.begin(), b.end());
        return out;
    }
    std::string write_glb(const std::string& name) const {
        auto p = temp_dir() / name;
        write_bytes(p, glb_bytes());
        return p.string();
    }
};

}  // namespace quatvk::test
