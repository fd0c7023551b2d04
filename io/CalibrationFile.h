// A camera calibration as OpenCV YAML (camera_matrix, distortion_coefficients, image_width,
// image_height, per-view errors, board, date, RMS), written atomically and read with checks.
#pragma once

#include "core/CameraModel.h"
#include "core/Result.h"

#include <array>
#include <string>
#include <vector>

namespace sorter {

struct CalibrationRecord {
    int imageWidth = 0, imageHeight = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0, skew = 0;
    std::array<double, 5> distortion{}; // k1, k2, p1, p2, k3
    double rmsPx = 0;
    std::vector<std::string> views;
    std::vector<double> perViewRmsPx;
    int boardCols = 0, boardRows = 0;
    double squareMm = 0;
    std::string model; // distortion model name
    std::string date;  // ISO 8601, UTC
    // The covariance of (fx, fy, cx, cy, k1, k2, p1, p2, k3), row-major, in px and px^2 (zero rows
    // for fixed parameters), when the calibration recorded it (`intrinsics_covariance`): what the
    // projection uncertainty is computed from.
    bool hasCovariance = false;
    std::array<double, 81> covariance{};
    // The table's pose in the camera frame, when a table-pose image was taken (R_cam_table,
    // t_cam_table_mm in the file); otherwise the base model's pose stands.
    bool hasTablePose = false;
    Eigen::Isometry3d T_cam_table = Eigen::Isometry3d::Identity();

    // The camera model with these intrinsics and, if recorded, this table pose (otherwise base's);
    // the pixel pitch from `base`, scaled if the calibrated size differs from base's.
    CameraModel applyTo(const CameraModel& base) const;
};

std::string saveCalibration(const CalibrationRecord& record, const std::string& path);
Result<CalibrationRecord> loadCalibration(const std::string& path);

} // namespace sorter
