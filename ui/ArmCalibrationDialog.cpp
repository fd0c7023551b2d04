// "Locate the arm": the worker is the cell's (in its calibration thread); the dialog only sends
// run() and the cancel flag, and takes the values its signals carry.
#include "ArmCalibrationDialog.h"

#include "cell/ArmCalibrationWorker.h"
#include "cell/Cell.h"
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
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace sorter::ui {

namespace {

QString num(double v, int precision) {
    return std::isfinite(v) ? QString::number(v, 'f', precision) : QStringLiteral("-");
}

} // namespace

ArmCalibrationDialog::ArmCalibrationDialog(Cell* cell, QWidget* parent)
    : QDialog(parent), cell_(cell) {
    setWindowTitle(tr("Locate the arm"));
    auto* layout = new QVBoxLayout(this);
    auto* intro = new QLabel(
        tr("The camera watches the blue ball on the gripper while the arm moves through poses "
           "spread over the working area, at several heights and wrist pitches. From where it "
           "sees the ball, the base's place on the table and the servos' zeros are solved, and "
           "each pose is checked against a fit of the others. Keep the table clear of people "
           "and things: the arm moves on its own."),
        this);
    intro->setWordWrap(true);
    layout->addWidget(intro);
    auto* form = new QFormLayout;
    poses_ = new QSpinBox(this);
    poses_->setObjectName(QStringLiteral("armPoses"));
    poses_->setRange(8, 40);
    poses_->setValue(20);
    poses_->setSuffix(tr(" poses"));
    form->addRow(tr("Poses"), poses_);
    layout->addLayout(form);
    progress_ = new QProgressBar(this);
    progress_->setObjectName(QStringLiteral("armProgress"));
    progress_->setValue(0);
    layout->addWidget(progress_);
    status_ = new QLabel(tr("Enable the arm, then Start."), this);
    status_->setObjectName(QStringLiteral("armStatus"));
    status_->setWordWrap(true);
    layout->addWidget(status_);
    table_ = new QTableWidget(0, 4, this);
    table_->setObjectName(QStringLiteral("armPosesTable"));
    table_->setHorizontalHeaderLabels(
        {tr("Joints (deg)"), tr("Marker (px)"), tr("Residual (px)"), tr("Held out (mm)")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    layout->addWidget(table_, 1);
    summary_ = new QLabel(this);
    summary_->setObjectName(QStringLiteral("armSummary"));
    summary_->setWordWrap(true);
    summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(summary_);
    auto* buttons = new QHBoxLayout;
    start_ = new QPushButton(tr("Start"), this);
    start_->setObjectName(QStringLiteral("armStart"));
    cancel_ = new QPushButton(tr("Cancel run"), this);
    cancel_->setObjectName(QStringLiteral("armCancel"));
    cancel_->setEnabled(false);
    apply_ = new QPushButton(tr("Apply"), this);
    apply_->setObjectName(QStringLiteral("armApply"));
    apply_->setEnabled(false);
    apply_->setToolTip(tr("The base's place and the servos' zeros into the cell in use; the loop "
                          "takes them at once. Save the cell file in the Cell tab to keep them."));
    close_ = new QPushButton(tr("Close"), this);
    buttons->addWidget(start_);
    buttons->addWidget(cancel_);
    buttons->addStretch(1);
    buttons->addWidget(apply_);
    buttons->addWidget(close_);
    layout->addLayout(buttons);
    connect(start_, &QPushButton::clicked, this, &ArmCalibrationDialog::start);
    connect(cancel_, &QPushButton::clicked, this, &ArmCalibrationDialog::cancelRun);
    connect(apply_, &QPushButton::clicked, this, &ArmCalibrationDialog::apply);
    connect(close_, &QPushButton::clicked, this, &QDialog::reject);
    resize(720, 560);
}

ArmCalibrationDialog::~ArmCalibrationDialog() {
    // A run still going is told to end after its move; the worker goes when it has.
    if (shared_)
        shared_->cancelled = true;
}

void ArmCalibrationDialog::running(bool on) {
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
    worker_ = worker;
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

void ArmCalibrationDialog::failed(const QString& why) {
    worker_ = nullptr;
    shared_.reset();
    running(false);
    status_->setText(tr("The run ended: %1. Nothing was changed.").arg(why));
}

void ArmCalibrationDialog::finished(const ArmRunReport& report) {
    worker_ = nullptr;
    shared_.reset();
    running(false);
    report_ = report;
    progress_->setValue(progress_->maximum());
    showReport(report);
}

void ArmCalibrationDialog::showReport(const ArmRunReport& report) {
    table_->setRowCount(int(report.poses.size()));
    for (int i = 0; i < int(report.poses.size()); ++i) {
        const PoseRecord& p = report.poses[std::size_t(i)];
        QStringList joints;
        for (int j = 0; j < kArmJoints; ++j)
            joints << num(radToDeg(p.commandedRad[j]), 1);
        const QString cells[] = {
            joints.join(QStringLiteral(", ")),
            p.pixel ? QStringLiteral("%1, %2").arg(num(p.pixel->x(), 1), num(p.pixel->y(), 1))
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
           "Fit %8 px RMS over %9 poses; held out: %10 mm RMS, %11 mm at worst. %12")
            .arg(num(p.baseMm.x(), 2), num(p.baseMm.y(), 2), num(radToDeg(p.yawRad), 3),
                 num(p.baseMm.z(), 2), num(radToDeg(p.zeroOffsetRad[1]), 3),
                 num(radToDeg(p.zeroOffsetRad[2]), 3), num(radToDeg(p.zeroOffsetRad[3]), 3))
            .arg(num(c.rms, 3))
            .arg(c.residuals.size())
            .arg(num(report.heldOut.rmsMm, 2), num(report.heldOut.maxMm, 2),
                 QString::fromStdString(report.verdict)));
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
    const QString summary = tr("the arm's calibration applied (held out %1 mm RMS): save the "
                               "cell file in the Cell tab to keep it")
                                .arg(num(report_->heldOut.rmsMm, 2));
    status_->setText(tr("Applied: the loop uses it now. Save the cell file in the Cell tab to "
                        "keep it."));
    emit applied(summary);
}

} // namespace sorter::ui
