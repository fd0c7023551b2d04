// The Model tab's widgets; the uncertainty is worked out where the calibration is read (it is a
// few milliseconds for 1200 image points) only if the record carries a covariance.
#include "ModelPanel.h"

#include "calibration/Uncertainty.h"
#include "core/Angles.h"

#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace sorter::ui {

namespace {

QString num(double v, int precision) {
    return QString::number(v, 'f', precision);
}

QLabel* valueLabel(const char* name, QWidget* parent) {
    auto* l = new QLabel(parent);
    l->setObjectName(QLatin1String(name));
    l->setWordWrap(true);
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    return l;
}

QTableWidget* dhTable(const ArmModel& arm, QWidget* parent) {
    auto* table = new QTableWidget(kArmJoints, 6, parent);
    table->setObjectName(QStringLiteral("dhTable"));
    table->setHorizontalHeaderLabels({QObject::tr("a (mm)"), QObject::tr("d (mm)"),
                                      QObject::tr("alpha"), QObject::tr("offset"),
                                      QObject::tr("min"), QObject::tr("max")});
    for (int i = 0; i < kArmJoints; ++i) {
        const DhRow& r = arm.dh[i];
        const double values[] = {r.aMm,
                                 r.dMm,
                                 radToDeg(r.alphaRad),
                                 radToDeg(r.thetaOffsetRad),
                                 radToDeg(arm.limits[i].minRad),
                                 radToDeg(arm.limits[i].maxRad)};
        for (int c = 0; c < 6; ++c) {
            auto* item = new QTableWidgetItem(num(values[c], c < 2 ? 2 : 1));
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            table->setItem(i, c, item);
        }
    }
    table->setVerticalHeaderLabels({QObject::tr("J1 base"), QObject::tr("J2 shoulder"),
                                    QObject::tr("J3 elbow"), QObject::tr("J4 wrist")});
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    return table;
}

} // namespace

ModelPanel::ModelPanel(const ArmModel& arm, QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    auto* box = new QGroupBox(
        tr("Arm (D-H, %1; angles in deg)").arg(QString::fromStdString(arm.name)), this);
    auto* bl = new QVBoxLayout(box);
    bl->addWidget(dhTable(arm, box));
    layout->addWidget(box);

    auto* camBox = new QGroupBox(tr("Camera (angles in deg, lengths in mm)"), this);
    auto* form = new QFormLayout(camBox);
    cameraSource_ = valueLabel("cameraSource", camBox);
    cameraFit_ = valueLabel("cameraFit", camBox);
    intrinsics_ = valueLabel("cameraIntrinsics", camBox);
    height_ = valueLabel("cameraHeight", camBox);
    form->addRow(tr("Calibration"), cameraSource_);
    form->addRow(tr("Fit"), cameraFit_);
    form->addRow(tr("Intrinsics"), intrinsics_);
    form->addRow(tr("Placement"), height_);
    layout->addWidget(camBox);

    auto* armBox = new QGroupBox(tr("The arm on the table"), this);
    auto* af = new QFormLayout(armBox);
    base_ = valueLabel("armBase", armBox);
    armCalibration_ = valueLabel("armCalibration", armBox);
    locate_ = new QPushButton(tr("Locate the arm..."), armBox);
    locate_->setObjectName(QStringLiteral("locateArm"));
    locate_->setToolTip(tr("Measure where the arm stands and its servos' zeros with the camera"));
    connect(locate_, &QPushButton::clicked, this, &ModelPanel::locateArmRequested);
    af->addRow(tr("Base"), base_);
    af->addRow(tr("Calibration"), armCalibration_);
    af->addRow(QString(), locate_);
    layout->addWidget(armBox);
    layout->addStretch(1);
}

void ModelPanel::showCamera(const CameraModel& cam, const QString& file,
                            const std::optional<CalibrationRecord>& record) {
    if (record) {
        cameraSource_->setText(tr("%1, %2").arg(
            QFileInfo(file).fileName(),
            record->date.empty() ? tr("undated") : QString::fromStdString(record->date)));
        cameraSource_->setToolTip(file);
        QString fit = tr("RMS %1 px over %2 views (%3 model)")
                          .arg(num(record->rmsPx, 3))
                          .arg(record->views.size())
                          .arg(QString::fromStdString(record->model.empty() ? "?" : record->model));
        const UncertaintyMap u = projectionUncertainty(*record, cv::Size(20, 15));
        if (!u.px.empty())
            fit += tr("; projection uncertainty %1 px at worst, %2 px RMS")
                       .arg(num(u.maxPx, 2), num(u.rmsPx, 2));
        if (u.hasMm)
            fit += tr(" (%1 mm on the table at worst)").arg(num(u.maxMm, 2));
        cameraFit_->setText(fit);
    } else {
        cameraSource_->setText(tr("none: the camera's nominal model (%1)")
                                   .arg(cam.generic ? tr("generic") : tr("the paper's")));
        cameraSource_->setToolTip({});
        cameraFit_->setText(tr("not calibrated: run the calibration wizard (Camera calibration)"));
    }
    intrinsics_->setText(tr("%1 x %2 px; fc %3, %4 px; cc %5, %6 px; kc %7, %8, %9, %10, %11")
                             .arg(cam.imageWidth)
                             .arg(cam.imageHeight)
                             .arg(num(cam.fx, 2), num(cam.fy, 2), num(cam.cx, 2), num(cam.cy, 2))
                             .arg(num(cam.distortion[0], 4), num(cam.distortion[1], 4),
                                  num(cam.distortion[2], 4), num(cam.distortion[3], 4),
                                  num(cam.distortion[4], 4)));
    height_->setText(tr("%1 mm above the table%2")
                         .arg(num(cam.heightAboveTableMm(), 1))
                         .arg(record && record->hasTablePose ? tr(" (measured: table pose)")
                                                             : tr(" (nominal)")));
}

void ModelPanel::showArm(const CellFile& cell) {
    base_->setText(tr("x %1 mm, y %2 mm, yaw %3 deg; height %4 mm, tilt %5, %6 deg")
                       .arg(num(cell.baseXyMm.x(), 1), num(cell.baseXyMm.y(), 1),
                            num(cell.baseYawDeg, 2), num(cell.baseHeightMm, 1),
                            num(cell.baseTiltDeg.x(), 2), num(cell.baseTiltDeg.y(), 2)));
    if (const auto& a = cell.armCalibration) {
        armCalibration_->setText(
            tr("%1, by %2 (%3 used, fit %4 %5); held out: %6 mm RMS, %7 mm at worst. %8")
                .arg(QString::fromStdString(a->date), QString::fromStdString(a->method))
                .arg(a->used)
                .arg(num(a->rms, 3), QString::fromStdString(a->rmsUnit), num(a->heldOutRmsMm, 2),
                     num(a->heldOutMaxMm, 2), QString::fromStdString(a->verdict)));
    } else {
        armCalibration_->setText(tr("not measured: the base's place is as typed in the cell "
                                    "file, and the servos' zeros are taken on trust"));
    }
}

} // namespace sorter::ui
