// sorter-cli move and pick: the servo controller driven from the command line. The controller runs
// in its worker thread exactly as in the application; this thread only waits for its answers.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "core/Angles.h"
#include "core/motion/PickPlace.h"
#include "servo/ControllerFactory.h"

#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonObject>
#include <QMutex>
#include <QMutexLocker>
#include <QThread>

#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

namespace sorter::cli {
namespace {

QJsonArray toJson(const ServoPulses& p) {
    QJsonArray a;
    for (int v : p)
        a.append(v);
    return a;
}

QString pulsesText(const ServoPulses& p) {
    QStringList parts;
    for (int v : p)
        parts << QString::number(v);
    return parts.join(QLatin1Char(' '));
}

// One controller in its own thread, connected and enabled; moves block this thread until done.
class Session {
  public:
    // `board` "ssc32" or "lsc"; `port` "sim": that board simulated in this process.
    Session(const QString& board, const QString& port, qint32 baud, const ServoMap& map,
            const PickPlaceConfig& pick) {
        registerServoMetaTypes();
        ControllerSpec spec;
        const bool sim = port == QLatin1String("sim");
        spec.kind = board == QLatin1String("lsc")
                        ? (sim ? QStringLiteral("lsc-sim") : QStringLiteral("lsc"))
                        : (sim ? QStringLiteral("simulated") : QStringLiteral("ssc32"));
        spec.port = sim ? QString() : port;
        spec.baudRate = baud;
        spec.map = map;
        if (const Result<ServoPulses> rest = waitingPulses(map, pick))
            spec.restPulses = rest.value(); // where silent servos start: the waiting pose
        Result<std::unique_ptr<ServoController>> made = makeController(spec);
        device_ = spec.port.isEmpty() ? QStringLiteral("in-process simulation") : spec.port;
        if (!made) { // start() says why; nothing else is called then
            error_ = QString::fromStdString(made.error());
            return;
        }
        ctl_ = made.value().release();
        QObject::connect(
            ctl_, &ServoController::moveFinished, ctl_,
            [this](const MoveResult& r) {
                QMutexLocker lock(&mutex_);
                result_ = r;
                resultAtMs_ = double(clock_.nsecsElapsed()) / 1e6;
            },
            Qt::DirectConnection);
        QObject::connect(
            ctl_, &ServoController::segmentReached, ctl_,
            [this](quint64 id, int index) {
                QMutexLocker lock(&mutex_);
                if (id == lastId_)
                    reached_.push_back({index, double(clock_.nsecsElapsed()) / 1e6});
            },
            Qt::DirectConnection);
        ctl_->moveToThread(&thread_);
        QObject::connect(&thread_, &QThread::finished, ctl_, &QObject::deleteLater);
        thread_.start();
    }
    ~Session() {
        if (!ctl_)
            return;
        QMetaObject::invokeMethod(ctl_, &ServoController::disconnectController,
                                  Qt::BlockingQueuedConnection);
        thread_.quit();
        thread_.wait(5000);
    }

    // Connect and enable; the reason when either fails.
    QString start() {
        if (!error_.isEmpty())
            return error_;
        QMetaObject::invokeMethod(ctl_, &ServoController::connectController, Qt::QueuedConnection);
        if (!waitState(ServoState::Connected, 5000))
            return failureText(QStringLiteral("connect"));
        version_ = ctl_->lastMessage();
        QMetaObject::invokeMethod(ctl_, &ServoController::enable, Qt::QueuedConnection);
        if (!waitState(ServoState::Enabled, 5000))
            return failureText(QStringLiteral("enable"));
        return {};
    }
    ServoPulses pulses() const { return ctl_->lastPulses(); }
    const QString& version() const { return version_; }

    // When each marked segment of the last move was passed, and when the move was done: ms from
    // the move's request, on this program's clock.
    struct Timeline {
        std::vector<std::pair<int, double>> reached;
        double doneMs = 0;
    };
    Timeline timeline() {
        QMutexLocker lock(&mutex_);
        Timeline t;
        t.reached = reached_;
        t.doneMs = resultAtMs_ - sentAtMs_;
        for (auto& r : t.reached)
            r.second -= sentAtMs_;
        return t;
    }

