// The size histogram: bars of a whole-millimetre width, coloured by grade; the thresholds as
// vertical lines.
#include "SizeHistogram.h"

#include <QAreaSeries>
#include <QChart>
#include <QLineSeries>
#include <QTimer>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <map>

namespace sorter::ui {

namespace {
constexpr double kMaxDiameterMm = 500;
const QColor kNoGrade(150, 150, 150);

// The first of `steps` that cuts `span` into at most `most` parts.
double stepFor(double span, int most, std::initializer_list<double> steps) {
    for (const double s : steps)
        if (span / s <= most)
            return s;
    return *(steps.end() - 1);
}
} // namespace

SizeHistogram::SizeHistogram(QWidget* parent) : QChartView(parent) {
    setObjectName(QStringLiteral("sizeHistogram"));
    auto* chart = new QChart;
    chart->legend()->hide();
    chart->setMargins(QMargins(2, 2, 2, 2));
    axisX_ = new QValueAxis;
    axisY_ = new QValueAxis;
    axisY_->setLabelFormat(QStringLiteral("%d"));
    axisY_->setTitleText(tr("fruit"));
    // Ticks on multiples of the step from 0: each label is the value it stands at.
    axisX_->setTickType(QValueAxis::TicksDynamic);
    axisX_->setTickAnchor(0);
    axisX_->setLabelFormat(QStringLiteral("%.0f"));
    axisX_->setTitleText(tr("diameter (mm)"));
    chart->addAxis(axisX_, Qt::AlignBottom);
    chart->addAxis(axisY_, Qt::AlignLeft);
    setChart(chart);
    setRenderHint(QPainter::Antialiasing);
    setMinimumHeight(150);
    replotTimer_ = new QTimer(this);
    replotTimer_->setSingleShot(true);
    replotTimer_->setInterval(200);
    connect(replotTimer_, &QTimer::timeout, this, &SizeHistogram::replot);
}

void SizeHistogram::setMeasure(Measure m) {
    measure_ = m;
    replot();
}

double SizeHistogram::valueOf(const Fruit& f) const {
    if (measure_ == Measure::Diameter)
        return f.diameterMm;
    // Red runs on through 0: a hue of 350 deg is drawn at -10.
    return f.hueDeg >= 300 ? f.hueDeg - 360 : f.hueDeg;
}

void SizeHistogram::addHandled(double diameterMm, double hueDeg) {
    handled_.push_back({diameterMm, hueDeg});
    while (handled_.size() > 300)
        handled_.pop_front();
    replotSoon();
}

void SizeHistogram::setCurrent(const std::vector<Detection>& detections) {
    current_.clear();
    for (const Detection& d : detections)
        if (d.usable())
            current_.push_back({d.diameterMm, d.colour.measured
                                                  ? d.colour.hueDeg
                                                  : std::numeric_limits<double>::quiet_NaN()});
    replotSoon();
}

void SizeHistogram::setGrading(const std::vector<Threshold>& thresholds,
                               const std::vector<Band>& bands, const QString& axisTitle) {
    thresholds_ = thresholds;
    bands_ = bands;
    axisX_->setTitleText(axisTitle);
    replot();
}

QString SizeHistogram::axisTitle() const {
    return axisX_->titleText();
}

QColor SizeHistogram::barColorAt(double diameterMm) const {
    for (const Band& b : bands_)
        if (diameterMm >= b.fromMm && diameterMm < b.toMm)
            return b.color;
    return kNoGrade;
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
    for (const Fruit& f : handled_)
        widen(valueOf(f));
    for (const Fruit& f : current_)
        widen(valueOf(f));
    lo = std::max(lo, measure_ == Measure::Diameter ? 0.0 : -60.0);
    hi = std::min(hi, measure_ == Measure::Diameter ? kMaxDiameterMm : 200.0);
}

void SizeHistogram::replot() {
    double lo = 30, hi = 80;
    if (measure_ == Measure::Hue) { // red to green, whatever the fruit
        lo = 0;
        hi = 140;
    }
    diameterRange(lo, hi);
    // Bars of 1, 2, 5 or 10 mm: at most 60 of them.
    const double w = stepFor(hi - lo, 60, {1.0, 2.0, 5.0, 10.0});
    const int bins = std::max(1, int(std::lround((hi - lo) / w)));
    std::vector<int> counts(std::size_t(bins), 0);
    auto count = [&](double d) {
        if (!std::isfinite(d))
            return; // a skin not measured
        const int b = int(std::floor((d - lo) / w));
        if (b >= 0 && b < bins)
            ++counts[std::size_t(b)];
    };
    for (const Fruit& f : handled_)
        count(valueOf(f));
    for (const Fruit& f : current_)
        count(valueOf(f));
    // A step outline per colour: its bars up, zero elsewhere.
    std::map<QRgb, QList<QPointF>> outlines;
    int top = 1;
    for (int b = 0; b < bins; ++b) {
        const int n = counts[std::size_t(b)];
        top = std::max(top, n);
        if (n == 0)
            continue;
        const double x0 = lo + b * w;
        QList<QPointF>& pts = outlines[barColorAt(x0 + 0.5 * w).rgb()];
        pts << QPointF(x0, 0) << QPointF(x0, n) << QPointF(x0 + w, n) << QPointF(x0 + w, 0);
    }
    std::size_t used = 0;
    for (const auto& [rgb, pts] : outlines) {
        if (used == bars_.size()) {
            auto* upper = new QLineSeries(this);
            auto* area = new QAreaSeries(upper);
            chart()->addSeries(area);
            area->attachAxis(axisX_);
            area->attachAxis(axisY_);
            bars_.push_back(area);
        }
        QAreaSeries* area = bars_[used++];
        const QColor c = QColor::fromRgb(rgb);
        area->setPen(QPen(c.darker(130), 1));
        area->setBrush(QColor(c.red(), c.green(), c.blue(), 170));
        area->upperSeries()->replace(pts);
        area->setVisible(true);
    }
    for (std::size_t i = used; i < bars_.size(); ++i) {
        bars_[i]->upperSeries()->clear();
        bars_[i]->setVisible(false);
    }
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
    tickStep_ = stepFor(hi - lo, 8, {5.0, 10.0, 20.0, 50.0, 100.0});
    axisX_->setRange(lo, hi);
    axisX_->setTickInterval(tickStep_);
    axisY_->setRange(0, yTop);
    axisY_->applyNiceNumbers(); // whole fruit counts on the ticks
}

} // namespace sorter::ui
