// The calibration target: a chessboard given by its inner corners (cols x rows, OpenCV's
// convention) and its square size.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sorter {

struct BoardSpec {
    cv::Size innerCorners{9, 6};
    double squareMm = 25.0;

    std::string validate() const; // empty when usable
    // Corner positions on the board (z = 0), row by row, in mm: the order OpenCV's detectors use.
    std::vector<cv::Point3f> objectPoints() const;
    int cornerCount() const { return innerCorners.area(); }
};

} // namespace sorter
