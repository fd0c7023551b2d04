// Grading panel: slider units are 1e-4 mm^2 (paper) and 0.5 mm (physical).
#include "GradingPanel.h"

#include <QChart>
#include <QChartView>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sorter::ui {
namespace {

constexpr double kAreaStep = 1e-4; // mm^2 per slider step
constexpr double kDiameterStep = 0.5;
constexpr double kMaxDiameterMm = 500;
enum Column { kName, kFrom, kTo, kBin, kColour, kColumns };

QColor toQColor(const Rgb& c) {
    return QColor(c.r, c.g, c.b);
}

void paintSwatch(QPushButton* b, const Rgb& c) {
    b->setStyleSheet(
        QStringLiteral("background-color: %1; border: 1px solid #666;").arg(toQColor(c).name()));
    b->setToolTip(
        QObject::tr("Overlay colour %1, %2, %3 (click to change)").arg(c.r).arg(c.g).arg(c.b));
}

QDoubleSpinBox* diameterBox(QWidget* parent) {
    auto* s = new QDoubleSpinBox(parent);
    s->setDecimals(2); // a file's bounds as written; the arrows step by half a millimetre
    s->setRange(0, kMaxDiameterMm);
    s->setSingleStep(kDiameterStep);
    s->setSuffix(QStringLiteral(" mm"));
    s->setKeyboardTracking(false);
    return s;
}

} // namespace

