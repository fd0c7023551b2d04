// Regular files read with O_NONBLOCK (a FIFO opened by mistake returns at once and is then
// refused by its type); the image headers of PNG, JPEG and BMP walked by their chunk and segment
// lengths.
#include "InputFile.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sorter {
namespace {

std::string megabytes(std::uint64_t bytes) {
    const double mb = double(bytes) / double(1 << 20);
    char text[32];
    std::snprintf(text, sizeof text, mb >= 10 ? "%.0f MB" : "%.1f MB", mb);
    return text;
}

std::string withArticle(InputKind kind) {
    return (kind == InputKind::Image ? "an " : "a ") + std::string(toString(kind));
}

std::string whatItIs(mode_t mode) {
    if (S_ISDIR(mode))
        return "a directory";
    if (S_ISFIFO(mode))
        return "a FIFO (named pipe)";
    if (S_ISCHR(mode))
        return "a character device";
    if (S_ISBLK(mode))
        return "a block device";
    if (S_ISSOCK(mode))
        return "a socket";
    return "not a regular file";
}

// Opens for reading and checks the type and size; the descriptor on success (the caller closes).
int openChecked(const std::string& path, InputKind kind, std::uint64_t& size, std::string& error) {
    int fd = -1;
    do
        fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        const int e = errno;
        error = path + ": cannot open the " + toString(kind) + ": " + std::strerror(e) +
                (e == ENOENT ? " (check the path)" : "");
        return -1;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        error = path + ": " + std::strerror(errno);
        ::close(fd);
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        error = path + " is " + whatItIs(st.st_mode) + ", not " + withArticle(kind) +
                ": give the path of a regular file";
        ::close(fd);
        return -1;
    }
    const std::uint64_t cap = InputLimits::bytesFor(kind);
    size = std::uint64_t(st.st_size);
    if (size > cap) {
        error = path + " is " + megabytes(size) + "; " + withArticle(kind) +
                " is read only up to " + megabytes(cap) + " (is it the right file?)";
        ::close(fd);
        return -1;
    }
    // Reads block from here on, as for any regular file.
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0)
        (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    return fd;
}

std::uint32_t be32(const unsigned char* p) {
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}
std::uint16_t be16(const unsigned char* p) {
    return std::uint16_t(p[0] << 8 | p[1]);
}
std::int32_t le32(const unsigned char* p) {
    return std::int32_t(std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                        std::uint32_t(p[3]) << 24);
}

ImageHeader pngHeader(const std::vector<unsigned char>& b) {
    ImageHeader h;
    h.format = "png";
    h.complete = false;
    // Chunks: length (4), type (4), data, CRC (4); IHDR first, IEND last.
    std::size_t at = 8;
    bool first = true;
    while (at + 12 <= b.size()) {
        const std::uint64_t length = be32(&b[at]);
        const unsigned char* type = &b[at + 4];
        if (first) {
            if (std::memcmp(type, "IHDR", 4) != 0 || length < 8 || at + 16 > b.size())
                return h;
            h.width = int(std::min<std::uint32_t>(be32(&b[at + 8]), 0x7fffffff));
            h.height = int(std::min<std::uint32_t>(be32(&b[at + 12]), 0x7fffffff));
            first = false;
        }
        if (at + 12 + length > b.size())
            return h; // the chunk runs past the end of the file
        if (std::memcmp(type, "IEND", 4) == 0) {
            h.complete = true;
            return h;
        }
        at += 12 + length;
    }
    return h;
}

ImageHeader jpegHeader(const std::vector<unsigned char>& b) {
    ImageHeader h;
    h.format = "jpeg";
    h.complete = false;
    // Segments from SOI: FF, marker, then (except standalone markers) a 2-byte length that counts
    // itself. The first SOFn gives the size; after the first SOS comes entropy-coded data, which
    // the EOI marker (FF D9) must end. A thumbnail inside APP1 is skipped with its segment.
    std::size_t at = 2;
    while (at + 4 <= b.size()) {
        if (b[at] != 0xFF)
            return h; // not a marker where one must be
        const unsigned char marker = b[at + 1];
        if (marker == 0xFF) { // fill byte
            ++at;
            continue;
        }
        if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
            at += 2;
            continue;
        }
        if (marker == 0xD9) { // EOI before any scan
            h.complete = true;
            return h;
        }
        const std::size_t length = be16(&b[at + 2]);
        if (length < 2 || at + 2 + length > b.size())
            return h;
        const bool sof =
            marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (sof && h.width == 0 && length >= 7) {
            h.height = be16(&b[at + 5]);
            h.width = be16(&b[at + 7]);
        }
        if (marker == 0xDA) { // SOS: the scans follow; the image ends at EOI
            for (std::size_t k = at + 2 + length; k + 1 < b.size(); ++k)
                if (b[k] == 0xFF && b[k + 1] == 0xD9) {
                    h.complete = true;
                    return h;
                }
            return h;
        }
        at += 2 + length;
    }
    return h;
}

