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

#include "calibration/CalibrationWorker.h"
#include "calibration/CaptureGuide.h"
#include "core/CameraModel.h"
#include "io/CalibrationFile.h"

#include <QImage>
#include <QWizard>

#include <optional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;
class QChartView;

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
    int capturedViews() const { return int(views_.size()); }
    const std::optional<CalibrationResult>& result() const { return result_; }
    const std::optional<TablePose>& tablePose() const { return tablePose_; }
    QString savedPath() const { return saved_; }
    void setFrameIntervalMs(int ms);
    bool busy() const;

  signals:
    void calibrationSaved(const QString& path);

  protected:
    void initializePage(int id) override;
    bool validateCurrentPage() override;

  private:
    void nextFrame();
    void onFrame(const BoardFrame& f);
    void capture(bool automatic);
    void refreshViews();
    void startCalibration();
    void onCalibrated(const CalibrationOutcome& outcome);
    void onTable(const TableOutcome& outcome);
    void showResults();
    void findTable();
    bool save();
    BoardSpec board() const;
    QImage drawFrame(const BoardFrame& f) const;
    cv::Size imageSize() const;

    CalibrationWorker* worker_;
    CameraModel camera_;
    QString defaultPath_;
    // Board page.
    QSpinBox *cols_ = nullptr, *rows_ = nullptr;
    QDoubleSpinBox* square_ = nullptr;
    // Capture page.
    QLabel *live_ = nullptr, *coverage_ = nullptr, *guidance_ = nullptr;
    QListWidget* viewList_ = nullptr;
    QCheckBox* auto_ = nullptr;
    QPushButton *captureButton_ = nullptr, *removeButton_ = nullptr;
    QTimer* frameTimer_ = nullptr;
    bool grabbing_ = false; // a frame requested and not yet shown
    std::optional<BoardFrame> last_;
    std::vector<cv::Point2f> lastCaptured_; // the corners of the last view captured
    std::vector<CalibrationView> views_;
    std::vector<BoardDetection> viewQuality_;
    int captureCount_ = 0;
    // Calibrate page.
    QComboBox* model_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* calibrateStatus_ = nullptr;
    QPushButton *calibrateButton_ = nullptr, *cancelButton_ = nullptr;
    bool calibrating_ = false, cancelled_ = false;
    quint64 jobId_ = 0;
    std::optional<CalibrationResult> result_;
    // Results page.
    QLabel *intrinsics_ = nullptr, *verdict_ = nullptr, *preview_ = nullptr;
    QChartView* perView_ = nullptr;
    cv::Mat undistorted_;
    // Table page.
    QLabel *tableImage_ = nullptr, *tableStatus_ = nullptr;
    QDoubleSpinBox *cornerX_ = nullptr, *cornerY_ = nullptr;
    QPushButton* findButton_ = nullptr;
    std::optional<TablePose> tablePose_;
    // Save page.
    QLineEdit* path_ = nullptr;
    QLabel* saveStatus_ = nullptr;
    QString saved_;
};

} // namespace sorter::ui
