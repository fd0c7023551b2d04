// Capture guidance for the calibration wizard: how well the views cover the image, how much the
// board was tilted and moved nearer and farther, and what is still missing, in the operator's
// words.
#pragma once

#include "BoardSpec.h"
#include "Calibrator.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sorter {

struct ViewGeometry {
    double tiltXDeg = 0; // > 0: its bottom edge nearer the camera (turned about the image's x axis)
    double tiltYDeg = 0; // > 0: its right edge nearer the camera (turned about the image's y axis)
    double widthPx = 0;  // the board's extent in the image
};

struct CoverageReport {
    int gridCols = 8, gridRows = 6;
    std::vector<int> cornersPerCell; // row-major, gridCols x gridRows
    double coveredFraction = 0;      // cells with at least one corner
    std::vector<ViewGeometry> views;
    double tiltXMinDeg = 0, tiltXMaxDeg = 0, tiltYMinDeg = 0, tiltYMaxDeg = 0;
    double scaleRatio = 1; // largest over smallest board extent
    bool goodEnough = false;
    std::vector<std::string> missing; // what to do next, most important first
};

struct CoverageTargets {
    int minViews = 10;
    double minCoveredFraction = 0.7;
    double minTiltDeg = 15; // wanted in each of the four directions
    double minScaleRatio = 1.3;
};

// Tilt is estimated from each view's homography with a nominal focal length (the calibration is
// not known yet when guidance is needed); its sign and size are good enough to guide.
CoverageReport assessCoverage(const std::vector<CalibrationView>& views, const BoardSpec& board,
                              cv::Size imageSize, const CoverageTargets& targets = {});

// Undistortion of whole frames for preview: the maps are built once, applied per frame.
class UndistortPreview {
  public:
    UndistortPreview(const cv::Mat& cameraMatrix, const cv::Mat& distCoeffs, cv::Size size);
    void apply(const cv::Mat& in, cv::Mat& out) const;

  private:
    cv::Mat map1_, map2_;
};

} // namespace sorter
