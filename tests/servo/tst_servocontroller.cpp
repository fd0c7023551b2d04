// The servo controllers in their worker threads, through the same tests: the SSC-32 driver over
// QSerialPort against the simulated board on a real pseudo-terminal, the in-process simulation,
// and a board in memory registered from here (what a new board family needs: one ServoBoard and
// one registration), each built by the controller factory.
#include "core/Angles.h"
#include "servo/ControllerFactory.h"
#include "servo/PtyServoSimulator.h"
#include "servo/lsc/LscController.h"
#include "servo/lsc/LscMemoryLink.h"
#include "servo/ssc32/SimulatedServoController.h"
#include "servo/ssc32/Ssc32Controller.h"
#include "servo/ssc32/Ssc32Protocol.h"
#include "tests/support/FakeBoard.h"
#include "tests/support/ServoRig.h"

#include <QtTest>

#include <algorithm>
#include <memory>
#include <random>

using namespace sorter;
using sorter::testing::PtySim;
using sorter::testing::Rig;

namespace {

ServoPulses pulses(int base, int shoulder, int elbow, int wrist, int gripper) {
    return ServoPulses{base, shoulder, elbow, wrist, gripper};
}

// The default map on servo ids 1 - 5, as an LSC board numbers them.
ServoMap lscMap() {
    ServoMap m = ServoMap::defaults(ArmModel::paper());
    for (int i = 0; i < kServoCount; ++i)
        m.servos[std::size_t(i)].channel = i + 1;
    return m;
}

Ssc32Settings settingsFor(const QString& device) {
    Ssc32Settings s;
    s.portName = device;
    s.map = ServoMap::defaults(ArmModel::paper());
    return s;
}

} // namespace

class TestServoController : public QObject {
    Q_OBJECT
  private slots:
    void init();
    void cleanup();
    void moveArrivesWithTheRightBytesAndTiming_data();
    void blendedPickRunsItsSegmentsBackToBackOnTime_data();
    void blendedPickRunsItsSegmentsBackToBackOnTime();
    void moveArrivesWithTheRightBytesAndTiming();
    void eStopStopsAMoveInFlightAndNeedsEnable_data();
    void eStopStopsAMoveInFlightAndNeedsEnable();
    void eStopAfterEnableWins_data();
    void eStopAfterEnableWins();
    void refusesMotionOutsideTheLimitsOrWhenNotEnabled_data();
    void refusesMotionOutsideTheLimitsOrWhenNotEnabled();
    void eachFaultEndsFaultedAndReconnectWorks_data();
    void eachFaultEndsFaultedAndReconnectWorks();
    void unpluggedBoardFaultsAndAnotherPortReconnects();
    void missingPortFaultsWithTheReason();
    void everyCommandSentIsAcceptedAndWithinLimits();
    void simulatedArmCarriesTheServoError();
    void aBoardsFaultEndsFaultedAndReconnectWorks_data();
    void aBoardsFaultEndsFaultedAndReconnectWorks();
    void factoryRefusesWhatItCannotBuild();
    void powerUpStartsEachServoWithoutASwing();
    void manyConnectsAndMovesSurviveCrLfAndSplitReplies();
    void lscBoardWithoutPositionsMovesByTime();
    void silentLscBoardFaultsNamingThePort();
    void lscRefusesAServoMapNumberedFromZero();

  private:
    std::unique_ptr<PtySim> pty_;
    std::unique_ptr<Rig> rig_;
    SimulatedServoController* simCtl_ = nullptr;
    std::shared_ptr<sorter::testing::FakeBoardState> fake_;
    SimVariant variant_;
    QString kind_;
    std::shared_ptr<LscMemoryBoard> lscBoard_; // the in-process LSC board under test
    // Whether the wire under test speaks SSC-32 (the byte-level checks).
    bool ssc32Wire() const { return pty_ && kind_.startsWith(QLatin1String("ssc32")); }
    // Builds the controller under test through the factory: "ssc32" on a pty (with a simulator
    // variant after a colon, "ssc32:crlf,split"), "simulated", or "fake"; connected and enabled.
    bool makeRig(const QString& kind);
    // The pulses the board under test generates now.
    ServoPulses generated() const;
};

void TestServoController::init() {
    qRegisterMetaType<Ssc32Settings>();
}

void TestServoController::cleanup() {
    rig_.reset();
    pty_.reset();
    simCtl_ = nullptr;
    fake_.reset();
    variant_ = {};
    kind_.clear();
    lscBoard_.reset();
}

bool TestServoController::makeRig(const QString& kindAndVariant) {
    const QString kind = kindAndVariant.section(QLatin1Char(':'), 0, 0);
    kind_ = kindAndVariant;
    ControllerSpec spec;
    spec.kind = kind;
    spec.map =
        kind.startsWith(QLatin1String("lsc")) ? lscMap() : ServoMap::defaults(ArmModel::paper());
    spec.seed = 7;
    ServoController* direct = nullptr;
    if (kind == QLatin1String("lsc")) {
        pty_ = std::make_unique<PtySim>(std::make_unique<LscDevice>(spec.map, 7), 7);
        if (!pty_->ok)
            return false;
        spec.port = QString::fromStdString(pty_->sim.devicePath());
    } else if (kind == QLatin1String("lsc-sim")) {
        // Built here rather than by the factory's "lsc-sim", to see the board's pulses.
        lscBoard_ = std::make_shared<LscMemoryBoard>(std::make_unique<LscDevice>(spec.map, 7));
        LscSettings s;
        s.map = spec.map;
        direct = new LscController(s, std::make_unique<LscMemoryLink>(lscBoard_));
    } else if (kind == QLatin1String("ssc32")) {
        std::string error;
        if (!simVariantFromString(kindAndVariant.section(QLatin1Char(':'), 1).toStdString(),
                                  variant_, error))
            return false;
        pty_ = std::make_unique<PtySim>(7, spec.map, variant_);
        if (!pty_->ok)
            return false;
        spec.port = QString::fromStdString(pty_->sim.devicePath());
    } else if (kind == QLatin1String("fake")) {
        fake_ = std::make_shared<sorter::testing::FakeBoardState>();
        sorter::testing::registerFakeBoard(fake_);
    }
    ServoController* ctl = direct;
    if (!ctl) {
        Result<std::unique_ptr<ServoController>> made = makeController(spec);
        if (!made)
            return false;
        ctl = made.value().release();
    }
    simCtl_ = qobject_cast<SimulatedServoController*>(ctl);
    rig_ = std::make_unique<Rig>(ctl);
    rig_->connectController();
    if (!rig_->waitState(ServoState::Connected, 2000))
        return false;
    rig_->enable();
    if (!rig_->waitState(ServoState::Enabled, 2000))
        return false;
    // Enabling sends a hold (a group move without T); let it reach the simulator's log.
    return !ssc32Wire() || pty_->waitLogged([](const std::string& c) {
        return !c.empty() && c[0] == '#' && c.find('T') == std::string::npos;
    });
}

