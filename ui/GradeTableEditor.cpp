// The grade table editor: slider units are 0.5 mm.
#include "GradeTableEditor.h"

#include "LiveView.h"

#include <QButtonGroup>
#include <QColorDialog>
#include <QComboBox>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sorter::ui {
namespace {

constexpr double kDiameterStep = 0.5;
constexpr double kMaxDiameterMm = 500;
enum Column { kName, kFrom, kTo, kRipeness, kBin, kColour, kColumns };

// A grade's colour range in the operator's words.
QString ripenessText(const ColourRange& c) {
    auto stage = [](int st) { return LiveView::stageWord(TomatoStage(std::clamp(st, 0, 5))); };
    switch (c.kind) {
    case ColourRange::Kind::Any:
        return QCoreApplication::translate("GradeTableEditor", "any");
    case ColourRange::Kind::Stages:
        return c.stageFrom == c.stageTo
                   ? stage(c.stageFrom)
                   : QStringLiteral("%1 \u2013 %2").arg(stage(c.stageFrom), stage(c.stageTo));
    case ColourRange::Kind::Cci:
        if (!std::isfinite(c.cciMin))
            return QStringLiteral("CCI < %1").arg(c.cciMax);
        if (!std::isfinite(c.cciMax))
            return QStringLiteral("CCI \u2265 %1").arg(c.cciMin);
        return QStringLiteral("CCI %1 \u2013 %2").arg(c.cciMin).arg(c.cciMax);
    }
    return {};
}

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

GradeTableEditor::GradeTableEditor(QWidget* parent) : QWidget(parent) {
    auto* tl = new QVBoxLayout(this);
    tl->setContentsMargins(0, 0, 0, 0);
    title_ = new QLabel(this);
    title_->setObjectName(QStringLiteral("gradeTableTitle"));
    title_->setWordWrap(true);
    tl->addWidget(title_);
    grades_ = new QTableWidget(0, kColumns, this);
    grades_->setObjectName(QStringLiteral("gradeTable"));
    grades_->setHorizontalHeaderLabels(
        {tr("Grade"), tr("From (\u2265)"), tr("To (<)"), tr("Ripeness"), tr("Bin"), tr("Colour")});
    grades_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    grades_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::Stretch);
    grades_->verticalHeader()->hide();
    grades_->setSelectionBehavior(QAbstractItemView::SelectRows);
    grades_->setSelectionMode(QAbstractItemView::SingleSelection);
    grades_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                             QAbstractItemView::AnyKeyPressed);
    tl->addWidget(grades_);
    auto* buttons = new QHBoxLayout;
    auto* add = new QPushButton(tr("Add grade"), this);
    add->setObjectName(QStringLiteral("addGrade"));
    remove_ = new QPushButton(tr("Remove grade"), this);
    remove_->setObjectName(QStringLiteral("removeGrade"));
    auto* open = new QPushButton(tr("Open table..."), this);
    open->setObjectName(QStringLiteral("openGradeTable"));
    buttons->addWidget(add);
    buttons->addWidget(remove_);
    buttons->addWidget(open);
    buttons->addStretch(1);
    tl->addLayout(buttons);
    auto* boundaryRow = new QHBoxLayout;
    boundaryLabel_ = new QLabel(this);
    boundarySlider_ = new QSlider(Qt::Horizontal, this);
    boundarySlider_->setObjectName(QStringLiteral("boundarySlider"));
    boundarySlider_->setRange(0, int(kMaxDiameterMm / kDiameterStep));
    boundarySpin_ = diameterBox(this);
    boundarySpin_->setObjectName(QStringLiteral("boundarySpin"));
    boundaryRow->addWidget(boundaryLabel_);
    boundaryRow->addWidget(boundarySlider_, 1);
    boundaryRow->addWidget(boundarySpin_);
    tl->addLayout(boundaryRow);

    connect(grades_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (updating_ || item->column() != kName)
            return;
        const int row = item->row();
        const std::string name = item->text().trimmed().toStdString();
        edit([&](GradeTable& t) { t.grades[std::size_t(row)].name = name; });
    });
    connect(grades_, &QTableWidget::itemSelectionChanged, this, &GradeTableEditor::showValues);
    connect(boundarySlider_, &QSlider::valueChanged, this, [this](int v) {
        if (!updating_)
            moveLowerBound(selected(), v * kDiameterStep);
    });
    connect(boundarySpin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!updating_)
            moveLowerBound(selected(), v);
    });
    connect(add, &QPushButton::clicked, this, [this] {
        edit([](GradeTable& t) {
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
    connect(remove_, &QPushButton::clicked, this, [this] {
        const int row = selected();
        if (draft_.grades.size() > 1 && row >= 0)
            edit([row](GradeTable& t) { t.grades.erase(t.grades.begin() + row); });
    });
    connect(open, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open a grade table"), folder_,
                                         tr("Grade tables (*.yaml *.yml);;All files (*)"));
        if (!path.isEmpty())
            emit openRequested(path);
    });
}

void GradeTableEditor::setTable(const GradeTable& table) {
    inUse_ = draft_ = table;
    buildRows();
}

void GradeTableEditor::edit(const std::function<void(GradeTable&)>& change) {
    const std::size_t before = draft_.grades.size();
    change(draft_);
    if (draft_.grades.size() != before)
        buildRows();
    else
        showValues();
    emit edited(draft_);
}

void GradeTableEditor::buildRows() {
    updating_ = true;
    const int n = int(draft_.grades.size());
    const int was = selected();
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
        addRow(r, n);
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
    grades_->selectRow(was >= 0 ? std::min(was, n - 1) : std::min(1, n - 1));
    showValues();
}

void GradeTableEditor::addRow(int r, int n) {
    QDoubleSpinBox* from = diameterBox(grades_);
    from->setObjectName(QStringLiteral("gradeFrom%1").arg(r));
    QDoubleSpinBox* to = diameterBox(grades_);
    to->setObjectName(QStringLiteral("gradeTo%1").arg(r));
    // The last grade may be open above (0 stands for no upper bound); in a table by colour,
    // every grade.
    if (r + 1 == n || draft_.byColour())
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
    auto* ripeness = new QPushButton(grades_);
    ripeness->setObjectName(QStringLiteral("gradeRipeness%1").arg(r));
    ripeness->setToolTip(tr("The colour this grade takes: any, a run of USDA stages (tomatoes) "
                            "or a range of the colour index CCI (oranges). Click to change."));
    grades_->setCellWidget(r, kFrom, from);
    grades_->setCellWidget(r, kTo, to);
    grades_->setCellWidget(r, kRipeness, ripeness);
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
        edit([&](GradeTable& t) { t.grades[std::size_t(r)].bin = v - 1; });
    });
    connect(ripeness, &QPushButton::clicked, this, [this, r] {
        grades_->selectRow(r);
        editRipeness(r);
    });
    connect(colour, &QPushButton::clicked, this, [this, r] {
        grades_->selectRow(r);
        const QColor c = QColorDialog::getColor(
            toQColor(draft_.grades[std::size_t(r)].color), this,
            tr("Overlay colour of '%1'")
                .arg(QString::fromStdString(draft_.grades[std::size_t(r)].name)));
        if (c.isValid())
            edit([&](GradeTable& t) {
                t.grades[std::size_t(r)].color = {std::uint8_t(c.red()), std::uint8_t(c.green()),
                                                  std::uint8_t(c.blue())};
            });
    });
}

