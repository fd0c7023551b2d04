// Board detection: findChessboardCornersSB, then the classic detector, on a copy at most 1280 px
// wide; cornerSubPix at full resolution with a window sized from the corner spacing. The classic
// detector runs without adaptive thresholding: with it, a board of another size than the one asked
// for took 42 s to be refused (seen here), which no operator should wait for.
#include "BoardDetector.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sorter {

BoardDetection detectBoard(const cv::Mat& image, const BoardSpec& board) {
    BoardDetection out;
    if (image.empty()) {
        out.reason = "the image is empty";
        return out;
    }
    if (const std::string bad = board.validate(); !bad.empty()) {
        out.reason = bad;
        return out;
    }
    cv::Mat grey;
    if (image.channels() == 3)
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    else if (image.channels() == 4)
        cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
    else
        grey = image;
    if (grey.depth() != CV_8U) {
        out.reason = "the image must have 8-bit samples";
        return out;
    }
    const double scale = std::min(1.0, 1280.0 / grey.cols);
    cv::Mat small;
    if (scale < 1.0)
        cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
    else
        small = grey;

    std::vector<cv::Point2f> corners;
    if (cv::findChessboardCornersSB(small, board.innerCorners, corners,
                                    cv::CALIB_CB_NORMALIZE_IMAGE)) {
        out.detector = "sector-based";
    } else if (cv::findChessboardCorners(small, board.innerCorners, corners,
                                         cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
        out.detector = "classic";
    } else {
        out.reason =
            "no " + std::to_string(board.innerCorners.width) + " x " +
            std::to_string(board.innerCorners.height) +
            " board found: is the whole board in view, sharp, and of this size (inner corners)?";
        return out;
    }
    // Back to full resolution: pixel centres map as (p + 0.5) / scale - 0.5.
    for (cv::Point2f& p : corners)
        p = cv::Point2f(float((p.x + 0.5) / scale - 0.5), float((p.y + 0.5) / scale - 0.5));
    double spacing = INFINITY;
    const int cols = board.innerCorners.width;
    for (std::size_t i = 0; i < corners.size(); ++i) {
        if ((i + 1) % cols != 0)
            spacing = std::min(spacing, double(cv::norm(corners[i + 1] - corners[i])));
        if (i + cols < corners.size())
            spacing = std::min(spacing, double(cv::norm(corners[i + cols] - corners[i])));
    }
    out.spacingPx = spacing;
    // Half-window of about a third of the corner spacing: the whole corner, no neighbour.
    const int half = std::clamp(int(std::lround(spacing * 0.3)), 2, 25);
    cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 60, 1e-4));
    out.corners = std::move(corners);
    out.found = true;
    return out;
}

} // namespace sorter