ServoPulses TestServoController::generated() const {
    if (lscBoard_) {
        std::lock_guard lock(lscBoard_->mutex);
        lscBoard_->advance();
        return lscBoard_->device->pulses();
    }
    return pty_ ? pty_->sim.pulses() : fake_ ? fake_->pulses() : simCtl_->generatedPulses();
}

static bool isHold(const std::string& c) {
    return !c.empty() && c[0] == '#' && c.find('T') == std::string::npos;
}

// Every kind, and the SSC-32 driver against every variant of the simulated board.
static void addKindRows() {
    QTest::addColumn<QString>("kind");
    QTest::newRow("ssc32 over a pty") << QStringLiteral("ssc32");
    for (const char* v :
         {"crlf", "lf", "split", "truncating", "power-up", "auto-baud", "crlf,split"})
        QTest::newRow(qPrintable(QStringLiteral("ssc32 %1").arg(QLatin1String(v))))
            << QStringLiteral("ssc32:%1").arg(QLatin1String(v));
    QTest::newRow("lsc over a pty") << QStringLiteral("lsc");
    QTest::newRow("lsc in process") << QStringLiteral("lsc-sim");
    QTest::newRow("in-process simulation") << QStringLiteral("simulated");
    QTest::newRow("a board in memory") << QStringLiteral("fake");
}

void TestServoController::moveArrivesWithTheRightBytesAndTiming_data() {
    addKindRows();
}

void TestServoController::moveArrivesWithTheRightBytesAndTiming() {
    QFETCH(QString, kind);
    QVERIFY(makeRig(kind));
    if (pty_)
        pty_->sim.clearReceived();
    const ServoPulses target = pulses(1800, 1300, 1650, 1420, 1900);
    rig_->move(11, {ServoSegment{target, 300}});
    const auto r = rig_->waitMove(3000);
    QVERIFY(r);
    QVERIFY2(r->ok, qPrintable(r->error));
    QCOMPARE(r->id, quint64(11));
    QCOMPARE(r->plannedMs, 300);
    // The board takes 300 ms; once it is due, Q is polled every 2 ms. The upper bound only
    // catches a move that waits for something else (a timeout): a loaded 2-core CI machine may
    // delay a thread by tens of ms.
    QVERIFY2(r->elapsedMs >= 295 && r->elapsedMs < 1000, qPrintable(QString::number(r->elapsedMs)));
    QCOMPARE(r->commanded, target);
    for (int i = 0; i < kServoCount; ++i) { // QP reports pulse / 10, rounded or truncated
        const int below = target[std::size_t(i)] - r->readback[std::size_t(i)];
        if (variant_.firmware.truncatingQp)
            QVERIFY(below >= 0 && below <= 9);
        else
            QVERIFY(std::abs(below) <= 5);
    }
    if (pty_ && !ssc32Wire()) { // LSC: one group move frame, ids 1 - 5, 300 ms
        const auto cmds = pty_->commands();
        QVERIFY(!cmds.empty());
        QCOMPARE(cmds.front(),
                 *lsc::servoMove({{1, 1800}, {2, 1300}, {3, 1650}, {4, 1420}, {5, 1900}}, 300));
        // The driver counts a servo arrived within its read-back tolerance (2 us), which the
        // simulated board may still be crossing for one more of its ticks.
        QTRY_COMPARE_WITH_TIMEOUT(pty_->sim.pulses(), target, 200);
    } else if (pty_) {
        const auto cmds = pty_->commands();
        QVERIFY(!cmds.empty());
        QCOMPARE(cmds.front(), std::string("#0P1800#1P1300#2P1650#3P1420#4P1900T300\r"));
        int polls = 0, queries = 0;
        for (const std::string& c : cmds) {
            polls += c == "Q\r";
            queries += c.rfind("QP", 0) == 0;
        }
        QVERIFY(polls >= 10); // every 20 ms over 300 ms
        QCOMPARE(queries, kServoCount);
        QCOMPARE(pty_->sim.pulses(), target);
    } else {
        QCOMPARE(generated(), target);
    }
    if (fake_) { // the board got one timed group move, after the enable's untimed commands
        const std::vector<GroupMove> got = fake_->received();
        QVERIFY(got.size() >= 2);
        for (std::size_t k = 0; k + 1 < got.size(); ++k)
            QVERIFY(!got[k].durationMs);
        QCOMPARE(got.back().pulses, target);
        QCOMPARE(got.back().durationMs, std::optional<int>(300));
    }
    // A multi-segment move runs its segments in order and ends at the last.
    const ServoPulses second = pulses(1500, 1500, 1500, 1500, 1500);
    rig_->move(12, {ServoSegment{target, 50}, ServoSegment{second, 120}});
    const auto r2 = rig_->waitMove(3000);
    QVERIFY(r2 && r2->ok);
    QCOMPARE(r2->commanded, second);
    QVERIFY(r2->elapsedMs >= 115);
}

