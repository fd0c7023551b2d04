// "Locate the arm": the worker is the cell's (in its calibration thread); the dialog only sends
// run() and the cancel flag, and takes the values its signals carry.
#include "ArmCalibrationDialog.h"

#include "JogPanel.h"
#include "cell/ArmCalibrationWorker.h"
#include "cell/Cell.h"
#include "cell/Documents.h"
#include "core/Angles.h"

#include <QDateTime>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace sorter::ui {

namespace {

QString num(double v, int precision) {
    return std::isfinite(v) ? QString::number(v, 'f', precision) : QStringLiteral("-");
}

} // namespace

ArmCalibrationDialog::ArmCalibrationDialog(Cell* cell, const QString& cellPath, QWidget* parent)
    : QDialog(parent), cell_(cell), cellPath_(cellPath) {
    setWindowTitle(tr("Locate the arm"));
    auto* layout = new QVBoxLayout(this);
    methods_ = new QTabWidget(this);
    methods_->setObjectName(QStringLiteral("armMethods"));
    methods_->addTab(cameraPage(), tr("Camera"));
    methods_->addTab(touchPage(), tr("Touch-off"));
    layout->addWidget(methods_, 3);
    status_ =
        new QLabel(tr("Enable the arm, then Start (camera) or touch the marks (touch-off)."), this);
    status_->setObjectName(QStringLiteral("armStatus"));
    status_->setWordWrap(true);
    layout->addWidget(status_);
    table_ = new QTableWidget(0, 4, this);
    table_->setObjectName(QStringLiteral("armPosesTable"));
    table_->setHorizontalHeaderLabels(
        {tr("Joints (deg)"), tr("Marker (px)"), tr("Residual (px)"), tr("Held out (mm)")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    layout->addWidget(table_, 2);
    summary_ = new QLabel(this);
    summary_->setObjectName(QStringLiteral("armSummary"));
    summary_->setWordWrap(true);
    summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    summary_->setMinimumHeight(4 * summary_->fontMetrics().height());
    summary_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    layout->addWidget(summary_);
    auto* buttons = new QHBoxLayout;
    apply_ = new QPushButton(tr("Apply"), this);
    apply_->setObjectName(QStringLiteral("armApply"));
    apply_->setEnabled(false);
    apply_->setToolTip(
        cellPath_.isEmpty()
            ? tr("The base's place and the servos' zeros into the cell in use; the loop takes "
                 "them at once. Save the cell file in the Cell tab to keep them.")
            : tr("The base's place and the servos' zeros into the cell in use (the loop takes "
                 "them at once) and into %1.")
                  .arg(cellPath_));
    close_ = new QPushButton(tr("Close"), this);
    buttons->addStretch(1);
    buttons->addWidget(apply_);
    buttons->addWidget(close_);
    layout->addLayout(buttons);
    connect(apply_, &QPushButton::clicked, this, &ArmCalibrationDialog::apply);
    connect(close_, &QPushButton::clicked, this, &QDialog::reject);
    resize(760, 720);
}

QWidget* ArmCalibrationDialog::cameraPage() {
    auto* page = new QWidget(this);
    auto* layout = new QVBoxLayout(page);
    auto* intro = new QLabel(
        tr("The camera watches the blue ball on the gripper while the arm moves through poses "
           "spread over the working area, at several heights and wrist pitches. From where it "
           "sees the ball, the base's place on the table and the servos' zeros are solved, and "
           "each pose is checked against a fit of the others. Keep the table clear of people "
           "and things: the arm moves on its own."),
        page);
    intro->setWordWrap(true);
    layout->addWidget(intro);
    auto* row = new QHBoxLayout;
    poses_ = new QSpinBox(page);
    poses_->setObjectName(QStringLiteral("armPoses"));
    poses_->setRange(8, 40);
    poses_->setValue(20);
    poses_->setSuffix(tr(" poses"));
    start_ = new QPushButton(tr("Start"), page);
    start_->setObjectName(QStringLiteral("armStart"));
    cancel_ = new QPushButton(tr("Cancel run"), page);
    cancel_->setObjectName(QStringLiteral("armCancel"));
    cancel_->setEnabled(false);
    row->addWidget(new QLabel(tr("Poses"), page));
    row->addWidget(poses_);
    row->addWidget(start_);
    row->addWidget(cancel_);
    row->addStretch(1);
    layout->addLayout(row);
    progress_ = new QProgressBar(page);
    progress_->setObjectName(QStringLiteral("armProgress"));
    progress_->setValue(0);
    layout->addWidget(progress_);
    layout->addStretch(1);
    connect(start_, &QPushButton::clicked, this, &ArmCalibrationDialog::start);
    connect(cancel_, &QPushButton::clicked, this, &ArmCalibrationDialog::cancelRun);
    return page;
}

QWidget* ArmCalibrationDialog::touchPage() {
    auto* page = new QWidget(this);
    auto* layout = new QHBoxLayout(page);
    auto* left = new QVBoxLayout;
    auto* intro = new QLabel(
        tr("Mark these points on the table (x, y in the table's frame, mm). For each: select it, "
           "jog the claw's tip onto it (the jog panel), and press Touched. Four points give the "
           "base's place; eight also the servos' zeros."),
        page);
    intro->setWordWrap(true);
    left->addWidget(intro);
    marks_ = defaultTouchMarks(cell_->cellFile());
    marksTable_ = new QTableWidget(int(marks_.size()), 2, page);
    marksTable_->setObjectName(QStringLiteral("touchMarks"));
    marksTable_->setHorizontalHeaderLabels({tr("Mark (mm)"), tr("Touched at (deg)")});
    marksTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    marksTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    marksTable_->setSelectionBehavior(QAbstractItemView::SelectRows);
    marksTable_->setSelectionMode(QAbstractItemView::SingleSelection);
    left->addWidget(marksTable_, 1);
    auto* row = new QHBoxLayout;
    touched_ = new QPushButton(tr("Touched"), page);
    touched_->setObjectName(QStringLiteral("touchTouched"));
    touched_->setToolTip(tr("The selected mark is under the claw's tip now"));
    solve_ = new QPushButton(tr("Solve"), page);
    solve_->setObjectName(QStringLiteral("touchSolve"));
    solve_->setEnabled(false);
    row->addWidget(touched_);
    row->addWidget(solve_);
    row->addStretch(1);
    left->addLayout(row);
    touchStatus_ = new QLabel(page);
    touchStatus_->setObjectName(QStringLiteral("touchStatus"));
    touchStatus_->setWordWrap(true);
    left->addWidget(touchStatus_);
    layout->addLayout(left, 1);
    const LoopConfig& cfg = cell_->config();
    auto* jog = new JogPanel(cfg.map, cfg.pick, page);
    jog->setObjectName(QStringLiteral("touchJog"));
    layout->addWidget(jog, 1);
    connect(jog, &JogPanel::jogRequested, cell_, &Cell::jog);
    connect(jog, &JogPanel::cartesianJogRequested, cell_, &Cell::jogCartesian);
    connect(cell_, &Cell::jogAnswered, jog, &JogPanel::showCartesianAnswer);
    connect(cell_, &Cell::poseChanged, jog, &JogPanel::setPose);
    connect(cell_, &Cell::poseChanged, this, [this](const ArmPose& pose) { pose_ = pose; });
    connect(cell_, &Cell::cellApplied, jog, [this, jog](const CellFile&) {
        jog->setCell(cell_->config().map, cell_->config().pick);
    });
    connect(touched_, &QPushButton::clicked, this, &ArmCalibrationDialog::touched);
    connect(solve_, &QPushButton::clicked, this, &ArmCalibrationDialog::solveTouches);
    showMarks();
    selectMark(0);
    return page;
}

void ArmCalibrationDialog::selectMark(int row) {
    marksTable_->selectRow(row);
}

void ArmCalibrationDialog::showMarks() {
    int done = 0;
    for (int i = 0; i < int(marks_.size()); ++i) {
        const TouchMark& m = marks_[std::size_t(i)];
        marksTable_->setItem(
            i, 0,
            new QTableWidgetItem(
                QStringLiteral("%1, %2, %3")
                    .arg(num(m.tableMm.x(), 1), num(m.tableMm.y(), 1), num(m.tableMm.z(), 1))));
        QString at = tr("to touch");
        if (m.commandedRad) {
            QStringList joints;
            for (int j = 0; j < kArmJoints; ++j)
                joints << num(radToDeg((*m.commandedRad)[j]), 1);
            at = joints.join(QStringLiteral(", "));
            ++done;
        }
        marksTable_->setItem(i, 1, new QTableWidgetItem(at));
    }
    solve_->setEnabled(done >= 4);
    touchStatus_->setText(tr("%1 of %2 touched%3")
                              .arg(done)
                              .arg(marks_.size())
                              .arg(done >= 4 ? tr(": Solve, or touch more") : QString()));
}

void ArmCalibrationDialog::touched() {
    const int row = marksTable_->currentRow();
    if (row < 0 || row >= int(marks_.size())) {
        touchStatus_->setText(tr("Select the mark that the tip is on."));
        return;
    }
    if (!pose_.known) {
        touchStatus_->setText(
            tr("The arm's pose is not known (%1): enable the arm and jog it.").arg(pose_.why));
        return;
    }
    marks_[std::size_t(row)].commandedRad = pose_.angles.jointsRad;
    showMarks();
    if (row + 1 < int(marks_.size()))
        selectMark(row + 1);
}

void ArmCalibrationDialog::solveTouches() {
    std::vector<TouchPoint> touches;
    for (const TouchMark& m : marks_)
        if (m.commandedRad)
            touches.push_back({*m.commandedRad, m.tableMm});
    // A few small least-squares problems (the fit and one per point left out): well under a
    // millisecond each, so in this thread.
    finished(solveTouchOff(cell_->cellFile(), cell_->config().arm, touches));
}

ArmCalibrationDialog::~ArmCalibrationDialog() {
    // A run still going is told to end after its move; the worker goes when it has.
    if (shared_)
        shared_->cancelled = true;
}

void ArmCalibrationDialog::running(bool on) {
    methods_->setTabEnabled(1, !on);
    start_->setEnabled(!on);
    poses_->setEnabled(!on);
    cancel_->setEnabled(on);
    close_->setEnabled(!on);
    if (on)
        apply_->setEnabled(false);
}

void ArmCalibrationDialog::start() {
    QString why;
    ArmCalibrationWorker* worker = cell_->newArmCalibrationWorker(poses_->value(), &why);
    if (!worker) {
        status_->setText(tr("Not started: %1.").arg(why));
        return;
    }
    shared_ = worker->shared();
    report_.reset();
    table_->setRowCount(0);
    summary_->clear();
    progress_->setRange(0, poses_->value());
    progress_->setValue(0);
    status_->setText(tr("Moving to the first pose..."));
    running(true);
    connect(worker, &ArmCalibrationWorker::progress, this,
            [this](int done, int total, const QString& what) {
                progress_->setRange(0, total);
                progress_->setValue(done);
                status_->setText(tr("Pose %1 of %2: %3").arg(done).arg(total).arg(what));
            });
    connect(worker, &ArmCalibrationWorker::finished, this, &ArmCalibrationDialog::finished);
    connect(worker, &ArmCalibrationWorker::failed, this, &ArmCalibrationDialog::failed);
    connect(worker, &ArmCalibrationWorker::finished, worker, &QObject::deleteLater);
    connect(worker, &ArmCalibrationWorker::failed, worker, &QObject::deleteLater);
    QMetaObject::invokeMethod(worker, &ArmCalibrationWorker::run, Qt::QueuedConnection);
}

void ArmCalibrationDialog::cancelRun() {
    if (shared_)
        shared_->cancelled = true;
    status_->setText(tr("Cancelling after the move under way..."));
}

void ArmCalibrationDialog::reject() {
    if (shared_) {
        closeWhenEnded_ = true;
        cancelRun();
        return;
    }
    QDialog::reject();
}

void ArmCalibrationDialog::failed(const QString& why) {
    shared_.reset();
    running(false);
    status_->setText(tr("The run ended: %1. Nothing was changed.").arg(why));
    if (closeWhenEnded_)
        QDialog::reject();
}

void ArmCalibrationDialog::finished(const ArmRunReport& report) {
    shared_.reset();
    running(false);
    if (closeWhenEnded_) {
        QDialog::reject();
        return;
    }
    report_ = report;
    progress_->setValue(progress_->maximum());
    showReport(report);
}

void ArmCalibrationDialog::showReport(const ArmRunReport& report) {
    const bool touch = report.input.method == ArmCalibrationMethod::Touch;
    table_->setHorizontalHeaderLabels(
        {tr("Joints (deg)"), touch ? tr("Point (mm)") : tr("Marker (px)"),
         touch ? tr("Residual (mm)") : tr("Residual (px)"), tr("Held out (mm)")});
    table_->setRowCount(int(report.poses.size()));
    for (int i = 0; i < int(report.poses.size()); ++i) {
        const PoseRecord& p = report.poses[std::size_t(i)];
        QStringList joints;
        for (int j = 0; j < kArmJoints; ++j)
            joints << num(radToDeg(p.commandedRad[j]), 1);
        const QString cells[] = {
            joints.join(QStringLiteral(", ")),
            touch ? QStringLiteral("%1, %2, %3")
                        .arg(num(report.input.touches[std::size_t(i)].tableMm.x(), 1),
                             num(report.input.touches[std::size_t(i)].tableMm.y(), 1),
                             num(report.input.touches[std::size_t(i)].tableMm.z(), 1))
            : p.pixel ? QStringLiteral("%1, %2").arg(num(p.pixel->x(), 1), num(p.pixel->y(), 1))
                      : tr("not seen: %1").arg(QString::fromStdString(p.problem)),
            num(p.residual, 3), num(p.heldOutMm, 2)};
        for (int c = 0; c < 4; ++c)
            table_->setItem(i, c, new QTableWidgetItem(cells[c]));
    }
    if (!report.calibration) {
        status_->setText(tr("No calibration: %1").arg(QString::fromStdString(report.refusal)));
        return;
    }
    const ArmCalibration& c = *report.calibration;
    const ArmPlacement& p = c.placement;
    summary_->setText(
        tr("Base at x %1, y %2 mm, yaw %3 deg (z %4 mm); zeros of joints 2 - 4: %5, %6, %7 deg. "
           "Fit %8 %13 RMS over %9 %14; held out: %10 mm RMS, %11 mm at worst. %12")
            .arg(num(p.baseMm.x(), 2), num(p.baseMm.y(), 2), num(radToDeg(p.yawRad), 3),
                 num(p.baseMm.z(), 2), num(radToDeg(p.zeroOffsetRad[1]), 3),
                 num(radToDeg(p.zeroOffsetRad[2]), 3), num(radToDeg(p.zeroOffsetRad[3]), 3))
            .arg(num(c.rms, 3))
            .arg(c.residuals.size())
            .arg(num(report.heldOut.rmsMm, 2), num(report.heldOut.maxMm, 2),
                 QString::fromStdString(report.verdict), touch ? tr("mm") : tr("px"),
                 touch ? tr("points") : tr("poses")));
    status_->setText(tr("Done. Apply puts it into the cell in use; Close leaves the cell as it "
                        "was."));
    apply_->setEnabled(true);
}

void ArmCalibrationDialog::apply() {
    if (!report_)
        return;
    const Result<CellFile> next =
        cell_->applyArmCalibration(*report_, QDateTime::currentDateTimeUtc().toString(Qt::ISODate));
    if (!next) {
        status_->setText(tr("Not applied: %1.").arg(QString::fromStdString(next.error())));
        return;
    }
    apply_->setEnabled(false);
    const QString heldOut = num(report_->heldOut.rmsMm, 2);
    if (cellPath_.isEmpty()) {
        status_->setText(tr("Applied: the loop uses it now. Save the cell file in the Cell tab to "
                            "keep it."));
        emit applied(tr("the arm's calibration applied (held out %1 mm RMS): save the cell file "
                        "in the Cell tab to keep it")
                         .arg(heldOut));
        return;
    }
    status_->setText(tr("Applied: the loop uses it now; writing %1...").arg(cellPath_));
    Documents* files = cell_->documents();
    auto* once = new QObject(this); // the answer to this request only
    connect(files, &Documents::cellFileWritten, once,
            [this, once, heldOut](const QString& path, const QString& error) {
                if (path != cellPath_)
                    return;
                once->deleteLater();
                if (!error.isEmpty()) {
                    status_->setText(tr("Applied, but %1 was not written: %2. Save the cell file "
                                        "in the Cell tab.")
                                         .arg(path, error));
                    emit applied(
                        tr("the arm's calibration applied, %1 not written: %2").arg(path, error));
                    return;
                }
                status_->setText(tr("Applied and written to %1.").arg(path));
                emit applied(tr("the arm's calibration applied (held out %1 mm RMS) and written "
                                "to %2")
                                 .arg(heldOut, path));
            });
    files->writeCellFile(next.value(), cellPath_);
    return;
}

} // namespace sorter::ui