GradingPanel::GradingPanel(const DetectorConfig& initial, QWidget* parent)
    : QWidget(parent), config_(initial), draft_(initial.grading.table) {
    setObjectName(QStringLiteral("gradingPanel"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    mode_ = new QComboBox(this);
    mode_->setObjectName(QStringLiteral("gradingMode"));
    mode_->addItem(tr("Paper: sensor area S (mm\u00b2)"), int(GradingMode::Paper));
    mode_->addItem(tr("Physical: diameter (mm)"), int(GradingMode::Physical));
    profile_ = new QComboBox(this);
    profile_->setObjectName(QStringLiteral("profile"));
    profile_->setPlaceholderText(tr("(none: the grading as set here)"));
    auto* saveProfile = new QPushButton(tr("Save as..."), this);
    saveProfile->setObjectName(QStringLiteral("saveProfile"));
    auto* profileRow = new QHBoxLayout;
    profileRow->addWidget(profile_, 1);
    profileRow->addWidget(saveProfile);
    form->addRow(tr("Profile"), profileRow);
    connect(profile_, &QComboBox::activated, this,
            [this](int i) { emit profileRequested(profile_->itemData(i).toString()); });
    connect(saveProfile, &QPushButton::clicked, this, [this] {
        bool ok = false;
        const QString name =
            QInputDialog::getText(this, tr("Save profile"), tr("Profile name (e.g. tomato):"),
                                  QLineEdit::Normal, profile_->currentText(), &ok)
                .trimmed();
        if (ok && !name.isEmpty())
            emit saveProfileRequested(name);
    });
    form->addRow(tr("Mode"), mode_);
    layout->addLayout(form);

    // Paper mode: G and M.
    paperRows_ = new QWidget(this);
    auto* paperForm = new QFormLayout(paperRows_);
    paperForm->setContentsMargins(0, 0, 0, 0);
    auto makeRow = [&](QSlider*& slider, QDoubleSpinBox*& spin, QLabel*& label,
                       const QString& name) {
        slider = new QSlider(Qt::Horizontal, paperRows_);
        slider->setObjectName(name + QStringLiteral("Slider"));
        slider->setRange(200, 1500);
        spin = new QDoubleSpinBox(paperRows_);
        spin->setObjectName(name + QStringLiteral("Spin"));
        spin->setKeyboardTracking(false);
        spin->setDecimals(4);
        spin->setRange(0.02, 0.15);
        spin->setSingleStep(kAreaStep * 5);
        spin->setSuffix(QStringLiteral(" mm\u00b2"));
        auto* row = new QHBoxLayout;
        row->addWidget(slider, 1);
        row->addWidget(spin);
        label = new QLabel(paperRows_);
        paperForm->addRow(label, row);
        connect(slider, &QSlider::valueChanged, this, [this, spin](int v) {
            if (updating_)
                return;
            updating_ = true;
            spin->setValue(v * kAreaStep);
            updating_ = false;
            emitChange();
        });
        connect(spin, &QDoubleSpinBox::valueChanged, this, [this, slider](double v) {
            if (updating_)
                return;
            updating_ = true;
            slider->setValue(int(std::lround(v / kAreaStep)));
            updating_ = false;
            emitChange();
        });
    };
    makeRow(lowSlider_, lowSpin_, lowLabel_, QStringLiteral("low"));
    makeRow(highSlider_, highSpin_, highLabel_, QStringLiteral("high"));
    lowLabel_->setText(tr("G (small below)"));
    highLabel_->setText(tr("M (large above)"));
    layout->addWidget(paperRows_);

    // Physical mode: the grade table.
    tableBox_ = new QWidget(this);
    auto* tl = new QVBoxLayout(tableBox_);
    tl->setContentsMargins(0, 0, 0, 0);
    tableTitle_ = new QLabel(tableBox_);
    tableTitle_->setObjectName(QStringLiteral("gradeTableTitle"));
    tableTitle_->setWordWrap(true);
    tl->addWidget(tableTitle_);
    grades_ = new QTableWidget(0, kColumns, tableBox_);
    grades_->setObjectName(QStringLiteral("gradeTable"));
    grades_->setHorizontalHeaderLabels(
        {tr("Grade"), tr("From (\u2265)"), tr("To (<)"), tr("Bin"), tr("Colour")});
    grades_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    grades_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::Stretch);
    grades_->verticalHeader()->hide();
    grades_->setSelectionBehavior(QAbstractItemView::SelectRows);
    grades_->setSelectionMode(QAbstractItemView::SingleSelection);
    grades_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                             QAbstractItemView::AnyKeyPressed);
    tl->addWidget(grades_);
    auto* buttons = new QHBoxLayout;
    auto* add = new QPushButton(tr("Add grade"), tableBox_);
    add->setObjectName(QStringLiteral("addGrade"));
    removeGrade_ = new QPushButton(tr("Remove grade"), tableBox_);
    removeGrade_->setObjectName(QStringLiteral("removeGrade"));
    auto* open = new QPushButton(tr("Open table..."), tableBox_);
    open->setObjectName(QStringLiteral("openGradeTable"));
    buttons->addWidget(add);
    buttons->addWidget(removeGrade_);
    buttons->addWidget(open);
    buttons->addStretch(1);
    tl->addLayout(buttons);
    auto* boundaryRow = new QHBoxLayout;
    boundaryLabel_ = new QLabel(tableBox_);
    boundarySlider_ = new QSlider(Qt::Horizontal, tableBox_);
    boundarySlider_->setObjectName(QStringLiteral("boundarySlider"));
    boundarySlider_->setRange(0, int(kMaxDiameterMm / kDiameterStep));
    boundarySpin_ = diameterBox(tableBox_);
    boundarySpin_->setObjectName(QStringLiteral("boundarySpin"));
    boundaryRow->addWidget(boundaryLabel_);
    boundaryRow->addWidget(boundarySlider_, 1);
    boundaryRow->addWidget(boundarySpin_);
    tl->addLayout(boundaryRow);
    layout->addWidget(tableBox_);

    connect(grades_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (updating_ || item->column() != kName)
            return;
        const int row = item->row();
        const std::string name = item->text().trimmed().toStdString();
        editGrade([&](GradeTable& t) { t.grades[std::size_t(row)].name = name; });
    });
    connect(grades_, &QTableWidget::itemSelectionChanged, this, &GradingPanel::showGradeValues);
    connect(boundarySlider_, &QSlider::valueChanged, this, [this](int v) {
        if (!updating_)
            moveLowerBound(selectedGrade(), v * kDiameterStep);
    });
    connect(boundarySpin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_)
            moveLowerBound(selectedGrade(), v);
    });
    connect(add, &QPushButton::clicked, this, [this] {
        editGrade([](GradeTable& t) {
            Grade& last = t.grades.back();
            Grade g;
            if (std::isinf(last.maxMm))
                last.maxMm = last.minMm + 10;
            g.minMm = last.maxMm;
            g.maxMm = std::numeric_limits<double>::infinity();
            g.name = "grade " + std::to_string(t.grades.size() + 1);
            g.color = {128, 128, 128};
            g.bin = kBinCount - 1;
            t.grades.push_back(g);
        });
        grades_->selectRow(grades_->rowCount() - 1);
    });
    connect(removeGrade_, &QPushButton::clicked, this, [this] {
        const int row = selectedGrade();
        if (draft_.grades.size() > 1 && row >= 0)
            editGrade([row](GradeTable& t) { t.grades.erase(t.grades.begin() + row); });
    });
    connect(open, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open a grade table"), tableFolder_,
                                         tr("Grade tables (*.yaml *.yml);;All files (*)"));
        if (!path.isEmpty())
            emit gradeTableRequested(path);
    });

    note_ = new QLabel(this);
    note_->setObjectName(QStringLiteral("gradingNote"));
    note_->setWordWrap(true);
    layout->addWidget(note_);

    auto* chart = new QChart;
    chart->legend()->hide();
    chart->setMargins(QMargins(2, 2, 2, 2));
    bars_ = new QLineSeries;
    bars_->setColor(QColor(90, 90, 90));
    chart->addSeries(bars_);
    axisX_ = new QValueAxis;
    axisY_ = new QValueAxis;
    axisY_->setLabelFormat(QStringLiteral("%d"));
    axisY_->setTitleText(tr("fruit"));
    chart->addAxis(axisX_, Qt::AlignBottom);
    chart->addAxis(axisY_, Qt::AlignLeft);
    bars_->attachAxis(axisX_);
    bars_->attachAxis(axisY_);
    chart_ = new QChartView(chart, this);
    chart_->setObjectName(QStringLiteral("sizeHistogram"));
    chart_->setRenderHint(QPainter::Antialiasing);
    chart_->setMinimumHeight(170);
    layout->addWidget(chart_, 1);

    replotTimer_ = new QTimer(this);
    replotTimer_->setSingleShot(true);
    replotTimer_->setInterval(200);
    connect(replotTimer_, &QTimer::timeout, this, &GradingPanel::replot);
    connect(mode_, &QComboBox::currentIndexChanged, this, [this](int) {
        if (updating_)
            return;
        config_.grading.mode = GradingMode(mode_->currentData().toInt());
        const bool dropped = !problem_.isEmpty() && config_.grading.mode == GradingMode::Paper;
        showConfig();
        emitChange();
        if (dropped)
            note_->setText(note_->text() +
                           tr(" (The grade table edit that was not applied has been dropped.)"));
    });
    showConfig();
}

