// The only translation unit that includes tiny_gltf.h (Debian's libtinygltf: the implementation,
// with stb_image, is compiled into the shared library, so TINYGLTF_IMPLEMENTATION is not defined
// here). tinygltf parses the JSON and loads the buffers; everything it hands over is copied into
// a detail::Document and validated later by the importer.
#include "import/document.hpp"

#include <quatvk/rotation.hpp>

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <utility>

namespace quatvk::gltf::detail {

void fail(const std::string& path, const std::string& what) {
    throw InvalidInput(path + ": " + what);
}

namespace {

// Files larger than this are refused before reading (tinygltf's GLB reader takes a 32-bit size).
constexpr std::uint64_t max_file_bytes = std::uint64_t(1) << 31;
// Deeper JSON nesting than any glTF needs; refused before parsing so that a hostile file cannot
// exhaust the stack of the JSON library.
constexpr int max_json_depth = 256;

// tinygltf's messages can span several lines and end with '\n': make them one line.
std::string one_line(std::string s) {
    std::string out;
    for (char c : s) {
        if (c == '\n' || c == '\r') {
            if (!out.empty() && out.back() != ' ') out += "; ";
        } else {
            out += c;
        }
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
    return out;
}

bool is_regular_file(const std::string& path, std::uint64_t* size) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
    if (size) *size = static_cast<std::uint64_t>(st.st_size);
    return true;
}

// Reads a regular file of at most max_file_bytes. Returns an empty string on success, else why not.
std::string read_file(const std::string& path, std::vector<unsigned char>& out) {
    std::uint64_t size = 0;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return "cannot open file (no such file)";
    if (!S_ISREG(st.st_mode)) return "not a regular file";
    size = static_cast<std::uint64_t>(st.st_size);
    if (size > max_file_bytes)
        return "file is too large (" + std::to_string(size) + " bytes, at most " +
               std::to_string(max_file_bytes) + ")";
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) return "cannot open file";
    out.resize(static_cast<std::size_t>(size));
    std::size_t got = out.empty() ? 0 : std::fread(out.data(), 1, out.size(), f.get());
    if (got != out.size()) return "read error";
    return {};
}

// Filesystem callbacks for tinygltf: no path expansion, only regular files, only below the
// directory of the glTF file (tinygltf also tries the current directory otherwise), a size cap,
// and no writing.
struct FsContext {
    std::string base_dir;
};

bool fs_file_exists(const std::string& path, void* user) {
    const auto* ctx = static_cast<const FsContext*>(user);
    if (!ctx->base_dir.empty()) {
        std::string prefix = ctx->base_dir.back() == '/' ? ctx->base_dir : ctx->base_dir + "/";
        if (path.compare(0, prefix.size(), prefix) != 0) return false;
    }
    return is_regular_file(path, nullptr);
}
std::string fs_expand(const std::string& path, void*) { return path; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
    std::string why = read_file(path, *out);
    if (why.empty()) return true;
    if (err) *err += why;
    return false;
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is disabled";
    return false;
}

// Images are not needed for animation: accept them without decoding.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
    return true;
}

// Maximum nesting of [ and { outside strings.
int json_depth(const unsigned char* p, std::size_t n) {
    int depth = 0, max_depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < n; ++i) {
        unsigned char c = p[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth) max_depth = depth;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return max_depth;
}

std::uint32_t read_u32(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
           std::uint32_t(p[3]) << 24;
}

