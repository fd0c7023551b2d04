// What the servo controller tests share: the simulated board on a pty served from a thread of
// the test, and a controller in its own worker thread driven only through queued calls.
#pragma once

#include "core/ArmModel.h"
#include "servo/PtyServoSimulator.h"
#include "servo/ServoController.h"
#include "tests/support/TestTime.h"

#include <QElapsedTimer>
#include <QMutex>
#include <QMutexLocker>
#include <QThread>
#include <QtTest>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace sorter::testing {

// The simulated board on a pty, served from a thread of this process so that the test can see
// what arrived on the wire and switch faults.
struct PtySim {
    PtyServoSimulator sim;
    std::thread thread;
    bool ok = false;

    explicit PtySim(std::uint64_t seed, const ServoMap& map = ServoMap::defaults(ArmModel::paper()),
                    const SimVariant& variant = {})
        : sim(seed, SimFault::None, map, variant) {
        start();
    }
    // Another board family's simulated device.
    PtySim(std::unique_ptr<SimulatedDevice> device, std::uint64_t seed)
        : sim(std::move(device), seed, SimFault::None) {
        start();
    }
    void start() {
        ok = sim.open();
        if (ok)
            thread = std::thread([this] { sim.serve(); });
    }
    ~PtySim() {
        sim.stop();
        if (thread.joinable())
            thread.join();
    }
    // Waits until the simulator has logged a command that satisfies `done`.
    bool waitLogged(const std::function<bool(const std::string&)>& done, int timeoutMs = 2000) {
        QElapsedTimer t;
        t.start();
        while (t.elapsed() < scaledMs(timeoutMs)) {
            for (const auto& r : sim.received())
                if (done(r.command))
                    return true;
            QTest::qWait(2);
        }
        return false;
    }
    std::vector<std::string> commands() const {
        std::vector<std::string> out;
        for (const auto& r : sim.received())
            out.push_back(r.command);
        return out;
    }
};

// A controller moved to its own thread, driven only through queued calls, as the application
// drives it.
struct Rig {
    QThread thread;
    ServoController* ctl = nullptr;
    // Results arrive in the worker's thread, possibly before the caller starts waiting.
    QMutex mutex;
    std::map<quint64, MoveResult> results;
    quint64 lastId = 0;
    // Marked segments passed: (move, segment, ms since that move was asked for).
    struct Reached {
        quint64 id = 0;
        int index = 0;
        double atMs = 0;
    };
    std::vector<Reached> reached;
    QElapsedTimer sinceMove;

    explicit Rig(ServoController* c) : ctl(c) {
        registerServoMetaTypes();
        sinceMove.start();
        QObject::connect(
            c, &ServoController::moveFinished, c,
            [this](const MoveResult& r) {
                QMutexLocker lock(&mutex);
                results[r.id] = r;
            },
            Qt::DirectConnection);
        QObject::connect(
            c, &ServoController::segmentReached, c,
            [this](quint64 id, int index) {
                QMutexLocker lock(&mutex);
                reached.push_back({id, index, double(sinceMove.nsecsElapsed()) / 1e6});
            },
            Qt::DirectConnection);
        c->moveToThread(&thread);
        QObject::connect(&thread, &QThread::finished, c, &QObject::deleteLater);
        thread.start();
    }
    ~Rig() {
        // Stop any move first: the worker may be inside one, and a QThread must not be destroyed
        // while it runs.
        ctl->emergencyStop();
        QMetaObject::invokeMethod(ctl, &ServoController::disconnectController,
                                  Qt::BlockingQueuedConnection);
        thread.quit();
        thread.wait();
    }
    void connectController() {
        QMetaObject::invokeMethod(ctl, &ServoController::connectController, Qt::QueuedConnection);
    }
    void disconnectController() {
        QMetaObject::invokeMethod(ctl, &ServoController::disconnectController,
                                  Qt::QueuedConnection);
    }
    void enable() {
        QMetaObject::invokeMethod(ctl, &ServoController::enable, Qt::QueuedConnection);
    }
    void move(quint64 id, const QList<ServoSegment>& segments) {
        lastId = id;
        {
            QMutexLocker lock(&mutex);
            sinceMove.restart();
        }
        QMetaObject::invokeMethod(
            ctl, [c = ctl, id, segments] { c->move(id, segments); }, Qt::QueuedConnection);
    }
    // Waits for the result of the last move() and returns it.
    std::optional<MoveResult> waitMove(int timeoutMs) {
        QElapsedTimer t;
        t.start();
        while (true) {
            {
                QMutexLocker lock(&mutex);
                if (const auto it = results.find(lastId); it != results.end())
                    return it->second;
            }
            if (t.elapsed() >= scaledMs(timeoutMs))
                return std::nullopt;
            QTest::qWait(2);
        }
    }
    bool waitState(ServoState s, int timeoutMs) {
        QElapsedTimer t;
        t.start();
        while (ctl->state() != s && t.elapsed() < scaledMs(timeoutMs))
            QTest::qWait(5);
        return ctl->state() == s;
    }
};

// The faults the simulated board injects, with a word the driver's message must contain: the
// rows (columns "fault", "expected") of a data-driven test.
inline void addFaultRows() {
    QTest::addColumn<int>("fault");
    QTest::addColumn<QString>("expected");
    QTest::newRow("no answer") << int(SimFault::Drop) << "no answer";
    QTest::newRow("late answer") << int(SimFault::Delay) << "no answer";
    QTest::newRow("garbage") << int(SimFault::Garbage) << "garbage";
    QTest::newRow("stalled write") << int(SimFault::Stall) << "stopped taking bytes";
}

} // namespace sorter::testing
