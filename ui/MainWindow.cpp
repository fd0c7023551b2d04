// Main window: the hardware model the cell runs with, in the operator's units (mm, deg).
#include "MainWindow.h"

#include "core/Angles.h"

#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QStatusBar>
#include <QTableWidget>
#include <QVBoxLayout>

namespace sorter::ui {
namespace {

QString num(double v, int precision) {
    return QString::number(v, 'f', precision);
}

QWidget* armPanel(const ArmModel& arm) {
    auto* box = new QGroupBox(QObject::tr("Arm (D-H, %1)").arg(QString::fromStdString(arm.name)));
    auto* table = new QTableWidget(kArmJoints, 6, box);
    table->setObjectName(QStringLiteral("dhTable"));
    table->setHorizontalHeaderLabels({QObject::tr("a (mm)"), QObject::tr("d (mm)"),
                                      QObject::tr("alpha (deg)"), QObject::tr("offset (deg)"),
                                      QObject::tr("min (deg)"), QObject::tr("max (deg)")});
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
            item->setFlags(Qt::ItemIsEnabled);
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            table->setItem(i, c, item);
        }
    }
    table->setVerticalHeaderLabels({QObject::tr("J1 base"), QObject::tr("J2 shoulder"),
                                    QObject::tr("J3 elbow"), QObject::tr("J4 wrist")});
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    auto* layout = new QVBoxLayout(box);
    layout->addWidget(table);
    return box;
}

QWidget* cameraPanel(const CameraModel& cam) {
    auto* box = new QGroupBox(QObject::tr("Camera"));
    auto* form = new QFormLayout(box);
    form->addRow(QObject::tr("Image"),
                 new QLabel(QStringLiteral("%1 x %2 px").arg(cam.imageWidth).arg(cam.imageHeight)));
    form->addRow(QObject::tr("fc"),
                 new QLabel(QStringLiteral("%1, %2 px").arg(num(cam.fx, 3), num(cam.fy, 3))));
    form->addRow(QObject::tr("cc"),
                 new QLabel(QStringLiteral("%1, %2 px").arg(num(cam.cx, 3), num(cam.cy, 3))));
    QStringList kc;
    for (double k : cam.distortion)
        kc << num(k, 3);
    form->addRow(QObject::tr("kc"), new QLabel(kc.join(QStringLiteral(", "))));
    form->addRow(
        QObject::tr("Pixel pitch"),
        new QLabel(QStringLiteral("%1 x %2 um")
                       .arg(num(cam.pixelPitchXMm * 1000, 3), num(cam.pixelPitchYMm * 1000, 3))));
    form->addRow(
        QObject::tr("Height"),
        new QLabel(QStringLiteral("%1 mm above the table").arg(num(cam.heightAboveTableMm(), 1))));
    return box;
}

} // namespace

MainWindow::MainWindow(const ArmModel& arm, const CameraModel& camera, QWidget* parent)
    : QMainWindow(parent) {
    setWindowTitle(tr("Sorter — simulation"));
    auto* central = new QWidget(this);
    auto* layout = new QHBoxLayout(central);
    layout->addWidget(armPanel(arm), 3);
    layout->addWidget(cameraPanel(camera), 2);
    setCentralWidget(central);
    statusBar()->showMessage(tr("Simulation: paper hardware model"));
    resize(1100, 420);
}

} // namespace sorter::ui
