// The grading panel: the profile chooser, the mode, and the paper's thresholds G and M (paper mode)
// on sliders and spin boxes, or the grade table (physical mode): each grade's name, diameter range,
// bin and colour, with a slider for the boundary below the selected grade; and a live histogram of
// recent fruit sizes with every threshold drawn on it. A valid change is sent at once and the loop
// re-grades the overlay; an invalid one is shown with its reason and not sent.
#pragma once

#include "core/vision/Detector.h"

#include <QWidget>

class QComboBox;
class QLabel;

namespace sorter::ui {

class ColourTeacher;
class GradeTableEditor;
class PaperThresholds;
class ProfileChooser;
class SizeHistogram;

// Composed of widgets with one job each: ProfileChooser, PaperThresholds, GradeTableEditor and
// SizeHistogram. This panel holds the grading in use, checks each edit and says why one is not
// applied.
class GradingPanel : public QWidget {
    Q_OBJECT
  public:
    explicit GradingPanel(const DetectorConfig& initial, QWidget* parent = nullptr);

    const DetectorConfig& config() const { return config_; }
    const SizeHistogram* histogram() const { return histogram_; }
    // Where clicked fruit are labelled with a colour class while the operator teaches them.
    ColourTeacher* colourTeacher() const { return teacher_; }
    void setConfig(const DetectorConfig& config);
    // The histogram counts each fruit once: those the loop has handled (the last 300), and those
    // in the current frame.
    void addHandled(double diameterMm, double hueDeg);
    // The camera whose height turns the paper's areas into the histogram's diameters.
    void setCamera(const CameraModel& camera);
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
    void setGradeTableFolder(const QString& folder);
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
    void applyEdit(); // the mode and the paper thresholds shown, checked, in use
    void tableEdited(const GradeTable& draft);
    void drawThresholds(); // the grading in use (an edit refused is not drawn)
    void showModeNote();   // what the mode grades by
    void clearProblem();

    DetectorConfig config_;
    CameraModel camera_ = CameraModel::paper();
    QComboBox* mode_ = nullptr;
    ProfileChooser* profiles_ = nullptr;
    PaperThresholds* paper_ = nullptr;
    GradeTableEditor* table_ = nullptr;
    SizeHistogram* histogram_ = nullptr;
    ColourTeacher* teacher_ = nullptr;
    QComboBox* measure_ = nullptr; // what the histogram counts
    QLabel* note_ = nullptr;
    QString problem_;
    bool updating_ = false;
};

} // namespace sorter::ui
