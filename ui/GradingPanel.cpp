// Grading panel: the grading in use, and the widgets that edit it.
#include "GradingPanel.h"

#include "ColourTeacher.h"

#include "cell/CellTypes.h"

#include "GradeTableEditor.h"
#include "PaperThresholds.h"
#include "ProfileChooser.h"
#include "SizeHistogram.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QVBoxLayout>

#include <cmath>
#include <limits>

namespace sorter::ui {

GradingPanel::GradingPanel(const DetectorConfig& initial, QWidget* parent)
    : QWidget(parent), config_(initial) {
    setObjectName(QStringLiteral("gradingPanel"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    mode_ = new QComboBox(this);
    mode_->setObjectName(QStringLiteral("gradingMode"));
    mode_->addItem(tr("Paper: sensor area S (mm\u00b2)"), int(GradingMode::Paper));
    mode_->addItem(tr("Physical: diameter (mm)"), int(GradingMode::Physical));
    profiles_ = new ProfileChooser(this);
    form->addRow(tr("Profile"), profiles_);
    form->addRow(tr("Mode"), mode_);
    layout->addLayout(form);
    paper_ = new PaperThresholds(this);
    layout->addWidget(paper_);
    table_ = new GradeTableEditor(this);
    layout->addWidget(table_);
    note_ = new QLabel(this);
    note_->setObjectName(QStringLiteral("gradingNote"));
    note_->setWordWrap(true);
    layout->addWidget(note_);
    measure_ = new QComboBox(this);
    measure_->setObjectName(QStringLiteral("histogramMeasure"));
    measure_->addItem(tr("Histogram of the fruit's diameter"));
    measure_->addItem(tr("Histogram of the skin's hue (colour classes)"));
    layout->addWidget(measure_);
    histogram_ = new SizeHistogram(this);
    layout->addWidget(histogram_, 1);
    connect(measure_, &QComboBox::currentIndexChanged, this, [this](int i) {
        histogram_->setMeasure(i == 1 ? SizeHistogram::Measure::Hue
                                      : SizeHistogram::Measure::Diameter);
        drawThresholds();
    });
    teacher_ = new ColourTeacher(this);
    teacher_->setObjectName(QStringLiteral("colourTeacher"));
    layout->addWidget(teacher_);
    connect(teacher_, &ColourTeacher::boundsChosen, this,
            [this](const std::array<double, kColourClasses - 1>& bounds) {
                config_.colour.hueBoundsDeg = bounds;
                showConfig();
                emit configChanged(config_);
            });

    connect(profiles_, &ProfileChooser::profileRequested, this, &GradingPanel::profileRequested);
    connect(profiles_, &ProfileChooser::saveRequested, this, &GradingPanel::saveProfileRequested);
    connect(paper_, &PaperThresholds::changed, this, &GradingPanel::applyEdit);
    connect(table_, &GradeTableEditor::edited, this, &GradingPanel::tableEdited);
    connect(table_, &GradeTableEditor::openRequested, this, &GradingPanel::gradeTableRequested);
    connect(mode_, &QComboBox::currentIndexChanged, this, [this](int) {
        if (updating_)
            return;
        config_.grading.mode = GradingMode(mode_->currentData().toInt());
        const bool dropped = !problem_.isEmpty() && config_.grading.mode == GradingMode::Paper;
        showConfig();
        applyEdit();
        if (dropped)
            note_->setText(note_->text() +
                           tr(" (The grade table edit that was not applied has been dropped.)"));
    });
    showConfig();
}

void GradingPanel::setProfiles(const std::vector<std::pair<std::string, std::string>>& profiles,
                               const QString& current) {
    profiles_->setProfiles(profiles, current);
}

void GradingPanel::setGradeTableFolder(const QString& folder) {
    table_->setFolder(folder);
}

QStringList GradingPanel::gradeNames() const {
    QStringList names;
    if (config_.grading.mode == GradingMode::Paper)
        return {gradeWord("small"), gradeWord("medium"), gradeWord("large")};
    for (const Grade& g : config_.grading.table.grades)
        names << QString::fromStdString(g.name);
    return names;
}

QStringList GradingPanel::binNames() const {
    if (config_.grading.mode == GradingMode::Paper)
        return {gradeWord("small"), gradeWord("medium"), gradeWord("large")};
    QStringList bins;
    for (int b = 0; b < kBinCount; ++b) {
        const std::vector<std::string> names = config_.grading.table.gradesInBin(b);
        bins << (names.size() == 1 ? QString::fromStdString(names.front())
                                   : tr("bin %1").arg(b + 1));
    }
    return bins;
}

QString GradingPanel::binLegend() const {
    if (config_.grading.mode == GradingMode::Paper)
        return {};
    QStringList parts;
    bool shared = false;
    for (int b = 0; b < kBinCount; ++b) {
        QStringList names;
        for (const std::string& n : config_.grading.table.gradesInBin(b))
            names << QString::fromStdString(n);
        shared = shared || names.size() != 1;
        parts << tr("bin %1 takes %2")
                     .arg(b + 1)
                     .arg(names.isEmpty() ? tr("no grade") : names.join(QStringLiteral(", ")));
    }
    return shared ? parts.join(QStringLiteral("; ")) + QLatin1Char('.') : QString();
}

void GradingPanel::setConfig(const DetectorConfig& config) {
    config_ = config;
    showConfig();
}

void GradingPanel::useGradeTable(const GradeTable& table) {
    config_.grading.mode = GradingMode::Physical;
    config_.grading.table = table;
    showConfig();
    emit configChanged(config_);
}

void GradingPanel::showConfig() {
    updating_ = true;
    const bool paper = config_.grading.mode == GradingMode::Paper;
    mode_->setCurrentIndex(paper ? 0 : 1);
    paper_->setVisible(paper);
    table_->setVisible(!paper);
    paper_->setValues(config_.grading.paper.gMm2, config_.grading.paper.mMm2);
    updating_ = false;
    table_->setTable(config_.grading.table);
    teacher_->setConfig(config_.colour);
    clearProblem();
    showModeNote();
    drawThresholds();
}

void GradingPanel::showModeNote() {
    if (config_.grading.mode == GradingMode::Paper)
        note_->setText(
            tr("The paper's eq. (19): S = N dx dy; S < G small (red), G \u2264 S \u2264 M "
               "medium (green), S > M large (blue). The histogram draws G and M as the diameters "
               "they mean for a fruit on the optical axis at the camera's height."));
    else
        note_->setText(tr("Equatorial diameter, whatever the camera's height. Fruit outside "
                          "every grade stay on the table. The slider moves the selected grade's "
                          "lower bound."));
}

void GradingPanel::tableEdited(const GradeTable& draft) {
    if (const QString bad = GradeTableEditor::problemOf(draft); !bad.isEmpty()) {
        showProblem(bad);
        drawThresholds();
        return;
    }
    clearProblem();
    note_->setText(tr("Applied: %1 grades. A fruit outside every grade stays on the table.")
                       .arg(draft.grades.size()));
    config_.grading.table = draft;
    table_->setInUse(draft);
    drawThresholds();
    emit configChanged(config_);
}

void GradingPanel::clearProblem() {
    problem_.clear();
    note_->setStyleSheet(QString());
}

void GradingPanel::showProblem(const QString& why) {
    problem_ = why;
    note_->setStyleSheet(QStringLiteral("color: #b00000;"));
    note_->setText(tr("Not applied: %1. The grading in use stays as it was.").arg(why));
}

void GradingPanel::applyEdit() {
    DetectorConfig next = config_;
    if (next.grading.mode == GradingMode::Paper) {
        next.grading.paper.gMm2 = paper_->g();
        next.grading.paper.mMm2 = paper_->m();
        if (const std::string bad = next.grading.paper.validate(); !bad.empty()) {
            showProblem(tr("G must stay below M: %1").arg(QString::fromStdString(bad)));
            return;
        }
    } else if (const QString bad = GradeTableEditor::problemOf(next.grading.table);
               !bad.isEmpty()) {
        showProblem(bad);
        return;
    }
    config_ = next;
    const bool wasRefused = !problem_.isEmpty();
    clearProblem();
    if (wasRefused)
        showModeNote(); // the refusal is over: its words go
    drawThresholds();
    emit configChanged(config_);
}

void GradingPanel::setCamera(const CameraModel& camera) {
    camera_ = camera;
    drawThresholds();
}

void GradingPanel::drawThresholds() {
    // Each in the colour of the grade it opens (or closes); the grading in use, never an edit
    // that was refused. In mm in both modes.
    std::vector<SizeHistogram::Threshold> lines;
    std::vector<SizeHistogram::Band> bands;
    QString title = tr("diameter (mm)");
    if (histogram_->measure() == SizeHistogram::Measure::Hue) {
        // The colour classes by hue, each band in its colour, the bounds in use drawn.
        const ColourConfig& c = config_.colour;
        const std::array<QColor, kColourClasses> colours{QColor(200, 30, 30), QColor(240, 130, 110),
                                                         QColor(220, 190, 60), QColor(80, 160, 60)};
        double from = -60;
        for (int k = 0; k < kColourClasses; ++k) {
            const double to = k + 1 < kColourClasses ? c.hueBoundsDeg[std::size_t(k)] : 200.0;
            bands.push_back({from, to, colours[std::size_t(k)]});
            if (k + 1 < kColourClasses)
                lines.push_back({to, colours[std::size_t(k)].darker(140)});
            from = to;
        }
        histogram_->setGrading(lines, bands, tr("skin hue (deg): the colour classes' bounds"));
        return;
    }
    if (config_.grading.mode == GradingMode::Paper) {
        // G and M as the diameters of a fruit on the optical axis at the camera's height.
        const double f =
            0.5 * (camera_.fx * camera_.pixelPitchXMm + camera_.fy * camera_.pixelPitchYMm);
        const double h = camera_.heightAboveTableMm();
        const double g = sphereDiameterForSensorAreaMm(config_.grading.paper.gMm2, f, h);
        const double m = sphereDiameterForSensorAreaMm(config_.grading.paper.mMm2, f, h);
        auto qc = [](const Rgb& c) { return QColor(c.r, c.g, c.b); };
        const QColor small = qc(kSmallColor), medium = qc(kMediumColor), large = qc(kLargeColor);
        lines = {{g, small}, {m, large}};
        bands = {
            {0, g, small}, {g, m, medium}, {m, std::numeric_limits<double>::infinity(), large}};
        title = tr("diameter (mm); G and M at %1 mm").arg(h, 0, 'f', 0);
    } else {
        const GradeTable& t = config_.grading.table;
        for (std::size_t i = 0; i < t.grades.size(); ++i) {
            const Grade& g = t.grades[i];
            const QColor c(g.color.r, g.color.g, g.color.b);
            bands.push_back({g.minMm, g.maxMm, c});
            if (g.minMm > 0)
                lines.push_back({g.minMm, c});
            const bool sharedAbove = i + 1 < t.grades.size() && t.grades[i + 1].minMm == g.maxMm;
            if (std::isfinite(g.maxMm) && !sharedAbove)
                lines.push_back({g.maxMm, c});
        }
    }
    histogram_->setGrading(lines, bands, title);
}

void GradingPanel::addHandled(double diameterMm, double hueDeg) {
    histogram_->addHandled(diameterMm, hueDeg);
}

void GradingPanel::setCurrent(const std::vector<Detection>& detections) {
    histogram_->setCurrent(detections);
}

} // namespace sorter::ui
