// Counts the process's operator new calls: how `quatvk bench` checks that a warm call allocates
// nothing. Linking src/bench/alloc_count.cpp replaces the global operator new of the program
// (the quatvk tool) with one that counts and then calls malloc.
#pragma once

namespace quatvk::bench {

long long allocation_count();  // operator new calls so far, every thread
bool allocations_counted();    // false in a sanitizer build (its runtime owns operator new)

}  // namespace quatvk::bench
