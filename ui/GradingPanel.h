// The grading panel: the paper's thresholds G and M (paper mode) on sliders and spin boxes, or the
// grade table (physical mode): each grade's name, diameter range, bin and colour, with a slider
// for the boundary below the selected grade; and a live histogram of recent fruit sizes with every
// threshold drawn on it. A valid change is sent at once and the loop re-grades the overlay; an
// invalid one is shown with its reason and not sent.
#pragma once

#include "core/vision/Detector.h"

#include <QWidget>

#include <deque>
#include <functional>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;
class QTimer;
class QChartView;
class QLineSeries;
class QValueAxis;

namespace sorter::ui {

class GradingPanel : public QWidget {
    Q_OBJECT
  public:
    explicit GradingPanel(const DetectorConfig& initial, QWidget* parent = nullptr);

    const DetectorConfig& config() const { return config_; }
    void setConfig(const DetectorConfig& config);
    // The histogram counts each fruit once: those the loop has handled (the last 300), and those
    // in the current frame.
    void addHandled(double diameterMm, double sensorAreaMm2);
    void setCurrent(const std::vector<Detection>& detections);
    QStringList gradeNames() const;
    // A label for each of the cell's bins: its grade's name, or "bin 2" when grades share it;
    // and, when they do, which grades each bin takes ("bin 1 takes code 7, code 6; ...").
    QStringList binNames() const;
    QString binLegend() const;

    // The profiles to offer, (name, path); `current` is selected.
    void setProfiles(const std::vector<std::pair<std::string, std::string>>& profiles,
                     const QString& current);
    // Where "Open table..." starts (the shipped grade tables).
    void setGradeTableFolder(const QString& folder) { tableFolder_ = folder; }
    // A grade table (read from a file by the caller) into the editor, applied (configChanged).
    void useGradeTable(const sorter::GradeTable& table);
    // Shows why an edit or a file was not applied (problem() returns it).
    void showProblem(const QString& why);
    // The reason the last edit was not applied, empty when it was.
    QString problem() const { return problem_; }

  signals:
    void configChanged(const sorter::DetectorConfig& config);
    void profileRequested(const QString& path);
    void saveProfileRequested(const QString& name);
    // "Open table..." chose this file: the caller reads it and answers with useGradeTable() or
    // showProblem().
    void gradeTableRequested(const QString& path);

  private:
    void showConfig();
    void emitChange();
    void replot();
    // The grade table editor: rebuilt when the number of grades changes, else refreshed in place.
    void buildGradeRows();
    void showGradeValues();
    void editGrade(const std::function<void(GradeTable&)>& change);
    void moveLowerBound(int row, double mm);
    void moveUpperBound(int row, double mm);
    bool sharedBound(int lower) const;
    void clearProblem();
    static QString tableProblem(const GradeTable& table);
    int selectedGrade() const;

    DetectorConfig config_;
    GradeTable draft_; // the table as edited; config_.grading.table is the last valid one
    QComboBox* mode_ = nullptr;
    QComboBox* profile_ = nullptr;
    QSlider *lowSlider_ = nullptr, *highSlider_ = nullptr, *boundarySlider_ = nullptr;
    QDoubleSpinBox *lowSpin_ = nullptr, *highSpin_ = nullptr, *boundarySpin_ = nullptr;
    QLabel *lowLabel_ = nullptr, *highLabel_ = nullptr, *boundaryLabel_ = nullptr;
    QLabel *note_ = nullptr, *tableTitle_ = nullptr;
    QWidget* paperRows_ = nullptr;
    QWidget* tableBox_ = nullptr;
    QTableWidget* grades_ = nullptr;
    QPushButton* removeGrade_ = nullptr;
    QChartView* chart_ = nullptr;
    QLineSeries* bars_ = nullptr;
    std::vector<QLineSeries*> thresholdLines_;
    QValueAxis *axisX_ = nullptr, *axisY_ = nullptr;
    QTimer* replotTimer_ = nullptr;
    QString tableFolder_, problem_;
    struct Size {
        double diameterMm, areaMm2;
    };
    std::deque<Size> handled_;
    std::vector<Size> current_;
    bool updating_ = false;
};

} // namespace sorter::ui
