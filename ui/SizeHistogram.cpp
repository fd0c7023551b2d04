// The size histogram: 40 bars over the axis, the thresholds as vertical lines.
#include "SizeHistogram.h"

#include <QChart>
#include <QLineSeries>
#include <QTimer>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace sorter::ui {

namespace {
constexpr double kMaxDiameterMm = 500;
}

SizeHistogram::SizeHistogram(QWidget* parent) : QChartView(parent) {
    setObjectName(QStringLiteral("sizeHistogram"));
    auto* chart = new QChart;
    chart->legend()->hide();
    chart->setMargins(QMargins(2, 2, 2, 2));
    bars_ = new QLineSeries;
    bars_->setColor(QColor(90, 90, 90));
    chart->addSeries(bars_);
    axisX_ = new QValueAxis;
    axisY_ = new QValueAxis;
    axisY_->setLabelFormat(QStringLiteral("%d"));
    axisY_->setTitleText(tr("fruit"));
    chart->addAxis(axisX_, Qt::AlignBottom);
    chart->addAxis(axisY_, Qt::AlignLeft);
    bars_->attachAxis(axisX_);
    bars_->attachAxis(axisY_);
    setChart(chart);
    setRenderHint(QPainter::Antialiasing);
    setMinimumHeight(170);
    replotTimer_ = new QTimer(this);
    replotTimer_->setSingleShot(true);
    replotTimer_->setInterval(200);
    connect(replotTimer_, &QTimer::timeout, this, &SizeHistogram::replot);
}

void SizeHistogram::addHandled(double diameterMm, double sensorAreaMm2) {
    handled_.push_back({diameterMm, sensorAreaMm2});
    while (handled_.size() > 300)
        handled_.pop_front();
    replotSoon();
}

void SizeHistogram::setCurrent(const std::vector<Detection>& detections) {
    current_.clear();
    for (const Detection& d : detections)
        if (d.usable())
            current_.push_back({d.diameterMm, d.sensorAreaMm2});
    replotSoon();
}

void SizeHistogram::setThresholds(bool paper, const std::vector<Threshold>& thresholds) {
    paper_ = paper;
    thresholds_ = thresholds;
    replot();
}

void SizeHistogram::replotSoon() {
    if (!replotTimer_->isActive())
        replotTimer_->start();
}

void SizeHistogram::diameterRange(double& lo, double& hi) const {
    auto widen = [&](double v) {
        if (std::isfinite(v)) {
            lo = std::min(lo, std::floor((v - 5) / 5) * 5);
            hi = std::max(hi, std::ceil((v + 5) / 5) * 5);
        }
    };
    for (const Threshold& t : thresholds_)
        widen(t.at);
    for (const Size& s : handled_)
        widen(s.diameterMm);
    for (const Size& s : current_)
        widen(s.diameterMm);
    lo = std::max(lo, 0.0);
    hi = std::min(hi, kMaxDiameterMm);
}

void SizeHistogram::replot() {
    double lo = paper_ ? 0.02 : 30, hi = paper_ ? 0.12 : 80;
    if (!paper_)
        diameterRange(lo, hi);
    const int bins = 40;
    std::vector<int> counts(bins, 0);
    auto count = [&](const Size& s) {
        const double v = paper_ ? s.areaMm2 : s.diameterMm;
        const int b = int(std::floor((v - lo) / (hi - lo) * bins));
        if (b >= 0 && b < bins)
            ++counts[std::size_t(b)];
    };
    for (const Size& s : handled_)
        count(s);
    for (const Size& s : current_)
        count(s);
    QList<QPointF> pts;
    const double w = (hi - lo) / bins;
    int top = 1;
    for (int b = 0; b < bins; ++b) {
        const double x0 = lo + b * w;
        pts << QPointF(x0, 0) << QPointF(x0, counts[std::size_t(b)])
            << QPointF(x0 + w, counts[std::size_t(b)]) << QPointF(x0 + w, 0);
        top = std::max(top, counts[std::size_t(b)]);
    }
    bars_->replace(pts);
    const int yTop = std::max(4, int(std::ceil(top * 1.15)));
    while (lines_.size() < thresholds_.size()) {
        auto* line = new QLineSeries;
        chart()->addSeries(line);
        line->attachAxis(axisX_);
        line->attachAxis(axisY_);
        lines_.push_back(line);
    }
    for (std::size_t i = 0; i < lines_.size(); ++i) {
        QLineSeries* line = lines_[i];
        if (i < thresholds_.size()) {
            line->setPen(QPen(thresholds_[i].color, 2));
            line->replace({QPointF(thresholds_[i].at, 0), QPointF(thresholds_[i].at, yTop)});
        } else {
            line->clear();
        }
    }
    axisX_->setRange(lo, hi);
    axisX_->setLabelFormat(paper_ ? QStringLiteral("%.3f") : QStringLiteral("%.0f"));
    axisX_->setTitleText(paper_ ? tr("sensor area S (mm\u00b2)") : tr("diameter (mm)"));
    axisY_->setRange(0, yTop);
    axisY_->applyNiceNumbers(); // whole fruit counts on the ticks
}

} // namespace sorter::ui
