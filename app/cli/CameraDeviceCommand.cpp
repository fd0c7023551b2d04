// sorter-cli camera: open a camera device, lock its exposure, gain and white balance as the
// Connection tab would, read a frame, and say what was locked and what could not be.
#include "CliSupport.h"
#include "Commands.h"

#include "io/FrameSource.h"

#include <QJsonArray>

#include <cmath>

namespace sorter::cli {

int runCamera(const QStringList& args) {
    Command cmd(QStringLiteral("camera"),
                QStringLiteral("sorter-cli camera DEVICE [--no-lock] [--exposure N] [--gain N] "
                               "[--white-balance K] [--json]"),
                args);
    cmd.addOption({QStringLiteral("no-lock"),
                   QStringLiteral("Leave automatic exposure, gain and white balance on.")});
    cmd.addOption({QStringLiteral("exposure"),
                   QStringLiteral("Exposure in the device's units (V4L2 exposure_time_absolute: "
                                  "100 us); default: as the automatic mode found it."),
                   QStringLiteral("N")});
    cmd.addOption({QStringLiteral("gain"),
                   QStringLiteral("Gain in the device's units; default: as found."),
                   QStringLiteral("N")});
    cmd.addOption({QStringLiteral("white-balance"),
                   QStringLiteral("White balance temperature in K; default: as found."),
                   QStringLiteral("K")});
    if (!cmd.parse(1, 1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    CameraControlSettings controls;
    controls.lock = !cmd.isSet(QStringLiteral("no-lock"));
    for (auto [name, slot] :
         {std::pair{QStringLiteral("exposure"), &controls.exposure},
          std::pair{QStringLiteral("gain"), &controls.gain},
          std::pair{QStringLiteral("white-balance"), &controls.whiteBalanceK}}) {
        if (!cmd.isSet(name))
            continue;
        const auto v = cmd.number(cmd.value(name), QStringLiteral("--") + name);
        if (!v)
            return kExitUsage;
        if (*v < 0 || *v != std::floor(*v) || *v > 1e9)
            return cmd.usageError(QStringLiteral("--%1 must be a whole number >= 0").arg(name));
        *slot = int(*v);
    }
    if (!controls.lock && (controls.exposure || controls.gain || controls.whiteBalanceK))
        return cmd.usageError(QStringLiteral("--no-lock leaves the camera automatic: give no "
                                             "--exposure, --gain or --white-balance with it"));
    const std::string device = cmd.positional().front().toStdString();
    VideoCaptureSource source(device, controls);
    if (!source.isDevice())
        return cmd.usageError(QStringLiteral("%1 is not a camera device (give 0 or /dev/video0)")
                                  .arg(cmd.positional().front()));
    if (!source.open())
        return cmd.failure(QString::fromStdString(source.message()));
    Frame frame;
    if (!source.read(frame))
        return cmd.failure(QString::fromStdString(source.message()));
    const CameraControlReport& report = source.controlReport();
    QJsonArray locked, warnings;
    for (const std::string& s : report.locked)
        locked.append(QString::fromStdString(s));
    for (const std::string& s : report.warnings)
        warnings.append(QString::fromStdString(s));
    QJsonObject json{{QStringLiteral("camera"), QString::fromStdString(source.describe())},
                     {QStringLiteral("size"), QJsonArray{frame.bgr.cols, frame.bgr.rows}},
                     {QStringLiteral("lock"), controls.lock},
                     {QStringLiteral("locked"), locked},
                     {QStringLiteral("warnings"), warnings}};
    QString text = QStringLiteral("%1: %2 x %3\n  %4")
                       .arg(QString::fromStdString(source.describe()))
                       .arg(frame.bgr.cols)
                       .arg(frame.bgr.rows)
                       .arg(QString::fromStdString(source.note()));
    if (!source.warning().empty())
        text += QStringLiteral("\n  warning: %1").arg(QString::fromStdString(source.warning()));
    return cmd.success(json, text);
}

} // namespace sorter::cli
