// Image files through OpenCV's codecs; writes go through QSaveFile.
#include "ImageFile.h"

#include "AtomicFile.h"
#include "InputFile.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <libexif/exif-data.h>

#include <cstdlib>
#include <memory>

namespace sorter {

ImageInfo readImageInfo(const std::vector<unsigned char>& bytes) {
    ImageInfo info;
    // Only JPEG carries EXIF in an APP1 segment that libexif finds; other formats have none here.
    if (bytes.size() < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8)
        return info;
    std::unique_ptr<ExifData, decltype(&exif_data_unref)> exif(
        exif_data_new_from_data(bytes.data(), static_cast<unsigned int>(bytes.size())),
        &exif_data_unref);
    if (!exif)
        return info;
    const ExifByteOrder order = exif_data_get_byte_order(exif.get());
    auto entry = [&](ExifTag tag) -> ExifEntry* {
        for (int ifd = 0; ifd < EXIF_IFD_COUNT; ++ifd)
            if (ExifEntry* e = exif_content_get_entry(exif->ifd[ifd], tag))
                return e;
        return nullptr;
    };
    if (ExifEntry* e = entry(EXIF_TAG_ORIENTATION);
        e && e->format == EXIF_FORMAT_SHORT && e->components >= 1) {
        const int o = exif_get_short(e->data, order);
        if (o >= 1 && o <= 8)
            info.exifOrientation = o;
    }
    if (ExifEntry* e = entry(EXIF_TAG_FOCAL_LENGTH_IN_35MM_FILM);
        e && e->format == EXIF_FORMAT_SHORT && e->components >= 1)
        info.focal35Mm = exif_get_short(e->data, order);
    if (ExifEntry* e = entry(EXIF_TAG_FOCAL_LENGTH);
        e && e->format == EXIF_FORMAT_RATIONAL && e->components >= 1) {
        const ExifRational r = exif_get_rational(e->data, order);
        if (r.denominator > 0)
            info.focalMm = double(r.numerator) / r.denominator;
    }
    return info;
}

void applyExifOrientation(cv::Mat& image, int orientation) {
    switch (orientation) {
    case 2:
        cv::flip(image, image, 1);
        break;
    case 3:
        cv::rotate(image, image, cv::ROTATE_180);
        break;
    case 4:
        cv::flip(image, image, 0);
        break;
    case 5:
        cv::transpose(image, image);
        break;
    case 6:
        cv::rotate(image, image, cv::ROTATE_90_CLOCKWISE);
        break;
    case 7:
        cv::transpose(image, image);
        cv::rotate(image, image, cv::ROTATE_180);
        break;
    case 8:
        cv::rotate(image, image, cv::ROTATE_90_COUNTERCLOCKWISE);
        break;
    default:
        break;
    }
}

Result<cv::Mat> readImage8Bit(const std::string& path, ImageInfo* info) {
    // OpenCV's own limit on decoded pixels, for the formats whose headers are not read here
    // (TIFF, WebP, ...): read once, at its first decode, unless the environment sets it.
    static const bool limited = [] {
        ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(InputLimits::kImagePixels).c_str(),
                 0);
        return true;
    }();
    (void)limited;
    const Result<std::vector<unsigned char>> read = readInputFile(path, InputKind::Image);
    if (!read)
        return Result<cv::Mat>::failure(read.error());
    const std::vector<uchar>& bytes = read.value();
    if (bytes.empty())
        return Result<cv::Mat>::failure(path + ": the file is empty");
    if (const std::string e = checkImageHeader(readImageHeader(bytes), path); !e.empty())
        return Result<cv::Mat>::failure(e);
    cv::Mat image;
    const ImageInfo exif = readImageInfo(bytes);
    try {
        // As stored (IMREAD_UNCHANGED does not turn it); turned below, by the EXIF read here.
        image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        return Result<cv::Mat>::failure(path + ": not a readable image: " + e.err);
    } catch (const std::exception& e) { // a decoder's own exception
        return Result<cv::Mat>::failure(path + ": not a readable image: " + e.what());
    }
    if (image.empty())
        return Result<cv::Mat>::failure(path +
                                        ": not an image OpenCV can decode (corrupt, truncated or "
                                        "another kind of file)");
    if (image.depth() != CV_8U)
        return Result<cv::Mat>::failure(path + ": the image has " +
                                        std::to_string(8 * image.elemSize1()) +
                                        "-bit samples; an 8-bit image is needed");
    if (image.channels() == 4)
        cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    else if (image.channels() != 1 && image.channels() != 3)
        return Result<cv::Mat>::failure(path + ": the image has " +
                                        std::to_string(image.channels()) +
                                        " channels; a grey or colour image is needed");
    applyExifOrientation(image, exif.exifOrientation);
    if (info) {
        *info = exif;
        info->turned = exif.exifOrientation != 1;
    }
    return Result<cv::Mat>::success(image);
}

Result<cv::Mat> readColorImage(const std::string& path, ImageInfo* info) {
    Result<cv::Mat> image = readImage8Bit(path, info);
    if (image && image->channels() == 1)
        return Result<cv::Mat>::failure(path +
                                        ": the image has one channel (grey); sorting by colour "
                                        "needs a colour image");
    return image;
}

std::string writeImageAtomically(const std::string& path, const cv::Mat& image) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos)
        return "cannot write " + path + ": give the file an image extension such as .png";
    std::vector<uchar> buffer;
    try {
        if (!cv::imencode(path.substr(dot), image, buffer))
            return "cannot write " + path + ": OpenCV cannot encode this image type";
    } catch (const cv::Exception& e) {
        return "cannot write " + path + ": " + e.err;
    }
    return writeFileAtomically(path, std::string(buffer.begin(), buffer.end()));
}

} // namespace sorter