void GradingPanel::setProfiles(const std::vector<std::pair<std::string, std::string>>& profiles,
                               const QString& current) {
    const QSignalBlocker block(profile_);
    profile_->clear();
    for (const auto& [name, path] : profiles)
        profile_->addItem(QString::fromStdString(name), QString::fromStdString(path));
    const int i = profile_->findText(current);
    profile_->setCurrentIndex(i);
}

QStringList GradingPanel::gradeNames() const {
    QStringList names;
    if (config_.grading.mode == GradingMode::Paper)
        return {tr("small"), tr("medium"), tr("large")};
    for (const Grade& g : config_.grading.table.grades)
        names << QString::fromStdString(g.name);
    return names;
}

QStringList GradingPanel::binNames() const {
    if (config_.grading.mode == GradingMode::Paper)
        return {tr("small"), tr("medium"), tr("large")};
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
    paperRows_->setVisible(paper);
    tableBox_->setVisible(!paper);
    lowSpin_->setValue(config_.grading.paper.gMm2);
    highSpin_->setValue(config_.grading.paper.mMm2);
    lowSlider_->setValue(int(std::lround(config_.grading.paper.gMm2 / kAreaStep)));
    highSlider_->setValue(int(std::lround(config_.grading.paper.mMm2 / kAreaStep)));
    updating_ = false;
    draft_ = config_.grading.table;
    buildGradeRows();
    clearProblem();
    if (paper)
        note_->setText(
            tr("The paper's eq. (19): S = N dx dy; S < G small (red), G \u2264 S \u2264 M "
               "medium (green), S > M large (blue)."));
    else
        note_->setText(tr("Equatorial diameter, whatever the camera's height. Fruit outside "
                          "every grade stay on the table. The slider moves the selected grade's "
                          "lower bound."));
    replot();
}