void TestServoController::blendedPickRunsItsSegmentsBackToBackOnTime_data() {
    QTest::addColumn<QString>("kind");
    QTest::newRow("ssc32 over a pty") << QStringLiteral("ssc32");
    QTest::newRow("lsc over a pty") << QStringLiteral("lsc");
    QTest::newRow("in-process simulation") << QStringLiteral("simulated");
}

void TestServoController::blendedPickRunsItsSegmentsBackToBackOnTime() {
    // A pick as the loop sends it: two moves, each of several steps run back to back (the
    // gripper opening on the way into the bin). Every segment starts on the plan's clock, each
    // step's end is told as the arm passes it, and the move ends on time.
    QFETCH(QString, kind);
    QVERIFY(makeRig(kind));
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = kind.startsWith(QLatin1String("lsc")) ? lscMap() : ServoMap::defaults(arm);
    const PickPlaceConfig pick;
    ServoAngles start{pick.waitPose, pick.gripperOpenDeg};
    const auto plan = planPickAndPlace(arm, map, pick, Eigen::Vector3d(160, 40, 28), 2, start);
    QVERIFY2(plan, plan ? "" : plan.error().c_str());
    quint64 id = 100;
    std::vector<double> lateMs; // a segment's command after its place on the plan's clock
    for (const StepRun& run : plan->moves()) {
        const QList<ServoSegment> segments = segmentsOf(plan.value(), run);
        QVERIFY(segments.size() >= 2);
        std::vector<int> marked;
        std::vector<double> dueMs{0}; // when each segment starts, from the first
        for (int k = 0; k < segments.size(); ++k) {
            if (segments[k].mark)
                marked.push_back(k);
            dueMs.push_back(dueMs.back() + segments[k].durationMs);
        }
        QCOMPARE(marked.size(), run.last - run.first); // every step's end but the move's last
        if (pty_)
            pty_->sim.clearReceived();
        rig_->move(++id, segments);
        const auto r = rig_->waitMove(int(dueMs.back()) + 3000);
        QVERIFY(r);
        QVERIFY2(r->ok, qPrintable(r->error));
        QCOMPARE(r->plannedMs, int(dueMs.back()));
        // On time, and not waiting for anything else (a loaded CI machine delays a thread by
        // tens of ms: the bound only catches a stop between segments).
        QVERIFY2(
            r->elapsedMs >= dueMs.back() - 5 && r->elapsedMs < dueMs.back() + 500,
            qPrintable(QStringLiteral("%1 ms for %2 planned").arg(r->elapsedMs).arg(dueMs.back())));
        // The marks, in order, each once, as their segment's time runs out.
        std::vector<Rig::Reached> got;
        {
            QMutexLocker lock(&rig_->mutex);
            for (const Rig::Reached& m : rig_->reached)
                if (m.id == id)
                    got.push_back(m);
        }
        QCOMPARE(got.size(), marked.size());
        for (std::size_t m = 0; m < got.size(); ++m) {
            QCOMPARE(got[m].index, marked[m]);
            const double due = dueMs[std::size_t(marked[m]) + 1];
            QVERIFY2(got[m].atMs >= due - 5 && got[m].atMs < due + 500,
                     qPrintable(QStringLiteral("segment %1 told at %2 ms, due %3 ms")
                                    .arg(marked[m])
                                    .arg(got[m].atMs)
                                    .arg(due)));
        }
        if (!ssc32Wire())
            continue;
        // On the wire: one timed group move per segment, each sent when the one before is due.
        std::vector<PtyServoSimulator::Clock::time_point> sent;
        for (const auto& c : pty_->sim.received())
            if (!c.command.empty() && c.command[0] == '#' &&
                c.command.find('T') != std::string::npos)
                sent.push_back(c.at);
        QCOMPARE(int(sent.size()), segments.size());
        for (std::size_t k = 1; k < sent.size(); ++k) {
            const double at =
                std::chrono::duration<double, std::milli>(sent[k] - sent.front()).count();
            QVERIFY2(at >= dueMs[k] - 2, qPrintable(QStringLiteral("segment %1 sent at %2 ms, "
                                                                   "due %3 ms")
                                                        .arg(k)
                                                        .arg(at)
                                                        .arg(dueMs[k])));
            lateMs.push_back(at - dueMs[k]);
        }
    }
    if (!lateMs.empty()) {
        std::sort(lateMs.begin(), lateMs.end());
        const double median = lateMs[lateMs.size() / 2];
        qInfo("%zu segments sent back to back: late by median %.2f ms, at most %.2f ms",
              lateMs.size(), median, lateMs.back());
        QVERIFY2(median <= 5, qPrintable(QString::number(median)));
    }
}

void TestServoController::eStopStopsAMoveInFlightAndNeedsEnable_data() {
    addKindRows();
}

