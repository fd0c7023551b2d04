// The operator's main window: the live view with grade overlays, the run controls and the
// E-STOP, and the panels (run statistics and the cell's drawing, grading, jog, connection, the
// hardware model), with the log below. It owns no worker and holds no pointer to one: it sends
// requests to the Cell and shows the values the Cell's signals carry.
#pragma once

#include "ConnectionPanel.h"
#include "cell/Cell.h"
#include "cell/CellTypes.h"
#include "cell/Documents.h"
#include "io/CellFile.h"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QPointer>

#include <functional>
#include <utility>
#include <vector>

class QAction;
class QCloseEvent;
class QLabel;
class QPushButton;
class QTabWidget;

namespace sorter::ui {

class ArmCalibrationDialog;
class CalibrationWizard;
class ModelPanel;
class RecordsPanel;
class CellPanel;
class CellView;
class GradingPanel;
class JogPanel;
class LiveView;
class LogPanel;
class StatisticsPanel;

struct CellHandles {
    // The cell shown: requests go to it, its signals come back. Its configuration and cell file
    // (Cell::config(), Cell::cellFile()) are the ones the window shows; it keeps no copy.
    Cell* cell = nullptr;
    CameraModel camera = CameraModel::paper();
    Eigen::AlignedBox2d viewMm; // the table area the camera sees
    QStringList profileFolders; // shipped profiles first; the last is the operator's own
    QString gradeTableFolder;   // where "Open table..." starts (the shipped grade tables)
    QString calibrationPath;    // where the wizard saves a calibration
    QString cellPath;           // the cell file's path; empty: the built-in cell
};

class StateBanner;

// The README's operator sections (the application and its calibration wizard) as the help
// page's Markdown, without its screenshots; empty when `readme` has no such section.
QString operatorGuideMarkdown(const QString& readme);

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(const CellHandles& cell, QWidget* parent = nullptr);
    ~MainWindow() override;

    // After the cell put the arm on another cell (or refused to).
    void cellApplied(const CellFile& cell);
    void cellRefused(const QString& why);
    LogPanel* logPanel() const { return log_; }
    // A file found at start (a remembered cell, calibration or profile) that cannot be used: the
    // reason goes to the log and `what` ("calibration", "cell file") to a warning that stays in
    // the status bar, so that a start on defaults is never silent.
    void warnAtStart(const QString& what, const QString& message);
    QStringList startupProblems() const { return startupProblems_; }
    // Brings a panel to the front by its tab's name (case-insensitive); false if there is none.
    bool showPanel(const QString& name);
    CalibrationWizard* openCalibrationWizard();
    // "Locate the arm": the arm's camera-based calibration (one dialog at a time).
    ArmCalibrationDialog* openArmCalibration();
    // "Use a grey card": (in simulation, one is laid on the table) the operator drags a
    // rectangle inside it in the live view; the grading keeps it. "Stop using the grey card".
    void chooseGreyCard();
    void stopUsingGreyCard();
    // Restored settings: the grading shown and sent to the loop.
    void setGrading(const DetectorConfig& config);
    // Files, read by the cell's documents off this thread; the answer comes later: applied
    // (profileChanged, gradeTableApplied, calibrationChanged) or refused (fileRefused, with the
    // reason in the log).
    // A fruit profile (grading and fruit).
    void loadProfileFile(const QString& path);
    // Grades by this grade table file (physical mode).
    void loadGradeTableFile(const QString& path);
    // A calibration, for detection from the next frame.
    void loadCalibrationFile(const QString& path);
    // The same, read already (at start, by the application).
    void applyProfile(const sorter::Profile& profile);
    void applyGradeTable(const QString& path, const sorter::GradeTable& table);
    void applyCalibration(const QString& path, const sorter::CalibrationRecord& record);
    QString gradingProblem() const; // why the last grading change was not applied
    QString currentProfile() const { return profileName_; }
    LiveView* liveView() const { return live_; }
    StateBanner* banner() const { return banner_; }
    ConnectionPanel* connectionPanel() const { return connection_; }

