#pragma once
// fuzz/ drives the readers of io/ and protocol/ with mutated bytes (libFuzzer). It may call
// io/ and protocol/.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace granpack::fuzz {

/// The readers take a path: each input is written to one file per process, replaced every run.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* ext) {
    static const std::string path =
        "/tmp/granpack_fuzz_" + std::to_string(::getpid()) + std::string(ext);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) __builtin_trap();
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
    return path;
}

} // namespace granpack::fuzz
