// quatvk's own renderer (`quatvk render`, `quatvk view`): a host application of the embedding
// interface. It
// makes its Vulkan instance and device with plain Vulkan calls (a queue family with graphics and
// compute), hands them to quatvk (Device::adopt), samples with quatvk's engines into GPU buffers,
// and draws from those buffers in the same command buffer — no read-back of quatvk's results.
// The image it draws is read back and written as PNG.
#pragma once

#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/device.hpp>
#include <quatvk/mesh.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace quatvk::render {

struct Image {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // row-major, top row first
    void save_png(const std::filesystem::path& file) const;  // throws Error naming the file
};

// One copy of the mesh: its [R·S | T] rows and colour (linear RGBA).
struct MeshInstance {
    Mat3x4 model;
    glm::vec4 color{1.0f};
};

// A triangle mesh: positions and normals, three vertices a triangle.
struct Mesh {
    std::vector<glm::vec3> positions, normals;
};
Mesh letter_f();  // an asymmetric shape (a block letter F, 1 tall) for the comparison scene

// A line of text over the picture (stb_easy_font's segments, drawn after the scene, no depth test).
// Its size follows the picture's height: label_scale() pixels per font unit (a capital is 7 units
// tall). The anchor is the ink's vertical centre and, by `align`, its left end, centre or right end;
// the label is then kept whole inside the picture (render/labels.hpp: its measured box).
struct Label {
    enum class Anchor { world, picture };  // world: a point projected by view_projection;
                                           // picture: (x, y) in [0, 1] from the top-left corner
    enum class Align { left, centre, right };
    std::string text;
    glm::vec3 at{0.0f};
    Anchor anchor = Anchor::world;
    Align align = Align::left;
};
float label_scale(std::uint32_t picture_height);  // max(1, round(height / 270))

// A mesh drawn from a vertex buffer of anim::SkinnedVertex (48 bytes: position, normal, tangent,
// what the skin cache writes) as it is, in every pass: placed by `model` (rigid; normals turned by
// its 3×3), in one colour.
struct VertexMesh {
    // The skin cache's output, written by one of Scene::skin_jobs in this frame (vertices from
    // first_vertex), or else host vertices, copied into the frame slot's buffer.
    const anim::SkinnedVertices* skinned = nullptr;
    std::size_t first_vertex = 0;
    std::span<const anim::SkinnedVertex> vertices;
    std::span<const std::uint32_t> indices;  // three per triangle
    Mat3x4 model;
    glm::vec4 color{0.80f, 0.72f, 0.62f, 1.0f};
};

// What one picture shows: copies of a mesh, meshes from vertex buffers, and the bones of a pose
// that `pose_frame` records (its `pose` job, then the `skin_jobs`, in the same command buffer;
// `bone_ends` lists joint pairs of pose.model).
struct Scene {
    glm::mat4 view_projection{1.0f};
    glm::vec4 background{0.96f, 0.96f, 0.94f, 1.0f};
    const Mesh* mesh = nullptr;
    std::vector<MeshInstance> instances;
    anim::Frame* pose_frame = nullptr;  // the frame slot's (frames in flight: one Frame per slot)
    anim::PoseJob pose;                 // instances, model and (for skin jobs) skinning poses
    std::vector<anim::SkinMeshJob> skin_jobs;  // the skin cache: outputs that vertex_meshes draw
    std::vector<std::uint32_t> bone_ends;
    glm::vec4 bone_color{0.1f, 0.1f, 0.1f, 1.0f};
    float triad = 0;         // > 0: an axis triad of this length at each of the first animated_joints joints
    std::size_t animated_joints = 0;
    glm::vec4 grid{0.0f};    // w > 0: a ground grid at y = grid.y around (grid.x, grid.z), half size w
    std::vector<VertexMesh> vertex_meshes;
    std::vector<Label> labels;
    glm::vec4 label_color{0.1f, 0.1f, 0.1f, 1.0f};
};

struct Core;  // core.hpp: the instance, device, pipelines shared by both targets

// Pictures into an image that is read back (no window, no display).
class Offscreen {
public:
    // Throws quatvk::Error: no Vulkan, no device with a graphics + compute queue, a size of 0
    // or over the device's image limit (the message names it).
    Offscreen(std::uint32_t width, std::uint32_t height);
    ~Offscreen();
    Offscreen(const Offscreen&) = delete;
    Offscreen& operator=(const Offscreen&) = delete;

    Device& device();  // quatvk's view of the renderer's device (adopted)
    std::string device_name() const;
    Image draw(const Scene& scene);
    std::uint64_t validation_messages() const;  // reported to the renderer's own messenger

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

// What the viewer's window reports between frames.
struct WindowInput {
    std::vector<int> keys;        // GLFW key codes pressed since the last poll
    glm::vec2 drag{0.0f};         // mouse movement with the left button held, pixels
    float scroll = 0;             // wheel steps
    bool resized = false;
};

// A GLFW window with a Vulkan surface and swapchain on the renderer's device (the same device
// quatvk runs on). Resizing recreates the swapchain; a minimized window draws nothing.
class Window {
public:
    // Throws quatvk::Error: no display (use `quatvk render`, or xvfb-run), no Vulkan surface
    // support, no device that presents to it.
    Window(std::uint32_t width, std::uint32_t height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    Device& device();
    std::string device_name() const;
    bool open() const;                       // false once closed (or Esc, as the viewer decides)
    void close();
    WindowInput poll();                      // processes events
    void set_title(const std::string& title);
    void resize(std::uint32_t width, std::uint32_t height);  // as the user would (tests)
    void minimize();
    void restore();
    glm::uvec2 size() const;                 // drawable size in pixels (0 when minimized)
    // Draws one frame and presents it; with `keep` the frame is also read back (screenshot).
    // Two frames in flight: draw() waits only for the frame two before, so a scene's pose_frame
    // and pose buffers must be those of frame_slot() (reused once that slot's frame completed).
    void draw(const Scene& scene, Image* keep = nullptr);
    std::size_t frame_slot() const;          // the slot (0 or 1) of the next draw()
    static constexpr std::size_t frame_slots = 2;
    std::uint64_t validation_messages() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace quatvk::render