int GradeTableEditor::selected() const {
    const QList<QTableWidgetItem*> items = grades_->selectedItems();
    return items.isEmpty() ? -1 : items.front()->row();
}

void GradeTableEditor::showValues() {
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
        static_cast<QPushButton*>(grades_->cellWidget(r, kRipeness))
            ->setText(ripenessText(g.colour));
        paintSwatch(static_cast<QPushButton*>(grades_->cellWidget(r, kColour)), g.color);
    }
    showSelected();
    title_->setText(tr("Table '%1': %2 grades into %3 bins")
                        .arg(QString::fromStdString(draft_.name))
                        .arg(n)
                        .arg(kBinCount));
    updating_ = false;
}

void GradeTableEditor::showSelected() {
    const int n = int(draft_.grades.size());
    const int s = selected();
    for (QWidget* w : std::initializer_list<QWidget*>{boundarySlider_, boundarySpin_})
        w->setEnabled(s >= 0);
    remove_->setEnabled(s >= 0 && n > 1);
    if (s >= 0) {
        const Grade& g = draft_.grades[std::size_t(s)];
        boundaryLabel_->setText(tr("'%1' from").arg(QString::fromStdString(g.name)));
        boundarySpin_->setValue(g.minMm);
        boundarySlider_->setValue(int(std::lround(g.minMm / kDiameterStep)));
    } else {
        boundaryLabel_->setText(tr("Select a grade"));
    }
}

