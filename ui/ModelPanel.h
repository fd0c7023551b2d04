// The Model tab: the arm's D-H table, the camera in use with the calibration it came from (file,
// date, RMS, table pose, projection uncertainty), and the arm's calibration (the base's place on
// the table, when and how it was measured, its held-out error), each updated when it changes.
#pragma once

#include "core/ArmModel.h"
#include "core/CameraModel.h"
#include "io/CalibrationFile.h"
#include "io/CellFile.h"

#include <QWidget>

#include <optional>

class QLabel;
class QPushButton;

namespace sorter::ui {

class ModelPanel : public QWidget {
    Q_OBJECT
  public:
    ModelPanel(const ArmModel& arm, QWidget* parent = nullptr);

    // The camera the cell uses now; `file` and `record` when a calibration gave it.
    void showCamera(const CameraModel& camera, const QString& file,
                    const std::optional<CalibrationRecord>& record);
    // The cell file in use: its base pose and arm calibration record.
    void showArm(const CellFile& cell);

  signals:
    void locateArmRequested();

  private:
    QLabel *cameraSource_ = nullptr, *cameraFit_ = nullptr, *intrinsics_ = nullptr,
           *height_ = nullptr;
    QLabel *base_ = nullptr, *armCalibration_ = nullptr;
    QPushButton* locate_ = nullptr;
};

} // namespace sorter::ui
