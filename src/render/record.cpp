// Recording a frame (core.hpp Core::record): quatvk poses and skins into its buffers, the barrier
// the embedding interface prescribes, the host's buffers and descriptor sets of this frame, then
// the render pass reading them (bones: the model matrices in the vertex shader; skinned meshes:
// the skin cache's output as vertex buffers; labels last, over everything).
#include "render/core.hpp"
#include "render/labels.hpp"

#include <quatvk/vulkan.hpp>

#include <algorithm>
#include <cstring>

namespace quatvk::render {

// The scene's pose job and skin jobs into `cmd`, the barrier before the vertex stages read their
// outputs, and the bones' descriptor set (the model matrices, the joint pairs). True when there
// are bones to draw.
bool Core::record_pose(const Scene& scene) {
    if (scene.pose_frame && scene.pose.model) {
        vulkan::begin_frame(*scene.pose_frame, cmd);
        anim::JobResult r = scene.pose_frame->add(scene.pose);
        for (std::size_t k = 0; k < scene.skin_jobs.size() && r; ++k) r = scene.pose_frame->add(scene.skin_jobs[k]);
        vulkan::end_frame(*scene.pose_frame);
        if (!r) throw InvalidInput(r.message);
        vulkan::barrier_before_read(*quatvk, cmd,
                                    VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                                        (scene.skin_jobs.empty() ? VkPipelineStageFlags(0) : VkPipelineStageFlags(VK_PIPELINE_STAGE_VERTEX_INPUT_BIT)));
    }
    if (!(scene.pose_frame && scene.pose.model && !scene.bone_ends.empty())) return false;
    const vulkan::BufferRange model = vulkan::buffer(*scene.pose.model);
    ensure(ends, scene.bone_ends.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    std::memcpy(ends.mapped, scene.bone_ends.data(), scene.bone_ends.size() * sizeof(std::uint32_t));
    const VkDescriptorBufferInfo infos[2] = {{model.buffer, model.offset, model.range},
                                             {ends.buffer, 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet w[2] = {info<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET),
                                 info<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET)};
    for (std::uint32_t i = 0; i < 2; ++i) {
        w[i].dstSet = bones_set;
        w[i].dstBinding = i;
        w[i].descriptorCount = 1;
        w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w[i].pBufferInfo = &infos[i];
    }
    fn.vkUpdateDescriptorSets(dev, 2, w, 0, nullptr);
    return true;
}

// The copies of Scene::mesh: its vertices and the instances' rows into this slot's buffers. True
// when there are copies to draw.
bool Core::upload_meshes(const Scene& scene) {
    const bool meshes = scene.mesh && !scene.mesh->positions.empty() && !scene.instances.empty();
    if (!meshes) return false;
    const Mesh& m = *scene.mesh;
    ensure(vertices, m.positions.size() * 2 * sizeof(glm::vec3), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    auto* v = static_cast<glm::vec3*>(vertices.mapped);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        v[2 * i] = m.positions[i];
        v[2 * i + 1] = m.normals[i];
    }
    ensure(instances, scene.instances.size() * sizeof(MeshInstance), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    std::memcpy(instances.mapped, scene.instances.data(), scene.instances.size() * sizeof(MeshInstance));
    const VkDescriptorBufferInfo buffer_info{instances.buffer, 0, VK_WHOLE_SIZE};
    auto w = info<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    w.dstSet = mesh_set;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &buffer_info;
    fn.vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);
    return true;
}

// Meshes from vertex buffers: the skin cache's (written by the skin jobs), or host vertices into
// this slot's buffer; the indices into this slot's buffer. One draw per Scene::vertex_meshes.
std::vector<Core::VertexDraw> Core::upload_vertex_meshes(const Scene& scene) {
    std::vector<VertexDraw> vertex_draws;
    std::size_t nv = 0, ni = 0;
    for (const VertexMesh& m : scene.vertex_meshes) nv += m.skinned ? 0 : m.vertices.size(), ni += m.indices.size();
    if (ni == 0) return vertex_draws;
    ensure(mesh_vertices, nv * sizeof(anim::SkinnedVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    ensure(mesh_indices, ni * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    auto* v = static_cast<anim::SkinnedVertex*>(mesh_vertices.mapped);
    auto* x = static_cast<std::uint32_t*>(mesh_indices.mapped);
    std::size_t base = 0, first = 0;
    for (const VertexMesh& m : scene.vertex_meshes) {
        std::copy(m.indices.begin(), m.indices.end(), x + first);
        if (m.skinned) {
            const vulkan::BufferRange range = vulkan::buffer(*m.skinned);
            vertex_draws.push_back({range.buffer, range.offset + m.first_vertex * sizeof(anim::SkinnedVertex),
                                    std::uint32_t(first)});
        } else {
            std::copy(m.vertices.begin(), m.vertices.end(), v + base);
            vertex_draws.push_back({mesh_vertices.buffer, base * sizeof(anim::SkinnedVertex), std::uint32_t(first)});
            base += m.vertices.size();
        }
        first += m.indices.size();
    }
    return vertex_draws;
}

// The labels' triangles (labels.hpp) into this slot's buffer; their vertex count.
std::uint32_t Core::upload_labels(const Scene& scene, VkExtent2D extent) {
    const std::vector<glm::vec2> text_triangles =
        label_triangles(scene.labels, scene.view_projection, glm::uvec2(extent.width, extent.height));
    if (text_triangles.empty()) return 0;
    ensure(text, text_triangles.size() * sizeof(glm::vec2), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    std::memcpy(text.mapped, text_triangles.data(), text_triangles.size() * sizeof(glm::vec2));
    return std::uint32_t(text_triangles.size());
}

// The render pass: the mesh copies, the meshes from vertex buffers, the lines (grid, bones,
// triads) from quatvk's buffer, the labels.
void Core::draw_pass(VkFramebuffer framebuffer, VkExtent2D extent, const Scene& scene, const Drawn& drawn) {
    VkClearValue clear[2]{};
    std::memcpy(clear[0].color.float32, &scene.background, sizeof(float) * 4);
    clear[1].depthStencil = {1.0f, 0};
    auto rb = info<VkRenderPassBeginInfo>(VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO);
    rb.renderPass = pass;
    rb.framebuffer = framebuffer;
    rb.renderArea = {{0, 0}, extent};
    rb.clearValueCount = 2;
    rb.pClearValues = clear;
    fn.vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
    // Vulkan's y points down; flipping the viewport makes +y up, as in the notes' figures.
    const VkViewport viewport{0, float(extent.height), float(extent.width), -float(extent.height), 0, 1};
    const VkRect2D scissor{{0, 0}, extent};
    fn.vkCmdSetViewport(cmd, 0, 1, &viewport);
    fn.vkCmdSetScissor(cmd, 0, 1, &scissor);
    if (drawn.meshes) {
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pipeline);
        fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pipeline_layout, 0, 1, &mesh_set, 0, nullptr);
        const VkDeviceSize offset = 0;
        fn.vkCmdBindVertexBuffers(cmd, 0, 1, &vertices.buffer, &offset);
        fn.vkCmdPushConstants(cmd, mesh_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(glm::mat4), &scene.view_projection);
        fn.vkCmdDraw(cmd, static_cast<std::uint32_t>(scene.mesh->positions.size()),
                     static_cast<std::uint32_t>(scene.instances.size()), 0, 0);
    }
    if (!drawn.vertex_draws.empty()) {
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, vertices_pipeline);
        fn.vkCmdBindIndexBuffer(cmd, mesh_indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        for (std::size_t k = 0; k < drawn.vertex_draws.size(); ++k) {
            const VertexMesh& m = scene.vertex_meshes[k];
            fn.vkCmdBindVertexBuffers(cmd, 0, 1, &drawn.vertex_draws[k].buffer, &drawn.vertex_draws[k].offset);
            const VerticesPush push{scene.view_projection, m.color, m.model};
            fn.vkCmdPushConstants(cmd, vertices_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
            fn.vkCmdDrawIndexed(cmd, std::uint32_t(m.indices.size()), 1, drawn.vertex_draws[k].first_index, 0, 0);
        }
    }
    if (drawn.bones) {
        // Lines from quatvk's buffer: the ground grid, the bones, the joints' axis triads.
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bones_pipeline);
        fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bones_pipeline_layout, 0, 1, &bones_set, 0, nullptr);
        LinePush push{scene.view_projection, scene.bone_color, scene.grid, 0, scene.triad};
        auto lines = [&](std::uint32_t mode, std::uint32_t vertices) {
            push.mode = mode;
            fn.vkCmdPushConstants(cmd, bones_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
            fn.vkCmdDraw(cmd, vertices, 1, 0, 0);
        };
        if (scene.grid.w > 0) lines(2, 2 * 42);
        lines(0, static_cast<std::uint32_t>(scene.bone_ends.size()));
        if (scene.triad > 0) lines(1, 6 * static_cast<std::uint32_t>(scene.animated_joints));
    }
    if (drawn.text_vertices > 0) {  // last, over everything
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, text_pipeline);
        const VkDeviceSize offset = 0;
        fn.vkCmdBindVertexBuffers(cmd, 0, 1, &text.buffer, &offset);
        const TextPush push{scene.label_color, glm::vec2(float(extent.width), float(extent.height))};
        fn.vkCmdPushConstants(cmd, text_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
        fn.vkCmdDraw(cmd, drawn.text_vertices, 1, 0, 0);
    }
    fn.vkCmdEndRenderPass(cmd);
}

void Core::record(VkFramebuffer framebuffer, VkExtent2D extent, const Scene& scene) {
    Drawn drawn;
    drawn.bones = record_pose(scene);
    drawn.meshes = upload_meshes(scene);
    drawn.vertex_draws = upload_vertex_meshes(scene);
    drawn.text_vertices = upload_labels(scene, extent);
    draw_pass(framebuffer, extent, scene, drawn);
}

}  // namespace quatvk::render