int components_of(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}
const char* type_name_of(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

// An index as written in the JSON: −1 when absent, −2 when present but not an integer in range.
int json_index(const nlohmann::json& obj, const char* key) {
    if (!obj.is_object()) return -1;
    auto it = obj.find(key);
    if (it == obj.end()) return -1;
    if (it->is_number_integer()) {
        auto v = it->get<std::int64_t>();
        return v >= 0 && v <= std::numeric_limits<int>::max() ? int(v) : -2;
    }
    if (it->is_number_float()) {
        double v = it->get<double>();
        return v >= 0 && v <= std::numeric_limits<int>::max() && v == double(int(v)) ? int(v) : -2;
    }
    return -2;
}

// tinygltf drops an animation channel it cannot parse (e.g. a target without "node", as
// KHR_animation_pointer writes), which would renumber the channels after it. Channels are
// therefore taken from the JSON itself, in file order.
void channels_from_json(const nlohmann::json& j, Document& doc) {
    auto anims = j.find("animations");
    if (anims == j.end() || !anims->is_array()) return;
    for (std::size_t a = 0; a < anims->size() && a < doc.animations.size(); ++a) {
        const nlohmann::json& an = (*anims)[a];
        auto chs = an.is_object() ? an.find("channels") : an.end();
        if (!an.is_object() || chs == an.end() || !chs->is_array()) continue;
        std::vector<AnimationChannel> out;
        for (const auto& c : *chs) {
            AnimationChannel ch;
            ch.sampler = c.is_object() && c.contains("sampler") ? json_index(c, "sampler") : -2;
            const nlohmann::json* target = c.is_object() && c.contains("target") ? &c["target"] : nullptr;
            if (target && target->is_object()) {
                ch.target_node = json_index(*target, "node");
                auto p = target->find("path");
                if (p != target->end() && p->is_string()) ch.target_path = p->get<std::string>();
            } else {
                ch.target_node = -1;
            }
            out.push_back(std::move(ch));
        }
        doc.animations[a].channels = std::move(out);
    }
}

const nlohmann::json* meshopt_extension(const nlohmann::json& obj) {
    if (!obj.is_object()) return nullptr;
    auto ext = obj.find("extensions");
    if (ext == obj.end() || !ext->is_object()) return nullptr;
    auto m = ext->find("EXT_meshopt_compression");
    return m != ext->end() && m->is_object() ? &*m : nullptr;
}

// A non-negative integer field; false when present but not one.
bool json_unsigned(const nlohmann::json& obj, const char* key, std::size_t& out, bool required) {
    auto it = obj.find(key);
    if (it == obj.end()) return !required;
    if (it->is_number_unsigned()) {
        out = it->get<std::uint64_t>();
        return true;
    }
    if (it->is_number_integer()) {
        auto v = it->get<std::int64_t>();
        if (v < 0) return false;
        out = std::size_t(v);
        return true;
    }
    return false;
}

// The EXT_meshopt_compression objects of the bufferViews, as written.
void meshopt_from_json(const nlohmann::json& j, Document& doc) {
    auto views = j.find("bufferViews");
    if (views == j.end() || !views->is_array()) return;
    for (std::size_t v = 0; v < views->size() && v < doc.buffer_views.size(); ++v) {
        const nlohmann::json* m = meshopt_extension((*views)[v]);
        if (!m) continue;
        BufferView& view = doc.buffer_views[v];
        view.compressed = true;
        MeshoptView& out = view.meshopt;
        out.buffer = json_index(*m, "buffer");
        out.valid_numbers = json_unsigned(*m, "byteOffset", out.byte_offset, false) &&
                            json_unsigned(*m, "byteLength", out.byte_length, true) &&
                            json_unsigned(*m, "byteStride", out.byte_stride, true) &&
                            json_unsigned(*m, "count", out.count, true);
        auto text = [&](const char* key, const char* fallback) {
            auto it = m->find(key);
            if (it == m->end()) return std::string(fallback);
            return it->is_string() ? it->get<std::string>() : std::string("(not a string)");
        };
        out.mode = text("mode", "(missing)");
        out.filter = text("filter", "NONE");
    }
}

// Indices of the buffers that are EXT_meshopt_compression fallbacks without a uri: tinygltf 2.7
// would give each of them a copy of the GLB's BIN chunk (or refuse the file when the chunk is
// shorter), so they are replaced by a 4-byte data URI before tinygltf reads the JSON, and emptied.
std::vector<std::size_t> uriless_fallbacks(const nlohmann::json& j, Document& doc) {
    std::vector<std::size_t> out;
    auto buffers = j.find("buffers");
    if (buffers == j.end() || !buffers->is_array()) return out;
    doc.fallback_byte_length.assign(buffers->size(), 0);
    for (std::size_t b = 0; b < buffers->size(); ++b) {
        const nlohmann::json* m = meshopt_extension((*buffers)[b]);
        if (!m) continue;
        auto f = m->find("fallback");
        if (f == m->end() || !f->is_boolean() || !f->get<bool>()) continue;
        std::size_t length = 0;
        if (!json_unsigned((*buffers)[b], "byteLength", length, true) || length == 0) continue;  // tinygltf refuses it
        doc.fallback_byte_length[b] = length;
        if (!(*buffers)[b].contains("uri")) out.push_back(b);
    }
    return out;
}

std::vector<unsigned char> glb_with_json(const std::vector<unsigned char>& glb, std::uint32_t length,
                                         std::uint32_t json_length, std::string json) {
    while (json.size() % 4) json += ' ';
    std::vector<unsigned char> out(glb.begin(), glb.begin() + 12);
    auto u32 = [&](std::uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
    };
    u32(std::uint32_t(json.size()));
    u32(0x4E4F534A);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    const std::size_t rest = 20 + std::size_t(json_length);  // the chunks after JSON, unchanged
    out.insert(out.end(), glb.begin() + std::ptrdiff_t(rest), glb.begin() + std::ptrdiff_t(length));
    const auto total = std::uint32_t(out.size());
    for (int i = 0; i < 4; ++i) out[8 + std::size_t(i)] = static_cast<unsigned char>(total >> (8 * i));
    return out;
}

std::size_t to_offset(int v) { return v < 0 ? std::numeric_limits<std::size_t>::max() : std::size_t(v); }

// Where the JSON text lies in the file's bytes: all of them, or a GLB's JSON chunk.
struct JsonText {
    bool binary = false;
    const unsigned char* text = nullptr;
    std::size_t length = 0;
    std::uint32_t glb_length = 0;  // a GLB's declared length
};

JsonText locate_json(const std::string& path, const std::vector<unsigned char>& bytes) {
    JsonText out;
    out.binary = bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F';
    out.text = bytes.data();
    out.length = bytes.size();
    if (out.binary) {
        // Check the GLB header here, for messages that say what is wrong.
        if (bytes.size() < 20)
            fail(path, "truncated GLB file: " + std::to_string(bytes.size()) +
                           " bytes, the header alone is 20");
        std::uint32_t version = read_u32(&bytes[4]);
        out.glb_length = read_u32(&bytes[8]);
        out.length = read_u32(&bytes[12]);
        if (version != 2) fail(path, "GLB version " + std::to_string(version) + " is not supported (only 2)");
        if (out.glb_length > bytes.size())
            fail(path, "truncated GLB file: the header says " + std::to_string(out.glb_length) +
                           " bytes, the file has " + std::to_string(bytes.size()));
        if (20ull + out.length > out.glb_length)
            fail(path, "truncated GLB file: the JSON chunk (" + std::to_string(out.length) +
                           " bytes) does not fit in the file's " + std::to_string(out.glb_length) + " bytes");
        out.text = &bytes[20];
    }
    return out;
}

// The file's bytes with the `blanked` buffers made 4-byte data URIs (see uriless_fallbacks);
// `json.glb_length` follows a rewritten GLB.
void blank_buffers(const std::vector<std::size_t>& blanked, nlohmann::json& j, JsonText& json,
                   std::vector<unsigned char>& bytes) {
    for (std::size_t b : blanked)
        j["buffers"][b] = {{"byteLength", 4}, {"uri", "data:application/octet-stream;base64,AAAAAA=="}};
    std::string patched = j.dump();
    if (json.binary) {
        bytes = glb_with_json(bytes, json.glb_length, std::uint32_t(json.length), std::move(patched));
        json.glb_length = std::uint32_t(bytes.size());
    } else {
        bytes.assign(patched.begin(), patched.end());
    }
}

// tinygltf's parse, with buffer files read through `ctx` and images skipped; its error as one line.
tinygltf::Model load_model(const std::string& path, const std::vector<unsigned char>& bytes, const JsonText& json,
                           FsContext& ctx) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&skip_image, nullptr);
    loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_file_exists, &fs_expand, &fs_read, &fs_write, &ctx});

    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    if (json.binary)
        ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), json.glb_length, ctx.base_dir);
    else
        ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                        static_cast<unsigned int>(bytes.size()), ctx.base_dir);
    if (!ok) {
        std::string what = one_line(err);
        if (what.empty()) what = "tinygltf could not load it";
        if (auto p = what.find("File not found : "); p != std::string::npos)
            what = "missing buffer file '" + what.substr(p + 17) + "' (not found next to the glTF file)";
        fail(path, std::string(json.binary ? "not a valid GLB file: " : "not a valid glTF file: ") + what);
    }
    return model;
}

