// The simulation's board camera: a chessboard rendered through a known camera, moving from pose to
// pose as an operator would show it (each pose held for a few frames, so that there are still
// views to capture), or lying flat on the table for the table pose. A frame source like any other,
// so that the calibration wizard runs the same way on it as on a real camera.
#pragma once

#include "BoardRenderer.h"
#include "BoardSpec.h"
#include "io/FrameSource.h"

#include <optional>

namespace sorter {

class SimulatedBoardCamera final : public FrameSource {
  public:
    static constexpr int kFramesPerPose = 5;

    SimulatedBoardCamera(const CameraModel& camera, std::uint64_t seed = 7);
    bool open() override;
    void close() override;
    bool read(Frame& frame) override;
    std::string describe() const override;

    const CameraModel& camera() const { return camera_; }
    // The board shown (its poses are drawn again for it); it moves from pose to pose.
    void setBoard(const BoardSpec& board);
    // The board lies on the table with its first corner at `firstCornerMm` (table frame) until
    // the next setBoard().
    void layOnTable(const Eigen::Vector2d& firstCornerMm);

  private:
    CameraModel camera_;
    std::uint64_t seed_;
    BoardSpec board_;
    std::vector<BoardView> poses_;
    std::optional<BoardView> onTable_;
    std::size_t pose_ = 0;
    int framesAtPose_ = 0;
    cv::Mat grey_;
};

} // namespace sorter