void GradingPanel::buildGradeRows() {
    updating_ = true;
    const int n = int(draft_.grades.size());
    const int selected = selectedGrade();
    // The old rows' widgets go with deleteLater(): unnamed now, so that a name finds a live one.
    for (int r = 0; r < grades_->rowCount(); ++r)
        for (int c = kFrom; c < kColumns; ++c)
            if (QWidget* w = grades_->cellWidget(r, c))
                w->setObjectName(QString());
    grades_->clearContents();
    grades_->setRowCount(n);
    for (int r = 0; r < n; ++r) {
        grades_->setItem(r, kName, new QTableWidgetItem);
        for (int c = kFrom; c < kColumns; ++c) {
            auto* item = new QTableWidgetItem;
            item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
            grades_->setItem(r, c, item);
        }
        QDoubleSpinBox* from = diameterBox(grades_);
        from->setObjectName(QStringLiteral("gradeFrom%1").arg(r));
        QDoubleSpinBox* to = diameterBox(grades_);
        to->setObjectName(QStringLiteral("gradeTo%1").arg(r));
        if (r + 1 == n) // the last grade may be open above: 0 stands for no upper bound
            to->setSpecialValueText(tr("no limit"));
        else
            to->setMinimum(0.01);
        auto* bin = new QSpinBox(grades_);
        bin->setObjectName(QStringLiteral("gradeBin%1").arg(r));
        bin->setRange(1, kBinCount);
        bin->setKeyboardTracking(false);
        auto* colour = new QPushButton(grades_);
        colour->setObjectName(QStringLiteral("gradeColour%1").arg(r));
        colour->setMinimumWidth(36);
        grades_->setCellWidget(r, kFrom, from);
        grades_->setCellWidget(r, kTo, to);
        grades_->setCellWidget(r, kBin, bin);
        grades_->setCellWidget(r, kColour, colour);
        connect(from, &QDoubleSpinBox::valueChanged, this, [this, r](double v) {
            if (updating_)
                return;
            grades_->selectRow(r);
            moveLowerBound(r, v);
        });
        connect(to, &QDoubleSpinBox::valueChanged, this, [this, r](double v) {
            if (updating_)
                return;
            grades_->selectRow(r);
            moveUpperBound(r, v);
        });
        connect(bin, &QSpinBox::valueChanged, this, [this, r](int v) {
            if (updating_)
                return;
            grades_->selectRow(r);
            editGrade([&](GradeTable& t) { t.grades[std::size_t(r)].bin = v - 1; });
        });
        connect(colour, &QPushButton::clicked, this, [this, r] {
            grades_->selectRow(r);
            const QColor c = QColorDialog::getColor(
                toQColor(draft_.grades[std::size_t(r)].color), this,
                tr("Overlay colour of '%1'")
                    .arg(QString::fromStdString(draft_.grades[std::size_t(r)].name)));
            if (c.isValid())
                editGrade([&](GradeTable& t) {
                    t.grades[std::size_t(r)].color = {
                        std::uint8_t(c.red()), std::uint8_t(c.green()), std::uint8_t(c.blue())};
                });
        });
    }
    // Every grade in view without scrolling the table itself (the tab scrolls).
    int h = grades_->horizontalHeader()->sizeHint().height() + 2 * grades_->frameWidth();
    for (int r = 0; r < n; ++r) {
        grades_->resizeRowToContents(r);
        h += grades_->rowHeight(r);
    }
    grades_->setFixedHeight(h);
    grades_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    updating_ = false;
    grades_->selectRow(selected >= 0 ? std::min(selected, n - 1) : std::min(1, n - 1));
    showGradeValues();
}

int GradingPanel::selectedGrade() const {
    const QList<QTableWidgetItem*> items = grades_->selectedItems();
    return items.isEmpty() ? -1 : items.front()->row();
}

void GradingPanel::showGradeValues() {
    if (updating_)
        return;
    updating_ = true;
    const int n = int(draft_.grades.size());
    for (int r = 0; r < n && r < grades_->rowCount(); ++r) {
        const Grade& g = draft_.grades[std::size_t(r)];
        grades_->item(r, kName)->setText(QString::fromStdString(g.name));
        static_cast<QDoubleSpinBox*>(grades_->cellWidget(r, kFrom))->setValue(g.minMm);
        static_cast<QDoubleSpinBox*>(grades_->cellWidget(r, kTo))
            ->setValue(std::isinf(g.maxMm) ? 0.0 : g.maxMm);
        static_cast<QSpinBox*>(grades_->cellWidget(r, kBin))->setValue(g.bin + 1);
        paintSwatch(static_cast<QPushButton*>(grades_->cellWidget(r, kColour)), g.color);
    }
    const int s = selectedGrade();
    for (QWidget* w : std::initializer_list<QWidget*>{boundarySlider_, boundarySpin_})
        w->setEnabled(s >= 0);
    removeGrade_->setEnabled(s >= 0 && n > 1);
    if (s >= 0) {
        const Grade& g = draft_.grades[std::size_t(s)];
        boundaryLabel_->setText(tr("'%1' from").arg(QString::fromStdString(g.name)));
        boundarySpin_->setValue(g.minMm);
        boundarySlider_->setValue(int(std::lround(g.minMm / kDiameterStep)));
    } else {
        boundaryLabel_->setText(tr("Select a grade"));
    }
    tableTitle_->setText(tr("Table '%1': %2 grades into %3 bins")
                             .arg(QString::fromStdString(draft_.name))
                             .arg(n)
                             .arg(kBinCount));
    updating_ = false;
}

