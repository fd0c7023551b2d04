// Reading and writing frames as image files, with reasons instead of empty matrices.
#pragma once

#include "core/Result.h"

#include <opencv2/core.hpp>

#include <string>

namespace sorter {

// Reads a colour image as 8-bit BGR. Refused with the reason: unreadable, not an image, one channel
// (sorting by colour needs colour), or a depth other than 8 bits.
Result<cv::Mat> readColorImage(const std::string& path);

// Reads an 8-bit grey or colour image (BGR; an alpha channel is dropped), for calibration boards.
Result<cv::Mat> readImage8Bit(const std::string& path);

// Encodes by the file's extension (.png, .jpg, ...) and replaces the file atomically.
std::string writeImageAtomically(const std::string& path, const cv::Mat& image);

} // namespace sorter