void TestServoController::eStopStopsAMoveInFlightAndNeedsEnable() {
    QFETCH(QString, kind);
    QVERIFY(makeRig(kind));
    if (pty_)
        pty_->sim.clearReceived();
    const ServoPulses target = pulses(2300, 700, 2300, 700, 2300);
    rig_->move(1, {ServoSegment{target, 1500}});
    QTest::qWait(300);
    const auto requested = PtyServoSimulator::Clock::now();
    rig_->ctl->emergencyStop(); // from this (the GUI's) thread, not the worker's
    const auto r = rig_->waitMove(1000);
    QVERIFY(r);
    QVERIFY(!r->ok);
    QVERIFY(r->stopped);
    QVERIFY(rig_->waitState(ServoState::EStopped, 500));
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("refused until re-armed")),
             qPrintable(rig_->ctl->lastMessage()));
    if (ssc32Wire()) // the hold after the <esc> has reached the simulator
        QVERIFY(pty_->waitLogged([](const std::string& c) {
            return isHold(c) && c.find("P2300") == std::string::npos;
        }));
    // Motion stopped: the outputs hold, short of the target. (An LSC board's hold is a move of
    // 20 ms to where the servos are by then: let it end.)
    if (!ssc32Wire())
        QTest::qWait(50);
    const ServoPulses held = generated();
    QTest::qWait(200);
    QCOMPARE(generated(), held);
    QVERIFY(held[0] < 2250 && held[0] > 1500);
    if (ssc32Wire()) {
        // Order on the wire: the move, polls, then <esc>, the position queries and the hold.
        const auto log = pty_->sim.received();
        std::size_t esc = log.size();
        for (std::size_t k = 0; k < log.size(); ++k)
            if (log[k].command == ssc32::cancel()) {
                esc = k;
                break;
            }
        QVERIFY(esc < log.size());
        QVERIFY(log.front().command.rfind("#0P2300", 0) == 0);
        QVERIFY(esc + 1 < log.size());
        QVERIFY(isHold(log[esc + 1].command)); // the hold follows the cancel at once
        qInfo("cancel on the wire %.2f ms, hold %.2f ms after the e-stop request",
              std::chrono::duration<double, std::milli>(log[esc].at - requested).count(),
              std::chrono::duration<double, std::milli>(log[esc + 1].at - requested).count());
        // The hold is where the board was: between start and target, as the outputs show.
        const std::string& h = log[esc + 1].command;
        const int heldBase = std::stoi(h.substr(h.find("#0P") + 3));
        QVERIFY2(std::abs(heldBase - held[0]) <= 10, h.c_str());
    }
    // Refused until enabled, and nothing goes out.
    const std::size_t before = pty_ ? pty_->sim.received().size() : 0;
    rig_->move(2, {ServoSegment{pulses(1500, 1500, 1500, 1500, 1500), 100}});
    const auto refused = rig_->waitMove(1000);
    QVERIFY(refused && !refused->ok && !refused->stopped);
    QVERIFY2(refused->error.contains(QLatin1String("e-stopped")), qPrintable(refused->error));
    if (pty_)
        QCOMPARE(pty_->sim.received().size(), before);
    rig_->enable();
    QVERIFY(rig_->waitState(ServoState::Enabled, 1000));
    // Enabling holds where the arm is: no jump.
    QCOMPARE(generated(), held);
    rig_->move(3, {ServoSegment{pulses(1500, 1500, 1500, 1500, 1500), 100}});
    const auto after = rig_->waitMove(2000);
    QVERIFY(after && after->ok);
}

void TestServoController::eStopAfterEnableWins_data() {
    addKindRows();
}

void TestServoController::eStopAfterEnableWins() {
    QFETCH(QString, kind);
    QVERIFY(makeRig(kind));
    rig_->ctl->emergencyStop();
    QVERIFY(rig_->waitState(ServoState::EStopped, 1000));
    // Enable, then at once E-STOP: the later press wins, whatever the worker was doing.
    for (int k = 0; k < 5; ++k) {
        rig_->enable();
        rig_->ctl->emergencyStop();
        QTest::qWait(100);
        QCOMPARE(rig_->ctl->state(), ServoState::EStopped);
    }
    rig_->move(9, {ServoSegment{pulses(1600, 1500, 1500, 1500, 1500), 100}});
    const auto r = rig_->waitMove(1000);
    QVERIFY(r && !r->ok);
}

void TestServoController::refusesMotionOutsideTheLimitsOrWhenNotEnabled_data() {
    addKindRows();
}

void TestServoController::refusesMotionOutsideTheLimitsOrWhenNotEnabled() {
    QFETCH(QString, kind);
    QVERIFY(makeRig(kind));
    const std::size_t before = pty_ ? pty_->sim.received().size() : 0;
    rig_->move(1, {ServoSegment{pulses(1500, 1500, 2600, 1500, 1500), 100}});
    auto r = rig_->waitMove(1000);
    QVERIFY(r && !r->ok);
    QVERIFY2(r->error.contains(QLatin1String("elbow")) && r->error.contains(QLatin1String("2600")),
             qPrintable(r->error));
    rig_->move(2, {ServoSegment{pulses(1500, 1500, 1500, 1500, 1500), 0}});
    r = rig_->waitMove(1000);
    QVERIFY(r && !r->ok && r->error.contains(QLatin1String("0 ms")));
    rig_->move(3, {});
    r = rig_->waitMove(1000);
    QVERIFY(r && !r->ok);
    if (pty_)
        QCOMPARE(pty_->sim.received().size(), before); // nothing was sent
    QMetaObject::invokeMethod(rig_->ctl, &ServoController::disable, Qt::QueuedConnection);
    QVERIFY(rig_->waitState(ServoState::Connected, 1000));
    rig_->move(4, {ServoSegment{pulses(1500, 1500, 1500, 1500, 1500), 100}});
    r = rig_->waitMove(1000);
    QVERIFY(r && !r->ok && r->error.contains(QLatin1String("not enabled")));
    QCOMPARE(rig_->ctl->state(), ServoState::Connected);
}

void TestServoController::eachFaultEndsFaultedAndReconnectWorks_data() {
    // Every fault against the variants that change how a fault shows: line ends and replies in
    // pieces (crlf,split), silent channels at connect (power-up), a first line eaten (auto-baud).
    // (lf, split and truncating alone change nothing on a fault's path that these do not.)
    QTest::addColumn<QString>("kind");
    QTest::addColumn<int>("fault");
    QTest::addColumn<QString>("expected");
    const std::pair<const char*, SimFault> faults[] = {{"no answer", SimFault::Drop},
                                                       {"late answer", SimFault::Delay},
                                                       {"garbage", SimFault::Garbage},
                                                       {"stalled write", SimFault::Stall}};
    const char* expected[] = {"no answer", "no answer", "garbage", "stopped taking bytes"};
    for (const char* v : {"manual", "crlf,split", "power-up", "auto-baud"})
        for (std::size_t f = 0; f < std::size(faults); ++f)
            QTest::newRow(qPrintable(
                QStringLiteral("%1, %2").arg(QLatin1String(v), QLatin1String(faults[f].first))))
                << QStringLiteral("ssc32:%1").arg(QLatin1String(v)) << int(faults[f].second)
                << QString::fromLatin1(expected[f]);
}

