// The servo controllers in their worker threads, through the same tests: the SSC-32 driver over
// QSerialPort against the simulated board on a real pseudo-terminal, the in-process simulation,
// and a board in memory registered from here (what a new board family needs: one ServoBoard and
// one registration), each built by the controller factory.
#include "core/Angles.h"
#include "servo/ControllerFactory.h"
#include "servo/ssc32/PtyServoSimulator.h"
#include "servo/ssc32/SimulatedServoController.h"
#include "servo/ssc32/Ssc32Controller.h"
#include "servo/ssc32/Ssc32Protocol.h"
#include "tests/support/FakeBoard.h"
#include "tests/support/ServoRig.h"

#include <QtTest>

#include <memory>
#include <random>

using namespace sorter;
using sorter::testing::PtySim;
using sorter::testing::Rig;

namespace {

ServoPulses pulses(int base, int shoulder, int elbow, int wrist, int gripper) {
    return ServoPulses{base, shoulder, elbow, wrist, gripper};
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

  private:
    std::unique_ptr<PtySim> pty_;
    std::unique_ptr<Rig> rig_;
    SimulatedServoController* simCtl_ = nullptr;
    std::shared_ptr<sorter::testing::FakeBoardState> fake_;
    // Builds the controller under test through the factory: "ssc32" on a pty, "simulated", or
    // "fake"; connected and enabled.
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
}

bool TestServoController::makeRig(const QString& kind) {
    ControllerSpec spec;
    spec.kind = kind;
    spec.map = ServoMap::defaults(ArmModel::paper());
    spec.seed = 7;
    if (kind == QLatin1String("ssc32")) {
        pty_ = std::make_unique<PtySim>(7, spec.map);
        if (!pty_->ok)
            return false;
        spec.port = QString::fromStdString(pty_->sim.devicePath());
    } else if (kind == QLatin1String("fake")) {
        fake_ = std::make_shared<sorter::testing::FakeBoardState>();
        sorter::testing::registerFakeBoard(fake_);
    }
    Result<std::unique_ptr<ServoController>> made = makeController(spec);
    if (!made)
        return false;
    ServoController* ctl = made.value().release();
    simCtl_ = qobject_cast<SimulatedServoController*>(ctl);
    rig_ = std::make_unique<Rig>(ctl);
    rig_->connectController();
    if (!rig_->waitState(ServoState::Connected, 2000))
        return false;
    rig_->enable();
    if (!rig_->waitState(ServoState::Enabled, 2000))
        return false;
    // Enabling sends a hold (a group move without T); let it reach the simulator's log.
    return !pty_ || pty_->waitLogged([](const std::string& c) {
        return !c.empty() && c[0] == '#' && c.find('T') == std::string::npos;
    });
}

ServoPulses TestServoController::generated() const {
    return pty_ ? pty_->sim.pulses() : fake_ ? fake_->pulses() : simCtl_->generatedPulses();
}

static bool isHold(const std::string& c) {
    return !c.empty() && c[0] == '#' && c.find('T') == std::string::npos;
}

void TestServoController::moveArrivesWithTheRightBytesAndTiming_data() {
    QTest::addColumn<QString>("kind");
    QTest::newRow("ssc32 over a pty") << QStringLiteral("ssc32");
    QTest::newRow("in-process simulation") << QStringLiteral("simulated");
    QTest::newRow("a board in memory") << QStringLiteral("fake");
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
    for (int i = 0; i < kServoCount; ++i) // QP reports pulse / 10
        QVERIFY(std::abs(r->readback[std::size_t(i)] - target[std::size_t(i)]) <= 5);
    if (pty_) {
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
    if (fake_) { // the board got one timed group move, after the enable's hold
        const std::vector<GroupMove> got = fake_->received();
        QCOMPARE(got.size(), std::size_t(2));
        QVERIFY(!got.front().durationMs);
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

void TestServoController::eStopStopsAMoveInFlightAndNeedsEnable_data() {
    moveArrivesWithTheRightBytesAndTiming_data();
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
    QVERIFY(rig_->ctl->lastMessage().contains(QLatin1String("Enable")));
    if (pty_) // the hold after the <esc> has reached the simulator
        QVERIFY(pty_->waitLogged([](const std::string& c) {
            return isHold(c) && c.find("P2300") == std::string::npos;
        }));
    // Motion stopped: the outputs hold, short of the target.
    const ServoPulses held = generated();
    QTest::qWait(200);
    QCOMPARE(generated(), held);
    QVERIFY(held[0] < 2250 && held[0] > 1500);
    if (pty_) {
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
    moveArrivesWithTheRightBytesAndTiming_data();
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
    moveArrivesWithTheRightBytesAndTiming_data();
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
    sorter::testing::addFaultRows();
}

void TestServoController::eachFaultEndsFaultedAndReconnectWorks() {
    QFETCH(int, fault);
    QFETCH(QString, expected);
    QVERIFY(makeRig(QStringLiteral("ssc32")));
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
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("Reconnect")),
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
                 r->error.contains(QLatin1String("Reconnect")),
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
    QVERIFY2(rig_->ctl->lastMessage().contains(QLatin1String("Reconnect")),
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
}

QTEST_GUILESS_MAIN(TestServoController)
#include "tst_servocontroller.moc"
