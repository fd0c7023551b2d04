// The simulated controller as a serial device: sorter-cli servo-sim on a real pseudo-terminal,
// spoken to through QSerialPort exactly as a real SSC-32 on /dev/ttyUSB0 would be.
#include "core/servo/Ssc32Protocol.h"

#include <QProcess>
#include <QSerialPort>
#include <QtTest>

using namespace sorter;

namespace {

struct Sim {
    QProcess process;
    QString device;

    explicit Sim(const QStringList& args) {
        process.start(QStringLiteral(SORTER_CLI), QStringList{"servo-sim"} + args);
        if (process.waitForReadyRead(5000))
            device = QString::fromUtf8(process.readLine()).trimmed();
    }
    ~Sim() {
        process.terminate();
        if (!process.waitForFinished(3000))
            process.kill();
    }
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

} // namespace

class TestServoSim : public QObject {
    Q_OBJECT
  private slots:
    void answersOverARealSerialPort();
    void faultsShowOnTheWire();
};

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
