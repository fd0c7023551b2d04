// Finding the board's corners in a photo: on a reduced copy first (fast on 12 MP), refined at full
// resolution, with OpenCV's two detectors one after the other.
#pragma once

#include "BoardSpec.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sorter {

struct BoardDetection {
    bool found = false;
    std::vector<cv::Point2f> corners; // full-resolution pixels, in objectPoints() order
    std::string detector;             // "sector-based" (findChessboardCornersSB) or "classic"
    std::string reason;               // why not found
    double spacingPx = 0;             // smallest distance between neighbouring corners
    double blurPx = 0;                // median edge spread (Gaussian sigma) between squares
};

// A board whose edges spread over more than `maxBlurFraction` of the corner spacing (and over 2 px)
// is refused as blurred: its corners would not be trustworthy.
BoardDetection detectBoard(const cv::Mat& image, const BoardSpec& board,
                           double maxBlurFraction = 0.08);

} // namespace sorter
