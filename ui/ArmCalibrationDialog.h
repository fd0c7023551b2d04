// "Locate the arm": the arm's calibration to the table, two ways.
// - Camera: run by the cell in its calibration thread; the operator chooses the number of poses
//   and starts; each pose's progress comes as it is reached.
// - Touch-off: the operator jogs the claw's tip onto each of eight marks on the table (with the
//   jog panel inside the dialog) and confirms it; Solve when four or more are touched.
// Either way, at the end: the residual and held-out error per pose or point, the solved base and
// zeros, the verdict, and Apply (the loop takes the result at once) or Close (nothing changed).
#pragma once

#include "calibration/ArmCalibrationCell.h"
#include "calibration/ArmCalibrationRun.h"
#include "cell/CellTypes.h"

#include <QDialog>

#include <memory>
#include <optional>

class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableWidget;

namespace sorter {
class Cell;
class ArmCalibrationWorker;
struct ArmRunShared;
} // namespace sorter

namespace sorter::ui {

class ArmCalibrationDialog : public QDialog {
    Q_OBJECT
  public:
    // `cellPath`: the cell file in use, where Apply also writes the result (empty: the built-in
    // cell, kept only until the Cell tab saves it).
    ArmCalibrationDialog(Cell* cell, const QString& cellPath, QWidget* parent = nullptr);
    ~ArmCalibrationDialog() override;
    const std::optional<ArmRunReport>& report() const { return report_; }

    // Touch-off: the marks to touch (table mm) and the row now selected.
    const std::vector<TouchMark>& marks() const { return marks_; }
    void selectMark(int row);
    // The arm's pose as the cell last reported it (what Touched records).
    const ArmPose& lastPose() const { return pose_; }

    // While a run moves the arm, closing the dialog (Esc, the window's X) cancels the run first
    // and closes when it has ended.
    void reject() override;

  public slots:
    void start();
    void cancelRun();
    void apply();
    void touched(); // the selected mark touched at the pose the arm now holds
    void solveTouches();

  signals:
    void applied(const QString& summary);

  private:
    void finished(const ArmRunReport& report);
    void failed(const QString& why);
    void showReport(const ArmRunReport& report);
    void running(bool on);
    QWidget* cameraPage();
    QWidget* touchPage();
    void showMarks();

    Cell* cell_;
    QString cellPath_;
    QSpinBox* poses_ = nullptr;
    QPushButton *start_ = nullptr, *cancel_ = nullptr, *apply_ = nullptr, *close_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel *status_ = nullptr, *summary_ = nullptr;
    QTableWidget* table_ = nullptr;
    QTabWidget* methods_ = nullptr;
    QTableWidget* marksTable_ = nullptr;
    QPushButton *touched_ = nullptr, *solve_ = nullptr;
    QLabel* touchStatus_ = nullptr;
    std::vector<TouchMark> marks_;
    ArmPose pose_;                         // as the cell last reported it
    std::shared_ptr<ArmRunShared> shared_; // while a run is under way
    bool closeWhenEnded_ = false;
    std::optional<ArmRunReport> report_;
};

} // namespace sorter::ui
