// Overlays: each detection's outline and label drawn in its grade's colour on a copy of the frame.
#pragma once

#include "Detector.h"

#include <opencv2/core.hpp>

#include <vector>

namespace sorter {

struct OverlayStyle {
    bool labels = true;  // grade, size and position next to each fruit
    int nextTarget = -1; // index of the detection to mark as the next pick, -1 for none
};

// Draws on `frame` (BGR) in place. Line widths and text scale follow the frame size.
void drawDetections(cv::Mat& frame, const std::vector<Detection>& detections,
                    const Detector& detector, const OverlayStyle& style = {});

} // namespace sorter