void TestServoController::eachFaultEndsFaultedAndReconnectWorks() {
    QFETCH(QString, kind);
    QFETCH(int, fault);
    QFETCH(QString, expected);
    QVERIFY(makeRig(kind));
    pty_->sim.setFault(SimFault(fault));
    QElapsedTimer t;
    t.start();
    rig_->move(1, {ServoSegment{pulses(2100, 1500, 1500, 1500, 1500), 1500}});
    const auto r = rig_->waitMove(3000);
    QVERIFY(r);
    QVERIFY(!r->ok);
    qInfo("%s", qPrintable(r->error));
    QVERIFY2(r->error.contains(expected), qPrintable(r->error));
    QCOMPARE(rig_->ctl->state(), ServoState::Faulted);
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("press Connect")),
             qPrintable(rig_->ctl->lastMessage()));
    // Within the timeouts: a 200 ms move, then a 250 ms reply or write timeout, with slack
    // for a loaded machine; a hang would take the test's 3 s wait.
    QVERIFY2(t.elapsed() < 2500, qPrintable(QString::number(t.elapsed())));
    // A faulted driver does not leave the board running the move: it sent a cancel and a hold
    // (except when the line takes no bytes at all).
    if (fault != int(SimFault::Stall)) {
        QVERIFY(pty_->waitLogged([](const std::string& c) { return c == ssc32::cancel(); }));
        QTest::qWait(20); // the hold follows the cancel in the same write
        const ServoPulses afterFault = pty_->sim.pulses();
        QTest::qWait(300);
        QCOMPARE(pty_->sim.pulses(), afterFault);
        QVERIFY(afterFault[0] < 2050);
    }
    // The cause goes away (late answers drain first); the next command after a reconnect works.
    pty_->sim.setFault(SimFault::None);
    QTest::qWait(fault == int(SimFault::Delay) ? 1000 : 50);
    rig_->connectController();
    QVERIFY2(rig_->waitState(ServoState::Connected, 2000), qPrintable(rig_->ctl->lastMessage()));
    rig_->enable();
    QVERIFY(rig_->waitState(ServoState::Enabled, 2000));
    rig_->move(2, {ServoSegment{pulses(1400, 1500, 1500, 1500, 1500), 100}});
    const auto again = rig_->waitMove(2000);
    QVERIFY(again);
    QVERIFY2(again->ok, qPrintable(again->error));
}

void TestServoController::unpluggedBoardFaultsAndAnotherPortReconnects() {
    QVERIFY(makeRig(QStringLiteral("ssc32")));
    pty_->sim.setFault(SimFault::Hangup);
    rig_->move(1, {ServoSegment{pulses(1600, 1500, 1500, 1500, 1500), 200}});
    const auto r = rig_->waitMove(3000);
    QVERIFY(r && !r->ok);
    QCOMPARE(rig_->ctl->state(), ServoState::Faulted);
    qInfo("%s", qPrintable(r->error));
    QVERIFY2(r->error.contains(QString::fromStdString(pty_->sim.devicePath())) &&
                 (r->error.contains(QLatin1String("went away")) ||
                  r->error.contains(QLatin1String("failed"))) &&
                 r->error.contains(QLatin1String("press Connect")),
             qPrintable(r->error));
    // The board comes back (on whatever device the system gives it): reconnect without a restart.
    rig_.reset();
    auto fresh = std::make_unique<PtySim>(8);
    QVERIFY(fresh->ok);
    auto* ctl = new Ssc32Controller(settingsFor(QStringLiteral("/dev/null-none")));
    rig_ = std::make_unique<Rig>(ctl);
    rig_->connectController();
    QVERIFY(rig_->waitState(ServoState::Faulted, 2000));
    QVERIFY(rig_->ctl->lastMessage().contains(QLatin1String("cannot open")));
    QMetaObject::invokeMethod(
        ctl,
        [ctl, s = settingsFor(QString::fromStdString(fresh->sim.devicePath()))] {
            ctl->reconfigure(s);
        },
        Qt::QueuedConnection);
    QVERIFY(rig_->waitState(ServoState::Disconnected, 1000));
    rig_->connectController();
    QVERIFY2(rig_->waitState(ServoState::Connected, 2000), qPrintable(rig_->ctl->lastMessage()));
    rig_->enable();
    QVERIFY(rig_->waitState(ServoState::Enabled, 1000));
    rig_->move(2, {ServoSegment{pulses(1600, 1500, 1500, 1500, 1500), 100}});
    const auto again = rig_->waitMove(2000);
    QVERIFY(again && again->ok);
    rig_.reset();
}

void TestServoController::missingPortFaultsWithTheReason() {
    Rig rig(new Ssc32Controller(settingsFor(QStringLiteral("/dev/ttyNOPE"))));
    rig.connectController();
    QVERIFY(rig.waitState(ServoState::Faulted, 2000));
    const QString m = rig.ctl->lastMessage();
    QVERIFY2(m.contains(QLatin1String("/dev/ttyNOPE")) && m.contains(QLatin1String("port name")),
             qPrintable(m));
}

