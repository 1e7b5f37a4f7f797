// Linked into every program of a LeakSanitizer build (QUATVK_SANITIZE with address or leak),
// never into the library: dlclose does nothing, so no shared object is unloaded before the
// process ends. LeakSanitizer cannot scan the globals of a module that is gone: blocks a Vulkan
// driver keeps for the whole process behind its own globals (lavapipe's graphics path allocates
// two of 56 bytes, libvulkan_lvp.so+0x776bb/0x776df in Mesa 22.3.6) were reported as leaks from
// "<unknown module>" once the loader had unloaded the driver at vkDestroyInstance, failing every
// render and view test. With the modules kept, a real leak in a driver is still reported, with
// its symbols. The executable's definition wins over libc's for every library's call
// (-Wl,--export-dynamic-symbol=dlclose, set where this file is added).
extern "C" int dlclose(void*) { return 0; }
