// The cell panel: the engineer's editor of the cell file, the servo map (channel, pulse at zero,
// us per degree with its sign, pulse and angle limits, speed, per servo), the bins' drop points and
// radius, the waiting pose, the gripper's angles, the approach height and where the base stands.
// Save as... writes a cell file (atomically, read back before it is reported saved); the
// application then starts on it. The cell in use changes only at a start: the arm never switches
// servo maps under way.
#pragma once

#include "core/ArmModel.h"
#include "core/io/CellFile.h"

#include <QWidget>

#include <array>
#include <map>

class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace sorter::ui {

class CellPanel : public QWidget {
    Q_OBJECT
  public:
    // `inUse` is the cell the arm runs on; `path` its file (empty: the built-in cell).
    CellPanel(const ArmModel& arm, const CellFile& inUse, const QString& path,
              QWidget* parent = nullptr);

    CellFile edited() const;
    void setCell(const CellFile& cell);
    // Writes the edited cell to `path`. Empty on success, else why (nothing written then).
    QString saveTo(const QString& path);
    QString status() const;

  signals:
    void cellSaved(const QString& path);

  private:
    void saveAs();

    ArmModel arm_;
    CellFile inUse_;
    QString inUsePath_;
    struct ServoRow {
        QSpinBox* channel = nullptr;
        std::array<QDoubleSpinBox*, 7>
            values{}; // zero, us/deg, pulse min/max, angle min/max, speed
    };
    std::array<ServoRow, kServoCount> servos_{};
    std::array<std::array<QDoubleSpinBox*, 3>, 3> bins_{};
    QDoubleSpinBox* binRadius_ = nullptr;
    std::array<QDoubleSpinBox*, kArmJoints> wait_{};
    QDoubleSpinBox *gripperOpen_ = nullptr, *gripperClosed_ = nullptr, *approach_ = nullptr;
    QDoubleSpinBox *baseX_ = nullptr, *baseY_ = nullptr, *baseYaw_ = nullptr;
    QLabel* status_ = nullptr;
    std::map<const QDoubleSpinBox*, double> shown_; // what setCell() put in each box
    double exactOr(const QDoubleSpinBox* box, double original) const;
};

} // namespace sorter::ui
