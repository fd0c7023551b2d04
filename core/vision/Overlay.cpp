// Overlay drawing with OpenCV's primitives.
#include "Overlay.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

namespace sorter {

void drawDetections(cv::Mat& frame, const std::vector<Detection>& detections,
                    const Detector& detector, const OverlayStyle& style) {
    const double scale = std::max(0.4, frame.cols / 1600.0);
    const int thickness = std::max(1, int(std::lround(2 * scale)));
    for (std::size_t i = 0; i < detections.size(); ++i) {
        const Detection& d = detections[i];
        const cv::Scalar color(d.color.b, d.color.g, d.color.r);
        if (!d.outline.empty())
            cv::polylines(frame, d.outline, true, color, thickness, cv::LINE_AA);
        const cv::Point c(int(std::lround(d.centroidPx.x())), int(std::lround(d.centroidPx.y())));
        cv::drawMarker(frame, c, color, cv::MARKER_CROSS, int(12 * scale), thickness);
        if (int(i) == style.nextTarget)
            cv::circle(frame, c, int(30 * scale), cv::Scalar(255, 255, 255), thickness + 1,
                       cv::LINE_AA);
        if (!style.labels)
            continue;
        char text[96];
        if (detector.config().grading.mode == GradingMode::Paper)
            std::snprintf(text, sizeof text, "%s S=%.4f", detector.gradeName(d).c_str(),
                          d.sensorAreaMm2);
        else
            std::snprintf(text, sizeof text, "%s %.1f mm", detector.gradeName(d).c_str(),
                          d.diameterMm);
        char where[64];
        std::snprintf(where, sizeof where, "(%.0f, %.0f)", d.tableMm.x(), d.tableMm.y());
        const cv::Rect box =
            d.outline.empty() ? cv::Rect(c, cv::Size(1, 1)) : cv::boundingRect(d.outline);
        const cv::Point at(box.x, std::max(int(14 * scale), box.y - int(6 * scale)));
        for (int pass = 0; pass < 2; ++pass) {
            const cv::Scalar ink = pass == 0 ? cv::Scalar(0, 0, 0) : color;
            const int t = pass == 0 ? thickness + 2 : thickness;
            cv::putText(frame, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5 * scale, ink, t,
                        cv::LINE_AA);
            if (d.located)
                cv::putText(frame, where, cv::Point(box.x, box.y + box.height + int(16 * scale)),
                            cv::FONT_HERSHEY_SIMPLEX, 0.45 * scale, ink, t, cv::LINE_AA);
        }
    }
}

} // namespace sorter
