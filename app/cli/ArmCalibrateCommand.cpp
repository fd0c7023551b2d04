// sorter-cli arm-calibrate: where the arm really is. Camera-based: the arm takes the planned poses
// and the overhead camera sees the marker on its gripper; touch-off: the claw's tip on known
// table points. Solves the base's pose and the servos' zeros, validates them on held-out data,
// and writes the calibrated cell file. On `--port sim` the simulated cell runs it: its servos off
// by seeded errors and its base misplaced from the cell file, so that the claw's error at
// held-out targets can be told before and after, by the simulation's truth.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "calibration/ArmCalibrationCell.h"
#include "cell/ArmCalibrationWorker.h"
#include "cell/Cell.h"
#include "core/Angles.h"
#include "core/InverseKinematics.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonObject>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace sorter::cli {
namespace {

double round3(double v) {
    return std::round(v * 1000) / 1000;
}

struct Options {
    bool sim = true;
    QString port, board;
    qint32 baud = 115200;
    ArmCalibrationMethod method = ArmCalibrationMethod::Camera;
    int poses = 20;
    QString points, out, cameraDevice;
    ArmModel arm = ArmModel::paper();
    CellFile cell;
    CameraModel camera;
    std::uint64_t seed = 1;
    double servoErrorDeg = 3, baseErrorMm = 10, baseErrorDeg = 3, touchNoiseMm = 0.5;
    int targets = 50;
    bool verbose = false, force = false;
};

void addOptions(Command& cmd) {
    cmd.addOption({QStringLiteral("port"),
                   QStringLiteral("The board's serial device, or 'sim' for the simulated cell."),
                   QStringLiteral("PORT")});
    cmd.addOption({QStringLiteral("board"), QStringLiteral("ssc32 or lsc (default: the cell's)."),
                   QStringLiteral("KIND")});
    cmd.addOption({QStringLiteral("baud"), QStringLiteral("Baud rate (default: the board's)."),
                   QStringLiteral("RATE")});
    cmd.addOption({QStringLiteral("method"),
                   QStringLiteral("camera (the marker seen in planned poses, default) or touch "
                                  "(the tip on table points)."),
                   QStringLiteral("METHOD")});
    cmd.addOption({QStringLiteral("poses"),
                   QStringLiteral("Camera: poses to measure, 8 - 60 (default 20)."),
                   QStringLiteral("N")});
    cmd.addOption({QStringLiteral("points"),
                   QStringLiteral("Touch: the table points (YAML: points: [{table_mm: [x, y, z], "
                                  "pulses_us: [...]}]); on sim without pulses the simulated "
                                  "operator touches them. Default on sim: 8 marks."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("out"),
                   QStringLiteral("Write the calibrated cell file here (atomically)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("camera-device"),
                   QStringLiteral("Camera on a real cell (e.g. /dev/video0), with --calib."),
                   QStringLiteral("DEV")});
    cmd.addOption({QStringLiteral("seed"),
                   QStringLiteral("sim: the seed of the servos' errors and the base's misplacement "
                                  "(default 1)."),
                   QStringLiteral("S")});
    cmd.addOption({QStringLiteral("servo-error"),
                   QStringLiteral("sim: each servo's static error, up to DEG (default 3)."),
                   QStringLiteral("DEG")});
    cmd.addOption({QStringLiteral("base-error-mm"),
                   QStringLiteral("sim: the base misplaced by up to MM (default 10)."),
                   QStringLiteral("MM")});
    cmd.addOption({QStringLiteral("base-error-deg"),
                   QStringLiteral("sim: the base turned by up to DEG (default 3)."),
                   QStringLiteral("DEG")});
    cmd.addOption({QStringLiteral("targets"),
                   QStringLiteral("sim: held-out table targets for the claw's error (default 50)."),
                   QStringLiteral("N")});
    cmd.addOption({QStringLiteral("verbose"), QStringLiteral("Each pose as it is measured.")});
    cmd.addOption(
        {QStringLiteral("force"), QStringLiteral("Write --out even when the verdict is poor.")});
    addArmOptions(cmd);
    addCellOption(cmd);
    addCameraOptions(cmd);
}

std::optional<Options> optionsFrom(Command& cmd, int& code) {
    Options o;
    auto usage = [&](const QString& why) {
        code = cmd.usageError(why);
        return std::nullopt;
    };
    if (!cmd.isSet(QStringLiteral("port")))
        return usage(QStringLiteral("--port PORT or --port sim is required"));
    o.port = cmd.value(QStringLiteral("port"));
    o.sim = o.port == QLatin1String("sim");
    const QString method = cmd.value(QStringLiteral("method"));
    if (method == QLatin1String("touch"))
        o.method = ArmCalibrationMethod::Touch;
    else if (!method.isEmpty() && method != QLatin1String("camera"))
        return usage(QStringLiteral("--method must be camera or touch"));
    const auto poses = cmd.optionNumber(QStringLiteral("poses"), 20, 8, 60, "");
    const auto seed = cmd.optionNumber(QStringLiteral("seed"), 1, 0, 1e15, "");
    const auto servo = cmd.optionNumber(QStringLiteral("servo-error"), 3, 0, 20, "deg");
    const auto bmm = cmd.optionNumber(QStringLiteral("base-error-mm"), 10, 0, 100, "mm");
    const auto bdeg = cmd.optionNumber(QStringLiteral("base-error-deg"), 3, 0, 20, "deg");
    const auto targets = cmd.optionNumber(QStringLiteral("targets"), 50, 1, 10000, "");
    if (!poses || !seed || !servo || !bmm || !bdeg || !targets) {
        code = kExitUsage;
        return std::nullopt;
    }
    o.poses = int(*poses);
    o.seed = std::uint64_t(*seed);
    o.servoErrorDeg = *servo;
    o.baseErrorMm = *bmm;
    o.baseErrorDeg = *bdeg;
    o.targets = int(*targets);
    o.points = cmd.value(QStringLiteral("points"));
    o.out = cmd.value(QStringLiteral("out"));
    o.cameraDevice = cmd.value(QStringLiteral("camera-device"));
    o.verbose = cmd.isSet(QStringLiteral("verbose"));
    o.force = cmd.isSet(QStringLiteral("force"));
    const auto both = armAndCellFromOptions(cmd, code);
    if (!both)
        return std::nullopt;
    o.arm = both->arm;
    o.cell = both->cell;
    o.board = cmd.isSet(QStringLiteral("board")) ? cmd.value(QStringLiteral("board"))
                                                 : QString::fromStdString(o.cell.board);
    if (o.board != QLatin1String("ssc32") && o.board != QLatin1String("lsc"))
        return usage(QStringLiteral("--board must be ssc32 or lsc"));
    const auto baud = cmd.optionNumber(
        QStringLiteral("baud"), o.board == QLatin1String("lsc") ? 9600 : 115200, 300, 4000000, "");
    if (!baud) {
        code = kExitUsage;
        return std::nullopt;
    }
    o.baud = qint32(*baud);
    auto camera = renderCameraFromOptions(cmd, code);
    if (!camera)
        return std::nullopt;
    o.camera = *camera;
    if (!o.sim && o.method == ArmCalibrationMethod::Camera && o.cameraDevice.isEmpty())
        return usage(QStringLiteral("on a real cell the camera method needs --camera-device DEV "
                                    "and --calib FILE (the camera's calibration with its table "
                                    "pose)"));
    if (!o.sim && o.method == ArmCalibrationMethod::Touch && o.points.isEmpty())
        return usage(QStringLiteral("touch-off on a real cell needs --points FILE with the pulses "
                                    "recorded at each point"));
    return o;
}

// Waits in the event loop until `done` or `timeoutMs`.
template <class F> bool waitFor(F done, int timeoutMs) {
    QElapsedTimer t;
    t.start();
    while (!done()) {
        if (t.elapsed() > timeoutMs)
            return false;
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
    return true;
}

// The simulated operator: for each mark, the joints that put the real tip on it to `noiseMm`
// (the truth's base and servo errors), as whole-us pulses on the cell's map.
std::vector<TouchPoint> touchInSimulation(const Options& o, const std::vector<TouchMark>& marks,
                                          const Eigen::Isometry3d& trueBase,
                                          const std::array<double, kServoCount>& errorsDeg) {
    std::mt19937_64 rng(o.seed + 1000);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<TouchPoint> out;
    const double pitches[] = {-90, -70, -55};
    int k = 0;
    for (const TouchMark& m : marks) {
        Eigen::Vector3d off;
        do
            off = Eigen::Vector3d(u(rng), u(rng), u(rng)) * o.touchNoiseMm;
        while (off.norm() > o.touchNoiseMm);
        // The operator's pitch for this mark, or the nearest that the servos allow; a mark no
        // pitch reaches is left out (the solver counts what is left).
        if (const auto q = jointsTouching(o.arm, o.cell, trueBase, errorsDeg, m.tableMm + off,
                                          pitches[k++ % 3]))
            out.push_back({*q, m.tableMm});
    }
    return out;
}

QJsonObject errorsJson(const ClawErrors& e) {
    return QJsonObject{{QStringLiteral("rms"), round3(e.rmsMm)},
                       {QStringLiteral("max"), round3(e.maxMm)},
                       {QStringLiteral("targets"), e.reached}};
}

QJsonObject reportJson(const ArmRunReport& r, const CellFile& calibrated) {
    QJsonObject j;
    const ArmCalibration& c = *r.calibration;
    const ArmPlacement& p = c.placement;
    j[QStringLiteral("method")] = QLatin1String(toString(c.method));
    j[QStringLiteral("base_on_table")] =
        QJsonObject{{QStringLiteral("x_mm"), round3(p.baseMm.x())},
                    {QStringLiteral("y_mm"), round3(p.baseMm.y())},
                    {QStringLiteral("yaw_deg"), round3(radToDeg(wrapAngle(p.yawRad)))},
                    {QStringLiteral("height_mm"), round3(p.baseMm.z())},
                    {QStringLiteral("tilt_deg"),
                     QJsonArray{round3(radToDeg(p.tiltXRad)), round3(radToDeg(p.tiltYRad))}}};
    QJsonArray offsets;
    for (double o : p.zeroOffsetRad)
        offsets.append(round3(radToDeg(o)));
    j[QStringLiteral("joint_offsets_deg")] = offsets;
    QJsonObject sd, held;
    for (int k = 0; k < kArmParameters; ++k) {
        const auto a = ArmParameter(k);
        const QString key =
            QLatin1String(armParameterKey(a)) + (isAngle(a)   ? QStringLiteral("_deg")
                                                 : isScale(a) ? QString()
                                                              : QStringLiteral("_mm"));
        if (c.solved[std::size_t(k)])
            sd[key] = std::round((isAngle(a) ? radToDeg(c.stdDev[k]) : c.stdDev[k]) * 1e4) / 1e4;
    }
    j[QStringLiteral("std")] = sd;
    j[c.method == ArmCalibrationMethod::Camera ? QStringLiteral("rms_px")
                                               : QStringLiteral("rms_mm")] =
        std::round(c.rms * 1e4) / 1e4;
    j[QStringLiteral("holdout_error_mm")] =
        QJsonObject{{QStringLiteral("rms"), round3(r.heldOut.rmsMm)},
                    {QStringLiteral("max"), round3(r.heldOut.maxMm)},
                    {QStringLiteral("evaluated"), r.heldOut.evaluated}};
    j[QStringLiteral("poses_used")] = int(c.residuals.size());
    j[QStringLiteral("condition_number")] = std::round(c.conditionNumber * 10) / 10;
    j[QStringLiteral("iterations")] = c.iterations;
    QJsonArray notes;
    for (const std::string& n : c.notes)
        notes.append(QString::fromStdString(n));
    j[QStringLiteral("notes")] = notes;
    j[QStringLiteral("verdict")] = QString::fromStdString(r.verdict);
    QJsonArray pulses;
    for (const ServoChannel& s : calibrated.map.servos)
        pulses.append(round3(s.pulseAtZeroUs));
    j[QStringLiteral("pulse_at_zero_us")] = pulses;
    return j;
}

QJsonArray posesJson(const ArmRunReport& r) {
    QJsonArray a;
    for (const PoseRecord& p : r.poses) {
        QJsonObject o;
        QJsonArray q;
        for (int i = 0; i < kArmJoints; ++i)
            q.append(round3(radToDeg(p.commandedRad[i])));
        o[QStringLiteral("joints_deg")] = q;
        if (p.pixel)
            o[QStringLiteral("marker_px")] = QJsonArray{round3(p.pixel->x()), round3(p.pixel->y())};
        if (!p.problem.empty())
            o[QStringLiteral("problem")] = QString::fromStdString(p.problem);
        if (std::isfinite(p.residual))
            o[QStringLiteral("residual")] = std::round(p.residual * 1e4) / 1e4;
        if (std::isfinite(p.heldOutMm))
            o[QStringLiteral("held_out_mm")] = round3(p.heldOutMm);
        a.append(o);
    }
    return a;
}

// The cell the run uses: the simulation's (its servo errors and misplaced base seeded) or the
// port's, on the options' cell file and camera.
CellSetup cellSetupFor(const Options& o) {
    CellSetup setup;
    applyCellFile(o.cell, setup.config);
    setup.config.arm = o.arm;
    setup.config.liveFps = 0;
    setup.cellFile = o.cell;
    setup.camera = o.camera;
    setup.seed = o.seed;
    setup.worldSeed = o.seed ^ 0x5EEDull;
    setup.servoErrorDeg = o.servoErrorDeg;
    setup.baseErrorMm = o.baseErrorMm;
    setup.baseErrorDeg = o.baseErrorDeg;
    setup.timeScale = 100; // the simulated servos' clock: moves take a hundredth of their time
    setup.autoEnable = true;
    return setup;
}

// The result in words: the method and verdict, the base, the zeros, the notes.
QString resultText(const ArmRunReport& report) {
    QString text = QStringLiteral("%1 calibration: %2\n")
                       .arg(QLatin1String(toString(report.calibration->method)),
                            QString::fromStdString(report.verdict));
    const ArmPlacement& p = report.calibration->placement;
    text += QStringLiteral("base on the table: x %1 mm, y %2 mm, yaw %3 deg\n")
                .arg(p.baseMm.x(), 0, 'f', 2)
                .arg(p.baseMm.y(), 0, 'f', 2)
                .arg(radToDeg(wrapAngle(p.yawRad)), 0, 'f', 3);
    text += QStringLiteral("joint zeros: %1, %2, %3 deg (joints 2 - 4; joint 1's is in the yaw)\n")
                .arg(radToDeg(p.zeroOffsetRad[1]), 0, 'f', 3)
                .arg(radToDeg(p.zeroOffsetRad[2]), 0, 'f', 3)
                .arg(radToDeg(p.zeroOffsetRad[3]), 0, 'f', 3);
    for (const std::string& n : report.calibration->notes)
        text += QString::fromStdString(n) + QLatin1Char('\n');
    return text;
}

// On the simulation: the claw's error at held-out targets before and after (the truth's base and
// servo errors), into `out` as `simulation`; the line that says so.
QString simulationReport(const Options& o, Cell& cell, const CellFile& calibrated,
                         QJsonObject& out) {
    QString text;
    const auto errors = cell.servoErrorsDeg().value_or(std::array<double, kServoCount>{});
    const Eigen::Isometry3d trueBase = cell.simulatedBase()->T_table_base;
    const std::vector<Eigen::Vector3d> targets = workingAreaTargets(o.cell, o.targets, o.seed);
    const std::vector<double> e0 =
        clawErrorsAt(o.arm, o.cell, trueBase, o.cell.map, errors, targets);
    const std::vector<double> e1 =
        clawErrorsAt(o.arm, calibrated, trueBase, o.cell.map, errors, targets);
    const ClawErrors before = summarize(e0, &e1), after = summarize(e1, &e0);
    const ArmPlacement truth = ArmPlacement::fromTableBase(trueBase);
    QJsonArray servoErrors;
    for (double e : errors)
        servoErrors.append(round3(e));
    out[QStringLiteral("simulation")] =
        QJsonObject{{QStringLiteral("claw_error_before_mm"), errorsJson(before)},
                    {QStringLiteral("claw_error_after_mm"), errorsJson(after)},
                    {QStringLiteral("true_base_on_table"),
                     QJsonObject{{QStringLiteral("x_mm"), round3(truth.baseMm.x())},
                                 {QStringLiteral("y_mm"), round3(truth.baseMm.y())},
                                 {QStringLiteral("yaw_deg"),
                                  round3(radToDeg(wrapAngle(truth.yawRad)) + errors[0])}}},
                    {QStringLiteral("servo_errors_deg"), servoErrors}};
    text += QStringLiteral("claw error at %1 held-out targets (the simulation's truth): "
                           "%2 mm RMS, %3 mm max before; %4 mm RMS, %5 mm max after\n")
                .arg(after.reached)
                .arg(before.rmsMm, 0, 'f', 2)
                .arg(before.maxMm, 0, 'f', 2)
                .arg(after.rmsMm, 0, 'f', 2)
                .arg(after.maxMm, 0, 'f', 2);
    return text;
}

} // namespace

// The steps: options, the cell (simulated, or on the port), the run, the report.
static std::optional<ArmRunReport> calibrateOnCell(Command& cmd, const Options& o, Cell& cell,
                                                   int& code);

int runArmCalibrate(const QStringList& args) {
    Command cmd(QStringLiteral("arm-calibrate"),
                QStringLiteral("sorter-cli arm-calibrate --port PORT|sim [--method camera|touch] "
                               "[--poses N] [--points FILE] [--cell FILE] [--out FILE] [--json]"),
                args);
    addOptions(cmd);
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    int code = kExitOk;
    const std::optional<Options> o = optionsFrom(cmd, code);
    if (!o)
        return code;
    Cell cell(cellSetupFor(*o));
    const std::optional<ArmRunReport> report = calibrateOnCell(cmd, *o, cell, code);
    if (!report)
        return code;
    QJsonObject out;
    out[QStringLiteral("poses")] = posesJson(*report);
    if (!report->ok())
        return cmd.failure(QString::fromStdString(report->refusal), out);
    const Result<CellFile> calibrated =
        applyArmCalibration(o->cell, *report->calibration, report->heldOut,
                            QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString());
    if (!calibrated)
        return cmd.failure(QString::fromStdString(calibrated.error()), out);
    const QJsonObject r = reportJson(*report, calibrated.value());
    for (auto it = r.begin(); it != r.end(); ++it)
        out[it.key()] = it.value();
    QString text = resultText(*report);
    if (o->sim)
        text += simulationReport(*o, cell, calibrated.value(), out);
    out[QStringLiteral("out")] = QJsonValue(); // until written
    if (!o->out.isEmpty() && report->verdict.rfind("poor", 0) == 0 && !o->force)
        return cmd.failure(QStringLiteral("not written: %1 (--force writes it anyway)")
                               .arg(QString::fromStdString(report->verdict)),
                           out);
    if (!o->out.isEmpty()) {
        if (const std::string bad = saveCellFile(calibrated.value(), o->out.toStdString());
            !bad.empty())
            return cmd.failure(QString::fromStdString(bad), out);
        out[QStringLiteral("out")] = o->out;
        text += QStringLiteral("written to %1\n").arg(o->out);
    } else {
        out[QStringLiteral("out")] = QJsonValue();
        text += QStringLiteral("not written (give --out FILE to keep it)\n");
    }
    return cmd.success(out, text.trimmed());
}

std::optional<ArmRunReport> calibrateOnCell(Command& cmd, const Options& o, Cell& cell, int& code) {
    auto fail = [&](const QString& why) -> std::optional<ArmRunReport> {
        code = cmd.failure(why);
        return std::nullopt;
    };
    if (o.method == ArmCalibrationMethod::Touch) {
        std::vector<TouchMark> marks = defaultTouchMarks(o.cell);
        if (!o.points.isEmpty()) {
            const auto loaded = loadTouchPoints(o.points.toStdString(), o.cell.map);
            if (!loaded)
                return fail(QString::fromStdString(loaded.error()));
            marks = loaded.value();
        }
        std::vector<TouchPoint> touches;
        std::vector<TouchMark> toTouch;
        for (const TouchMark& m : marks) {
            if (m.commandedRad)
                touches.push_back({*m.commandedRad, m.tableMm});
            else
                toTouch.push_back(m);
        }
        if (!toTouch.empty()) {
            if (!o.sim)
                return fail(QStringLiteral("%1 points have no pulses: touch-off on a real cell "
                                           "needs the pulses recorded at each point")
                                .arg(toTouch.size()));
            const std::vector<TouchPoint> more = touchInSimulation(
                o, toTouch, cell.simulatedBase()->T_table_base,
                cell.servoErrorsDeg().value_or(std::array<double, kServoCount>{}));
            touches.insert(touches.end(), more.begin(), more.end());
        }
        return solveTouchOff(o.cell, o.arm, touches);
    }
    if (!o.sim) {
        SourceSettings s;
        s.camera = SourceSettings::Camera::Device;
        s.cameraPath = o.cameraDevice;
        s.controller = o.board;
        s.serialPort = o.port;
        s.baudRate = o.baud;
        if (const QString why = cell.applySources(s); !why.isEmpty())
            return fail(why);
        cell.setCameraModel(o.camera);
    }
    cell.begin();
    if (!o.sim && waitFor([&] { return cell.servoState() == ServoState::Connected; }, 5000))
        cell.enableController();
    if (!waitFor([&] { return cell.servoState() == ServoState::Enabled; }, 10000))
        return fail(QStringLiteral("the arm could not be enabled: %1").arg(cell.servoMessage()));
    QString why;
    ArmCalibrationWorker* worker = cell.newArmCalibrationWorker(o.poses, &why);
    if (!worker)
        return fail(why);
    std::optional<ArmRunReport> report;
    QString failure;
    bool ended = false;
    QObject::connect(worker, &ArmCalibrationWorker::finished, qApp, [&](const ArmRunReport& r) {
        report = r;
        ended = true;
    });
    QObject::connect(worker, &ArmCalibrationWorker::failed, qApp, [&](const QString& w) {
        failure = w;
        ended = true;
    });
    if (o.verbose)
        QObject::connect(worker, &ArmCalibrationWorker::progress, qApp,
                         [](int done, int total, const QString& what) {
                             std::fprintf(stderr, "pose %d of %d: %s\n", done, total,
                                          qPrintable(what));
                         });
    QMetaObject::invokeMethod(worker, &ArmCalibrationWorker::run, Qt::QueuedConnection);
    waitFor([&] { return ended; }, 30 * 60 * 1000);
    worker->deleteLater();
    if (!report)
        return fail(failure.isEmpty() ? QStringLiteral("the calibration did not end") : failure);
    return report;
}

} // namespace sorter::cli
