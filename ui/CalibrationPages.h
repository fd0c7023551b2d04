// The calibration wizard's pages, one QWizardPage each, over what they share: the session (the
// worker, the board, the captured views, the result, the table pose). Each page owns its widgets
// and says when it is complete; the wizard only puts them in order.
#pragma once

#include "calibration/CalibrationWorker.h"
#include "calibration/CaptureGuide.h"
#include "core/CameraModel.h"

#include <QImage>
#include <QWizardPage>

#include <optional>
#include <vector>

class QCheckBox;
class QChartView;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;

namespace sorter::ui {

// What the pages share, owned by the wizard. GUI thread only.
struct CalibrationSession {
    CalibrationWorker* worker = nullptr; // in its own thread; requests by queued calls
    CameraModel nominal;                 // the camera as the cell knows it
    BoardSpec board;                     // as the board page says
    std::vector<CalibrationView> views;
    std::vector<BoardDetection> viewQuality; // of each view, as captured
    std::optional<BoardFrame> last;          // the last frame shown
    std::optional<CalibrationResult> result;
    cv::Mat undistorted;        // the last frame, undistorted by the result
    UncertaintyMap uncertainty; // the result's projection uncertainty (px)
    bool calibrating = false;
    std::optional<TablePose> tablePose;
    QString saved; // where it was saved

    cv::Size imageSize() const;
    // A frame with its board's corners drawn, the first corner ringed (or why there is none).
    QImage drawFrame(const BoardFrame& f) const;
};

class BoardPage : public QWizardPage {
    Q_OBJECT
  public:
    BoardPage(CalibrationSession& session, QWidget* parent = nullptr);

  private:
    void update();
    CalibrationSession& s_;
    QSpinBox *cols_ = nullptr, *rows_ = nullptr;
    QDoubleSpinBox* square_ = nullptr;
};

class CapturePage : public QWizardPage {
    Q_OBJECT
  public:
    CapturePage(CalibrationSession& session, QWidget* parent = nullptr);
    bool isComplete() const override;
    void initializePage() override;
    void cleanupPage() override;
    void setFrameIntervalMs(int ms);
    void stopFrames(); // the wizard left this page (or goes)

  private:
    void nextFrame();
    void onFrame(const BoardFrame& f);
    bool addsCoverage(const BoardFrame& f) const;
    void capture(bool automatic);
    void refreshViews();

    CalibrationSession& s_;
    QLabel *live_ = nullptr, *coverage_ = nullptr, *guidance_ = nullptr;
    QListWidget* viewList_ = nullptr;
    QCheckBox* auto_ = nullptr;
    QPushButton *captureButton_ = nullptr, *removeButton_ = nullptr;
    QTimer* frameTimer_ = nullptr;
    bool grabbing_ = false;                 // a frame requested and not yet shown
    std::vector<cv::Point2f> lastCaptured_; // the corners of the last view captured
    int captureCount_ = 0;
};

class CalibratePage : public QWizardPage {
    Q_OBJECT
  public:
    CalibratePage(CalibrationSession& session, QWidget* parent = nullptr);
    bool isComplete() const override;
    // Calibrates at once on arrival (again if the views changed since): no extra click.
    void initializePage() override;

  private:
    void start();
    void onCalibrated(const CalibrationOutcome& outcome);

    CalibrationSession& s_;
    QComboBox* model_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* status_ = nullptr;
    QPushButton *calibrateButton_ = nullptr, *cancelButton_ = nullptr;
    bool cancelled_ = false;
    quint64 jobId_ = 0;
    std::size_t calibratedViews_ = 0; // the views the result came from
};

class ResultsPage : public QWizardPage {
    Q_OBJECT
  public:
    ResultsPage(CalibrationSession& session, QWidget* parent = nullptr);
    void initializePage() override;

  private:
    void showChart(const CalibrationResult& r);

    CalibrationSession& s_;
    QLabel *intrinsics_ = nullptr, *verdict_ = nullptr, *preview_ = nullptr,
           *uncertainty_ = nullptr;
    QChartView* perView_ = nullptr;
};

class TablePage : public QWizardPage {
    Q_OBJECT
  public:
    TablePage(CalibrationSession& session, QWidget* parent = nullptr);
    void initializePage() override;

  private:
    void find();
    void onTable(const TableOutcome& outcome);

    CalibrationSession& s_;
    QLabel *image_ = nullptr, *status_ = nullptr;
    QDoubleSpinBox *cornerX_ = nullptr, *cornerY_ = nullptr;
    QPushButton* findButton_ = nullptr;
};

class SavePage : public QWizardPage {
    Q_OBJECT
  public:
    SavePage(CalibrationSession& session, const QString& defaultPath, QWidget* parent = nullptr);
    void initializePage() override;
    // Finish: the worker writes the calibration atomically and reads it back; the page stays
    // (saying so) until it has, then finishes the wizard, or says why not.
    bool validatePage() override;

  signals:
    void saved(const QString& path);

  private:
    void onSaved(const QString& path, const QString& error);

    CalibrationSession& s_;
    QLineEdit* path_ = nullptr;
    QLabel* status_ = nullptr;
    bool saving_ = false;
    QString written_; // the file saved and read back, with the result as it is now
};

} // namespace sorter::ui
