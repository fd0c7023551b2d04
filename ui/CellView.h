// The simulated cell, drawn: a top view of the table (camera's view, the arm's links, the bins
// with their counts, the fruit) and a side view of the arm in its vertical plane. It follows the
// simulated servos as they really move (servo error included).
#pragma once

#include "cell/CellTypes.h"

#include <QWidget>

#include <functional>

namespace sorter::ui {

class CellView : public QWidget {
    Q_OBJECT
  public:
    CellView(const ArmModel& arm, const CellLayout& layout, const PickPlaceConfig& pick,
             const Eigen::AlignedBox2d& viewMm, QWidget* parent = nullptr);

    void setSnapshot(const CellSnapshot& snapshot);
    const CellSnapshot& snapshot() const { return snapshot_; }
    void setAngles(const ServoAngles& actual);
    // The grading in force: a fruit is drawn in the colour of its true grade, a bin in that of
    // the first grade it takes.
    void setGrading(const DetectorConfig& grading);
    void setCell(const CellLayout& layout, const PickPlaceConfig& pick);

    QSize sizeHint() const override { return {420, 300}; }

  protected:
    void paintEvent(QPaintEvent*) override;

  private:
    ArmModel arm_;
    CellLayout layout_;
    PickPlaceConfig pick_;
    Eigen::AlignedBox2d view_;
    CellSnapshot snapshot_;
    ServoAngles angles_;
    GradeTable table_ = GradeTable::threeClass();

    QColor fruitColor(const SceneFruit& fruit) const;
    QColor binColor(int bin) const;
};

} // namespace sorter::ui
