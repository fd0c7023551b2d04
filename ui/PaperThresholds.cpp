// Paper thresholds: slider units are 1e-4 mm^2.
#include "PaperThresholds.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>

#include <cmath>

namespace sorter::ui {

namespace {
constexpr double kAreaStep = 1e-4; // mm^2 per slider step
}

PaperThresholds::PaperThresholds(QWidget* parent) : QWidget(parent) {
    auto* form = new QFormLayout(this);
    form->setContentsMargins(0, 0, 0, 0);
    addRow(lowSlider_, lowSpin_, QStringLiteral("low"), tr("G (small below)"));
    addRow(highSlider_, highSpin_, QStringLiteral("high"), tr("M (large above)"));
}

void PaperThresholds::addRow(QSlider*& slider, QDoubleSpinBox*& spin, const QString& name,
                             const QString& label) {
    slider = new QSlider(Qt::Horizontal, this);
    slider->setObjectName(name + QStringLiteral("Slider"));
    slider->setRange(200, 1500);
    spin = new QDoubleSpinBox(this);
    spin->setObjectName(name + QStringLiteral("Spin"));
    spin->setKeyboardTracking(false);
    spin->setDecimals(4);
    spin->setRange(0.02, 0.15);
    spin->setSingleStep(kAreaStep * 5);
    spin->setSuffix(QStringLiteral(" mm\u00b2"));
    auto* row = new QHBoxLayout;
    row->addWidget(slider, 1);
    row->addWidget(spin);
    static_cast<QFormLayout*>(layout())->addRow(new QLabel(label, this), row);
    connect(slider, &QSlider::valueChanged, this, [this, spin](int v) {
        if (updating_)
            return;
        updating_ = true;
        spin->setValue(v * kAreaStep);
        updating_ = false;
        emit changed();
    });
    connect(spin, &QDoubleSpinBox::valueChanged, this, [this, slider](double v) {
        if (updating_)
            return;
        updating_ = true;
        slider->setValue(int(std::lround(v / kAreaStep)));
        updating_ = false;
        emit changed();
    });
}

void PaperThresholds::setValues(double gMm2, double mMm2) {
    updating_ = true;
    lowSpin_->setValue(gMm2);
    highSpin_->setValue(mMm2);
    lowSlider_->setValue(int(std::lround(gMm2 / kAreaStep)));
    highSlider_->setValue(int(std::lround(mMm2 / kAreaStep)));
    updating_ = false;
}

double PaperThresholds::g() const {
    return lowSpin_->value();
}

double PaperThresholds::m() const {
    return highSpin_->value();
}

} // namespace sorter::ui