void TestServoController::everyCommandSentIsAcceptedAndWithinLimits() {
    // Narrow limits on the elbow: the driver must never send beyond them.
    ServoMap map = ServoMap::defaults(ArmModel::paper());
    map.servos[2].minPulseUs = 1000;
    map.servos[2].maxPulseUs = 2000;
    pty_ = std::make_unique<PtySim>(9, map);
    QVERIFY(pty_->ok);
    Ssc32Settings s = settingsFor(QString::fromStdString(pty_->sim.devicePath()));
    s.map = map;
    rig_ = std::make_unique<Rig>(new Ssc32Controller(s));
    rig_->connectController();
    QVERIFY(rig_->waitState(ServoState::Connected, 2000));
    rig_->enable();
    QVERIFY(rig_->waitState(ServoState::Enabled, 2000));
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> pw(700, 2300), ms(20, 80);
    int refused = 0;
    for (int k = 0; k < 30; ++k) {
        const ServoPulses p = pulses(pw(rng), pw(rng), pw(rng), pw(rng), pw(rng));
        rig_->move(quint64(k), {ServoSegment{p, ms(rng)}});
        const auto r = rig_->waitMove(2000);
        QVERIFY(r);
        refused += !r->ok;
        QVERIFY2(r->ok || r->error.contains(QLatin1String("elbow")), qPrintable(r->error));
        if (k == 20) {
            // An e-stop in the middle of a long move: the hold it sends is within limits too.
            rig_->move(100, {ServoSegment{pulses(2300, 700, 1900, 2300, 700), 1000}});
            QTest::qWait(150);
            rig_->ctl->emergencyStop();
            const auto stopped = rig_->waitMove(2000);
            QVERIFY(stopped && stopped->stopped);
            QVERIFY(rig_->waitState(ServoState::EStopped, 1000));
            rig_->enable();
            QVERIFY(rig_->waitState(ServoState::Enabled, 1000));
        }
    }
    QVERIFY(refused > 5 && refused < 30); // both kinds happened
    QCOMPARE(pty_->sim.commandsIgnored(), 0);
    // Parse every group move that went out and check each pulse against the map.
    int moves = 0;
    for (const std::string& c : pty_->commands()) {
        if (c.empty() || c[0] != '#')
            continue;
        ++moves;
        std::size_t i = 0;
        while ((i = c.find('#', i)) != std::string::npos) {
            const int ch = std::stoi(c.substr(i + 1));
            const int p = std::stoi(c.substr(c.find('P', i) + 1));
            QVERIFY(ch >= 0 && ch < kServoCount);
            QVERIFY2(p >= map.servos[std::size_t(ch)].minPulseUs &&
                         p <= map.servos[std::size_t(ch)].maxPulseUs,
                     c.c_str());
            ++i;
        }
    }
    QVERIFY(moves >= 30 - refused);
}

void TestServoController::simulatedArmCarriesTheServoError() {
    QVERIFY(makeRig(QStringLiteral("simulated")));
    const ServoMap map = ServoMap::defaults(ArmModel::paper());
    const ServoPulses target = pulses(1700, 1400, 1600, 1500, 1500);
    rig_->move(1, {ServoSegment{target, 50}});
    const auto r = rig_->waitMove(2000);
    QVERIFY(r && r->ok);
    const ServoAngles cmd = simCtl_->commandedAngles(), real = simCtl_->actualAngles();
    bool anyError = false;
    for (int i = 0; i < kArmJoints; ++i) {
        const double expectedDeg =
            (target[std::size_t(i)] - 1500) / map.servos[std::size_t(i)].usPerDeg;
        QVERIFY(std::abs(radToDeg(cmd.jointsRad[i]) - expectedDeg) < 1e-9);
        const double err = radToDeg(real.jointsRad[i] - cmd.jointsRad[i]);
        QVERIFY(std::abs(err - simCtl_->servoErrorDeg(i)) < 1e-9);
        QVERIFY(std::abs(err) <= 3.0);
        anyError |= std::abs(err) > 1e-3;
    }
    QVERIFY(anyError);
}

void TestServoController::aBoardsFaultEndsFaultedAndReconnectWorks_data() {
    QTest::addColumn<int>("fault");
    QTest::addColumn<QString>("expected");
    using sorter::testing::FakeFault;
    QTest::newRow("silent") << int(FakeFault::Silent) << QStringLiteral("no answer from fake0");
    QTest::newRow("vanished") << int(FakeFault::Vanished) << QStringLiteral("went away");
    QTest::newRow("garbage") << int(FakeFault::Garbage) << QStringLiteral("outside its limits");
}

void TestServoController::aBoardsFaultEndsFaultedAndReconnectWorks() {
    // The shared controller's fault handling, over a board that is not the SSC-32: its message is
    // the one the operator sees, the move under way is cancelled and held, and a reconnect after
    // the cause has gone works.
    QFETCH(int, fault);
    QFETCH(QString, expected);
    QVERIFY(makeRig(QStringLiteral("fake")));
    rig_->move(1, {ServoSegment{pulses(2100, 1500, 1500, 1500, 1500), 1000}});
    QTest::qWait(100);
    fake_->setFault(sorter::testing::FakeFault(fault));
    const auto r = rig_->waitMove(3000);
    QVERIFY(r);
    QVERIFY(!r->ok && !r->stopped);
    QVERIFY2(r->error.contains(expected), qPrintable(r->error));
    QCOMPARE(rig_->ctl->state(), ServoState::Faulted);
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("press Connect")),
             qPrintable(rig_->ctl->lastMessage()));
    // A board that stops answering mid-move still takes the stop; a garbled read-back comes once
    // the move has ended, and a board that went away takes nothing.
    if (fault == int(sorter::testing::FakeFault::Silent)) {
        QVERIFY(fake_->cancels() >= 1);
        const ServoPulses afterFault = generated();
        QTest::qWait(100);
        QCOMPARE(generated(), afterFault);
        QVERIFY(afterFault[0] < 2050);
    }
    fake_->setFault(sorter::testing::FakeFault::Absent);
    QMetaObject::invokeMethod(rig_->ctl, &ServoController::disconnectController,
                              Qt::QueuedConnection);
    QVERIFY(rig_->waitState(ServoState::Disconnected, 1000));
    rig_->connectController();
    QVERIFY(rig_->waitState(ServoState::Faulted, 2000));
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("cannot open fake0")),
             qPrintable(rig_->ctl->lastMessage()));
    fake_->setFault(sorter::testing::FakeFault::None);
    rig_->connectController();
    QVERIFY2(rig_->waitState(ServoState::Connected, 2000), qPrintable(rig_->ctl->lastMessage()));
    QVERIFY(rig_->ctl->lastMessage().contains(QLatin1String("fake board 1.0")));
    rig_->enable();
    QVERIFY(rig_->waitState(ServoState::Enabled, 2000));
    rig_->move(2, {ServoSegment{pulses(1400, 1500, 1500, 1500, 1500), 100}});
    const auto again = rig_->waitMove(2000);
    QVERIFY(again);
    QVERIFY2(again->ok, qPrintable(again->error));
    QCOMPARE(generated(), pulses(1400, 1500, 1500, 1500, 1500));
}

