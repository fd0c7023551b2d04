// The SSC-32 driver on a busy machine: fault-free picks against `sorter-cli servo-sim` (a separate
// process on a real pseudo-terminal, as a board on /dev/ttyUSB0 would be) while busy threads,
// two per core, compete for the processor and its memory; then each injected fault, under the
// same load, still ends Faulted within the time it takes on an idle machine.
#include "core/Angles.h"
#include "core/motion/PickPlace.h"
#include "io/CellFile.h"
#include "servo/ssc32/Ssc32Controller.h"
#include "servo/ssc32/Ssc32Protocol.h"
#include "tests/support/ServoRig.h"
#include "tests/support/ServoSimProcess.h"

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <random>
#include <thread>
#include <vector>

using namespace sorter;
using sorter::testing::PtySim;
using sorter::testing::Rig;
using sorter::testing::scaledMs;
using sorter::testing::ServoSimProcess;

namespace {

// Two threads per core, each streaming over a buffer larger than the caches: the processor and
// the memory bus are both taken, as by detection at 12 MP beside the GUI.
class LoadGenerator {
  public:
    LoadGenerator() {
        const unsigned n = 2 * std::max(1u, std::thread::hardware_concurrency());
        for (unsigned i = 0; i < n; ++i)
            threads_.emplace_back([this, i] {
                std::vector<std::uint64_t> buffer(std::size_t(4) << 20, i); // 32 MB
                std::uint64_t x = i + 1;
                while (!stop_.load(std::memory_order_relaxed))
                    for (std::size_t k = 0; k < buffer.size(); k += 8) {
                        x = x * 6364136223846793005ull + buffer[k];
                        buffer[k] = x;
                    }
                sink_.fetch_add(x, std::memory_order_relaxed);
            });
    }
    ~LoadGenerator() {
        stop_ = true;
        for (auto& t : threads_)
            t.join();
    }
    std::size_t threads() const { return threads_.size(); }

  private:
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> sink_{0};
    std::vector<std::thread> threads_;
};

double quantile(std::vector<double> v, double q) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

} // namespace

class TestServoLoad : public QObject {
    Q_OBJECT
  private slots:
    void init() { qRegisterMetaType<Ssc32Settings>(); }
    void picksSucceedOnABusyMachine();
    void faultsEndFaultedInTimeOnABusyMachine_data();
    void faultsEndFaultedInTimeOnABusyMachine();
};

