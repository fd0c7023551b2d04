// The calibration wizard over the calibration library: board spec, live capture (corners drawn on
// the feed, the coverage map filling up, Capture and auto-capture when the board is still and the
// view adds coverage, per-view quality, views removable), calibrate (off the GUI thread, with
// progress and Cancel), results (intrinsics with uncertainty, per-view errors, an undistorted
// preview, a verdict), the table pose from the board lying on the table, and save.
//
// Its camera is its worker's: in simulation a rendered chessboard that moves from pose to pose (so
// that the wizard can be shown and tested without hardware), otherwise the line's camera, a video
// or a folder of photographs. Every frame, the calibration and the table pose are the worker's
// work in its thread; the GUI thread only shows the answers.
#pragma once

#include "ui/CalibrationPages.h"

#include <QWizard>

#include <optional>

namespace sorter::ui {

class CalibrationWizard : public QWizard {
    Q_OBJECT
  public:
    enum Page { BoardPage, CapturePage, CalibratePage, ResultsPage, TablePage, SavePage };

    // `worker` (in its own thread) is taken over: the wizard deletes it when it goes. `nominal`
    // is the camera as the cell knows it (the calibration replaces its intrinsics, the table
    // pose its placement); `savePath` the default file.
    CalibrationWizard(CalibrationWorker* worker, const CameraModel& nominal,
                      const QString& savePath, QWidget* parent = nullptr);
    ~CalibrationWizard() override;

    // For tests and for the operator's eyes.
    int capturedViews() const { return int(session_.views.size()); }
    const std::optional<CalibrationResult>& result() const { return session_.result; }
    const std::optional<TablePose>& tablePose() const { return session_.tablePose; }
    QString savedPath() const { return session_.saved; }
    void setFrameIntervalMs(int ms);
    bool busy() const { return session_.calibrating; }

  signals:
    void calibrationSaved(const QString& path);

  private:
    CalibrationSession session_;
    ui::CapturePage* capture_ = nullptr;
};

} // namespace sorter::ui
