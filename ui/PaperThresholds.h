// The paper's thresholds G and M (sensor area, mm^2), each on a slider and a spin box that follow
// each other. changed() on an edit by the operator, not on setValues().
#pragma once

#include <QWidget>

class QDoubleSpinBox;
class QLabel;
class QSlider;

namespace sorter::ui {

class PaperThresholds : public QWidget {
    Q_OBJECT
  public:
    explicit PaperThresholds(QWidget* parent = nullptr);
    void setValues(double gMm2, double mMm2);
    double g() const;
    double m() const;

  signals:
    void changed();

  private:
    void addRow(QSlider*& slider, QDoubleSpinBox*& spin, const QString& name, const QString& label);
    QSlider *lowSlider_ = nullptr, *highSlider_ = nullptr;
    QDoubleSpinBox *lowSpin_ = nullptr, *highSpin_ = nullptr;
    bool updating_ = false;
};

} // namespace sorter::ui