    MoveResult move(const QList<ServoSegment>& segments) {
        quint64 id = 0;
        {
            QMutexLocker lock(&mutex_);
            result_.reset();
            reached_.clear();
            if (!clock_.isValid())
                clock_.start();
            sentAtMs_ = resultAtMs_ = double(clock_.nsecsElapsed()) / 1e6;
            id = ++lastId_;
        }
        QMetaObject::invokeMethod(
            ctl_, [c = ctl_, id, segments] { c->move(id, segments); }, Qt::QueuedConnection);
        int planned = 0;
        for (const ServoSegment& s : segments)
            planned += s.durationMs;
        // The driver has its own timeouts; this one only guards against a lost answer.
        QElapsedTimer t;
        t.start();
        while (t.elapsed() < planned + 10000) {
            {
                QMutexLocker lock(&mutex_);
                if (result_ && result_->id == id)
                    return *result_;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        MoveResult lost;
        lost.error = QStringLiteral("the controller did not report the end of the move");
        return lost;
    }

  private:
    bool waitState(ServoState wanted, int timeoutMs) {
        QElapsedTimer t;
        t.start();
        while (t.elapsed() < timeoutMs) {
            const ServoState s = ctl_->state();
            if (s == wanted)
                return true;
            if (s == ServoState::Faulted)
                return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return false;
    }
    QString failureText(const QString& what) const {
        const QString m = ctl_->lastMessage();
        return m.isEmpty()
                   ? QStringLiteral("%1: no answer from the controller on %2").arg(what, device_)
                   : m;
    }

    ServoController* ctl_ = nullptr;
    QThread thread_;
    QString device_, version_, error_;
    QMutex mutex_;
    std::optional<MoveResult> result_;
    quint64 lastId_ = 0;
    QElapsedTimer clock_;
    double sentAtMs_ = 0, resultAtMs_ = 0;
    std::vector<std::pair<int, double>> reached_;
};

void addPortOptions(Command& cmd) {
    cmd.addOption({QStringLiteral("port"),
                   QStringLiteral("Serial device of the board (e.g. /dev/ttyUSB0, or the path "
                                  "servo-sim prints); 'sim' for the board simulated in this "
                                  "process."),
                   QStringLiteral("DEV")});
    cmd.addOption({QStringLiteral("board"),
                   QStringLiteral("ssc32 (Lynxmotion SSC-32/32U) or lsc (Hiwonder/LewanSoul LSC); "
                                  "default: the cell file's board, else ssc32."),
                   QStringLiteral("KIND")});
    cmd.addOption({QStringLiteral("baud"),
                   QStringLiteral("Baud rate (default: the board's, 115200 for ssc32, 9600 for "
                                  "lsc)."),
                   QStringLiteral("RATE")});
}

// The board from --board (default: the cell file's), its baud rate (--baud, default the board's),
// and its map: on an LSC with the built-in cell, the servos are ids 1 - 5 (the board numbers from
// 1). Nullopt after a usage error.
struct BoardChoice {
    QString board;
    qint32 baud = 115200;
    ServoMap map;
};

std::optional<BoardChoice> boardFromOptions(Command& cmd, const CellFile& cell) {
    BoardChoice b;
    b.board = cmd.isSet(QStringLiteral("board")) ? cmd.value(QStringLiteral("board"))
                                                 : QString::fromStdString(cell.board);
    if (b.board != QLatin1String("ssc32") && b.board != QLatin1String("lsc")) {
        cmd.usageError(QStringLiteral("--board must be ssc32 or lsc"));
        return std::nullopt;
    }
    const bool lsc = b.board == QLatin1String("lsc");
    const auto baud = cmd.optionNumber(QStringLiteral("baud"), lsc ? 9600 : 115200);
    if (!baud)
        return std::nullopt;
    if (*baud < 300 || *baud > 4000000 || *baud != std::floor(*baud)) {
        cmd.usageError(QStringLiteral("--baud must be a whole rate between 300 and 4000000"));
        return std::nullopt;
    }
    b.baud = qint32(*baud);
    b.map = cell.map;
    if (lsc && !cmd.isSet(QStringLiteral("cell")))
        for (int i = 0; i < kServoCount; ++i)
            b.map.servos[std::size_t(i)].channel = i + 1;
    return b;
}

} // namespace

int runMove(const QStringList& args) {
    Command cmd(
        QStringLiteral("move"),
        QStringLiteral("sorter-cli move --port DEV [--board ssc32|lsc] --joints Q1 Q2 Q3 Q4 "
                       "[--gripper open|closed] [--baud RATE] [--arm FILE] [--cell FILE] "
                       "[--json]"),
        args);
    addPortOptions(cmd);
    addArmOptions(cmd);
    addCellOption(cmd);
    cmd.addOption({QStringLiteral("joints"),
                   QStringLiteral("The four joint angles in deg follow (Q1 Q2 Q3 Q4).")});
    cmd.addOption({QStringLiteral("gripper"), QStringLiteral("open or closed (default: as it is)."),
                   QStringLiteral("STATE")});
    if (!cmd.parse(4, 4))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("joints")))
        return cmd.usageError(QStringLiteral("--joints Q1 Q2 Q3 Q4 is required"));
    if (!cmd.isSet(QStringLiteral("port")))
        return cmd.usageError(QStringLiteral("--port DEV is required"));
    ServoAngles target;
    for (int i = 0; i < kArmJoints; ++i) {
        const auto v = cmd.number(cmd.positional()[i], QStringLiteral("Q%1").arg(i + 1));
        if (!v)
            return kExitUsage;
        target.jointsRad[i] = degToRad(*v);
    }
    int code = kExitOk;
    const auto models = armAndCellFromOptions(cmd, code);
    if (!models)
        return code;
    const CellFile& cell = models->cell;
    const PickPlaceConfig& config = cell.pick;
    const auto board = boardFromOptions(cmd, cell);
    if (!board)
        return kExitUsage;
    const ServoMap& map = board->map;
    std::optional<double> gripper;
    if (cmd.isSet(QStringLiteral("gripper"))) {
        const QString g = cmd.value(QStringLiteral("gripper"));
        if (g == QLatin1String("open"))
            gripper = config.gripperOpenDeg;
        else if (g == QLatin1String("closed"))
            gripper = config.gripperClosedDeg;
        else
            return cmd.usageError(QStringLiteral("--gripper must be open or closed"));
    }

