// Reading and writing frames as image files, with reasons instead of empty matrices.
#pragma once

#include "core/Result.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sorter {

// What a photo's EXIF says about how it was taken, where it says it.
struct ImageInfo {
    int exifOrientation = 1; // 1 to 8 as EXIF numbers them; 1 (as stored) when absent
    bool turned = false;     // the pixels were turned or mirrored to that orientation
    double focal35Mm = 0;    // FocalLengthIn35mmFilm, 0 when absent
    double focalMm = 0;      // FocalLength, 0 when absent
};

// Reads a colour image as 8-bit BGR, turned the way its EXIF orientation says (as a viewer shows
// it). Refused with the reason: unreadable, not an image, one channel (sorting by colour needs
// colour), or a depth other than 8 bits.
Result<cv::Mat> readColorImage(const std::string& path, ImageInfo* info = nullptr);

// Reads an 8-bit grey or colour image (BGR; an alpha channel is dropped), for calibration boards;
// turned by its EXIF orientation as readColorImage.
Result<cv::Mat> readImage8Bit(const std::string& path, ImageInfo* info = nullptr);

// The EXIF of an encoded file (JPEG), or defaults when it has none.
ImageInfo readImageInfo(const std::vector<unsigned char>& bytes);
// Turns a frame as stored to the way EXIF orientation `orientation` (1 to 8) says it is viewed.
void applyExifOrientation(cv::Mat& image, int orientation);

// Encodes by the file's extension (.png, .jpg, ...) and replaces the file atomically.
std::string writeImageAtomically(const std::string& path, const cv::Mat& image);

} // namespace sorter