void copy_accessors(const tinygltf::Model& model, Document& doc) {
    for (const auto& a : model.accessors) {
        Accessor out;
        out.buffer_view = a.bufferView;
        out.byte_offset = a.byteOffset;
        out.component_type = a.componentType;
        out.components = components_of(a.type);
        out.type_name = type_name_of(a.type);
        out.normalized = a.normalized;
        out.count = a.count;
        if (a.sparse.isSparse) {
            out.sparse.present = true;
            out.sparse.count = a.sparse.count < 0 ? std::numeric_limits<std::size_t>::max()
                                                  : std::size_t(a.sparse.count);
            out.sparse.indices_view = a.sparse.indices.bufferView;
            out.sparse.indices_offset = to_offset(a.sparse.indices.byteOffset);
            out.sparse.indices_component_type = a.sparse.indices.componentType;
            out.sparse.values_view = a.sparse.values.bufferView;
            out.sparse.values_offset = to_offset(a.sparse.values.byteOffset);
        }
        doc.accessors.push_back(std::move(out));
    }
}

void copy_nodes(tinygltf::Model& model, Document& doc) {
    for (auto& n : model.nodes) {
        Node out;
        out.name = std::move(n.name);
        out.children = std::move(n.children);
        out.matrix = std::move(n.matrix);
        out.translation = std::move(n.translation);
        out.rotation = std::move(n.rotation);
        out.scale = std::move(n.scale);
        out.skin = n.skin;
        out.mesh = n.mesh;
        out.weights = std::move(n.weights);
        doc.nodes.push_back(std::move(out));
    }
}