void TestServoController::factoryRefusesWhatItCannotBuild() {
    ControllerSpec spec;
    spec.map = ServoMap::defaults(ArmModel::paper());
    spec.kind = QStringLiteral("lsc16");
    Result<std::unique_ptr<ServoController>> r = makeController(spec);
    QVERIFY(!r);
    QVERIFY2(QString::fromStdString(r.error()).contains(QLatin1String("simulated, ssc32")),
             r.error().c_str());
    spec.kind = QStringLiteral("ssc32");
    r = makeController(spec);
    QVERIFY(!r);
    QVERIFY2(r.error().find("serial port") != std::string::npos, r.error().c_str());
    spec.port = QStringLiteral("/dev/ttyUSB0");
    spec.map.servos[2].minPulseUs = 2600; // above its own maximum
    r = makeController(spec);
    QVERIFY(!r);
    QVERIFY2(r.error().find("servo map") != std::string::npos, r.error().c_str());
    spec.map = ServoMap::defaults(ArmModel::paper());
    r = makeController(spec);
    QVERIFY(r);
    QVERIFY(qobject_cast<Ssc32Controller*>(r.value().get()));
    // The built-in kinds come first, in the table's order.
    const std::vector<ControllerKind> kinds = controllerKinds();
    QVERIFY(kinds.size() >= 2);
    QCOMPARE(kinds[0].name, QStringLiteral("simulated"));
    QVERIFY(kinds[0].simulated && !kinds[0].onPort);
    QCOMPARE(kinds[1].name, QStringLiteral("ssc32"));
    QVERIFY(kinds[1].onPort);
    QCOMPARE(kinds[2].name, QStringLiteral("lsc"));
    QVERIFY(kinds[2].onPort);
    QCOMPARE(kinds[2].defaultBaud, 9600);
    QCOMPARE(kinds[3].name, QStringLiteral("lsc-sim"));
    QVERIFY(!kinds[3].onPort);
    spec.kind = QStringLiteral("lsc-sim");
    r = makeController(spec);
    QVERIFY(r && qobject_cast<LscController*>(r.value().get()));
}

void TestServoController::powerUpStartsEachServoWithoutASwing() {
    // A board fresh from power-up: every channel off, and a timed first command ramps from 500 us
    // (checked on the board itself in tst_ssc32). The driver must start each servo with a plain
    // command and time nothing until the board reports it.
    SimVariant v;
    std::string error;
    QVERIFY(simVariantFromString("power-up", v, error));
    const ServoMap map = ServoMap::defaults(ArmModel::paper());
    pty_ = std::make_unique<PtySim>(11, map, v);
    QVERIFY(pty_->ok);
    ControllerSpec spec;
    spec.kind = QStringLiteral("ssc32");
    spec.port = QString::fromStdString(pty_->sim.devicePath());
    spec.map = map;
    const Result<ServoPulses> rest = waitingPulses(map, PickPlaceConfig{});
    QVERIFY(rest);
    spec.restPulses = rest.value();
    Result<std::unique_ptr<ServoController>> made = makeController(spec);
    QVERIFY(made);
    rig_ = std::make_unique<Rig>(made.value().release());
    rig_->connectController();
    QVERIFY(rig_->waitState(ServoState::Connected, 2000));
    // The operator is told before Enable that the arm will move, and where.
    const QString told = rig_->ctl->lastMessage();
    QVERIFY2(told.contains(QLatin1String("no pulse yet")) &&
                 told.contains(QLatin1String("waiting pose")) &&
                 told.contains(QLatin1String("keep clear")),
             qPrintable(told));
    rig_->enable();
    QVERIFY2(rig_->waitState(ServoState::Enabled, 3000), qPrintable(rig_->ctl->lastMessage()));
    QVERIFY(rig_->ctl->lastMessage().contains(QLatin1String("started at the waiting pose")));
    QCOMPARE(pty_->sim.pulses(), rest.value());
    const ServoPulses target = pulses(1800, 1300, 1650, 1420, 1900);
    rig_->move(1, {ServoSegment{target, 300}});
    const auto r = rig_->waitMove(3000);
    QVERIFY(r && r->ok);
    // Every pulse each channel ever generated lies between its first one and the target.
    const auto history = pty_->sim.pulseHistory();
    QVERIFY(history.size() > 10);
    for (std::size_t i = 0; i < std::size_t(kServoCount); ++i) {
        int first = 0;
        for (const auto& h : history) {
            const int p = h.pulses[i];
            if (first == 0) {
                first = p;
                if (p != 0)
                    QCOMPARE(p, rest.value()[i]); // started by its plain command
                continue;
            }
            QVERIFY2(p >= std::min(first, target[i]) && p <= std::max(first, target[i]),
                     qPrintable(QStringLiteral("servo %1 generated %2 us outside %3 - %4")
                                    .arg(i)
                                    .arg(p)
                                    .arg(first)
                                    .arg(target[i])));
        }
        QVERIFY(first != 0);
    }
    // On the wire: one plain command per servo, each before anything timed.
    std::size_t firstTimed = 0, plain = 0;
    const auto cmds = pty_->commands();
    for (std::size_t k = 0; k < cmds.size(); ++k) {
        const std::string& c = cmds[k];
        if (c.empty() || c[0] != '#')
            continue;
        if (c.find('T') != std::string::npos || c.find('S') != std::string::npos) {
            firstTimed = firstTimed ? firstTimed : k;
            continue;
        }
        QVERIFY2(std::count(c.begin(), c.end(), '#') == 1, c.c_str());
        QVERIFY(firstTimed == 0);
        ++plain;
    }
    QCOMPARE(plain, std::size_t(kServoCount));
    QVERIFY(firstTimed > 0);
}

