// sorter-cli run-sim: the application's sorting loop without a GUI, on the simulated cell (the
// synthetic camera, the simulated servos with their static error, the claw's contact model),
// faster than real time. Reports the paper's Table 5 and the cycle times.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "Progress.h"
#include "calibration/ArmCalibrationRun.h"
#include "cell/ArmCalibrationWorker.h"
#include "cell/Cell.h"
#include "cell/FruitRecords.h"
#include "core/Angles.h"
#include "core/vision/Detector.h"
#include "core/vision/SceneRenderer.h"
#include "records/LineServer.h"
#include "records/RecordStore.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonObject>
#include <QTimer>

#include <cstdio>

namespace sorter::cli {
namespace {

const char* kClassNames[kBinCount] = {"small", "medium", "large"}; // the bins, in order

double rate(int n, int d) {
    return d > 0 ? double(n) / double(d) : 0.0;
}

double round4(double v) {
    return std::round(v * 1e4) / 1e4;
}

} // namespace

// A run as the options ask for it.
struct Run {
    LoopConfig config;
    CameraModel camera = CameraModel::paper();
    std::uint64_t seed = 1;
    double servoErrorDeg = 3;
    double baseErrorMm = 0, baseErrorDeg = 0;
    CellFile cell = CellFile::defaults(ArmModel::paper());
    bool calibrate = false; // the arm calibrated with the camera first
    QString recordsPath;    // every finished test written here (a lot of its own), if given
    QString cellName = QStringLiteral("run-sim"); // the cell's name in the records
    std::optional<LineServerSpec> server;         // the line's server, fed from the records
    bool quiet = false;                           // no progress on stderr
};

// What the run gave.
struct Outcome {
    SortStatistics stats;
    std::array<double, kServoCount> servoErrorsDeg{};
    std::optional<ArmRunReport> calibration; // when the arm was calibrated first
    QStringList cycleLines;                  // one per finished test
    QString failure;                         // the fault or e-stop that ended it early
    double wallS = 0;
    qint64 recordsLot = 0; // the lot the records went into
    int recordsWritten = 0;
    int serverSent = 0, serverWaiting = 0; // to the line server; still in the outbox at the end
    QString serverError;                   // why the last send stopped, if it did
};

// The records' way to the line server: after each record, unless the server was away less than
// a second ago (a refused connection costs little, a silent host up to its 3 s timeout).
struct LineDelivery {
    std::unique_ptr<LineServer> server;
    QElapsedTimer sinceFailure;
    bool away = false;