void TestServoLoad::picksSucceedOnABusyMachine() {
    // The shipped cell with servos four times as fast (720 deg/s, the gripper 1200 deg/s; fast
    // hobby servos do 0.08 s / 60 deg) and the gripper given 0.1 s instead of 0.25 s to close or
    // open: 120 picks take about 40 s instead of four minutes. A shorter move has as many exchanges
    // (Q polls, QP read-backs) and less time around them, so it asks more of the timeouts, not
    // less. The simulator is given the same cell.
    QFile shipped(QStringLiteral(SORTER_RESOURCES "/cell/default.yaml"));
    QVERIFY(shipped.open(QIODevice::ReadOnly));
    QByteArray text = shipped.readAll();
    QVERIFY(text.contains("max_speed_deg_per_s: 180.") &&
            text.contains("max_speed_deg_per_s: 300."));
    text.replace("max_speed_deg_per_s: 180.", "max_speed_deg_per_s: 720.");
    text.replace("max_speed_deg_per_s: 300.", "max_speed_deg_per_s: 1200.");
    QTemporaryDir dir;
    const QString cellPath = dir.filePath(QStringLiteral("fast.yaml"));
    {
        QFile f(cellPath);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(text);
    }
    const ArmModel arm = ArmModel::paper();
    Result<CellFile> cell = loadCellFile(cellPath.toStdString(), arm);
    QVERIFY2(cell, cell ? "" : cell.error().c_str());
    cell.value().pick.gripperTimeS = 0.1;

    // The simulated board stands for one with its own processor, which the host's load does not
    // slow: it runs at nice -5 where it may (root in CI), ahead of the busy threads. At the same
    // priority, a fresh-clone CI run once saw it answer Q after the driver's 250 ms (1 pick of
    // 120): the board's lateness, not the driver's.
    ServoSimProcess sim(QStringLiteral(SORTER_CLI), {"--seed", "11", "--cell", cellPath}, -5);
    QVERIFY2(!sim.device.isEmpty(), sim.process.readAllStandardError().constData());
    Ssc32Settings settings;
    settings.portName = sim.device;
    settings.map = cell->map;
    // As on an operator's laptop, where the process may not raise a thread's priority: the
    // margins alone must hold.
    settings.raisePriority = false;
    Rig rig(new Ssc32Controller(settings));

    const LoadGenerator load;
    qInfo("load: %zu busy threads on %u cores", load.threads(),
          std::thread::hardware_concurrency());
    QElapsedTimer clock;
    clock.start();
    rig.connectController();
    QVERIFY2(rig.waitState(ServoState::Connected, 3000), qPrintable(rig.ctl->lastMessage()));
    rig.enable();
    QVERIFY2(rig.waitState(ServoState::Enabled, 3000), qPrintable(rig.ctl->lastMessage()));

    // Fruit spread over the reachable table in front of the arm, in every bin.
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> reach(110, 230), bearing(-60, 60), height(15, 35);
    // Enabling holds every servo at its rest pulse; the first pick starts from there.
    const Result<ServoAngles> rest = pulsesToAngles(cell->map, settings.restPulses);
    QVERIFY(rest);
    ServoAngles current = rest.value();
    const int kPicks = 120; // 200 before: CI time (the exchanges per pick are what load tests)
    int picks = 0, unplannable = 0, moves = 0;
    QStringList failures;
    std::vector<double> lateMs; // elapsed - planned, per move
    quint64 id = 0;
    while (picks < kPicks && unplannable < 1000) {
        const double r = reach(rng), b = degToRad(bearing(rng));
        const Eigen::Vector3d fruit(r * std::cos(b), r * std::sin(b), height(rng));
        const int bin = int(rng() % 3);
        const Result<PickPlan> plan =
            planPickAndPlace(arm, cell->map, cell->pick, fruit, bin, current);
        if (!plan) {
            ++unplannable; // out of reach or of a servo's limits: not a pick
            continue;
        }
        ++picks;
        // As the loop sends a pick: its blended moves, steps back to back within each.
        for (const StepRun& run : plan->moves()) {
            const QList<ServoSegment> segments = segmentsOf(plan.value(), run);
            int plannedMs = 0;
            for (const ServoSegment& seg : segments)
                plannedMs += seg.durationMs;
            rig.move(++id, segments);
            ++moves;
            const auto result = rig.waitMove(plannedMs + 5000);
            if (!result || !result->ok) {
                failures << QStringLiteral("pick %1, %2: %3")
                                .arg(picks)
                                .arg(QString::fromStdString(plan->steps[run.first].name),
                                     result ? result->error : QStringLiteral("no result"));
                // Start afresh, as the operator would with Reconnect.
                rig.connectController();
                rig.waitState(ServoState::Connected, 3000);
                rig.enable();
                rig.waitState(ServoState::Enabled, 3000);
                break;
            }
            lateMs.push_back(result->elapsedMs - result->plannedMs);
        }
        current = plan->steps.back().waypoints.back();
    }
    qInfo("%d picks (%d moves) in %.1f s under load; %d positions out of reach; a move ends after "
          "its plan by median %.1f ms, p99 %.1f ms, max %.1f ms",
          picks, moves, clock.elapsed() / 1000.0, unplannable, quantile(lateMs, 0.5),
          quantile(lateMs, 0.99), quantile(lateMs, 1.0));
    QCOMPARE(picks, kPicks);
    QVERIFY2(failures.isEmpty(),
             qPrintable(QStringLiteral("%1 of %2 picks failed: ").arg(failures.size()).arg(picks) +
                        failures.mid(0, 5).join(QStringLiteral("; "))));
}

void TestServoLoad::faultsEndFaultedInTimeOnABusyMachine_data() {
    sorter::testing::addFaultRows();
}

void TestServoLoad::faultsEndFaultedInTimeOnABusyMachine() {
    QFETCH(int, fault);
    QFETCH(QString, expected);
    const ServoMap map = ServoMap::defaults(ArmModel::paper());
    PtySim pty(7, map);
    QVERIFY(pty.ok);
    Ssc32Settings settings;
    settings.portName = QString::fromStdString(pty.sim.devicePath());
    settings.map = map;
    settings.raisePriority = false;
    Rig rig(new Ssc32Controller(settings));
    const LoadGenerator load;
    rig.connectController();
    QVERIFY2(rig.waitState(ServoState::Connected, 3000), qPrintable(rig.ctl->lastMessage()));
    rig.enable();
    QVERIFY(rig.waitState(ServoState::Enabled, 3000));
    pty.sim.setFault(SimFault(fault));
    QElapsedTimer t;
    t.start();
    rig.move(1, {ServoSegment{ServoPulses{2100, 1500, 1500, 1500, 1500}, 1500}});
    const auto r = rig.waitMove(3000);
    QVERIFY(r);
    QVERIFY(!r->ok);
    QVERIFY2(r->error.contains(expected), qPrintable(r->error));
    QCOMPARE(rig.ctl->state(), ServoState::Faulted);
    // The bound of the idle machine's test (tst_servocontroller): the fault shows at the first
    // poll or write, then a 250 ms reply or write timeout, with slack. Not scaled: it is the
    // driver's promise.
    QVERIFY2(t.elapsed() < 2500, qPrintable(QString::number(t.elapsed())));
}

QTEST_GUILESS_MAIN(TestServoLoad)
#include "tst_servoload.moc"
