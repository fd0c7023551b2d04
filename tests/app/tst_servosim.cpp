// The simulated controller as a serial device: sorter-cli servo-sim on a real pseudo-terminal,
// spoken to through QSerialPort exactly as a real SSC-32 on /dev/ttyUSB0 would be.
#include "core/Angles.h"
#include "core/motion/PickPlace.h"
#include "core/motion/ServoMap.h"
#include "servo/ssc32/Ssc32Protocol.h"

#include "tests/support/CliRun.h"
#include "tests/support/ServoSimProcess.h"
#include "tests/support/TestTime.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <QFile>
#include <QProcess>
#include <QSerialPort>
#include <QTemporaryDir>
#include <QTemporaryFile>
#include <QtTest>

#include <memory>

using namespace sorter;

using sorter::testing::scaledMs;

namespace {

// servo-sim from the sorter-cli under test.
struct Sim : sorter::testing::ServoSimProcess {
    explicit Sim(const QStringList& args) : ServoSimProcess(QStringLiteral(SORTER_CLI), args) {}
};

bool openPort(QSerialPort& port, const QString& device) {
    port.setPortName(device);
    port.setBaudRate(115200);
    return port.open(QIODevice::ReadWrite);
}

QByteArray ask(QSerialPort& port, const QByteArray& bytes, int expect, int timeoutMs = 1000) {
    if (!bytes.isEmpty()) {
        port.write(bytes);
        port.waitForBytesWritten(500);
    }
    QByteArray got;
    QElapsedTimer t;
    t.start();
    // Whatever arrived while writing is already buffered: read it before waiting for more.
    while (true) {
        got += port.readAll();
        if (got.size() >= expect || t.elapsed() >= timeoutMs)
            break;
        port.waitForReadyRead(20);
    }
    return got;
}

using Run = sorter::testing::CliRun;

Run cli(const QStringList& args) {
    return sorter::testing::runCli(QStringLiteral(SORTER_CLI), args);
}

ServoPulses pulsesOf(const QJsonValue& v) {
    ServoPulses p{};
    const QJsonArray a = v.toArray();
    for (int i = 0; i < kServoCount && i < a.size(); ++i)
        p[std::size_t(i)] = a[i].toInt();
    return p;
}

} // namespace

class TestServoSim : public QObject {
    Q_OBJECT
  private slots:
    void answersOverARealSerialPort();
    void faultsShowOnTheWire();
    void cliMoveReportsPulsesTimingAndReadback_data();
    void cliMoveReportsPulsesTimingAndReadback();
    void cliPickRunsTheWholeCycle();
    void cliReportsBadTargetsAndPorts();
    void cliMovesAnLscBoardAndNamesASilentOne();
    void runSimReportsThePapersTable();
};

