// The real `sorter` binary starting on what it finds by itself: settings and data folders of its
// own (XDG_CONFIG_HOME, XDG_DATA_HOME), holding files that no longer load. It must start on
// defaults, say why in its log and show a warning; files given on the command line that do not
// load end the start with the reason, never with an abort.
#include "tests/support/TestTime.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/stat.h>

using sorter::testing::scaledMs;

namespace {

struct Start {
    int exitCode = -1;
    bool crashed = false;
    QByteArray err;
    QByteArray log; // the app's log file
};

Start startSorter(const QTemporaryDir& home, const QStringList& args) {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), home.filePath(QStringLiteral("config")));
    env.insert(QStringLiteral("XDG_DATA_HOME"), home.filePath(QStringLiteral("data")));
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    p.setProcessEnvironment(env);
    p.start(QStringLiteral(SORTER_APP), args);
    Start s;
    if (!p.waitForFinished(scaledMs(60000))) {
        p.kill();
        p.waitForFinished();
        return s;
    }
    s.crashed = p.exitStatus() != QProcess::NormalExit;
    s.exitCode = p.exitCode();
    s.err = p.readAllStandardError();
    QFile log(home.filePath(QStringLiteral("data/Sorter/Sorter/sorter.log")));
    if (log.open(QIODevice::ReadOnly))
        s.log = log.readAll();
    return s;
}

bool writeFile(const QString& path, const QByteArray& bytes) {
    QDir().mkpath(QFileInfo(path).absolutePath());
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

QByteArray shipped(const char* relative) {
    QFile f(QStringLiteral(SORTER_RESOURCES "/") + QLatin1String(relative));
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

} // namespace

class TestAppStart : public QObject {
    Q_OBJECT
  private slots:
    void startsOnDefaultsWhenRememberedFilesAreBroken();
    void refusesBrokenFilesGivenOnTheCommandLine_data();
    void refusesBrokenFilesGivenOnTheCommandLine();
    void aQuitWhileSortingStopsTheArmAndExitsZero();
};

void TestAppStart::startsOnDefaultsWhenRememberedFilesAreBroken() {
    QTemporaryDir home;
    QVERIFY(home.isValid());
    // A user profile whose grade table is a directory: this aborted every start (issue 14).
    QByteArray profile = shipped("profiles/tomato.yaml");
    QVERIFY(profile.contains("grade_table:"));
    const int at = int(profile.indexOf("grade_table:"));
    profile = profile.left(at) + "grade_table: .\n" + profile.mid(profile.indexOf('\n', at) + 1);
    QVERIFY(
        writeFile(home.filePath(QStringLiteral("data/Sorter/Sorter/profiles/mine.yaml")), profile));
    // The cell file used last, cut short; the calibration used last, now a directory.
    const QByteArray cell = shipped("cell/default.yaml");
    QVERIFY(cell.size() > 200);
    const QString cellPath = home.filePath(QStringLiteral("cell.yaml"));
    QVERIFY(writeFile(cellPath, cell.left(cell.size() / 2)));
    const QString calibration = home.filePath(QStringLiteral("calibration.yaml"));
    QVERIFY(QDir().mkpath(calibration));
    QVERIFY(writeFile(home.filePath(QStringLiteral("config/Sorter/Sorter.conf")),
                      "[cell]\npath=" + cellPath.toUtf8() + "\n[calibration]\npath=" +
                          calibration.toUtf8() + "\n[profile]\nname=mine\n"));

    const Start s = startSorter(home, {"--quit-after", "1500"});
    QVERIFY2(!s.crashed, s.err.constData());
    QVERIFY2(s.exitCode == 0, s.err.constData());
    const QString log = QString::fromUtf8(s.log);
    QVERIFY2(log.contains(QLatin1String("profile left out")) &&
                 log.contains(QLatin1String("mine.yaml")),
             qPrintable(log));
    QVERIFY2(log.contains(QLatin1String("the cell file used last cannot be used")) &&
                 log.contains(QLatin1String("built-in cell")),
             qPrintable(log));
    QVERIFY2(log.contains(QLatin1String("the calibration used last")) &&
                 log.contains(QLatin1String("is a directory")),
             qPrintable(log));
    QVERIFY2(log.contains(QLatin1String("the profile 'mine' used last is not among")),
             qPrintable(log));
    // The broken cell is not forgotten: the next start says so again, until it is fixed.
    const Start again = startSorter(home, {"--quit-after", "500"});
    QCOMPARE(again.exitCode, 0);
    QVERIFY(QString::fromUtf8(again.log).count(QLatin1String("the cell file used last")) >= 2);
    // Fixed, it is used and nothing is said.
    QVERIFY(writeFile(cellPath, cell));
    QVERIFY(QFile::remove(home.filePath(QStringLiteral("data/Sorter/Sorter/sorter.log"))));
    const Start fixed = startSorter(home, {"--quit-after", "500"});
    QCOMPARE(fixed.exitCode, 0);
    QVERIFY(!fixed.log.isEmpty());
    QVERIFY2(!fixed.log.contains("the cell file used last"), fixed.log.constData());
}

void TestAppStart::refusesBrokenFilesGivenOnTheCommandLine_data() {
    QTest::addColumn<QString>("option");
    QTest::addColumn<QString>("kind"); // "dir", "fifo", "truncated"
    QTest::newRow("--cell directory") << "--cell"
                                      << "dir";
    QTest::newRow("--grade-table directory") << "--grade-table"
                                             << "dir";
    QTest::newRow("--cell fifo") << "--cell"
                                 << "fifo";
    QTest::newRow("--grade-table truncated") << "--grade-table"
                                             << "truncated";
}

void TestAppStart::refusesBrokenFilesGivenOnTheCommandLine() {
    QFETCH(QString, option);
    QFETCH(QString, kind);
    QTemporaryDir home;
    QString path = home.filePath(QStringLiteral("given"));
    if (kind == QLatin1String("dir")) {
        QVERIFY(QDir().mkpath(path));
    } else if (kind == QLatin1String("fifo")) {
        QCOMPARE(::mkfifo(path.toLocal8Bit().constData(), 0600), 0);
    } else {
        const QByteArray table = shipped("grades/three-class.yaml");
        QVERIFY(table.size() > 40);
        QVERIFY(writeFile(path, table.left(table.size() - 30)));
    }
    const Start s = startSorter(home, {option, path, "--quit-after", "500"});
    QVERIFY2(!s.crashed, s.err.constData()); // an uncaught exception aborts: exit code 134
    QCOMPARE(s.exitCode, 1);
    QVERIFY2(s.err.contains(path.toUtf8()), s.err.constData());
}

void TestAppStart::aQuitWhileSortingStopsTheArmAndExitsZero() {
    // The real program, sorting its simulation (it starts by itself), told to quit: the arm is
    // stopped where it is, the window closes once the loop is at rest, the exit code is 0.
    QTemporaryDir home;
    QVERIFY(home.isValid());
    const Start s = startSorter(home, {"--no-settings", "--no-records", "--quit-after", "2500"});
    QVERIFY2(!s.crashed, s.err.constData());
    QVERIFY2(s.exitCode == 0, s.err.constData());
    const QString log = QString::fromUtf8(s.log);
    QVERIFY2(log.contains(QLatin1String("target:")), qPrintable(log)); // it was sorting
    QVERIFY2(log.contains(QLatin1String("--quit-after 2500: the arm is stopped first")),
             qPrintable(log));
    QVERIFY2(log.contains(QLatin1String("window closed (e-stopped)")), qPrintable(log));
}

QTEST_GUILESS_MAIN(TestAppStart)
#include "tst_appstart.moc"
