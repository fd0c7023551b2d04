// The operator's main window. For now it shows the cell's hardware model; the live view, panels and
// the sorting loop join it in later issues.
#pragma once

#include "core/ArmModel.h"
#include "core/CameraModel.h"

#include <QMainWindow>

namespace sorter::ui {

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(const ArmModel& arm = ArmModel::paper(),
                        const CameraModel& camera = CameraModel::paper(),
                        QWidget* parent = nullptr);
};

} // namespace sorter::ui
