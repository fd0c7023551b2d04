// The Records tab's widgets, filled from the cell's RecordsView.
#include "RecordsPanel.h"

#include "records/LotReportDocument.h"

#include <QCheckBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QIcon>
#include <QLabel>
#include <QLineEdit>
#include <QPixmap>
#include <QPushButton>
#include <QScrollBar>
#include <QSignalBlocker>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace sorter::ui {

namespace {

QTableWidget* newTable(const QStringList& heads, const QString& name, QWidget* parent) {
    auto* t = new QTableWidget(0, int(heads.size()), parent);
    t->setObjectName(name);
    t->setHorizontalHeaderLabels(heads);
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    t->setSelectionBehavior(QAbstractItemView::SelectRows);
    t->setSelectionMode(QAbstractItemView::SingleSelection);
    t->verticalHeader()->hide();
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    t->horizontalHeader()->setStretchLastSection(true);
    return t;
}

void setRow(QTableWidget* t, int row, const QStringList& cells) {
    for (int c = 0; c < int(cells.size()); ++c)
        t->setItem(row, c, new QTableWidgetItem(cells[c]));
}

QString local(const QDateTime& t) {
    return t.isValid() ? t.toLocalTime().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"))
                       : QString();
}

QString documentsFolder() {
    return QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
}

} // namespace

RecordsPanel::RecordsPanel(QWidget* parent) : QWidget(parent) {
    auto* v = new QVBoxLayout(this);
    state_ = new QLabel(this);
    state_->setObjectName(QStringLiteral("recordsState"));
    state_->setWordWrap(true);
    state_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    v->addWidget(state_);
    v->addWidget(buildLotBox());

    views_ = new QTabWidget(this);
    reportView_ = new QTextBrowser(views_);
    reportView_->setObjectName(QStringLiteral("lotReport"));
    views_->addTab(reportView_, tr("Lot report"));
    newest_ = newTable({tr("#"), tr("time"), tr("diameter mm"), tr("grade"), tr("bin"),
                        tr("outcome"), tr("tries"), tr("cycle s"), tr("reason")},
                       QStringLiteral("newestRecords"), views_);
    views_->addTab(newest_, tr("Last records"));
    lots_ =
        newTable({tr("lot"), tr("name"), tr("grower"), tr("variety"), tr("opened"), tr("closed")},
                 QStringLiteral("lots"), views_);
    views_->addTab(lots_, tr("Lots"));
    v->addWidget(views_, 1);
    newest_->setIconSize(QSize(48, 48));
    thumbnails_ = new QCheckBox(tr("Keep a picture of each fruit (about 3 kB each)"), this);
    thumbnails_->setObjectName(QStringLiteral("keepThumbnails"));
    v->addWidget(thumbnails_);
    connect(thumbnails_, &QCheckBox::toggled, this, &RecordsPanel::thumbnailsToggled);

    auto* files = new QHBoxLayout;
    export_ = new QPushButton(tr("Export CSV..."), this);
    export_->setObjectName(QStringLiteral("exportCsv"));
    report_ = new QPushButton(tr("Save report..."), this);
    report_->setObjectName(QStringLiteral("saveReport"));
    report_->setToolTip(tr("The lot's report as a PDF to print, or an HTML page"));
    files->addWidget(export_);
    files->addWidget(report_);
    files->addStretch();
    v->addLayout(files);
    saved_ = new QLabel(this);
    saved_->setObjectName(QStringLiteral("recordsSaved"));
    saved_->setWordWrap(true);
    v->addWidget(saved_);
    connect(export_, &QPushButton::clicked, this, &RecordsPanel::askExport);
    connect(report_, &QPushButton::clicked, this, &RecordsPanel::askReport);
}

