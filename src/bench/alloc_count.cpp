#include "bench/alloc_count.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// Sanitizer runtimes replace operator new themselves (ASan pairs it with its own delete, and the
// libraries loaded later bind to theirs): no counting in such a build.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define QUATVK_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define QUATVK_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef QUATVK_COUNT_ALLOCATIONS
#define QUATVK_COUNT_ALLOCATIONS 1
#endif

#if QUATVK_COUNT_ALLOCATIONS
namespace {
std::atomic<long long> g_allocations{0};

void* counted_allocation(std::size_t bytes) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(bytes ? bytes : 1)) return p;
    throw std::bad_alloc();
}
void* counted_aligned_allocation(std::size_t bytes, std::align_val_t align) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    const std::size_t a = static_cast<std::size_t>(align);
    if (void* p = std::aligned_alloc(a, (bytes + a - 1) / a * a)) return p;
    throw std::bad_alloc();
}
}  // namespace

long long quatvk::bench::allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
bool quatvk::bench::allocations_counted() { return true; }

// The replaceable global allocation functions ([new.delete]); the nothrow and array forms of the
// standard library call these.
void* operator new(std::size_t bytes) { return counted_allocation(bytes); }
void* operator new[](std::size_t bytes) { return counted_allocation(bytes); }
void* operator new(std::size_t bytes, std::align_val_t align) { return counted_aligned_allocation(bytes, align); }
void* operator new[](std::size_t bytes, std::align_val_t align) { return counted_aligned_allocation(bytes, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#else
long long quatvk::bench::allocation_count() { return 0; }
bool quatvk::bench::allocations_counted() { return false; }
#endif
