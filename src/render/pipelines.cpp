// The renderer's render pass, pipelines and descriptor sets for one colour format (core.hpp),
// from the shaders of shaders/render.
#include "render/core.hpp"

#include <quatvk_render_shaders.hpp>

namespace quatvk::render {

void Core::create_pipelines(VkFormat color_format, VkImageLayout final_layout) {
    VkAttachmentDescription att[2]{};
    att[0].format = color_format;
    att[0].samples = VK_SAMPLE_COUNT_1_BIT;
    att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    att[0].finalLayout = final_layout;
    att[1] = att[0];
    att[1].format = VK_FORMAT_D32_SFLOAT;
    att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    const VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &color_ref;
    sub.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency deps[2]{};
    deps[0] = {VK_SUBPASS_EXTERNAL, 0,
               VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
               VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                   VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
               0};
    deps[1] = {0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
               VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0};
    auto rp = info<VkRenderPassCreateInfo>(VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO);
    rp.attachmentCount = 2;
    rp.pAttachments = att;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    rp.dependencyCount = 2;
    rp.pDependencies = deps;
    ok(fn.vkCreateRenderPass(dev, &rp, nullptr, &pass), "vkCreateRenderPass");

    // The mesh (instances from a storage buffer) and the bones (quatvk's model matrices).
    mesh_layout = storage_layout(1);
    bones_layout = storage_layout(2);
    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(glm::mat4)};
    auto pl = info<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pl.setLayoutCount = 1;
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &push;
    pl.pSetLayouts = &mesh_layout;
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &mesh_pipeline_layout), "vkCreatePipelineLayout");
    pl.pSetLayouts = &bones_layout;
    push.size = sizeof(LinePush);
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &bones_pipeline_layout), "vkCreatePipelineLayout");
    VkShaderModule mesh_vert = module(quatvk_spv_render_mesh, quatvk_spv_render_mesh_words);
    VkShaderModule bones_vert = module(quatvk_spv_render_bones, quatvk_spv_render_bones_words);
    VkShaderModule flat = module(quatvk_spv_render_flat, quatvk_spv_render_flat_words);
    mesh_pipeline = pipeline(mesh_pipeline_layout, mesh_vert, flat, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, Input::mesh, true);
    bones_pipeline = pipeline(bones_pipeline_layout, bones_vert, flat, VK_PRIMITIVE_TOPOLOGY_LINE_LIST, Input::none, false);
    // Labels and vertex-buffer meshes: push constants only.
    pl.setLayoutCount = 0;
    push.size = sizeof(TextPush);
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &text_pipeline_layout), "vkCreatePipelineLayout");
    push.size = sizeof(VerticesPush);
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &vertices_pipeline_layout), "vkCreatePipelineLayout");
    VkShaderModule text_vert = module(quatvk_spv_render_text, quatvk_spv_render_text_words);
    VkShaderModule vertices_vert = module(quatvk_spv_render_vertices, quatvk_spv_render_vertices_words);
    text_pipeline = pipeline(text_pipeline_layout, text_vert, flat, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, Input::text, false);
    vertices_pipeline =
        pipeline(vertices_pipeline_layout, vertices_vert, flat, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, Input::vertices, true);
    for (VkShaderModule m : {mesh_vert, bones_vert, flat, text_vert, vertices_vert})
        fn.vkDestroyShaderModule(dev, m, nullptr);
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3 * kSlots};
    auto dp = info<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    dp.maxSets = 2 * kSlots;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    ok(fn.vkCreateDescriptorPool(dev, &dp, nullptr, &pool), "vkCreateDescriptorPool");
    const VkDescriptorSetLayout set_layouts[2] = {mesh_layout, bones_layout};
    auto da = info<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    da.descriptorPool = pool;
    da.descriptorSetCount = 2;
    da.pSetLayouts = set_layouts;
    for (std::size_t k = 0; k < kSlots; ++k) {  // each frame slot its own sets
        use_slot(k);
        VkDescriptorSet sets[2];
        ok(fn.vkAllocateDescriptorSets(dev, &da, sets), "vkAllocateDescriptorSets");
        mesh_set = sets[0];
        bones_set = sets[1];
    }
    use_slot(0);
}

}  // namespace quatvk::render
