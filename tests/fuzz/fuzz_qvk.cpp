// libFuzzer harness: the built-set loader (anim::load, .qvk files) on arbitrary bytes. A file
// that passes the checksum but holds hostile indices must be refused too; the libFuzzer mutator
// rarely keeps a checksum valid, so every input is also tried with its checksum recomputed
// (the header layout of src/anim/build_file.cpp: magic, version, element size, payload size,
// FNV-1a 64 of the payload; written here independently of the loader, as the file format says).
#include "fuzz_input.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/rotation.hpp>

#include <cstring>
#include <vector>

namespace {

// FNV-1a 64-bit, as the .qvk format checksums its payload.
std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

void try_load(const std::filesystem::path& path) {
    try {
        (void)quatvk::anim::load(path);
    } catch (const quatvk::Error& e) {
        if (std::strchr(e.what(), '\n')) __builtin_trap();  // messages are one line
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path path = quatvk::fuzz::input_file(".qvk");
    quatvk::fuzz::write_input(path, data, size);
    try_load(path);
    // Header: 8 bytes magic, 4 version, 4 element size, 8 payload size, 8 checksum, the payload.
    constexpr std::size_t header = 32;
    if (size > header) {
        std::vector<std::uint8_t> fixed(data, data + size);
        const std::uint64_t payload = size - header, sum = fnv1a(fixed.data() + header, payload);
        for (int i = 0; i < 8; ++i) {
            fixed[16 + i] = static_cast<std::uint8_t>(payload >> (8 * i));
            fixed[24 + i] = static_cast<std::uint8_t>(sum >> (8 * i));
        }
        quatvk::fuzz::write_input(path, fixed.data(), fixed.size());
        try_load(path);
    }
    return 0;
}