void copy_meshes(tinygltf::Model& model, Document& doc) {
    for (auto& m : model.meshes) {
        Mesh out;
        out.name = std::move(m.name);
        out.weights = std::move(m.weights);
        for (auto& p : m.primitives) {
            auto attribute = [&p](const char* name) {
                auto it = p.attributes.find(name);
                return it == p.attributes.end() ? -1 : it->second;
            };
            Primitive prim;
            prim.mode = p.mode < 0 ? 4 : p.mode;
            prim.indices = p.indices;
            prim.position = attribute("POSITION");
            prim.normal = attribute("NORMAL");
            prim.tangent = attribute("TANGENT");
            prim.texcoord = attribute("TEXCOORD_0");
            prim.joints = attribute("JOINTS_0");
            prim.weights = attribute("WEIGHTS_0");
            prim.joints1 = attribute("JOINTS_1");
            prim.weights1 = attribute("WEIGHTS_1");
            prim.attributes.assign(p.attributes.begin(), p.attributes.end());
            for (const auto& target : p.targets) {
                auto delta = [&target](const char* name) {
                    auto it = target.find(name);
                    return it == target.end() ? -1 : it->second;
                };
                prim.targets.push_back({delta("POSITION"), delta("NORMAL"), delta("TANGENT")});
            }
            out.primitives.push_back(std::move(prim));
        }
        doc.meshes.push_back(std::move(out));
    }
}

void copy_animations(tinygltf::Model& model, Document& doc) {
    for (auto& a : model.animations) {
        Animation out;
        out.name = std::move(a.name);
        for (auto& c : a.channels) out.channels.push_back({c.sampler, c.target_node, std::move(c.target_path)});
        for (auto& s : a.samplers) out.samplers.push_back({s.input, s.output, std::move(s.interpolation)});
        doc.animations.push_back(std::move(out));
    }
}

}  // namespace

Document read_document(const std::string& path) {
    std::vector<unsigned char> bytes;
    if (std::string why = read_file(path, bytes); !why.empty()) fail(path, why);
    if (bytes.empty()) fail(path, "file is empty");

    FsContext ctx;
    if (auto slash = path.find_last_of('/'); slash != std::string::npos)
        ctx.base_dir = slash == 0 ? std::string("/") : path.substr(0, slash);

    JsonText json = locate_json(path, bytes);
    if (json_depth(json.text, json.length) > max_json_depth)
        fail(path, "JSON nested deeper than " + std::to_string(max_json_depth) + " levels");
    // Our own parse, for what tinygltf 2.7 loses or gets wrong (channels, meshopt fields, fallback
    // buffers). A parse error is left to tinygltf, whose message says where.
    nlohmann::json j = nlohmann::json::parse(json.text, json.text + json.length, nullptr, false);
    if (!j.is_object()) j = nlohmann::json::object();

    Document doc;
    const std::vector<std::size_t> blanked = uriless_fallbacks(j, doc);
    if (!blanked.empty()) blank_buffers(blanked, j, json, bytes);
    tinygltf::Model model = load_model(path, bytes, json, ctx);

    doc.path = path;
    doc.extensions_used = model.extensionsUsed;
    doc.extensions_required = model.extensionsRequired;
    doc.buffers.reserve(model.buffers.size());
    for (auto& b : model.buffers) doc.buffers.push_back(std::move(b.data));
    for (std::size_t b : blanked) doc.buffers[b].clear();
    doc.fallback_byte_length.resize(doc.buffers.size(), 0);
    for (const auto& v : model.bufferViews)
        doc.buffer_views.push_back({v.buffer, v.byteOffset, v.byteLength, v.byteStride, false, {}});
    copy_accessors(model, doc);
    copy_nodes(model, doc);
    copy_meshes(model, doc);
    for (auto& s : model.skins)
        doc.skins.push_back({std::move(s.name), std::move(s.joints), s.inverseBindMatrices});
    copy_animations(model, doc);
    if (!doc.animations.empty()) channels_from_json(j, doc);
    meshopt_from_json(j, doc);
    return doc;
}

}  // namespace quatvk::gltf::detail
