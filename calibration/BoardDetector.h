// Finding the board's corners in a photo: OpenCV's detectors in a bounded sequence on a reduced
// copy (fast on 12 MP), refined at full resolution; a board larger than the one asked for refused.
#pragma once

#include "BoardSpec.h"

#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

namespace sorter {

struct BoardDetection {
    bool found = false;
    std::vector<cv::Point2f> corners; // full-resolution pixels, in objectPoints() order
    // The stage that found it: "sector-based" (findChessboardCornersSB, normalised), "sector-based,
    // plain", "sector-based, exhaustive" or "classic, adaptive" (findChessboardCorners).
    std::string detector;
    std::vector<std::string> tried; // the stages run, in order (the last found it, if found)
    std::vector<double> stageMs;    // the time each took (waited for, the classic one)
    std::string reason;             // why not found
    double elapsedMs = 0;           // the whole search, refinement included
    double spacingPx = 0;           // smallest distance between neighbouring corners
    double blurPx = 0;              // median edge spread (Gaussian sigma) between squares
};

struct BoardSearch {
    // A board whose edges spread over more than this fraction of the corner spacing (and over
    // 2 px) is refused as blurred: its corners would not be trustworthy.
    double maxBlurFraction = 0.08;
    // The search gives up when this is spent: no stage starts after it, and the classic stage (the
    // one that can take seconds on a board of the wrong size) is waited for no longer than it.
    double budgetMs = 2500;

    // For frames a person waits on (the wizard's live view): a second, most of it the three
    // sector-based stages, so that a frame without a board does not hold the view up.
    static BoardSearch live() { return {0.08, 1000}; }
    // For photographs and files (a batch whose result must not depend on how busy the machine
    // is): ten seconds an image, in which every board the stages can find is found here.
    static BoardSearch batch() { return {0.08, 10000}; }
};

// The stages in order, each tried only if the ones before found nothing: sector-based with
// normalisation, without, exhaustive; then the classic detector with adaptive thresholding (as
// cv::findChessboardCorners's defaults), on a copy at most 640 px wide so that its search stays
// bounded. A detection whose grid goes on past an edge (a larger board) is refused.
BoardDetection detectBoard(const cv::Mat& image, const BoardSpec& board,
                           const BoardSearch& search = {});

// detectBoard on each of `count` images, on all cores, the results in order. `image(i)` gives the
// i-th (read from a file, say; called from any of the threads, once per image); each task holds
// one image at a time, so that twenty 12 MP photos are never all in memory at once.
std::vector<BoardDetection> detectBoards(int count, const std::function<cv::Mat(int)>& image,
                                         const BoardSpec& board, const BoardSearch& search = {});

} // namespace sorter
