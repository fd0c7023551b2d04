// The Grading tab's histogram of recent fruit diameters: each bar in the colour of the grade its
// sizes fall in, every grading threshold drawn on it in the colour of the grade it opens or
// closes, ticks on whole millimetres. In mm in both modes (paper mode draws G and M as the
// diameters they mean at the camera's height; the axis says so). It counts each fruit once: the
// last 300 the loop has handled and those in the current frame.
#pragma once

#include "core/vision/Detector.h"

#include <QChartView>
#include <QColor>

#include <deque>
#include <limits>
#include <vector>

class QAreaSeries;
class QLineSeries;
class QTimer;
class QValueAxis;

namespace sorter::ui {

class SizeHistogram : public QChartView {
    Q_OBJECT
  public:
    struct Threshold {
        double at; // mm of diameter
        QColor color;
    };
    // A grade's sizes [fromMm, toMm): bars whose middle lies there take its colour (grey
    // outside every band).
    struct Band {
        double fromMm, toMm;
        QColor color;
    };
    explicit SizeHistogram(QWidget* parent = nullptr);

    // What the bars count: the fruit's diameter (mm), or its skin's hue (deg, after white
    // balance; fruit whose skin was not measured are left out).
    enum class Measure { Diameter, Hue };
    void setMeasure(Measure m);
    Measure measure() const { return measure_; }

    void addHandled(double diameterMm, double hueDeg = std::numeric_limits<double>::quiet_NaN());
    void setCurrent(const std::vector<Detection>& detections);
    // The grading drawn: its thresholds, its grades' bands and the axis title; drawn at once.
    void setGrading(const std::vector<Threshold>& thresholds, const std::vector<Band>& bands,
                    const QString& axisTitle);
    const std::vector<Threshold>& thresholds() const { return thresholds_; }
    // For tests: the colour of the bar over `diameterMm`, as drawn; the axis' tick step.
    QColor barColorAt(double diameterMm) const;
    double tickStepMm() const { return tickStep_; }
    QString axisTitle() const;

  private:
    void replot();
    void replotSoon();
    // The axis: wide enough for every threshold and every fruit seen, in whole 5 mm.
    void diameterRange(double& lo, double& hi) const;

    struct Fruit {
        double diameterMm, hueDeg;
    };
    double valueOf(const Fruit& f) const;
    std::deque<Fruit> handled_;
    std::vector<Fruit> current_;
    Measure measure_ = Measure::Diameter;
    std::vector<Threshold> thresholds_;
    std::vector<Band> bands_;
    std::vector<QAreaSeries*> bars_; // one per colour drawn, reused
    std::vector<QLineSeries*> lines_;
    QValueAxis *axisX_ = nullptr, *axisY_ = nullptr;
    QTimer* replotTimer_ = nullptr;
    double tickStep_ = 5;
};

} // namespace sorter::ui
