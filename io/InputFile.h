// The one way in for every file the program reads: regular files only (a directory, a FIFO or a
// device is refused without blocking on it), at most a stated size per kind, read whole into
// memory; images are also checked before decoding (dimensions from the header, truncation).
#pragma once

#include "core/Result.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sorter {

enum class InputKind { Yaml, Image, Video };

struct InputLimits {
    // A cell, profile, grade table, arm or calibration file is a few kB.
    static constexpr std::uint64_t kYamlBytes = 2ull << 20;
    // A 108-megapixel phone photo is 30-60 MB as JPEG; uncompressed TIFFs are larger.
    static constexpr std::uint64_t kImageBytes = 400ull << 20;
    static constexpr std::uint64_t kVideoBytes = 64ull << 30;
    // Pixels and side of a decoded image (12000 x 9000 passes; 20000 x 20000 does not).
    static constexpr std::uint64_t kImagePixels = 120'000'000;
    static constexpr int kImageSide = 30000;

    static std::uint64_t bytesFor(InputKind kind);
};

const char* toString(InputKind kind); // "YAML file", "image", "video"

// Checks that `path` names a regular file of at most the kind's size. Empty when it does, else the
// reason (naming the file and what to do).
std::string checkInputFile(const std::string& path, InputKind kind);

// Reads the whole of a regular file of at most the kind's size.
Result<std::vector<unsigned char>> readInputFile(const std::string& path, InputKind kind);

// What an encoded image's header says, before decoding: its format and size when the format is
// one whose header is read here (PNG, JPEG, BMP; width 0 otherwise), and whether the file ends
// where its format says it must (a truncated download, a copy cut short).
struct ImageHeader {
    std::string format; // "png", "jpeg", "bmp", or "" when not recognised here
    int width = 0, height = 0;
    bool complete = true; // false: the data stops before the format's end
};
ImageHeader readImageHeader(const std::vector<unsigned char>& bytes);

// Empty when an image of this header may be decoded, else the reason (with the limit).
std::string checkImageHeader(const ImageHeader& header, const std::string& path);

} // namespace sorter