bool GradeTableEditor::sharedBound(int lower) const {
    // Whether grade `lower` ends where the next begins, in the table in use (an invalid draft in
    // between does not break the link) or, when grades were added or removed, in the draft.
    const GradeTable& t = inUse_.grades.size() == draft_.grades.size() ? inUse_ : draft_;
    // By colour, grades of the same size are apart by their colours: no bound is shared.
    if (t.byColour())
        return false;
    return lower >= 0 && std::size_t(lower) + 1 < t.grades.size() &&
           t.grades[std::size_t(lower)].maxMm == t.grades[std::size_t(lower) + 1].minMm;
}

void GradeTableEditor::moveLowerBound(int row, double mm) {
    if (row < 0)
        return;
    const bool shared = sharedBound(row - 1);
    edit([&](GradeTable& t) {
        // A shared boundary moves for both grades: the one below ends where this one begins.
        if (shared)
            t.grades[std::size_t(row) - 1].maxMm = mm;
        t.grades[std::size_t(row)].minMm = mm;
    });
}

void GradeTableEditor::moveUpperBound(int row, double mm) {
    const double to = mm == 0 ? std::numeric_limits<double>::infinity() : mm;
    const bool shared = sharedBound(row) && std::isfinite(to);
    edit([&](GradeTable& t) {
        if (shared)
            t.grades[std::size_t(row) + 1].minMm = to;
        t.grades[std::size_t(row)].maxMm = to;
    });
}

