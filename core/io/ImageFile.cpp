// Image files through OpenCV's codecs; writes go through QSaveFile.
#include "ImageFile.h"

#include "AtomicFile.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <libexif/exif-data.h>

#include <fstream>
#include <iterator>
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
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Result<cv::Mat>::failure(
            path + ": cannot open the file (does it exist and is it readable?)");
    const std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
    if (bytes.empty())
        return Result<cv::Mat>::failure(path + ": the file is empty");
    cv::Mat image;
    const ImageInfo exif = readImageInfo(bytes);
    try {
        // As stored (IMREAD_UNCHANGED does not turn it); turned below, by the EXIF read here.
        image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        return Result<cv::Mat>::failure(path + ": not a readable image: " + e.err);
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
