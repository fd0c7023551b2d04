// The Grading tab's histogram of recent fruit sizes (diameter, or the paper's sensor area) with
// every grading threshold drawn on it in the colour of the grade it opens or closes. It counts
// each fruit once: the last 300 the loop has handled and those in the current frame.
#pragma once

#include "core/vision/Detector.h"

#include <QChartView>
#include <QColor>

#include <deque>
#include <vector>

class QLineSeries;
class QTimer;
class QValueAxis;

namespace sorter::ui {

class SizeHistogram : public QChartView {
    Q_OBJECT
  public:
    struct Threshold {
        double at; // mm, or mm^2 by the paper's area
        QColor color;
    };
    explicit SizeHistogram(QWidget* parent = nullptr);

    void addHandled(double diameterMm, double sensorAreaMm2);
    void setCurrent(const std::vector<Detection>& detections);
    // The axis (area in paper mode, else diameter) and the lines; drawn at once.
    void setThresholds(bool paper, const std::vector<Threshold>& thresholds);
    const std::vector<Threshold>& thresholds() const { return thresholds_; }

  private:
    void replot();
    void replotSoon();
    // The diameter axis: wide enough for every threshold and every fruit seen.
    void diameterRange(double& lo, double& hi) const;

    struct Size {
        double diameterMm, areaMm2;
    };
    std::deque<Size> handled_;
    std::vector<Size> current_;
    bool paper_ = false;
    std::vector<Threshold> thresholds_;
    QLineSeries* bars_ = nullptr;
    std::vector<QLineSeries*> lines_;
    QValueAxis *axisX_ = nullptr, *axisY_ = nullptr;
    QTimer* replotTimer_ = nullptr;
};

} // namespace sorter::ui