void GradeTableEditor::editRipeness(int row) {
    if (row < 0 || std::size_t(row) >= draft_.grades.size())
        return;
    const Grade& g = draft_.grades[std::size_t(row)];
    auto* d = new QDialog(this);
    d->setObjectName(QStringLiteral("ripenessDialog"));
    d->setAttribute(Qt::WA_DeleteOnClose);
    d->setWindowTitle(tr("Ripeness of '%1'").arg(QString::fromStdString(g.name)));
    auto* layout = new QGridLayout(d);
    auto* any = new QRadioButton(tr("Any colour (by size alone)"), d);
    any->setObjectName(QStringLiteral("ripenessAny"));
    auto* stages = new QRadioButton(tr("USDA stages from"), d);
    stages->setObjectName(QStringLiteral("ripenessStages"));
    auto* cci = new QRadioButton(tr("Colour index (CCI) from"), d);
    cci->setObjectName(QStringLiteral("ripenessCci"));
    auto* group = new QButtonGroup(d);
    for (QRadioButton* b : {any, stages, cci})
        group->addButton(b);
    auto stageBox = [d](const QString& name, int value) {
        auto* c = new QComboBox(d);
        c->setObjectName(name);
        for (int k = 0; k < kTomatoStages; ++k)
            c->addItem(LiveView::stageWord(TomatoStage(k)));
        c->setCurrentIndex(std::clamp(value, 0, kTomatoStages - 1));
        return c;
    };
    QComboBox* stageFrom = stageBox(QStringLiteral("ripenessStageFrom"), g.colour.stageFrom);
    QComboBox* stageTo = stageBox(QStringLiteral("ripenessStageTo"), g.colour.stageTo);
    // CCI bounds, open where "no limit": the lowest value of the box stands for it.
    auto cciBox = [d](const QString& name, double value) {
        auto* s = new QDoubleSpinBox(d);
        s->setObjectName(name);
        s->setRange(-100.5, 100);
        s->setDecimals(1);
        s->setSingleStep(0.5);
        s->setSpecialValueText(tr("no limit"));
        s->setValue(std::isfinite(value) ? value : -100.5);
        return s;
    };
    QDoubleSpinBox* cciMin = cciBox(QStringLiteral("ripenessCciMin"), g.colour.cciMin);
    QDoubleSpinBox* cciMax = cciBox(QStringLiteral("ripenessCciMax"), g.colour.cciMax);
    (g.colour.kind == ColourRange::Kind::Stages ? stages
     : g.colour.kind == ColourRange::Kind::Cci  ? cci
                                                : any)
        ->setChecked(true);
    auto* note = new QLabel(d);
    note->setObjectName(QStringLiteral("ripenessNote"));
    note->setWordWrap(true);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, d);
    layout->addWidget(any, 0, 0, 1, 4);
    layout->addWidget(stages, 1, 0);
    layout->addWidget(stageFrom, 1, 1);
    layout->addWidget(new QLabel(tr("to"), d), 1, 2);
    layout->addWidget(stageTo, 1, 3);
    layout->addWidget(cci, 2, 0);
    layout->addWidget(cciMin, 2, 1);
    layout->addWidget(new QLabel(tr("below"), d), 2, 2);
    layout->addWidget(cciMax, 2, 3);
    layout->addWidget(note, 3, 0, 1, 4);
    layout->addWidget(buttons, 4, 0, 1, 4);
    // The range as the dialog has it now, and whether it can be used.
    auto range = [=] {
        ColourRange c;
        if (stages->isChecked()) {
            c.kind = ColourRange::Kind::Stages;
            c.stageFrom = stageFrom->currentIndex();
            c.stageTo = stageTo->currentIndex();
        } else if (cci->isChecked()) {
            c.kind = ColourRange::Kind::Cci;
            const double inf = std::numeric_limits<double>::infinity();
            c.cciMin = cciMin->value() == cciMin->minimum() ? -inf : cciMin->value();
            c.cciMax = cciMax->value() == cciMax->minimum() ? inf : cciMax->value();
        }
        return c;
    };
    auto check = [=] {
        const ColourRange c = range();
        stageFrom->setEnabled(stages->isChecked());
        stageTo->setEnabled(stages->isChecked());
        cciMin->setEnabled(cci->isChecked());
        cciMax->setEnabled(cci->isChecked());
        QString why;
        if (c.kind == ColourRange::Kind::Stages && c.stageFrom > c.stageTo)
            why = tr("the first stage must not be riper than the last");
        else if (c.kind == ColourRange::Kind::Cci && !(c.cciMin < c.cciMax))
            why = tr("the lower CCI bound must be below the upper");
        else if (c.kind == ColourRange::Kind::Cci && std::isinf(c.cciMin) && std::isinf(c.cciMax))
            why = tr("give at least one CCI bound (or choose Any colour)");
        note->setText(why.isEmpty() ? tr("Takes: %1").arg(ripenessText(c)) : why);
        buttons->button(QDialogButtonBox::Ok)->setEnabled(why.isEmpty());
    };
    for (QRadioButton* b : {any, stages, cci})
        connect(b, &QRadioButton::toggled, d, check);
    connect(stageFrom, &QComboBox::currentIndexChanged, d, check);
    connect(stageTo, &QComboBox::currentIndexChanged, d, check);
    connect(cciMin, &QDoubleSpinBox::valueChanged, d, check);
    connect(cciMax, &QDoubleSpinBox::valueChanged, d, check);
    connect(buttons, &QDialogButtonBox::rejected, d, &QDialog::reject);
    connect(buttons, &QDialogButtonBox::accepted, d, &QDialog::accept);
    connect(d, &QDialog::accepted, this, [this, row, range] {
        if (std::size_t(row) >= draft_.grades.size())
            return;
        const ColourRange c = range();
        const bool wasByColour = draft_.byColour();
        edit([&](GradeTable& t) { t.grades[std::size_t(row)].colour = c; });
        if (draft_.byColour() != wasByColour)
            buildRows(); // the upper bounds' "no limit" and the shared bounds change with it
    });
    check();
    d->open();
}

QString GradeTableEditor::problemOf(const GradeTable& t) {
    // In the editor's words (From, To); the file's rule stays GradeTable::validate().
    for (std::size_t i = 0; i < t.grades.size(); ++i) {
        const Grade& g = t.grades[i];
        const QString name = QString::fromStdString(g.name);
        if (g.name.empty())
            return tr("grade %1 has no name").arg(i + 1);
        if (!(g.maxMm > g.minMm))
            return tr("'%1': From must be below To").arg(name);
        if (i > 0 && !t.byColour() && g.minMm < t.grades[i - 1].maxMm)
            return tr("'%1' begins at %2 mm, before '%3' ends (%4 mm): grades must not overlap")
                .arg(name)
                .arg(g.minMm)
                .arg(QString::fromStdString(t.grades[i - 1].name))
                .arg(t.grades[i - 1].maxMm);
    }
    return QString::fromStdString(t.validate());
}

} // namespace sorter::ui
