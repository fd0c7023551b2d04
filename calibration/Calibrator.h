// Zhang calibration over detected board views: selectable distortion model, per-view error,
// standard deviations of the intrinsics, and automatic rejection of outlier views with the reason.
#pragma once

#include "BoardSpec.h"
#include "core/Result.h"
#include "io/CalibrationFile.h"

#include <opencv2/core.hpp>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace sorter {

enum class DistortionModel { K1, K1K2, K1K2P, Full }; // k1 only is the paper's eq. (10)
const char* toString(DistortionModel model);          // "k1", "k1k2", "k1k2p", "full"
bool distortionModelFromString(const std::string& text, DistortionModel& model);

struct CalibrationView {
    std::string name; // file name or capture label
    std::vector<cv::Point2f> corners;
};

struct RejectedView {
    std::string name;
    std::string reason;
};

struct CalibrationResult {
    cv::Size imageSize;
    DistortionModel model = DistortionModel::Full;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    std::array<double, 5> dist{}; // k1, k2, p1, p2, k3
    // One standard deviation of fx, fy, cx, cy, k1, k2, p1, p2, k3 (0 for a fixed parameter).
    std::array<double, 9> stdDev{};
    // Their covariance, row-major (see Uncertainty.h), when the normal matrix could be inverted.
    bool hasCovariance = false;
    std::array<double, 81> covariance{};
    double rmsPx = 0;
    std::vector<std::string> usedViews;
    std::vector<double> perViewRmsPx; // for usedViews
    std::vector<RejectedView> rejected;
};

struct CalibrationOptions {
    DistortionModel model = DistortionModel::Full;
    // A view whose RMS exceeds both this many times the median and the floor is dropped, worst
    // first.
    double outlierFactor = 3.0;
    double outlierFloorPx = 0.3;
    int minViews = 3;
};

// The result as the file records it (the board's size, the date given, ISO 8601 UTC); no table
// pose.
CalibrationRecord toRecord(const CalibrationResult& result, const BoardSpec& board,
                           const std::string& dateUtc);

// Told before each round of the solver (a round per outlier dropped, at most a quarter of the views
// plus one): the round about to run and the most there can be. Returning false cancels: the
// result is then the failure "cancelled". Called from the calibrating thread.
using CalibrationProgress = std::function<bool(int round, int maxRounds)>;

Result<CalibrationResult> calibrateViews(const std::vector<CalibrationView>& views,
                                         const BoardSpec& board, cv::Size imageSize,
                                         const CalibrationOptions& options = {},
                                         const CalibrationProgress& progress = {});

} // namespace sorter