bool GradingPanel::sharedBound(int lower) const {
    // Whether grade `lower` ends where the next begins, in the table in use (an invalid draft in
    // between does not break the link) or, when grades were added or removed, in the draft.
    const GradeTable& t = config_.grading.table.grades.size() == draft_.grades.size()
                              ? config_.grading.table
                              : draft_;
    return lower >= 0 && std::size_t(lower) + 1 < t.grades.size() &&
           t.grades[std::size_t(lower)].maxMm == t.grades[std::size_t(lower) + 1].minMm;
}

void GradingPanel::moveLowerBound(int row, double mm) {
    if (row < 0)
        return;
    const bool shared = sharedBound(row - 1);
    editGrade([&](GradeTable& t) {
        // A shared boundary moves for both grades: the one below ends where this one begins.
        if (shared)
            t.grades[std::size_t(row) - 1].maxMm = mm;
        t.grades[std::size_t(row)].minMm = mm;
    });
}

void GradingPanel::moveUpperBound(int row, double mm) {
    const double to = mm == 0 ? std::numeric_limits<double>::infinity() : mm;
    const bool shared = sharedBound(row) && std::isfinite(to);
    editGrade([&](GradeTable& t) {
        if (shared)
            t.grades[std::size_t(row) + 1].minMm = to;
        t.grades[std::size_t(row)].maxMm = to;
    });
}

void GradingPanel::editGrade(const std::function<void(GradeTable&)>& change) {
    const std::size_t before = draft_.grades.size();
    change(draft_);
    if (draft_.grades.size() != before)
        buildGradeRows();
    else
        showGradeValues();
    if (const QString bad = tableProblem(draft_); !bad.isEmpty()) {
        showProblem(bad);
        replot();
        return;
    }
    clearProblem();
    note_->setText(tr("Applied: %1 grades. A fruit outside every grade stays on the table.")
                       .arg(draft_.grades.size()));
    config_.grading.table = draft_;
    replot();
    emit configChanged(config_);
}

