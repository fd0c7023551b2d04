// The empty table, learned in the cell: the mean of a few consecutive frames that show no fruit
// and no motion, refreshed while the table stays clear. The detector then measures each pixel's
// colour against the table's own at that pixel (stains, texture, a lamp's reflection are table).
// Pure: the caller says whether a frame looks clear; no thread, no camera.
#pragma once

#include <opencv2/core.hpp>

namespace sorter {

struct EmptyTableConfig {
    int frames = 5;               // consecutive clear, still frames averaged into one
    double maxChangeLevels = 2.0; // "still": mean |difference| of 1/16-scale frames, 8-bit levels
    double refreshS = 20;         // a new learning at most this often while the table stays clear
};

class EmptyTableLearner {
  public:
    explicit EmptyTableLearner(EmptyTableConfig config = {}) : config_(config) {}

    // One frame (8-bit BGR) at time timeS, and whether the detector found nothing on it. True
    // when a new empty table is ready in emptyTable().
    bool offer(const cv::Mat& bgr, bool clear, double timeS);
    const cv::Mat& emptyTable() const { return emptyTable_; }
    bool learned() const { return !emptyTable_.empty(); }
    int learnings() const { return learnings_; }
    // Forgets everything (another camera, another frame size).
    void reset();

  private:
    void restartRun();

    EmptyTableConfig config_;
    cv::Mat sum_;           // CV_32FC3 over the current run of clear, still frames
    cv::Mat previousSmall_; // the last frame at 1/16 scale, for stillness
    cv::Mat small_, diff_;  // this frame at 1/16 scale, and its difference from the last
    int run_ = 0;           // frames in sum_
    cv::Mat emptyTable_;
    double learnedAtS_ = -1e300;
    int learnings_ = 0;
};

} // namespace sorter
