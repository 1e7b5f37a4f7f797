// The internal Vulkan layer (src/gpu): devices, a hand-made pipeline as compute.hpp documents it,
// the validation counter (including leaks reported when the device is destroyed), device choice.
#include "gpu/gpu_test_support.hpp"

#include "gpu/compute.hpp"

#include <quatvk_shaders.hpp>

#include "shared.h"  // binding numbers

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>

using namespace quatvk;

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
static void lsan_disable() { __lsan_disable(); }
static void lsan_enable() { __lsan_enable(); }
#else
static void lsan_disable() {}
static void lsan_enable() {}
#endif
using namespace quatvk::test;

TEST_CASE("devices: the loader lists at least one device with the limits we rely on", "[gpu][context]") {
    QUATVK_REQUIRE_DEVICE();
    auto devices = list_devices();
    REQUIRE_FALSE(devices.empty());
    for (const auto& d : devices) {
        INFO(d.name << " " << d.type << " " << d.api_version << " " << d.driver);
        CHECK_FALSE(d.name.empty());
        CHECK(d.max_workgroup_count[0] >= 65535);             // spec minimum
        CHECK(d.max_storage_buffer_range >= (1u << 27));     // spec minimum 2^27
        CHECK(d.max_workgroup_size[0] >= 64);
    }
}

TEST_CASE("context: a pipeline, buffers and commands as compute.hpp shows", "[gpu][context]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    for (bool staging : {false, true}) {
        ContextOptions co;
        co.force_staging = staging;
        gpu::Context ctx(co);
        CHECK(ctx.unified_memory() == (!staging && ctx.info().type != "discrete"));
        // compose.comp with the constant on the left: out[i] = c ⊗ b[i].
        // compose.comp: a, b, out, and the invalid-element counter (shared.h QUATVK_BATCH_BINDING_INVALID).
        gpu::ComputePipeline pipe(ctx, QUATVK_SHADER(compose));
        // Its interface, read from the SPIR-V: four storage buffers and a 32-byte push block.
        CHECK(pipe.bindings() == 0b1111u);
        CHECK(pipe.texel_bindings() == 0u);
        CHECK(pipe.push_constant_bytes() == 32u);
        CHECK(pipe.interface().names[QUATVK_BATCH_BINDING_INVALID] == "Invalid");
        if (ctx.texel_reads()) {  // a, b and t as uniform texel buffers, out and the counter storage buffers
            const gpu::ComputePipeline texel(ctx, QUATVK_SHADER(interpolate_texel));
            CHECK(texel.bindings() == 0b11111u);
            CHECK(texel.texel_bindings() == 0b111u);
            CHECK(texel.push_constant_bytes() == 32u);
        }
        gpu::Buffer a(ctx), b(ctx), out(ctx), counter(ctx);
        counter.resize(256);
        std::memset(counter.data(), 0, 8);
        const std::uint32_t n = 1000;
        a.resize(16);
        b.resize(n * 16);
        out.resize(n * 16);
        auto* bq = b.as<float>();
        for (std::uint32_t i = 0; i < n; ++i) {
            bq[4 * i + 0] = 0;
            bq[4 * i + 1] = 0;
            bq[4 * i + 2] = 0;
            bq[4 * i + 3] = 1;  // identity
        }
        struct {
            std::uint32_t base, count, flags, unused;
            float c[4];
        } push{0, n, 1, 0, {0.6f, 0.0f, 0.0f, 0.8f}};
        gpu::Commands cmd(ctx);
        for (int round = 0; round < 2; ++round) {  // reuse of the same Commands and descriptor sets
            cmd.begin();
            cmd.upload(b);
            cmd.upload(counter);
            cmd.dispatch(pipe,
                         gpu::Bindings().set(0, a.range()).set(1, b.range()).set(2, out.range())
                             .set(QUATVK_BATCH_BINDING_INVALID, counter.range(0, 8)),
                         &push, sizeof push, gpu::group_count(n, 64));
            cmd.download(out);
            cmd.run();
            const float* r = out.as<float>();
            CHECK(r[4 * (n - 1) + 0] == 0.6f);
            CHECK(r[4 * (n - 1) + 3] == 0.8f);
        }
        // Mistakes the layer catches before Vulkan sees them.
        cmd.begin();
        const gpu::Bindings all =
            gpu::Bindings().set(0, a.range()).set(1, b.range()).set(2, out.range()).set(3, counter.range(0, 8));
        CHECK_THROWS_WITH(cmd.dispatch(pipe, gpu::Bindings().set(0, a.range()).set(1, b.range()), &push, sizeof push, 1),
                          Catch::Contains("compose") && Catch::Contains("binding 2 (Out), 3 (Invalid) not bound"));
        CHECK_THROWS_WITH(cmd.dispatch(pipe, gpu::Bindings(all).set(1, a.range()), &push, sizeof push, 1),
                          Catch::Contains("binding 1 (B) bound twice"));
        CHECK_THROWS_WITH(cmd.dispatch(pipe, gpu::Bindings(all).set(5, a.range()), &push, sizeof push, 1),
                          Catch::Contains("binding 5 bound, but the shader has no such binding"));
        CHECK_THROWS_WITH(cmd.dispatch(pipe, all, &push, 8, 1),
                          Catch::Contains("push constants are 32 bytes, the dispatch gave 8"));
        CHECK_THROWS_AS(cmd.dispatch(pipe, all, &push, sizeof push, 70000), Error);
        cmd.submit();
        cmd.wait();
    }
    watch.check();
}

