// What the file-based harnesses share: the fuzzer's bytes written to a file of this process (the
// importer and the loader read paths, as users call them), in a RAM-backed folder where there is one.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace quatvk::fuzz {

inline std::filesystem::path input_file(const std::string& extension) {
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm", ec)
                                          ? std::filesystem::path("/dev/shm")
                                          : std::filesystem::temp_directory_path();
    return dir / ("quatvk_fuzz_" + std::to_string(::getpid()) + extension);
}

inline void write_input(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace quatvk::fuzz
