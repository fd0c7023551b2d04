// The cell panel: the engineer's editor of the cell file, the servo map (channel, pulse at zero,
// us per degree with its sign, pulse and angle limits, speed, per servo), the bins' drop points and
// radius, the waiting pose, the gripper's angles, the approach height and where the base stands.
// Save as... writes a cell file (atomically, checked as a start reads it); the application then
// starts on it. Use now hands the checked cell to the application, which takes it only while the
// loop is at rest, on a new controller that must be enabled again: the arm never switches servo
// maps under way.
#pragma once

#include "core/ArmModel.h"
#include "io/CellFile.h"

#include <QWidget>

#include <array>
#include <map>

class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QHBoxLayout;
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
    // Checks the edited cell as a start would and asks for it to be used now (useRequested);
    // empty, or why it was not asked.
    QString useNow();
    // The application's answer to useRequested.
    void cellApplied(const CellFile& cell);
    void cellRefused(const QString& why);
    QString status() const;
    // Save as...: asks where, then writes the edited cell there.
    void saveAs();

  signals:
    void cellSaved(const QString& path);
    void useRequested(const sorter::CellFile& cell);

  private:
    QGroupBox* servoBox();
    QGroupBox* binBox();
    QGroupBox* armBox();
    QHBoxLayout* buttonRow();
    Result<CellFile> checked() const;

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
    QComboBox* board_ = nullptr;
    static constexpr int kValueRows = 7;            // the rows of numbers under Channel
    std::map<const QDoubleSpinBox*, double> shown_; // what setCell() put in each box
    double exactOr(const QDoubleSpinBox* box, double original) const;
};

} // namespace sorter::ui