void TestServoController::manyConnectsAndMovesSurviveCrLfAndSplitReplies() {
    // The firmware that failed one connect in eight: VER ends with CR LF, and replies come in
    // pieces (the LF up to 15 ms after the CR, when the driver has asked its next question).
    SimVariant v;
    std::string error;
    QVERIFY(simVariantFromString("crlf,split", v, error));
    pty_ = std::make_unique<PtySim>(12, ServoMap::defaults(ArmModel::paper()), v);
    QVERIFY(pty_->ok);
    rig_ = std::make_unique<Rig>(
        new Ssc32Controller(settingsFor(QString::fromStdString(pty_->sim.devicePath()))));
    int connects = 0, moves = 0;
    QString lastError;
    for (int k = 0; k < 200; ++k) {
        rig_->connectController();
        if (rig_->waitState(ServoState::Connected, 2000))
            ++connects;
        else
            lastError = rig_->ctl->lastMessage();
        if (k + 1 < 200) {
            rig_->disconnectController();
            QVERIFY(rig_->waitState(ServoState::Disconnected, 1000));
        }
    }
    QVERIFY2(connects == 200,
             qPrintable(QStringLiteral("%1 of 200 connects: %2").arg(connects).arg(lastError)));
    rig_->enable();
    QVERIFY(rig_->waitState(ServoState::Enabled, 2000));
    for (int k = 0; k < 200; ++k) {
        const int base = 1400 + 10 * (k % 20);
        rig_->move(quint64(k + 1), {ServoSegment{pulses(base, 1500, 1500, 1500, 1500), 10}});
        const auto r = rig_->waitMove(2000);
        if (r && r->ok)
            ++moves;
        else if (r)
            QFAIL(qPrintable(QStringLiteral("move %1: %2").arg(k + 1).arg(r->error)));
    }
    QCOMPARE(moves, 200);
    QCOMPARE(pty_->sim.commandsIgnored(), 0);
}

void TestServoController::lscBoardWithoutPositionsMovesByTime() {
    // A PWM LSC board does not answer the position query: the driver says so, times its moves,
    // and its read-back is its own record.
    pty_ = std::make_unique<PtySim>(
        std::make_unique<LscDevice>(lscMap(), 3, lsc::Firmware{.readsPositions = false}), 3);
    QVERIFY(pty_->ok);
    LscSettings s;
    s.portName = QString::fromStdString(pty_->sim.devicePath());
    s.map = lscMap();
    rig_ = std::make_unique<Rig>(new LscController(s));
    rig_->connectController();
    QVERIFY2(rig_->waitState(ServoState::Connected, 3000), qPrintable(rig_->ctl->lastMessage()));
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("positions not readable")) &&
                 rig_->ctl->lastMessage().contains(QLatin1String("battery 7.40 V")),
             qPrintable(rig_->ctl->lastMessage()));
    rig_->enable();
    QVERIFY2(rig_->waitState(ServoState::Enabled, 3000), qPrintable(rig_->ctl->lastMessage()));
    const ServoPulses target = pulses(1700, 1400, 1600, 1450, 1800);
    rig_->move(1, {ServoSegment{target, 200}});
    const auto r = rig_->waitMove(3000);
    QVERIFY(r);
    QVERIFY2(r->ok, qPrintable(r->error));
    QVERIFY2(r->elapsedMs >= 195 && r->elapsedMs < 1000, qPrintable(QString::number(r->elapsedMs)));
    QCOMPARE(r->readback, target);
    QTest::qWait(30);
    QCOMPARE(pty_->sim.pulses(), target);
    // Only frames the board knows went out, and its position query only once (at connect).
    int queries = 0;
    for (const std::string& f : pty_->commands())
        queries += f.size() > 3 && std::uint8_t(f[3]) == lsc::ReadPositions;
    QCOMPARE(queries, 1);
}

void TestServoController::silentLscBoardFaultsNamingThePort() {
    pty_ = std::make_unique<PtySim>(std::make_unique<LscDevice>(lscMap(), 4), 4);
    QVERIFY(pty_->ok);
    pty_->sim.setFault(SimFault::Drop);
    LscSettings s;
    s.portName = QString::fromStdString(pty_->sim.devicePath());
    s.map = lscMap();
    rig_ = std::make_unique<Rig>(new LscController(s));
    rig_->connectController();
    QVERIFY(rig_->waitState(ServoState::Faulted, 3000));
    const QString m = rig_->ctl->lastMessage();
    QVERIFY2(m.contains(s.portName) && m.contains(QLatin1String("no answer")) &&
                 m.contains(QLatin1String("battery")) && m.contains(QLatin1String("press Connect")),
             qPrintable(m));
}

void TestServoController::lscRefusesAServoMapNumberedFromZero() {
    pty_ = std::make_unique<PtySim>(std::make_unique<LscDevice>(lscMap(), 5), 5);
    QVERIFY(pty_->ok);
    LscSettings s;
    s.portName = QString::fromStdString(pty_->sim.devicePath());
    s.map = ServoMap::defaults(ArmModel::paper()); // channels 0 - 4, as on an SSC-32
    rig_ = std::make_unique<Rig>(new LscController(s));
    rig_->connectController();
    QVERIFY(rig_->waitState(ServoState::Faulted, 3000));
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("number their servos from 1")),
             qPrintable(rig_->ctl->lastMessage()));
    QVERIFY(pty_->sim.received().empty()); // nothing was sent
}

QTEST_GUILESS_MAIN(TestServoController)
#include "tst_servocontroller.moc"
