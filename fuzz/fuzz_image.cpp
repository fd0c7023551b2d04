// The image reader: the header check (dimensions, truncation) and EXIF before OpenCV decodes.
#include "FuzzInput.h"
#include "io/ImageFile.h"
#include "io/InputFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<unsigned char> bytes(data, data + size);
    const sorter::ImageHeader header = sorter::readImageHeader(bytes);
    if (header.width < 0 || header.height < 0)
        __builtin_trap();
    sorter::readImageInfo(bytes);
    sorter::ImageInfo info;
    const auto image = sorter::readColorImage(sorter::fuzz::asFile(data, size, "image"), &info);
    if (image && (image->empty() || image->type() != CV_8UC3))
        __builtin_trap(); // a frame is 8-bit colour or a refusal
    if (!image && image.error().empty())
        __builtin_trap();
    return 0;
}