QString GradingPanel::tableProblem(const GradeTable& t) {
    // In the editor's words (From, To); the file's rule stays GradeTable::validate().
    for (std::size_t i = 0; i < t.grades.size(); ++i) {
        const Grade& g = t.grades[i];
        const QString name = QString::fromStdString(g.name);
        if (g.name.empty())
            return tr("grade %1 has no name").arg(i + 1);
        if (!(g.maxMm > g.minMm))
            return tr("'%1': From must be below To").arg(name);
        if (i > 0 && g.minMm < t.grades[i - 1].maxMm)
            return tr("'%1' begins at %2 mm, before '%3' ends (%4 mm): grades must not overlap")
                .arg(name)
                .arg(g.minMm)
                .arg(QString::fromStdString(t.grades[i - 1].name))
                .arg(t.grades[i - 1].maxMm);
    }
    return QString::fromStdString(t.validate());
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

void GradingPanel::emitChange() {
    DetectorConfig next = config_;
    if (next.grading.mode == GradingMode::Paper) {
        next.grading.paper.gMm2 = lowSpin_->value();
        next.grading.paper.mMm2 = highSpin_->value();
        if (const std::string bad = next.grading.paper.validate(); !bad.empty()) {
            showProblem(tr("G must stay below M: %1").arg(QString::fromStdString(bad)));
            return;
        }
    } else if (const QString bad = tableProblem(next.grading.table); !bad.isEmpty()) {
        showProblem(bad);
        return;
    }
    config_ = next;
    clearProblem();
    replot();
    emit configChanged(config_);
}

void GradingPanel::addHandled(double diameterMm, double sensorAreaMm2) {
    handled_.push_back({diameterMm, sensorAreaMm2});
    while (handled_.size() > 300)
        handled_.pop_front();
    if (!replotTimer_->isActive())
        replotTimer_->start();
}

void GradingPanel::setCurrent(const std::vector<Detection>& detections) {
    current_.clear();
    for (const Detection& d : detections)
        if (d.usable())
            current_.push_back({d.diameterMm, d.sensorAreaMm2});
    if (!replotTimer_->isActive())
        replotTimer_->start();
}

void GradingPanel::replot() {
    const bool paper = config_.grading.mode == GradingMode::Paper;
    // The thresholds to draw, each in the colour of the grade it opens (or closes).
    struct Threshold {
        double at;
        QColor color;
    };
    std::vector<Threshold> thresholds;
    if (paper) {
        thresholds = {{lowSpin_->value(), QColor(200, 0, 0)},
                      {highSpin_->value(), QColor(0, 0, 200)}};
    } else {
        for (std::size_t i = 0; i < draft_.grades.size(); ++i) {
            const Grade& g = draft_.grades[i];
            if (g.minMm > 0)
                thresholds.push_back({g.minMm, toQColor(g.color)});
            const bool sharedAbove =
                i + 1 < draft_.grades.size() && draft_.grades[i + 1].minMm == g.maxMm;
            if (std::isfinite(g.maxMm) && !sharedAbove)
                thresholds.push_back({g.maxMm, toQColor(g.color)});
        }
    }
    double lo = paper ? 0.02 : 30, hi = paper ? 0.12 : 80;
    if (!paper) { // wide enough for every threshold and every fruit seen
        auto widen = [&](double v) {
            if (std::isfinite(v)) {
                lo = std::min(lo, std::floor((v - 5) / 5) * 5);
                hi = std::max(hi, std::ceil((v + 5) / 5) * 5);
            }
        };
        for (const Threshold& t : thresholds)
            widen(t.at);
        for (const Size& s : handled_)
            widen(s.diameterMm);
        for (const Size& s : current_)
            widen(s.diameterMm);
        lo = std::max(lo, 0.0);
        hi = std::min(hi, kMaxDiameterMm);
    }
    const int bins = 40;
    std::vector<int> counts(bins, 0);
    auto count = [&](const Size& s) {
        const double v = paper ? s.areaMm2 : s.diameterMm;
        const int b = int(std::floor((v - lo) / (hi - lo) * bins));
        if (b >= 0 && b < bins)
            ++counts[std::size_t(b)];
    };
    for (const Size& s : handled_)
        count(s);
    for (const Size& s : current_)
        count(s);
    QList<QPointF> pts;
    const double w = (hi - lo) / bins;
    int top = 1;
    for (int b = 0; b < bins; ++b) {
        const double x0 = lo + b * w;
        pts << QPointF(x0, 0) << QPointF(x0, counts[std::size_t(b)])
            << QPointF(x0 + w, counts[std::size_t(b)]) << QPointF(x0 + w, 0);
        top = std::max(top, counts[std::size_t(b)]);
    }
    bars_->replace(pts);
    const int yTop = std::max(4, int(std::ceil(top * 1.15)));
    QChart* chart = chart_->chart();
    while (thresholdLines_.size() < thresholds.size()) {
        auto* line = new QLineSeries;
        chart->addSeries(line);
        line->attachAxis(axisX_);
        line->attachAxis(axisY_);
        thresholdLines_.push_back(line);
    }
    for (std::size_t i = 0; i < thresholdLines_.size(); ++i) {
        QLineSeries* line = thresholdLines_[i];
        if (i < thresholds.size()) {
            line->setPen(QPen(thresholds[i].color, 2));
            line->replace({QPointF(thresholds[i].at, 0), QPointF(thresholds[i].at, yTop)});
        } else {
            line->clear();
        }
    }
    axisX_->setRange(lo, hi);
    axisX_->setLabelFormat(paper ? QStringLiteral("%.3f") : QStringLiteral("%.0f"));
    axisX_->setTitleText(paper ? tr("sensor area S (mm\u00b2)") : tr("diameter (mm)"));
    axisY_->setRange(0, yTop);
    axisY_->applyNiceNumbers(); // whole fruit counts on the ticks
}

} // namespace sorter::ui