    // Closes without asking: while the arm sorts it is stopped where it is first, and the window
    // closes once the loop is at rest (`why` goes to the log). What --quit-after does.
    void stopTheArmAndClose(const QString& why);

  public slots:
    void emergencyStop();

  signals:
    void sourcesChangeRequested(const sorter::SourceSettings& settings);
    void gradingChanged(const sorter::DetectorConfig& config);
    void profileChanged(const QString& name);
    void calibrationChanged(const QString& path);
    void cellFileSaved(const QString& path);
    void gradeTableApplied(const QString& path);
    // A file asked for could not be used: what and why (also in the log).
    void fileRefused(const QString& message);
    // The Cell tab's Use now: the application answers with cellApplied() or cellRefused().
    void cellUseRequested(const sorter::CellFile& cell);

  protected:
    // While the arm sorts: asks, then stops the arm and closes once the loop is at rest. Logged.
    void closeEvent(QCloseEvent* event) override;

  private:
    void showGrading();
    // The constructor's steps: the tabs, the window's frame (splitter, log dock, tool bar, status
    // bar), the cell's signals, the panels' requests, the documents' answers, the shortcuts.
    void buildPanels();
    void buildFrame();
    void connectCell();
    void connectPanels();
    void connectDocuments();
    void buildMenus(); // File, Cell (the keys), View, Help
    void buildToolBar();
    void showGuide();
    void showAbout();
    void watchFrames(); // every second: "no frames for N s" when the camera stopped
    void showState();   // the banner and the E-STOP button, from the states and reasons
    void onLoopState(LoopState state, const QString& message);
    void onServoState(ServoState state, const QString& message);
    void updateEnables();
    CellHandles cell_;
    Cell* c_ = nullptr;
    LiveView* live_ = nullptr;
    GradingPanel* grading_ = nullptr;
    JogPanel* jog_ = nullptr;
    StatisticsPanel* stats_ = nullptr;
    LogPanel* log_ = nullptr;
    CellView* cellView_ = nullptr;
    CellPanel* cellPanel_ = nullptr;
    ConnectionPanel* connection_ = nullptr;
    QTabWidget* tabs_ = nullptr;
    QPushButton *start_ = nullptr, *pause_ = nullptr, *stop_ = nullptr, *step_ = nullptr,
                *rearm_ = nullptr, *estop_ = nullptr, *addFruit_ = nullptr;
    QLabel *loopLabel_ = nullptr, *servoLabel_ = nullptr, *rateLabel_ = nullptr,
           *startupLabel_ = nullptr;
    QStringList startupProblems_;
    LoopState loopState_ = LoopState::Idle;
    ServoState servoState_ = ServoState::Disconnected;
    QString loopReason_, servoReason_; // the last message of each
    StateBanner* banner_ = nullptr;
    // The tool bar's loop buttons and their menu actions (Start, Pause, Stop, Step, Re-arm):
    // one list for the tooltips that name the keys and for the enables the actions follow.
    std::vector<std::pair<QPushButton*, QAction*>> loopControls_;
    QAction *exportAct_ = nullptr, *reportAct_ = nullptr, *greyCardOff_ = nullptr;
    QElapsedTimer lastFrame_, quitClock_;
    bool quitting_ = false;
    QPointer<CalibrationWizard> wizard_;
    QPointer<ArmCalibrationDialog> armDialog_;
    ModelPanel* model_ = nullptr;
    RecordsPanel* records_ = nullptr;
    QString profileName_;
    void refreshProfiles(bool atStart = false);
    void showProfiles(const sorter::ProfileList& profiles, const QStringList& skipped, int atStart);
    void saveProfileAs(const QString& name);
    void profileWritten(const QString& path, const sorter::Profile& profile, const QString& error);
    void refuse(const QString& message);
};

} // namespace sorter::ui