QWidget* RecordsPanel::buildLotBox() {
    auto* box = new QGroupBox(tr("Lot"), this);
    auto* f = new QGridLayout(box);
    current_ = new QLabel(box);
    current_->setObjectName(QStringLiteral("currentLot"));
    current_->setTextFormat(Qt::PlainText); // a lot's name is shown as typed
    current_->setWordWrap(true);
    f->addWidget(current_, 0, 0, 1, 4);
    name_ = new QLineEdit(box);
    name_->setObjectName(QStringLiteral("lotName"));
    name_->setPlaceholderText(tr("e.g. the delivery note's number"));
    grower_ = new QLineEdit(box);
    grower_->setObjectName(QStringLiteral("lotGrower"));
    variety_ = new QLineEdit(box);
    variety_->setObjectName(QStringLiteral("lotVariety"));
    note_ = new QLineEdit(box);
    note_->setObjectName(QStringLiteral("lotNote"));
    // Two fields a row: the tab is narrow, and the report below wants the height.
    const std::pair<QString, QLineEdit*> fields[] = {{tr("Name"), name_},
                                                     {tr("Grower"), grower_},
                                                     {tr("Variety"), variety_},
                                                     {tr("Note"), note_}};
    for (int i = 0; i < 4; ++i) {
        auto* label = new QLabel(fields[i].first, box);
        label->setBuddy(fields[i].second);
        f->addWidget(label, 1 + i / 2, (i % 2) * 2);
        f->addWidget(fields[i].second, 1 + i / 2, (i % 2) * 2 + 1);
    }
    auto* buttons = new QHBoxLayout;
    openLot_ = new QPushButton(tr("Start lot"), box);
    openLot_->setObjectName(QStringLiteral("startLot"));
    openLot_->setToolTip(tr("Every fruit from now on is recorded in this lot"));
    closeLot_ = new QPushButton(tr("Close lot"), box);
    closeLot_->setObjectName(QStringLiteral("closeLot"));
    closeLot_->setToolTip(tr("Fruit go to the day's lot until another lot is started"));
    buttons->addWidget(openLot_);
    buttons->addWidget(closeLot_);
    buttons->addStretch();
    f->addLayout(buttons, 3, 0, 1, 4);
    openLot_->setEnabled(false);
    connect(name_, &QLineEdit::textChanged, this,
            [this](const QString& t) { openLot_->setEnabled(!t.trimmed().isEmpty()); });
    connect(openLot_, &QPushButton::clicked, this, [this] {
        emit openLotRequested(name_->text().trimmed(), grower_->text().trimmed(),
                              variety_->text().trimmed(), note_->text().trimmed());
        for (QLineEdit* e : {name_, grower_, variety_, note_})
            e->clear();
    });
    connect(closeLot_, &QPushButton::clicked, this, &RecordsPanel::closeLotRequested);
    return box;
}

void RecordsPanel::showNoRecords() {
    state_->setText(tr("No records are kept in this session (started with --no-records). Start "
                       "the application without it to keep a record of every fruit."));
    setEnabled(true);
    for (QWidget* w : std::initializer_list<QWidget*>{name_, grower_, variety_, note_, openLot_,
                                                      closeLot_, export_, report_, thumbnails_})
        w->setEnabled(false);
}

void RecordsPanel::show(const RecordsView& view) {
    view_ = view;
    QString state =
        view.ready ? tr("Records: %1").arg(view.path.toHtmlEscaped())
                   : tr("<b>Records are not being written.</b> %1").arg(view.error.toHtmlEscaped());
    if (view.pending > 0)
        state += tr(" %1 record(s) wait to be written.").arg(view.pending);
    if (!view.server.isEmpty())
        state += view.serverError.isEmpty()
                     ? tr("<br>Line server: %1 (%2 to send).")
                           .arg(view.server.toHtmlEscaped(), QString::number(view.outbox))
                     : tr("<br><b>Line server away:</b> %1 record(s) wait to be sent to %2.")
                           .arg(QString::number(view.outbox), view.server.toHtmlEscaped());
    state_->setText(state);
    state_->setStyleSheet(view.ready ? QString() : QStringLiteral("color: #b00020"));
    const LotInfo& lot = view.current.lot;
    // One arg() of all five: a lot named "%3" stays as it is.
    current_->setText(lot.id == 0
                          ? tr("no lot yet")
                          : tr("lot %1, %2%3: %4 fruit since %5")
                                .arg(QString::number(lot.id), lot.name,
                                     lot.grower.isEmpty() ? QString() : tr(" (%1)").arg(lot.grower),
                                     QString::number(view.current.fruit), local(lot.startUtc)));
    closeLot_->setEnabled(lot.id != 0);
    export_->setEnabled(lot.id != 0 || lots_->rowCount() > 0);
    report_->setEnabled(export_->isEnabled());
    const int scroll =
        reportView_->verticalScrollBar() ? reportView_->verticalScrollBar()->value() : 0;
    reportView_->setHtml(lot.id == 0 ? QString() : lotReportHtml(view.current));
    reportView_->verticalScrollBar()->setValue(scroll);
    fillNewest(view);
    fillLots(view);
}

