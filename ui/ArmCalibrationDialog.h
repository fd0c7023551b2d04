// "Locate the arm": the camera-based calibration of the arm to the table, run by the cell in its
// calibration thread. The operator chooses the number of poses and starts; each pose's progress
// comes as it is reached; at the end, the residual and held-out error per pose, the parameters
// with their deviations, the verdict, and Apply (the loop takes the result at once) or Cancel.
// Touch-off is `sorter-cli arm-calibrate --method touch` for now (see the README).
#pragma once

#include "calibration/ArmCalibrationRun.h"

#include <QDialog>

#include <memory>
#include <optional>

class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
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
    ArmCalibrationDialog(Cell* cell, QWidget* parent = nullptr);
    ~ArmCalibrationDialog() override;
    const std::optional<ArmRunReport>& report() const { return report_; }

  public slots:
    void start();
    void cancelRun();
    void apply();

  signals:
    void applied(const QString& summary);

  private:
    void finished(const ArmRunReport& report);
    void failed(const QString& why);
    void showReport(const ArmRunReport& report);
    void running(bool on);

    Cell* cell_;
    QSpinBox* poses_ = nullptr;
    QPushButton *start_ = nullptr, *cancel_ = nullptr, *apply_ = nullptr, *close_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel *status_ = nullptr, *summary_ = nullptr;
    QTableWidget* table_ = nullptr;
    ArmCalibrationWorker* worker_ = nullptr;
    std::shared_ptr<ArmRunShared> shared_;
    std::optional<ArmRunReport> report_;
};

} // namespace sorter::ui
