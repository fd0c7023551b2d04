// What the fuzz targets share: the readers take paths (the gate in io/InputFile checks the
// file before anything reads it), so each input is written to a file of this process first.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace sorter::fuzz {

// The input as a file named `name` in a folder of this process's own ($TMPDIR or /tmp); the
// same path every time, overwritten.
inline std::string asFile(const std::uint8_t* data, std::size_t size, const char* name) {
    static const std::string folder = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string f =
            std::string(tmp && *tmp ? tmp : "/tmp") + "/sorter-fuzz-" + std::to_string(::getpid());
        ::mkdir(f.c_str(), 0700);
        return f;
    }();
    const std::string path = folder + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f)
        std::abort(); // the fuzzer's own folder must be writable
    if (size && std::fwrite(data, 1, size, f) != size)
        std::abort();
    std::fclose(f);
    return path;
}

} // namespace sorter::fuzz
