// The grade table editor: slider units are 0.5 mm.
#include "GradeTableEditor.h"

#include "LiveView.h"

#include <QColorDialog>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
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
        edit([&](GradeTable& t) { t.grades[std::size_t(r)].bin = v - 1; });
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
        grades_->item(r, kRipeness)->setText(ripenessText(g.colour));
        grades_->item(r, kRipeness)
            ->setToolTip(tr("The colour this grade takes: set in the grade table's file (stage, "
                            "or cci_min and cci_max)"));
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