void TestServoSim::runSimReportsThePapersTable() {
    const Run r = cli({"run-sim", "--fruits", "12", "--seed", "3", "--json"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonObject perClass = r.json[QLatin1String("per_class")].toObject();
    int tests = 0;
    for (const char* c : {"small", "medium", "large"}) {
        const QJsonObject k = perClass[QLatin1String(c)].toObject();
        for (const char* key : {"tests", "positioned", "grasped", "sorted"})
            QVERIFY2(k.contains(QLatin1String(key)), key);
        QCOMPARE(k[QLatin1String("tests")].toInt(), 4); // batches hold the classes evenly
        QVERIFY(k[QLatin1String("sorted")].toInt() <= k[QLatin1String("grasped")].toInt());
        tests += k[QLatin1String("tests")].toInt();
    }
    QCOMPARE(tests, 12);
    const QJsonObject rates = r.json[QLatin1String("rates")].toObject();
    for (const char* key : {"positioning", "grasping", "sorting", "classification"}) {
        const double v = rates[QLatin1String(key)].toDouble(-1);
        QVERIFY2(v >= 0 && v <= 1, key);
    }
    const QJsonObject cycle = r.json[QLatin1String("cycle_time_s")].toObject();
    QVERIFY(cycle[QLatin1String("mean")].toDouble() > 0.5);
    QVERIFY(cycle[QLatin1String("p95")].toDouble() >=
            cycle[QLatin1String("mean")].toDouble() * 0.5);
    QVERIFY(r.json[QLatin1String("fruit_per_minute")].toDouble() > 0);
    // The same seed, the same run.
    const Run again = cli({"run-sim", "--fruits", "12", "--seed", "3", "--json"});
    QCOMPARE(again.json[QLatin1String("per_class")], r.json[QLatin1String("per_class")]);
    // Cycle times include the real time of detection and planning: close, not equal.
    QVERIFY(
        std::abs(
            again.json[QLatin1String("cycle_time_s")].toObject()[QLatin1String("mean")].toDouble() -
            cycle[QLatin1String("mean")].toDouble()) < 0.1);
    // In another cell: faster servos make shorter cycles; a broken cell file is refused.
    QFile shipped(QStringLiteral(SORTER_RESOURCES "/cell/default.yaml"));
    QVERIFY(shipped.open(QIODevice::ReadOnly));
    QByteArray fast = shipped.readAll();
    fast.replace("max_speed_deg_per_s: 180.", "max_speed_deg_per_s: 360.");
    QTemporaryDir dir;
    QFile cellFile(dir.filePath(QStringLiteral("fast.yaml")));
    QVERIFY(cellFile.open(QIODevice::WriteOnly));
    cellFile.write(fast);
    cellFile.close();
    const Run quick =
        cli({"run-sim", "--fruits", "12", "--seed", "3", "--cell", cellFile.fileName(), "--json"});
    QVERIFY2(quick.exitCode == 0, quick.err.constData());
    QVERIFY(quick.json[QLatin1String("cycle_time_s")].toObject()[QLatin1String("mean")].toDouble() <
            cycle[QLatin1String("mean")].toDouble() - 0.2);
    const Run broken = cli({"run-sim", "--fruits", "3", "--cell", "/nonexistent.yaml", "--json"});
    QCOMPARE(broken.exitCode, 1);
    QVERIFY(broken.json[QLatin1String("error")].toString().contains(QLatin1String("nonexistent")));
    // Seven size codes into the three bins: per_class counts by bin. Bin 2 takes 47 - 67 mm
    // (codes 5 and 4), so the medium fruit (50 - 59 mm) and most large ones (61 - 68 mm) go there.
    const QString codes = QStringLiteral(SORTER_RESOURCES "/grades/tomato-size-codes.yaml");
    const Run coded =
        cli({"run-sim", "--fruits", "12", "--seed", "3", "--grade-table", codes, "--json"});
    QVERIFY2(coded.exitCode == 0, coded.err.constData());
    QCOMPARE(coded.json[QLatin1String("grade_table")].toString(),
             QStringLiteral("tomato-size-codes"));
    QCOMPARE(r.json[QLatin1String("grade_table")].toString(), QStringLiteral("three-class"));
    const QJsonObject byBin = coded.json[QLatin1String("per_class")].toObject();
    auto binTests = [&](const char* c) {
        return byBin[QLatin1String(c)].toObject()[QLatin1String("tests")].toInt();
    };
    QCOMPARE(binTests("small") + binTests("medium") + binTests("large"), 12);
    QCOMPARE(coded.json[QLatin1String("out_of_grade")].toInt(), 0); // codes cover 35 mm and up
    QCOMPARE(coded.json[QLatin1String("bins")].toObject()[QLatin1String("small")].toArray(),
             (QJsonArray{"code 7", "code 6"}));
    QCOMPARE(r.json[QLatin1String("bins")].toObject()[QLatin1String("large")].toArray(),
             (QJsonArray{"large"}));
    QVERIFY(binTests("medium") > 4);
    QVERIFY(binTests("large") < 4);
    // (No sorting rate is asserted here: codes 5 | 4 and 4 | 3 cut through the simulated sizes,
    // so fruit within the measurement's 0.3 mm rms of a bound can land in the neighbour's bin.
    // tst_cell checks that every grade goes to its bin.)
    QTemporaryFile noBins(dir.filePath(QStringLiteral("XXXXXX.yaml")));
    QVERIFY(noBins.open());
    noBins.write("name: t\ngrades:\n");
    for (int i = 0; i < 4; ++i)
        noBins.write(QByteArray("  - { name: g") + QByteArray::number(i) +
                     ", min_mm: " + QByteArray::number(40 + 5 * i) +
                     ", max_mm: " + QByteArray::number(45 + 5 * i) + ", color: [ 1, 2, 3 ] }\n");
    noBins.close();
    const Run unbinned =
        cli({"run-sim", "--fruits", "3", "--grade-table", noBins.fileName(), "--json"});
    QCOMPARE(unbinned.exitCode, 1);
    QVERIFY2(unbinned.json[QLatin1String("error")].toString().contains(
                 QLatin1String("missing key 'bin'")),
             qPrintable(unbinned.json[QLatin1String("error")].toString()));
    QCOMPARE(cli({"run-sim", "--fruits", "0"}).exitCode, 2);
    QCOMPARE(cli({"run-sim", "--fruit", "banana"}).exitCode, 2);
}

void TestServoSim::cliMoveReportsPulsesTimingAndReadback_data() {
    QTest::addColumn<bool>("overPty");
    QTest::newRow("servo-sim on a pty") << true;
    QTest::newRow("in-process simulation") << false;
}

void TestServoSim::cliMoveReportsPulsesTimingAndReadback() {
    QFETCH(bool, overPty);
    std::unique_ptr<Sim> sim;
    QString port = QStringLiteral("sim");
    if (overPty) {
        sim = std::make_unique<Sim>(QStringList{"--seed", "4"});
        QVERIFY(!sim->device.isEmpty());
        port = sim->device;
    }
    const Run r = cli({"move", "--port", port, "--joints", "20", "-30", "40", "-10", "--gripper",
                       "closed", "--json"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const ServoMap map = ServoMap::defaults(ArmModel::paper());
    ServoAngles want;
    want.jointsRad = JointVector(degToRad(20), degToRad(-30), degToRad(40), degToRad(-10));
    want.gripperDeg = PickPlaceConfig().gripperClosedDeg;
    const auto expected = anglesToPulses(map, want);
    QVERIFY(expected);
    QCOMPARE(pulsesOf(r.json[QLatin1String("pulses_us")]), expected.value());
    const ServoPulses rb = pulsesOf(r.json[QLatin1String("readback_us")]);
    for (int i = 0; i < kServoCount; ++i) // QP reports the pulse / 10
        QVERIFY(std::abs(rb[std::size_t(i)] - expected.value()[std::size_t(i)]) <= 5);
    // From the centred start (all 1500 us) the elbow's 40 deg at 180 deg/s take 222 ms; the
    // gripper's 70 deg at 300 deg/s take longer still: 233.3 ms, rounded up.
    const ServoMap m = ServoMap::defaults(ArmModel::paper());
    QCOMPARE(m.servos[kGripperServo].maxSpeedDegPerS, 300.0);
    QCOMPARE(m.servos[2].maxSpeedDegPerS, 180.0);
    QCOMPARE(r.json[QLatin1String("duration_ms")].toInt(), 234);
    QVERIFY(r.json[QLatin1String("elapsed_ms")].toDouble() >= 230);
}

void TestServoSim::cliPickRunsTheWholeCycle() {
    Sim sim({"--seed", "6"});
    QVERIFY(!sim.device.isEmpty());
    const Run r = cli(
        {"pick", "--port", sim.device, "--at", "160", "40", "20", "--grade", "large", "--json"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonArray steps = r.json[QLatin1String("steps")].toArray();
    const QStringList names{"approach",        "descend", "close gripper", "lift",
                            "move to the bin", "release", "return to wait"};
    QCOMPARE(steps.size(), names.size());
    double sum = 0;
    for (int k = 0; k < steps.size(); ++k) {
        const QJsonObject st = steps[k].toObject();
        QCOMPARE(st[QLatin1String("name")].toString(), names[k]);
        QVERIFY(st[QLatin1String("ok")].toBool());
        sum += st[QLatin1String("elapsed_ms")].toDouble();
    }
    QVERIFY(std::abs(r.json[QLatin1String("cycle_time_ms")].toDouble() - sum) < 1.0);
    QVERIFY(r.json[QLatin1String("cycle_time_ms")].toDouble() >=
            r.json[QLatin1String("planned_cycle_time_ms")].toDouble() - 1);
    // The gripper closes on the fruit and opens over the large bin.
    const ServoPulses closed = pulsesOf(steps[2].toObject()[QLatin1String("pulses_us")]);
    const ServoPulses released = pulsesOf(steps[5].toObject()[QLatin1String("pulses_us")]);
    QVERIFY(closed[kGripperServo] > released[kGripperServo]);
    // Blended: three moves on the board (approach and descend; close to release; back to the
    // waiting pose). A step the arm runs on from has no read-back: the board was not asked.
    QVERIFY(r.json[QLatin1String("blended")].toBool());
    const QJsonArray moves = r.json[QLatin1String("moves")].toArray();
    QCOMPARE(moves.size(), 3);
    QCOMPARE(moves[0].toObject()[QLatin1String("steps")].toArray().size(), 2);
    QCOMPARE(moves[1].toObject()[QLatin1String("steps")].toArray().size(), 4);
    for (int k = 0; k < steps.size(); ++k) {
        const QJsonObject st = steps[k].toObject();
        const bool joined = k == 0 || (k >= 2 && k <= 4);
        QCOMPARE(st[QLatin1String("joined")].toBool(), joined);
        QCOMPARE(st[QLatin1String("readback_us")].isNull(), joined);
    }
    // Without blending: a move a step, each read back, and the gripper opening at the bin only:
    // the same cycle takes longer on the plan (by the opening it overlapped: the 60 ms lead).
    const Run plain = cli({"pick", "--port", sim.device, "--at", "160", "40", "20", "--grade",
                           "large", "--no-blend", "--json"});
    QVERIFY2(plain.exitCode == 0, plain.err.constData());
    QVERIFY(!plain.json[QLatin1String("blended")].toBool());
    QCOMPARE(plain.json[QLatin1String("moves")].toArray().size(), names.size());
    const double longer = plain.json[QLatin1String("planned_cycle_time_ms")].toDouble() -
                          r.json[QLatin1String("planned_cycle_time_ms")].toDouble();
    QVERIFY2(longer > 0 && longer <= PickPlaceConfig().releaseLeadS * 1000 + 1,
             qPrintable(QString::number(longer)));
}

void TestServoSim::cliReportsBadTargetsAndPorts() {
    Run r = cli({"move", "--port", "sim", "--joints", "0", "0", "0", "120", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json[QLatin1String("error")].toString().contains(QLatin1String("wrist")));
    r = cli({"move", "--port", "/dev/ttyNOPE", "--joints", "0", "0", "0", "0", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json[QLatin1String("error")].toString().contains(QLatin1String("/dev/ttyNOPE")));
    r = cli({"pick", "--port", "sim", "--at", "600", "0", "20", "--grade", "small", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json[QLatin1String("error")].toString().contains(QLatin1String("out of reach")));
    r = cli({"pick", "--port", "sim", "--at", "160", "0", "20", "--grade", "huge"});
    QCOMPARE(r.exitCode, 2);
    r = cli({"move", "--port", "sim", "--joints", "0", "0", "0"});
    QCOMPARE(r.exitCode, 2);
    r = cli({"move", "--joints", "0", "0", "0", "0"});
    QCOMPARE(r.exitCode, 2);
}

void TestServoSim::cliMovesAnLscBoardAndNamesASilentOne() {
    Sim sim({"--board", "lsc", "--seed", "4"});
    QVERIFY(!sim.device.isEmpty());
    const Run r = cli({"move", "--board", "lsc", "--port", sim.device, "--joints", "10", "20",
                       "-30", "15", "--json"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QCOMPARE(r.json[QLatin1String("board")].toString(), QStringLiteral("lsc"));
    QVERIFY(r.json[QLatin1String("controller")].toString().contains(QLatin1String("LSC board")));
    ServoAngles want;
    want.jointsRad = JointVector(degToRad(10), degToRad(20), degToRad(-30), degToRad(15));
    want.gripperDeg = PickPlaceConfig().gripperOpenDeg; // a board fresh from power-up: open
    const auto expected = anglesToPulses(ServoMap::defaults(ArmModel::paper()), want);
    QVERIFY(expected);
    QCOMPARE(pulsesOf(r.json[QLatin1String("pulses_us")]), expected.value());
    // The positions read back (the board answers 0x15 in us) within the driver's own read-back
    // tolerance for the LSC boards, 2 us: the move counts as done when every servo is that near,
    // and on a loaded machine the simulated board may still be one of its ticks short then (seen
    // once in a fresh-clone CI run).
    const ServoPulses back = pulsesOf(r.json[QLatin1String("readback_us")]);
    for (std::size_t i = 0; i < back.size(); ++i)
        QVERIFY2(std::abs(back[i] - expected.value()[i]) <= 2,
                 qPrintable(QStringLiteral("servo %1: %2 us read back, %3 us commanded")
                                .arg(i)
                                .arg(back[i])
                                .arg(expected.value()[i])));
    const int planned = r.json[QLatin1String("duration_ms")].toInt();
    QVERIFY(planned > 100);
    QVERIFY2(r.json[QLatin1String("elapsed_ms")].toDouble() >= planned - 1,
             qPrintable(QString::number(r.json[QLatin1String("elapsed_ms")].toDouble())));
    // A board that never answers: exit 1, and the message names the port.
    Sim silent({"--board", "lsc", "--fault", "drop"});
    QVERIFY(!silent.device.isEmpty());
    const Run s2 = cli({"move", "--board", "lsc", "--port", silent.device, "--joints", "0", "0",
                        "0", "0", "--json"});
    QCOMPARE(s2.exitCode, 1);
    const QString error = s2.json[QLatin1String("error")].toString();
    QVERIFY2(error.contains(silent.device) && error.contains(QLatin1String("no answer")),
             qPrintable(error));
    QCOMPARE(
        cli({"move", "--board", "xyz", "--port", "sim", "--joints", "0", "0", "0", "0"}).exitCode,
        2);
}

void TestServoSim::answersOverARealSerialPort() {
    Sim sim({"--seed", "3"});
    QVERIFY2(sim.device.startsWith(QLatin1String("/dev/pts/")), qPrintable(sim.device));
    QSerialPort port;
    QVERIFY2(openPort(port, sim.device), qPrintable(port.errorString()));
    QCOMPARE(ask(port, "VER\r", 15), QByteArray("SSC32-V2.50USB\r"));
    const std::string move =
        *ssc32::groupMove({{0, 2000, std::nullopt}, {1, 1000, std::nullopt}}, 300);
    port.write(QByteArray::fromStdString(move));
    QCOMPARE(ask(port, "Q\r", 1), QByteArray("+"));
    QTest::qWait(450);
    QCOMPARE(ask(port, "Q\r", 1), QByteArray("."));
    QCOMPARE(ask(port, "QP0\r", 1), QByteArray(1, char(200)));
    QCOMPARE(ask(port, "QP1\r", 1), QByteArray(1, char(100)));
}

void TestServoSim::faultsShowOnTheWire() {
    {
        Sim sim({"--fault", "drop"});
        QSerialPort port;
        QVERIFY(openPort(port, sim.device));
        QCOMPARE(ask(port, "VER\r", 1, 300), QByteArray()); // silence
    }
    {
        Sim sim({"--fault", "delay"});
        QSerialPort port;
        QVERIFY(openPort(port, sim.device));
        QCOMPARE(ask(port, "Q\r", 1, 300), QByteArray());  // not yet
        QCOMPARE(ask(port, "", 1, 1500), QByteArray(".")); // late
    }
    {
        Sim sim({"--fault", "garbage", "--seed", "5"});
        QSerialPort port;
        QVERIFY(openPort(port, sim.device));
        ssc32::ReplyParser parser;
        int failures = 0;
        for (int i = 0; i < 10; ++i) {
            parser.expect(ssc32::ReplyKind::Movement);
            std::size_t used = 0;
            parser.feed(ask(port, "Q\r", 1).toStdString(), used);
            failures += parser.failed();
        }
        QVERIFY(failures >= 8); // random bytes are rarely '.' or '+'
    }
    {
        Sim sim({"--fault", "hangup"});
        QSerialPort port;
        QVERIFY(openPort(port, sim.device));
        for (int i = 0; i < 3; ++i)
            ask(port, "Q\r", 1, 200);
        QVERIFY(sim.process.waitForFinished(2000)); // the device went away
        QCOMPARE(sim.process.exitCode(), 0);
    }
}

QTEST_GUILESS_MAIN(TestServoSim)
#include "tst_servosim.moc"