TEST_CASE("context: the validation counter sees a leak reported at device destruction", "[gpu][context]") {
    QUATVK_REQUIRE_DEVICE();
    ContextOptions co;
    co.validation = true;
    bool layer = false;
    ValidationCounts before = validation_counts();
    // The buffer's host memory comes from these callbacks, so the test frees it once the device
    // is gone: the Vulkan object leaks on purpose, the process's memory does not (LeakSanitizer
    // in CI's sanitizer stage sees nothing).
    struct Pool {
        std::map<void*, std::size_t> blocks;
        static void* alloc(void* user, std::size_t size, std::size_t align, VkSystemAllocationScope) {
            void* p = std::aligned_alloc(align, (size + align - 1) / align * align);
            if (p) static_cast<Pool*>(user)->blocks[p] = size;
            return p;
        }
        static void* realloc(void* user, void* old, std::size_t size, std::size_t align, VkSystemAllocationScope s) {
            if (!old) return alloc(user, size, align, s);
            auto& blocks = static_cast<Pool*>(user)->blocks;
            void* p = size ? alloc(user, size, align, s) : nullptr;
            if (p) std::memcpy(p, old, std::min(size, blocks[old]));
            blocks.erase(old);
            std::free(old);
            return p;
        }
        static void release(void* user, void* p) {
            if (!p) return;
            static_cast<Pool*>(user)->blocks.erase(p);
            std::free(p);
        }
        ~Pool() {
            for (auto& [p, size] : blocks) std::free(p);
        }
    } pool;
    const VkAllocationCallbacks callbacks{&pool, &Pool::alloc, &Pool::realloc, &Pool::release, nullptr, nullptr};
    {
        gpu::Context ctx(co);
        layer = ctx.validation_enabled();
        VkBufferCreateInfo bi{};
        bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        bi.size = 256;
        bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        VkBuffer leaked = VK_NULL_HANDLE;
        // What the driver and the layer allocate for the leaked buffer outside the callbacks is
        // leaked with it: LeakSanitizer is told to ignore this one call's allocations.
        lsan_disable();
        const VkResult created = ctx.fn().vkCreateBuffer(ctx.device(), &bi, &callbacks, &leaked);
        lsan_enable();
        REQUIRE(created == VK_SUCCESS);
        WARN("an intentional leak follows: the validation layer should report one VkBuffer at vkDestroyDevice");
    }
    if (!layer) {
        WARN("SKIPPED leak check: validation layer not installed");
        return;
    }
    CHECK(validation_counts().errors > before.errors);
}

TEST_CASE("context: device choice by index and by name, and clear errors", "[gpu][context]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    auto devices = list_devices();
    {
        ContextOptions co;
        co.device = "0";
        gpu::Context ctx(co);
        CHECK(ctx.info().name == devices[0].name);
    }
    {
        ContextOptions co;
        co.device = devices.back().name.substr(0, 4);
        gpu::Context ctx(co);
        CHECK(ctx.info().name.find(co.device) != std::string::npos);
    }
    ContextOptions bad;
    bad.device = "99";
    CHECK_THROWS_WITH(gpu::Context(bad), Catch::Contains("only"));
    bad.device = "no such device name";
    CHECK_THROWS_WITH(gpu::Context(bad), Catch::Contains("no Vulkan device has that in its name"));
    watch.check();
}
