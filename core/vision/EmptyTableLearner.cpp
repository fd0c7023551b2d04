// Runs of clear, still frames summed in floating point; the mean becomes the empty table.
#include "EmptyTableLearner.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <utility>

namespace sorter {

void EmptyTableLearner::reset() {
    restartRun();
    previousSmall_.release();
    emptyTable_.release();
    learnedAtS_ = -1e300;
    learnings_ = 0;
}

void EmptyTableLearner::restartRun() {
    run_ = 0;
    sum_.release();
}

bool EmptyTableLearner::offer(const cv::Mat& bgr, bool clear, double timeS) {
    if (bgr.empty() || bgr.type() != CV_8UC3)
        return false;
    if (!emptyTable_.empty() && emptyTable_.size() != bgr.size())
        reset(); // another camera mode: the old table says nothing about this one
    // Stillness against the previous frame, at a scale where sensor noise averages out. The
    // buffers are kept: nothing is allocated per frame once the size is known.
    const cv::Size smallSize(std::max(1, bgr.cols / 16), std::max(1, bgr.rows / 16));
    cv::resize(bgr, small_, smallSize, 0, 0, cv::INTER_AREA);
    bool still = false;
    if (previousSmall_.size() == small_.size()) {
        cv::absdiff(small_, previousSmall_, diff_);
        const cv::Scalar change = cv::mean(diff_);
        still = std::max({change[0], change[1], change[2]}) <= config_.maxChangeLevels;
    }
    std::swap(small_, previousSmall_);
    if (!clear || !still) {
        restartRun();
        return false;
    }
    if (learned() && timeS - learnedAtS_ < config_.refreshS)
        return false;
    if (sum_.empty())
        sum_ = cv::Mat::zeros(bgr.size(), CV_32FC3);
    cv::accumulate(bgr, sum_);
    if (++run_ < config_.frames)
        return false;
    sum_.convertTo(emptyTable_, CV_8UC3, 1.0 / run_);
    learnedAtS_ = timeS;
    ++learnings_;
    restartRun();
    return true;
}

} // namespace sorter