void RecordsPanel::fillNewest(const RecordsView& view) {
    newest_->setRowCount(int(view.newest.size()));
    for (int i = 0; i < int(view.newest.size()); ++i) {
        const FruitRecord& r = view.newest[std::size_t(i)];
        setRow(newest_, i,
               {QString::number(r.sequence), local(r.timeUtc),
                QString::number(r.diameterMm, 'f', 1), r.gradeName,
                r.bin > 0 ? QString::number(r.bin) : QStringLiteral("-"), r.outcome,
                QString::number(r.attempts), QString::number(r.cycleS, 'f', 2), r.reason});
        QPixmap picture;
        if (!r.thumbnailJpeg.isEmpty() && picture.loadFromData(r.thumbnailJpeg, "JPG"))
            newest_->item(i, 0)->setIcon(QIcon(picture));
    }
}

void RecordsPanel::fillLots(const RecordsView& view) {
    const qint64 chosen = chosenLot();
    lots_->setRowCount(int(view.lots.size()));
    for (int i = 0; i < int(view.lots.size()); ++i) {
        const LotInfo& l = view.lots[std::size_t(i)];
        setRow(lots_, i,
               {QString::number(l.id), l.name, l.grower, l.variety, local(l.startUtc),
                l.open() ? tr("open") : local(l.endUtc)});
        lots_->item(i, 0)->setData(Qt::UserRole, l.id);
        if (l.id == chosen && lots_->selectionModel()->hasSelection())
            lots_->selectRow(i);
    }
}

qint64 RecordsPanel::chosenLot() const {
    const QList<QTableWidgetItem*> sel = lots_->selectedItems();
    for (const QTableWidgetItem* item : sel)
        if (item->column() == 0)
            return item->data(Qt::UserRole).toLongLong();
    return view_.current.lot.id;
}

bool RecordsPanel::canExport() const {
    return export_->isEnabled();
}

void RecordsPanel::askExport() {
    const qint64 lot = chosenLot();
    if (lot == 0)
        return;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export the lot's records"),
        documentsFolder() + QStringLiteral("/lot-%1.csv").arg(lot), tr("CSV (*.csv)"));
    if (path.isEmpty())
        return;
    saved_->setText(tr("Exporting lot %1 to %2...").arg(lot).arg(path));
    emit exportRequested(lot, path);
}

void RecordsPanel::askReport() {
    const qint64 lot = chosenLot();
    if (lot == 0)
        return;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save the lot's report"),
        documentsFolder() + QStringLiteral("/lot-%1-report.pdf").arg(lot),
        tr("PDF (*.pdf);;HTML page (*.html *.htm)"));
    if (path.isEmpty())
        return;
    saved_->setText(tr("Writing the report of lot %1 to %2...").arg(lot).arg(path));
    emit reportRequested(lot, path);
}

void RecordsPanel::setThumbnails(bool keep) {
    const QSignalBlocker quiet(thumbnails_);
    thumbnails_->setChecked(keep);
}

void RecordsPanel::showSaved(const QString& path, const QString& error) {
    saved_->setText(error.isEmpty() ? tr("Written: %1").arg(path)
                                    : tr("Not written: %1").arg(error));
    saved_->setStyleSheet(error.isEmpty() ? QString() : QStringLiteral("color: #b00020"));
}

} // namespace sorter::ui