    Session session(board->board, cmd.value(QStringLiteral("port")), board->baud, map, config);
    if (const QString e = session.start(); !e.isEmpty())
        return cmd.failure(
            e, QJsonObject{{QStringLiteral("board"), board->board},
                           {QStringLiteral("port"), cmd.value(QStringLiteral("port"))}});
    const ServoPulses now = session.pulses();
    const Result<ServoAngles> current = pulsesToAngles(map, now);
    target.gripperDeg =
        gripper ? *gripper : (current ? current->gripperDeg : config.gripperOpenDeg);
    const Result<ServoSegment> segment = segmentTo(map, now, target);
    if (!segment)
        return cmd.failure(QString::fromStdString(segment.error()));
    const MoveResult r = session.move({segment.value()});
    QJsonObject out{{QStringLiteral("pulses_us"), toJson(segment->pulses)},
                    {QStringLiteral("duration_ms"), r.plannedMs},
                    {QStringLiteral("elapsed_ms"), std::round(r.elapsedMs * 10) / 10},
                    {QStringLiteral("readback_us"), toJson(r.readback)},
                    {QStringLiteral("controller"), session.version()},
                    {QStringLiteral("board"), board->board}};
    if (!r.ok)
        return cmd.failure(r.error, out);
    return cmd.success(out, QStringLiteral("moved to %1 us in %2 ms (planned %3 ms); read back %4 "
                                           "us\n")
                                .arg(pulsesText(segment->pulses))
                                .arg(r.elapsedMs, 0, 'f', 1)
                                .arg(r.plannedMs)
                                .arg(pulsesText(r.readback)));
}

namespace {

const QStringList& pickGrades() {
    static const QStringList grades{QStringLiteral("small"), QStringLiteral("medium"),
                                    QStringLiteral("large")};
    return grades;
}

struct PickTarget {
    Eigen::Vector3d fruitMm;
    int bin = 0; // the class's bin, in the cell file's order
};

// --at X Y Z and --grade; none (after a usage message) when they are wrong.
std::optional<PickTarget> pickTargetFromOptions(Command& cmd) {
    if (!cmd.isSet(QStringLiteral("at"))) {
        cmd.usageError(QStringLiteral("--at X Y Z is required"));
        return std::nullopt;
    }
    if (!cmd.isSet(QStringLiteral("port"))) {
        cmd.usageError(QStringLiteral("--port DEV is required"));
        return std::nullopt;
    }
    PickTarget t;
    for (int i = 0; i < 3; ++i) {
        const auto v = cmd.number(cmd.positional()[i], QString(QLatin1Char("XYZ"[i])));
        if (!v)
            return std::nullopt;
        t.fruitMm[i] = *v;
    }
    t.bin = int(pickGrades().indexOf(cmd.value(QStringLiteral("grade"))));
    if (t.bin < 0) {
        cmd.usageError(QStringLiteral("--grade must be small, medium or large"));
        return std::nullopt;
    }
    return t;
}

// A step as run: its planned time, the time from the end of the step before to its own end, and
// for the step that ends a move the pulses read back (a step the arm ran on from was not asked:
// "joined", and no read-back).
QJsonObject stepJson(const MotionStep& step, int plannedMs, double elapsedMs, bool joined,
                     const MoveResult& r) {
    return QJsonObject{{QStringLiteral("name"), QString::fromStdString(step.name)},
                       {QStringLiteral("waypoints"), int(step.pulses.size())},
                       {QStringLiteral("duration_ms"), plannedMs},
                       {QStringLiteral("elapsed_ms"), std::round(elapsedMs * 10) / 10},
                       {QStringLiteral("pulses_us"), toJson(step.pulses.back())},
                       {QStringLiteral("readback_us"), joined ? QJsonValue() : toJson(r.readback)},
                       {QStringLiteral("joined"), joined},
                       {QStringLiteral("ok"), r.ok}};
}

QString stepLine(const MotionStep& step, int plannedMs, double elapsedMs, bool joined) {
    return QStringLiteral("  %1 %2 ms (planned %3 ms, %4 waypoint%5)%6\n")
        .arg(QString::fromStdString(step.name), -16)
        .arg(elapsedMs, 7, 'f', 1)
        .arg(plannedMs)
        .arg(step.pulses.size())
        .arg(step.pulses.size() == 1 ? QString() : QStringLiteral("s"))
        .arg(joined ? QStringLiteral(", runs on into the next") : QString());
}

} // namespace

int runPick(const QStringList& args) {
    Command cmd(QStringLiteral("pick"),
                QStringLiteral("sorter-cli pick --port DEV [--board ssc32|lsc] --at X Y Z --grade "
                               "small|medium|large [--no-blend] [--baud RATE] [--arm FILE] "
                               "[--cell FILE] [--json]"),
                args);
    addPortOptions(cmd);
    addArmOptions(cmd);
    addCellOption(cmd);
    cmd.addOption({QStringLiteral("at"),
                   QStringLiteral("The fruit's centre in the base frame, mm, follows (X Y Z).")});
    cmd.addOption({QStringLiteral("grade"), QStringLiteral("small, medium or large: the bin."),
                   QStringLiteral("GRADE")});
    cmd.addOption(
        {QStringLiteral("no-blend"),
         QStringLiteral("Every step a move of its own, the arm stopping between them, "
                        "and the gripper opening at the drop point (as before blending).")});
    if (!cmd.parse(3, 3))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    const std::optional<PickTarget> target = pickTargetFromOptions(cmd);
    if (!target)
        return kExitUsage;
    const Eigen::Vector3d& fruit = target->fruitMm;
    const int bin = target->bin;
    const QStringList& grades = pickGrades();
    int code = kExitOk;
    const auto models = armAndCellFromOptions(cmd, code);
    if (!models)
        return code;
    const ArmModel& arm = models->arm;
    const CellFile& cell = models->cell;
    const auto board = boardFromOptions(cmd, cell);
    if (!board)
        return kExitUsage;
    const ServoMap& map = board->map;
    PickPlaceConfig config = cell.pick;
    config.blend = !cmd.isSet(QStringLiteral("no-blend"));

    Session session(board->board, cmd.value(QStringLiteral("port")), board->baud, map, config);
    if (const QString e = session.start(); !e.isEmpty())
        return cmd.failure(e);
    const Result<ServoAngles> current = pulsesToAngles(map, session.pulses());
    if (!current)
        return cmd.failure(QStringLiteral("the arm's present pose is unusable (%1): bring it "
                                          "into its limits with sorter-cli move first")
                               .arg(QString::fromStdString(current.error())));
    const Result<PickPlan> planResult =
        planPickAndPlace(arm, map, config, fruit, bin, current.value());
    if (!planResult)
        return cmd.failure(QString::fromStdString(planResult.error()));
    PickPlan cycle = planResult.value();
    const PickPlan* plan = &cycle;
    // Back out of the camera's view at the end, as its own move.
    const Result<MotionStep> home = returnToWait(map, config, cycle.steps.back().waypoints.back());
    if (!home)
        return cmd.failure(QString::fromStdString(home.error()));
    cycle.steps.push_back(home.value());
    cycle.cycleTimeS += home->durationS;

    QJsonArray steps, moves;
    QString text;
    double measured = 0;
    for (const StepRun& run : plan->moves()) {
        const QList<ServoSegment> segments = segmentsOf(*plan, run);
        const MoveResult r = session.move(segments);
        const Session::Timeline when = session.timeline();
        measured += when.doneMs;
        // Each step ends at its last segment: passed (a mark) or the move's end.
        double from = 0;
        int last = -1;
        QJsonArray names;
        for (std::size_t k = run.first; k <= run.last; ++k) {
            const MotionStep& step = plan->steps[k];
            last += int(step.pulses.size());
            int planned = 0;
            for (int s = last - int(step.pulses.size()) + 1; s <= last; ++s)
                planned += segments[s].durationMs;
            const bool joined = k < run.last;
            double end = when.doneMs;
            if (joined)
                for (const auto& [index, atMs] : when.reached)
                    if (index == last)
                        end = atMs;
            steps.append(stepJson(step, planned, end - from, joined, r));
            text += stepLine(step, planned, end - from, joined);
            names.append(QString::fromStdString(step.name));
            from = end;
        }
        moves.append(QJsonObject{{QStringLiteral("steps"), names},
                                 {QStringLiteral("duration_ms"), r.plannedMs},
                                 {QStringLiteral("elapsed_ms"), std::round(when.doneMs * 10) / 10},
                                 {QStringLiteral("ok"), r.ok}});
        if (!r.ok)
            return cmd.failure(
                QStringLiteral("%1: %2").arg(QString::fromStdString(plan->steps[run.first].name),
                                             r.error),
                QJsonObject{{QStringLiteral("steps"), steps}, {QStringLiteral("moves"), moves}});
    }
    const QJsonObject out{
        {QStringLiteral("cycle_time_ms"), std::round(measured * 10) / 10},
        {QStringLiteral("planned_cycle_time_ms"), std::round(plan->cycleTimeS * 10000) / 10},
        {QStringLiteral("blended"), config.blend},
        {QStringLiteral("moves"), moves},
        {QStringLiteral("grasp_pitch_deg"), std::round(radToDeg(plan->pitchRad) * 1e6) / 1e6},
        {QStringLiteral("grade"), grades[bin]},
        {QStringLiteral("steps"), steps},
        {QStringLiteral("controller"), session.version()}};
    return cmd.success(out, QStringLiteral("picked at (%1, %2, %3) mm, %4 bin, grasp pitch %5 "
                                           "deg\n%6cycle time %7 ms (planned %8 ms)\n")
                                .arg(fruit.x())
                                .arg(fruit.y())
                                .arg(fruit.z())
                                .arg(grades[bin])
                                .arg(radToDeg(plan->pitchRad), 0, 'f', 1)
                                .arg(text)
                                .arg(measured, 0, 'f', 1)
                                .arg(plan->cycleTimeS * 1000, 0, 'f', 1));
}

} // namespace sorter::cli