ImageHeader bmpHeader(const std::vector<unsigned char>& b) {
    ImageHeader h;
    h.format = "bmp";
    if (b.size() < 26) {
        h.complete = false;
        return h;
    }
    const std::uint32_t declared = std::uint32_t(le32(&b[2]));
    // A negative height means rows stored top-down; either may be INT32_MIN, whose std::abs is
    // undefined (it stayed negative: found by fuzzing), so that one counts as the largest.
    auto magnitude = [](std::int32_t v) { return v == INT32_MIN ? INT32_MAX : std::abs(v); };
    h.width = magnitude(le32(&b[18]));
    h.height = magnitude(le32(&b[22]));
    // The file size the header declares (0 is allowed by some writers).
    h.complete = declared == 0 || b.size() >= declared;
    return h;
}

} // namespace

std::uint64_t InputLimits::bytesFor(InputKind kind) {
    switch (kind) {
    case InputKind::Yaml:
        return kYamlBytes;
    case InputKind::Image:
        return kImageBytes;
    case InputKind::Video:
        return kVideoBytes;
    }
    return kYamlBytes;
}

const char* toString(InputKind kind) {
    switch (kind) {
    case InputKind::Yaml:
        return "YAML file";
    case InputKind::Image:
        return "image";
    case InputKind::Video:
        return "video";
    }
    return "file";
}

std::string checkInputFile(const std::string& path, InputKind kind) {
    std::uint64_t size = 0;
    std::string error;
    const int fd = openChecked(path, kind, size, error);
    if (fd >= 0)
        ::close(fd);
    return error;
}

Result<std::vector<unsigned char>> readInputFile(const std::string& path, InputKind kind) {
    using R = Result<std::vector<unsigned char>>;
    std::uint64_t size = 0;
    std::string error;
    const int fd = openChecked(path, kind, size, error);
    if (fd < 0)
        return R::failure(error);
    const std::uint64_t cap = InputLimits::bytesFor(kind);
    std::vector<unsigned char> bytes;
    bytes.resize(std::size_t(std::min(size, cap) + 1)); // one more: a file that grew is noticed
    std::size_t got = 0;
    while (got < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            return R::failure(path + ": read error: " + std::strerror(e));
        }
        if (n == 0)
            break;
        got += std::size_t(n);
        if (got == bytes.size() && got <= cap)
            bytes.resize(std::min<std::size_t>(std::size_t(cap) + 1, 2 * bytes.size()));
    }
    ::close(fd);
    if (got > cap)
        return R::failure(path + " grew past " + megabytes(cap) + " while being read; " +
                          withArticle(kind) + " is read only up to that");
    bytes.resize(got);
    return R::success(std::move(bytes));
}

ImageHeader readImageHeader(const std::vector<unsigned char>& b) {
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (b.size() >= 8 && std::memcmp(b.data(), kPng, 8) == 0)
        return pngHeader(b);
    if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF)
        return jpegHeader(b);
    if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M')
        return bmpHeader(b);
    return {};
}

std::string checkImageHeader(const ImageHeader& h, const std::string& path) {
    if (h.format.empty())
        return {};
    if (!h.complete)
        return path + ": the " + h.format +
               " file is truncated (its data stops before the image's end): copy or download "
               "it again";
    if (h.width <= 0 || h.height <= 0)
        return path + ": the " + h.format + " header gives no image size (a corrupt file)";
    if (h.width > InputLimits::kImageSide || h.height > InputLimits::kImageSide ||
        std::uint64_t(h.width) * std::uint64_t(h.height) > InputLimits::kImagePixels)
        return path + ": the image is " + std::to_string(h.width) + " x " +
               std::to_string(h.height) + "; at most " +
               std::to_string(InputLimits::kImagePixels / 1'000'000) + " megapixels and " +
               std::to_string(InputLimits::kImageSide) +
               " px a side are read (scale it down first)";
    return {};
}

} // namespace sorter
