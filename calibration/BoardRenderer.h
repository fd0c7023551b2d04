// Renders a chessboard at a pose through a camera model (lens distortion included), with blur and
// noise: the synthetic views that calibration is tested and demonstrated on.
#pragma once

#include "BoardSpec.h"
#include "core/CameraModel.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace sorter {

struct BoardView {
    Eigen::Isometry3d T_cam_board =
        Eigen::Isometry3d::Identity(); // board frame in the camera frame
    double blurSigmaPx = 0.7;
    double noiseSigma = 2.0;
    std::uint64_t seed = 0;
};

// Grey 8-bit image of the board (one white square's margin around the corners) on a mid-grey
// background; each pixel supersampled 4 x 4. `corners` receives the true corner pixels when given.
cv::Mat renderBoard(const CameraModel& camera, const BoardSpec& board, const BoardView& view,
                    std::vector<cv::Point2f>* corners = nullptr);

// The board lying flat on the table with its first corner at `firstCornerMm` (table frame): x
// along the table's x, z into the table. The view's pose through `camera`.
Eigen::Isometry3d boardOnTable(const Eigen::Vector2d& firstCornerMm); // T_table_board
BoardView boardLyingOnTable(const CameraModel& camera, const Eigen::Vector2d& firstCornerMm);

// Poses that a careful operator would show: the board at several distances, tilted up to
// `maxTiltDeg` about both axes, spread over the image. Deterministic for the seed; every pose keeps
// the whole board in view.
std::vector<BoardView> randomBoardViews(const CameraModel& camera, const BoardSpec& board,
                                        int count, std::uint64_t seed, double maxTiltDeg = 35.0);
// The tour an operator following the wizard's guidance makes: the board far, in each of the
// image's nine regions (its corners first), then near, tilted towards each of the four edges, in
// the middle of each side; then random poses up to `count`. Each pose pulled towards the image's
// centre until the whole board is in view.
std::vector<BoardView> touringBoardViews(const CameraModel& camera, const BoardSpec& board,
                                         int count, std::uint64_t seed);

} // namespace sorter