    void offer(RecordStore& records, Outcome& o, bool force) {
        if (!server || (away && !force && sinceFailure.elapsed() < 1000))
            return;
        const Result<int> sent = flushOutbox(records, *server);
        away = !sent;
        if (away) {
            o.serverError = QString::fromStdString(sent.error());
            sinceFailure.start();
        } else {
            o.serverSent += sent.value();
        }
    }
};

// The steps of run-sim: the options into a run (or the exit code, said), the run on a Cell till
// it is done, the report as JSON and as text.
static std::optional<Run> runFromOptions(Command& cmd, int& code);
static Outcome sortInCell(const Run& run, bool verbose);
static QJsonObject reportJson(const Run& run, const Outcome& o);
static QString reportText(const Run& run, const Outcome& o);

int runRunSim(const QStringList& args) {
    Command cmd(
        QStringLiteral("run-sim"),
        QStringLiteral(
            "sorter-cli run-sim --fruits N --seed S [--size WxH] [--fruit "
            "tomato|orange] [--attempts K] [--servo-error DEG] [--batch B] "
            "[--camera-height MM] [--cell FILE] [--grade-table FILE] [--records FILE] [--no-blend] "
            "[--order soonest|nearest|largest|left-to-right] [--json]"),
        args);
    addCameraOptions(cmd);
    cmd.addOption({QStringLiteral("fruits"), QStringLiteral("Fruit to sort (default 180)."),
                   QStringLiteral("N")});
    cmd.addOption(
        {QStringLiteral("seed"),
         QStringLiteral("Seed of the table, the servos' errors and the claw (default 1)."),
         QStringLiteral("S")});
    cmd.addOption({QStringLiteral("fruit"), QStringLiteral("tomato (default) or orange."),
                   QStringLiteral("KIND")});
    cmd.addOption({QStringLiteral("attempts"),
                   QStringLiteral("Grasps per fruit before it is left on the table (default 3)."),
                   QStringLiteral("K")});
    cmd.addOption({QStringLiteral("servo-error"),
                   QStringLiteral("Largest static error of a servo in deg (default 3, the "
                                  "paper's)."),
                   QStringLiteral("DEG")});
    addCellOption(cmd);
    cmd.addOption({QStringLiteral("grade-table"),
                   QStringLiteral("Grade table file: grades by diameter and the bin of each "
                                  "(default: the three classes, small to large)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("batch"),
                   QStringLiteral("Fruit dropped on the table at a time (default 6)."),
                   QStringLiteral("B")});
    cmd.addOption(
        {QStringLiteral("verbose"),
         QStringLiteral("Print the loop's log (every target, miss and skip) on stderr.")});
    cmd.addOption({QStringLiteral("base-error-mm"),
                   QStringLiteral("The simulated base set down up to MM off the cell file's place "
                                  "(default 0)."),
                   QStringLiteral("MM")});
    cmd.addOption({QStringLiteral("base-error-deg"),
                   QStringLiteral("The simulated base turned up to DEG off the cell file's yaw "
                                  "(default 0)."),
                   QStringLiteral("DEG")});
    cmd.addOption({QStringLiteral("calibrate"),
                   QStringLiteral("Calibrate the arm first: 'camera' (20 poses, the marker seen by "
                                  "the camera), applied before sorting.")});
    cmd.addOption({QStringLiteral("records"),
                   QStringLiteral("Write a record of every fruit into this SQLite file, in a lot "
                                  "of the run's own (see sorter-cli records)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("thumbnails"),
                   QStringLiteral("With --records: keep a small picture of each fruit (JPEG).")});
    cmd.addOption({QStringLiteral("cell-name"),
                   QStringLiteral("The cell's name in the records (default run-sim)."),
                   QStringLiteral("NAME")});
    cmd.addOption({QStringLiteral("server"),
                   QStringLiteral("With --records: also send every record to this line server "
                                  "(postgresql://USER[:PASSWORD]@HOST[:PORT]/DATABASE), through "
                                  "the file's outbox."),
                   QStringLiteral("URL")});
    cmd.addOption({QStringLiteral("vary-ripeness"),
                   QStringLiteral("Tomatoes of every USDA colour stage and oranges green to deep "
                                  "orange (on by default with a grade table by colour).")});
    cmd.addOption({QStringLiteral("no-blend"),
                   QStringLiteral("Every step a move of its own and the gripper opening at the "
                                  "drop point (as before blending).")});
    cmd.addOption({QStringLiteral("order"),
                   QStringLiteral("Which fruit next: soonest (default: the least turn of the base "
                                  "to the fruit and on to its bin), nearest (to the base), largest "
                                  "or left-to-right."),
                   QStringLiteral("ORDER")});
    cmd.addQuiet();
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    int code = kExitOk;
    std::optional<Run> run = runFromOptions(cmd, code);
    if (!run)
        return code;
    run->quiet = cmd.quiet();
    const Outcome o = sortInCell(*run, cmd.isSet(QStringLiteral("verbose")));
    const QJsonObject out = reportJson(*run, o);
    if (!o.failure.isEmpty())
        return cmd.failure(o.failure, out);
    // Every fruit of the run counted once: as a test, or as left outside every grade or flagged.
    const ClassCounts t = o.stats.total();
    if (const int counted = t.tests + o.stats.outOfGrade + o.stats.flagged;
        counted != run->config.totalFruit)
        return cmd.failure(counted < run->config.totalFruit
                               ? QStringLiteral("only %1 of %2 fruit were handled")
                                     .arg(counted)
                                     .arg(run->config.totalFruit)
                               : QStringLiteral("%1 fruit were counted for %2 (a fruit counted "
                                                "twice: please report it with --verbose)")
                                     .arg(counted)
                                     .arg(run->config.totalFruit),
                           out);
    return cmd.success(out, reportText(*run, o));
}

std::optional<Run> runFromOptions(Command& cmd, int& code) {
    const auto fruits = cmd.optionNumber(QStringLiteral("fruits"), 180);
    const auto seed = cmd.optionNumber(QStringLiteral("seed"), 1);
    const auto attempts = cmd.optionNumber(QStringLiteral("attempts"), 3);
    const auto servoError = cmd.optionNumber(QStringLiteral("servo-error"), 3.0);
    const auto batch = cmd.optionNumber(QStringLiteral("batch"), 6);
    const auto baseMm = cmd.optionNumber(QStringLiteral("base-error-mm"), 0, 0, 100, "mm");
    const auto baseDeg = cmd.optionNumber(QStringLiteral("base-error-deg"), 0, 0, 20, "deg");
    auto usage = [&](const QString& why) {
        code = cmd.usageError(why);
        return std::nullopt;
    };
    if (!fruits || !seed || !attempts || !servoError || !batch || !baseMm || !baseDeg) {
        code = kExitUsage;
        return std::nullopt;
    }
    if (*fruits < 1 || *fruits > 100000)
        return usage(QStringLiteral("--fruits must be 1 - 100000"));
    if (*seed < 0)
        return usage(QStringLiteral("--seed must be >= 0"));
    if (*attempts < 1 || *attempts > 10)
        return usage(QStringLiteral("--attempts must be 1 - 10"));
    if (*servoError < 0 || *servoError > 20)
        return usage(QStringLiteral("--servo-error must be 0 - 20 deg"));
    if (*batch < 1 || *batch > 30)
        return usage(QStringLiteral("--batch must be 1 - 30"));
    FruitKind kind = FruitKind::Tomato;
    if (cmd.isSet(QStringLiteral("fruit"))) {
        const auto k = fruitKindFromString(cmd.value(QStringLiteral("fruit")).toStdString());
        if (!k)
            return usage(QStringLiteral("--fruit must be tomato or orange"));
        kind = *k;
    }
    auto camera = cameraFromOptions(cmd, code);
    if (!camera)
        return std::nullopt;
    if (!cmd.isSet(QStringLiteral("size")))
        camera = camera->scaledTo(1000, 750);

    Run run;
    LoopConfig config;
    config.detector.grading.mode = GradingMode::Physical; // the three classes by diameter
    config.detector.shape = flatteningOf(config.batchSpec);
    config.maxAttempts = int(*attempts);
    config.liveFps = 0; // no view: frames only when the loop needs one
    if (cmd.isSet(QStringLiteral("cell"))) {
        const auto cell = cellFromOptions(cmd, ArmModel::paper(), code);
        if (!cell)
            return std::nullopt;
        applyCellFile(*cell, config);
        run.cell = *cell;
    }
    if (!gradeTableFromOption(cmd, config.detector.grading.table, code))
        return std::nullopt;
    config.batchSize = int(*batch);
    config.pick.blend = !cmd.isSet(QStringLiteral("no-blend"));
    if (cmd.isSet(QStringLiteral("order"))) {
        const QString o = cmd.value(QStringLiteral("order"));
        if (o == QLatin1String("soonest"))
            config.order = TargetOrder::SoonestFirst;
        else if (o == QLatin1String("nearest"))
            config.order = TargetOrder::NearestFirst;
        else if (o == QLatin1String("largest"))
            config.order = TargetOrder::LargestFirst;
        else if (o == QLatin1String("left-to-right"))
            config.order = TargetOrder::LeftToRight;
        else
            return usage(QStringLiteral("--order must be soonest, nearest, largest or "
                                        "left-to-right"));
    }
    config.totalFruit = int(*fruits);
    config.batchSpec.seed = std::uint64_t(*seed);
    config.batchSpec.kind = kind;
    config.batchSpec.varyLighting = true;
    config.batchSpec.varyNoise = true;
    config.batchSpec.varyRipeness = cmd.isSet(QStringLiteral("vary-ripeness")) ||
                                    (config.detector.grading.mode == GradingMode::Physical &&
                                     config.detector.grading.table.byColour());
    {
        // The table's colour as the cell's set-up reads it off the empty table, for the white
        // balance of every frame.
        SceneRenderer renderer(*camera);
        cv::Mat empty;
        renderer.render(Scene{}, empty);
        Detector probe(*camera, config.detector);
        if (const auto white = probe.measureTableWhite(empty))
            config.detector.colour.tableWhite = *white;
    }
    if (const std::string e = config.validate(); !e.empty()) {
        code = cmd.failure(QString::fromStdString(e));
        return std::nullopt;
    }
    run.config = config;
    run.camera = *camera;
    run.seed = std::uint64_t(*seed);
    run.servoErrorDeg = *servoError;
    run.baseErrorMm = *baseMm;
    run.baseErrorDeg = *baseDeg;
    run.calibrate = cmd.isSet(QStringLiteral("calibrate"));
    run.recordsPath = cmd.value(QStringLiteral("records"));
    run.config.thumbnails = cmd.isSet(QStringLiteral("thumbnails"));
    if (cmd.isSet(QStringLiteral("cell-name")))
        run.cellName = cmd.value(QStringLiteral("cell-name"));
    if (cmd.isSet(QStringLiteral("server"))) {
        const Result<LineServerSpec> spec =
            LineServerSpec::parse(cmd.value(QStringLiteral("server")));
        if (!spec || run.recordsPath.isEmpty()) {
            code = cmd.usageError(spec ? QStringLiteral("--server needs --records FILE")
                                       : QString::fromStdString(spec.error()));
            return std::nullopt;
        }
        run.server = spec.value();
    }
    return run;
}

// A cycle in words, for --verbose: the fruit, its true grade and size, what became of it.
QString cycleLine(const CycleReport& r, const GradeTable& table) {
    const auto gradeName = [&table](int g) {
        return g >= 0 ? QString::fromStdString(table.grades[std::size_t(g)].name)
                      : QStringLiteral("out of grade");
    };
    // A fruit in the wrong bin says what it was measured as.
    const QString measured = r.grasped && !r.sorted ? QStringLiteral(" (measured %1 mm: %2)")
                                                          .arg(r.diameterMm, 0, 'f', 1)
                                                          .arg(gradeName(r.grade))
                                                    : QString();
    return QStringLiteral("fruit %1 (%2, %3 mm): %4%5%6 after %7 attempt(s), cycle %8 s%9")
        .arg(r.fruitId)
        .arg(gradeName(r.trueGrade))
        .arg(r.trueDiameterMm, 0, 'f', 1)
        .arg(r.sorted    ? QStringLiteral("sorted")
             : r.grasped ? QStringLiteral("grasped, wrong bin")
                         : QStringLiteral("not grasped"))
        .arg(measured)
        .arg(r.positioned ? QString() : QStringLiteral(" (poorly located)"))
        .arg(r.attempt)
        .arg(r.cycleTimeS, 0, 'f', 2)
        .arg(r.reason.empty() ? QString()
                              : QStringLiteral(": ") + QString::fromStdString(r.reason));
}

// --calibrate: the camera-based calibration (20 poses) on the enabled arm, its result applied
// when it ends (the cell then takes a new controller); a failure ends the run with the reason.
void startArmCalibration(Cell& cell, Outcome& o) {
    QString why;
    ArmCalibrationWorker* worker = cell.newArmCalibrationWorker(20, &why);
    if (!worker) {
        o.failure = why;
        qApp->quit();
        return;
    }
    QObject::connect(worker, &ArmCalibrationWorker::failed, qApp, [&o](const QString& w) {
        o.failure = QStringLiteral("the arm's calibration failed: %1").arg(w);
        qApp->quit();
    });
    QObject::connect(
        worker, &ArmCalibrationWorker::finished, qApp, [&cell, &o, worker](const ArmRunReport& r) {
            worker->deleteLater();
            o.calibration = r;
            const Result<CellFile> applied =
                cell.applyArmCalibration(r, QDateTime::currentDateTimeUtc().toString(Qt::ISODate));
            if (!applied) {
                o.failure = QStringLiteral("the arm's calibration: %1")
                                .arg(QString::fromStdString(applied.error()));
                qApp->quit();
            }
        });
    QMetaObject::invokeMethod(worker, &ArmCalibrationWorker::run, Qt::QueuedConnection);
}

CellSetup setupOf(const Run& run) {
    CellSetup setup;
    setup.config = run.config;
    setup.camera = run.camera;
    setup.seed = run.seed;
    setup.worldSeed = run.seed ^ 0x5EEDull;
    setup.servoErrorDeg = run.servoErrorDeg;
    setup.baseErrorMm = run.baseErrorMm;
    setup.baseErrorDeg = run.baseErrorDeg;
    setup.cellFile = run.cell;
    setup.timeScale = 1000; // simulated time: the board's clock runs 1000 x
    setup.autoEnable = true;
    setup.autoStart = !run.calibrate; // else: once the calibration is applied
    return setup;
}

// The records, if asked for: opened before anything moves (no sorting without them), in a lot
// named after the run. False, with the failure in `o`, when they cannot be kept.
bool openRecords(const Run& run, RecordStore& records, Outcome& o) {
    if (run.recordsPath.isEmpty())
        return true;
    const Result<bool> opened = records.open(run.recordsPath);
    const Result<qint64> lot =
        opened ? records.openLot(QStringLiteral("run-sim seed %1").arg(run.seed), {}, {},
                                 QStringLiteral("simulation: %1 fruit").arg(run.config.totalFruit))
               : Result<qint64>::failure(opened.error());
    if (!lot) {
        o.failure = QString::fromStdString(lot.error());
        return false;
    }
    o.recordsLot = lot.value();
    return true;
}

// With --calibrate: enabled -> the camera-based calibration -> applied (a new controller on the
// new servo map) -> enabled again -> sorting. Without: the cell starts sorting by itself.
class Phases {
  public:
    Phases(Cell& cell, const Run& run, Outcome& o)
        : cell_(cell), o_(o), phase_(run.calibrate ? Phase::Calibrate : Phase::Sort) {
        QObject::connect(&cell, &Cell::cellApplied, qApp, [this](const CellFile&) {
            cellTaken_ = true; // the new controller connects, then is enabled
        });
        QObject::connect(&cell, &Cell::cellRefused, qApp, [this](const QString& why) {
            o_.failure = why;
            qApp->quit();
        });
        QObject::connect(&cell, &Cell::servoStateChanged, qApp,
                         [this](ServoState s, const QString& message) { onServo(s, message); });
    }

  private:
    enum class Phase { Calibrate, Apply, Sort };
    void onServo(ServoState s, const QString& message) {
        if (s == ServoState::Faulted) {
            o_.failure = message;
            qApp->quit();
            return;
        }
        if (phase_ == Phase::Apply && cellTaken_ && s == ServoState::Connected) {
            cell_.enableController();
            return;
        }
        if (s != ServoState::Enabled || phase_ == Phase::Sort)
            return;
        if (phase_ == Phase::Apply) {
            if (!cellTaken_)
                return;
            phase_ = Phase::Sort;
            cell_.start();
            return;
        }
        phase_ = Phase::Apply;
        startArmCalibration(cell_, o_);
    }

    Cell& cell_;
    Outcome& o_;
    Phase phase_;
    bool cellTaken_ = false;
};

Outcome sortInCell(const Run& run, bool verbose) {
    Cell cell(setupOf(run));
    const GradeTable& table = run.config.detector.grading.table;
    Outcome o;
    RecordStore records;
    LineDelivery line;
    if (run.server) {
        line.server = std::make_unique<LineServer>(*run.server);
        records.setOutbox(true);
    }
    if (!openRecords(run, records, o))
        return o;
    line.offer(records, o, true); // what waited in the file's outbox
    // A record per finished test, each in its own transaction.
    Progress progress(QStringLiteral("run-sim"), QStringLiteral("fruit"), run.config.totalFruit,
                      run.quiet);
    QObject::connect(&cell, &Cell::cycleFinished, qApp, [&](const CycleReport& r) {
        o.cycleLines << cycleLine(r, table);
        progress.update(int(o.cycleLines.size()));
    });
    QObject::connect(&cell, &Cell::testRecorded, qApp, [&](const CycleReport& r) {
        if (!records.isOpen())
            return;
        const Result<FruitRecord> written = records.append(recordOf(r, table, run.cellName));
        if (!written) {
            o.failure = QString::fromStdString(written.error());
            qApp->quit();
            return;
        }
        ++o.recordsWritten;
        line.offer(records, o, false);
    });
    if (verbose)
        QObject::connect(&cell, &Cell::logMessage, qApp, [](LogLevel, const QString& text) {
            std::fprintf(stderr, "%s\n", qPrintable(text));
        });
    QObject::connect(&cell, &Cell::loopStateChanged, qApp,
                     [&](LoopState s, const QString& message) {
                         if (s == LoopState::Idle && !message.isEmpty())
                             qApp->quit();
                         if (s == LoopState::Faulted || s == LoopState::EStopped) {
                             o.failure = message;
                             qApp->quit();
                         }
                     });
    const Phases phases(cell, run, o);
    QElapsedTimer wall;
    wall.start();
    cell.begin();
    QCoreApplication::exec();
    o.wallS = double(wall.nsecsElapsed()) / 1e9;
    o.stats = cell.statistics();
    if (records.isOpen()) {
        if (const Result<bool> closed = records.closeLot(); !closed && o.failure.isEmpty())
            o.failure = QStringLiteral("the records are kept, but the lot stays open: %1")
                            .arg(QString::fromStdString(closed.error()));
        line.offer(records, o, true); // the last ones, and the lot's end
        if (line.server)
            if (const Result<int> n = records.outboxSize())
                o.serverWaiting = n.value();
    }
    o.servoErrorsDeg = cell.servoErrorsDeg().value_or(std::array<double, kServoCount>{});
    return o;
}

QJsonObject reportJson(const Run& run, const Outcome& o) {
    const GradeTable& table = run.config.detector.grading.table;
    const SortStatistics& stats = o.stats;
    QJsonArray errors;
    for (const double e : o.servoErrorsDeg)
        errors.append(std::round(e * 1000) / 1000);
    const ClassCounts t = stats.total();
    // A part of the cycles' time: its mean and 95th percentile.
    auto part = [&stats](double CycleTiming::*p) {
        return QJsonObject{{QStringLiteral("mean"), round4(stats.mean(p))},
                           {QStringLiteral("p95"), round4(stats.percentile(p, 95))}};
    };
    // What each bin (small, medium, large: per_class's rows) takes.
    QJsonObject bins;
    for (int b = 0; b < kBinCount; ++b) {
        QJsonArray names;
        for (const std::string& n : table.gradesInBin(b))
            names.append(QString::fromStdString(n));
        bins.insert(QLatin1String(kClassNames[b]), names);
    }
    QJsonObject perClass;
    for (int c = 0; c < 3; ++c) {
        const ClassCounts& k = stats.perClass[std::size_t(c)];
        perClass.insert(QLatin1String(kClassNames[c]),
                        QJsonObject{{QStringLiteral("tests"), k.tests},
                                    {QStringLiteral("positioned"), k.positioned},
                                    {QStringLiteral("grasped"), k.grasped},
                                    {QStringLiteral("sorted"), k.sorted},
                                    {QStringLiteral("classified"), k.classified}});
    }
    // By the skin's colour as measured: the fruit per tomato stage (tomatoes only: an orange has
    // no USDA stage), and the colour index.
    QJsonObject perStage;
    for (int k = 0; k < kTomatoStages && run.config.batchSpec.kind == FruitKind::Tomato; ++k) {
        const StageCounts& s = stats.perStage[std::size_t(k)];
        QJsonObject counts{{QStringLiteral("fruit"), s.fruit},
                           {QStringLiteral("sorted"), s.sorted}};
        if (stats.simulated)
            counts.insert(QStringLiteral("stage_right"),
                          s.stageKnown > 0 ? QJsonValue(round4(rate(s.stageRight, s.stageKnown)))
                                           : QJsonValue());
        perStage.insert(QLatin1String(toString(TomatoStage(k))), counts);
    }
    const QJsonObject cci{{QStringLiteral("fruit"), stats.cciCount},
                          {QStringLiteral("mean"),
                           stats.cciCount > 0 ? QJsonValue(round4(stats.meanCci())) : QJsonValue()},
                          {QStringLiteral("sd"),
                           stats.cciCount > 1 ? QJsonValue(round4(stats.sdCci())) : QJsonValue()}};
    const QJsonObject rates{{QStringLiteral("positioning"), round4(rate(t.positioned, t.tests))},
                            {QStringLiteral("grasping"), round4(rate(t.grasped, t.tests))},
                            {QStringLiteral("sorting"), round4(rate(t.sorted, t.tests))},
                            {QStringLiteral("classification"), round4(rate(t.classified, t.tests))},
                            {QStringLiteral("first_attempt_grasping"),
                             round4(rate(stats.firstAttemptGrasps, t.tests))}};
    QJsonObject out{
        {QStringLiteral("per_class"), perClass},
        {QStringLiteral("per_stage"), perStage},
        {QStringLiteral("colour_measured"), stats.colourMeasured},
        {QStringLiteral("cci"), cci},
        {QStringLiteral("rates"), rates},
        {QStringLiteral("cycle_time_s"),
         QJsonObject{{QStringLiteral("mean"), round4(stats.meanCycleS())},
                     {QStringLiteral("p95"), round4(stats.percentileCycleS(95))}}},
        {QStringLiteral("motion_time_s"), part(&CycleTiming::motionS)},
        {QStringLiteral("processing_time_s"), part(&CycleTiming::processingS)},
        {QStringLiteral("processing_cpu_s"), part(&CycleTiming::processingAllS)},
        {QStringLiteral("cycle_lower_bound_s"), part(&CycleTiming::lowerBoundS)},
        {QStringLiteral("cycle_to_bound"),
         stats.mean(&CycleTiming::lowerBoundS) > 0
             ? round4(stats.meanCycleS() / stats.mean(&CycleTiming::lowerBoundS))
             : 0.0},
        {QStringLiteral("fruit_per_minute"), std::round(stats.fruitPerMinute() * 100) / 100},
        {QStringLiteral("fruits"), t.tests},
        {QStringLiteral("grade_table"), QString::fromStdString(table.name)},
        {QStringLiteral("bins"), bins},
        {QStringLiteral("out_of_grade"), stats.outOfGrade},
        {QStringLiteral("flagged"), stats.flagged},
        {QStringLiteral("flagged_no_fruit"), stats.flaggedNoFruit},
        {QStringLiteral("attempts"), stats.attempts},
        {QStringLiteral("skipped"), stats.skipped},
        {QStringLiteral("servo_error_deg"), errors},
        {QStringLiteral("seed"), qint64(run.seed)},
        {QStringLiteral("wall_time_s"), std::round(o.wallS * 100) / 100}};
    // The fallback a calibrated arm should rarely need: fruit taken only on a retry at another
    // height, and the height correction learned.
    out.insert(QStringLiteral("grasp_height_search"),
               QJsonObject{{QStringLiteral("used"), t.grasped - stats.firstAttemptGrasps},
                           {QStringLiteral("correction_mm"),
                            std::round(stats.graspHeightCorrectionMm * 100) / 100}});
    if (!run.recordsPath.isEmpty())
        out.insert(QStringLiteral("records"),
                   QJsonObject{{QStringLiteral("file"), run.recordsPath},
                               {QStringLiteral("lot"), o.recordsLot},
                               {QStringLiteral("written"), o.recordsWritten},
                               {QStringLiteral("server"),
                                run.server ? QJsonValue(QJsonObject{
                                                 {QStringLiteral("url"), run.server->describe()},
                                                 {QStringLiteral("sent"), o.serverSent},
                                                 {QStringLiteral("waiting"), o.serverWaiting},
                                                 {QStringLiteral("error"), o.serverError}})
                                           : QJsonValue()}});
    if (const auto& r = o.calibration; r && r->calibration) {
        QJsonArray offsets;
        for (double z : r->calibration->placement.zeroOffsetRad)
            offsets.append(std::round(radToDeg(z) * 1000) / 1000);
        out.insert(QStringLiteral("arm_calibration"),
                   QJsonObject{{QStringLiteral("method"), QStringLiteral("camera")},
                               {QStringLiteral("joint_offsets_deg"), offsets},
                               {QStringLiteral("holdout_error_mm"),
                                QJsonObject{{QStringLiteral("rms"), round4(r->heldOut.rmsMm)},
                                            {QStringLiteral("max"), round4(r->heldOut.maxMm)}}},
                               {QStringLiteral("verdict"), QString::fromStdString(r->verdict)}});
    }
    return out;
}

QString reportText(const Run& run, const Outcome& o) {
    const GradeTable& table = run.config.detector.grading.table;
    const SortStatistics& stats = o.stats;
    const ClassCounts t = stats.total();
    QString text = o.cycleLines.join(QLatin1Char('\n')) + QLatin1Char('\n');
    text += QStringLiteral("\n%1 %2 %3 %4 %5\n")
                .arg(QStringLiteral("bin"), -8)
                .arg(QStringLiteral("tests"), 6)
                .arg(QStringLiteral("positioned"), 11)
                .arg(QStringLiteral("grasped"), 8)
                .arg(QStringLiteral("sorted"), 7);
    for (int c = 0; c < kBinCount; ++c) {
        const ClassCounts& k = stats.perClass[std::size_t(c)];
        QStringList takes;
        for (const std::string& n : table.gradesInBin(c))
            takes << QString::fromStdString(n);
        text += QStringLiteral("%1 %2 %3 %4 %5   takes %6\n")
                    .arg(QLatin1String(kClassNames[c]), -8)
                    .arg(k.tests, 6)
                    .arg(k.positioned, 11)
                    .arg(k.grasped, 8)
                    .arg(k.sorted, 7)
                    .arg(takes.isEmpty() ? QStringLiteral("no grade") : takes.join(", "));
    }
    if (stats.colourMeasured > 0) {
        // Tomatoes by stage; oranges by colour index.
        if (run.config.batchSpec.kind == FruitKind::Tomato) {
            QStringList stages;
            for (int k = 0; k < kTomatoStages; ++k)
                if (const StageCounts& s = stats.perStage[std::size_t(k)]; s.fruit > 0)
                    stages << QStringLiteral("%1 %2 (%3 sorted)")
                                  .arg(QLatin1String(toString(TomatoStage(k))))
                                  .arg(s.fruit)
                                  .arg(s.sorted);
            text += QStringLiteral("stages as measured: %1\n").arg(stages.join(", "));
        } else if (stats.cciCount > 0) {
            text += QStringLiteral("colour index as measured: mean %1, sd %2 over %3 fruit\n")
                        .arg(stats.meanCci(), 0, 'f', 2)
                        .arg(stats.sdCci(), 0, 'f', 2)
                        .arg(stats.cciCount);
        }
    }
    if (stats.outOfGrade > 0)
        text += QStringLiteral("%1 fruit outside every grade left on the table\n")
                    .arg(stats.outOfGrade);
    if (stats.flagged > 0)
        text += QStringLiteral("%1 fruit flagged by the detector and in no bin left on the table\n")
                    .arg(stats.flagged);
    text += QStringLiteral("cycle: motion mean %1 s, processing waited for mean %2 s (%3 s in "
                           "all, CPU); lower bound mean %4 s, p95 %5 s; cycle / bound %6\n")
                .arg(stats.mean(&CycleTiming::motionS), 0, 'f', 3)
                .arg(stats.mean(&CycleTiming::processingS), 0, 'f', 3)
                .arg(stats.mean(&CycleTiming::processingAllS), 0, 'f', 3)
                .arg(stats.mean(&CycleTiming::lowerBoundS), 0, 'f', 3)
                .arg(stats.percentile(&CycleTiming::lowerBoundS, 95), 0, 'f', 3)
                .arg(stats.mean(&CycleTiming::lowerBoundS) > 0
                         ? stats.meanCycleS() / stats.mean(&CycleTiming::lowerBoundS)
                         : 0.0,
                     0, 'f', 3);
    text += QStringLiteral("rates: positioning %1, grasping %2 (first attempt %3), sorting %4, "
                           "classification %5\ncycle time mean %6 s, p95 %7 s; %8 fruit per "
                           "minute (%9 s of wall time)\n")
                .arg(rate(t.positioned, t.tests), 0, 'f', 4)
                .arg(rate(t.grasped, t.tests), 0, 'f', 4)
                .arg(rate(stats.firstAttemptGrasps, t.tests), 0, 'f', 4)
                .arg(rate(t.sorted, t.tests), 0, 'f', 4)
                .arg(rate(t.classified, t.tests), 0, 'f', 4)
                .arg(stats.meanCycleS(), 0, 'f', 3)
                .arg(stats.percentileCycleS(95), 0, 'f', 3)
                .arg(stats.fruitPerMinute(), 0, 'f', 1)
                .arg(o.wallS, 0, 'f', 1);
    return text;
}

} // namespace sorter::cli
