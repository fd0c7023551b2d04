// The table's pose from one image of the board lying flat on it (solvePnP): where the camera is
// and how it is tilted, so that positioning need not assume the camera looks straight down.
#pragma once

#include "BoardSpec.h"
#include "core/CameraModel.h"
#include "core/Result.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <vector>

namespace sorter {

struct TablePose {
    // The table frame in the camera frame: x along the board's columns (left to right in the
    // image), z up out of the table, the board's first corner (top left in the image) at the
    // configured position in it.
    Eigen::Isometry3d T_cam_table = Eigen::Isometry3d::Identity();
    double cameraHeightMm = 0; // optical centre above the table plane
    double tiltDeg = 0;        // optical axis against the table's normal
    double rmsPx = 0;          // reprojection error of the board's corners
};

// `corners` in the detector's order. The board is read with its x axis pointing right in the image
// (a board seen upside down is turned round), so the table frame does not depend on which end the
// detector started from. `boardOriginInTableMm` places the board's first corner on the table.
Result<TablePose>
estimateTablePose(const CameraModel& camera, const BoardSpec& board,
                  const std::vector<cv::Point2f>& corners,
                  const Eigen::Vector3d& boardOriginInTableMm = Eigen::Vector3d::Zero());

} // namespace sorter
