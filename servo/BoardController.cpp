// The life cycle and the moves, over any board: blocking exchanges inside the worker thread, in
// slices of a millisecond or two so that an e-stop from another thread is seen at once.
#include "servo/BoardController.h"

#include <QMetaObject>
#include <QStringList>
#include <QThread>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sorter {

BoardControllerSettings boardSettingsOf(const BoardLinkSettings& s) {
    BoardControllerSettings b;
    b.map = s.map;
    b.restPulses = s.restPulses;
    b.pollIntervalMs = s.pollIntervalMs;
    b.moveMarginMs = s.moveMarginMs;
    return b;
}

BoardController::BoardController(const BoardControllerSettings& settings,
                                 std::unique_ptr<ServoBoard> board, QObject* parent)
    : ServoController(parent), s_(settings), board_(std::move(board)) {
    board_->setInterruptFlag(&estop_);
}

BoardController::~BoardController() {
    board_->close();
}

void BoardController::replaceBoard(const BoardControllerSettings& settings,
                                   std::unique_ptr<ServoBoard> board, const QString& message) {
    board_->close();
    s_ = settings;
    board_ = std::move(board);
    board_->setInterruptFlag(&estop_);
    // The thread stays the same: what was done to it (its priority) still holds.
    moving_ = false;
    publishState(ServoState::Disconnected, message);
}

void BoardController::fault(const QString& message) {
    // A move may still run on the board: cancel and hold where it should be by now, if the line
    // still takes bytes. Best effort; the fault is what gets reported.
    if (moving_ && board_->isOpen())
        board_->abandon(holdAt(estimatePulses()).pulses); // servos out of range left alone
    moving_ = false;
    board_->close();
    publishState(ServoState::Faulted, message);
}

ServoPulses BoardController::estimatePulses() const {
    if (!moving_ || segMs_ <= 0)
        return segTo_;
    const double f = std::clamp(double(segClock_.nsecsElapsed()) / 1e6 / segMs_, 0.0, 1.0);
    ServoPulses p{};
    for (std::size_t i = 0; i < p.size(); ++i)
        p[i] = int(std::lround(segFrom_[i] + f * (segTo_[i] - segFrom_[i])));
    return p;
}

GroupMove BoardController::holdAt(const ServoPulses& p) const {
    GroupMove hold;
    for (std::size_t i = 0; i < p.size(); ++i)
        hold.pulses[i] = p[i] >= board_->minPulseUs() && p[i] <= board_->maxPulseUs() ? p[i] : 0;
    return hold;
}

QString BoardController::checkReadback(const ServoPulses& p) const {
    const int tolerance = board_->readbackToleranceUs();
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& c = s_.map.servos[std::size_t(i)];
        const int v = p[std::size_t(i)];
        if (v != 0 && (v < c.minPulseUs - tolerance || v > c.maxPulseUs + tolerance))
            return tr("servo %1 reads %2 us on %3, outside its limits [%4, %5] us: "
                      "check the servo map and the board, then press Connect")
                .arg(QString::fromStdString(c.name))
                .arg(v)
                .arg(board_->link())
                .arg(c.minPulseUs)
                .arg(c.maxPulseUs);
    }
    return {};
}

std::optional<ServoPulses> BoardController::readPulses(QString& error) {
    ServoPulses p{};
    if (board_->readPulses(p, error) != BoardIo::Ok)
        return std::nullopt;
    // What the board says it generates is checked before anything is commanded from it.
    if (const QString bad = checkReadback(p); !bad.isEmpty()) {
        error = bad;
        return std::nullopt;
    }
    return p;
}

void BoardController::connectController() {
    board_->close();
    moving_ = false;
    if (const std::string bad = s_.map.validate(); !bad.empty()) {
        publishState(ServoState::Faulted,
                     tr("the servo map is unusable: %1").arg(QString::fromStdString(bad)));
        return;
    }
    if (!prepared_) {
        prepared_ = true;
        threadNote_ = board_->prepareThread();
    }
    QString identity, error;
    if (board_->open(identity, error) != BoardIo::Ok) {
        fault(error);
        return;
    }
    const std::optional<ServoPulses> p = readPulses(error);
    if (!p) {
        fault(error);
        return;
    }
    segFrom_ = segTo_ = *p;
    publishPulses(*p);
    QString message =
        threadNote_.isEmpty() ? identity : QStringLiteral("%1 (%2)").arg(identity, threadNote_);
    QStringList silent;
    for (std::size_t i = 0; i < std::size_t(kServoCount); ++i)
        if ((*p)[i] == 0)
            silent << QString::fromStdString(s_.map.servos[i].name);
    if (!silent.isEmpty())
        message +=
            (silent.size() == 1
                 ? tr(". %1 generates no pulse yet: Enable moves it to the waiting pose at the "
                      "servos' own speed, one at a time; keep clear of the arm")
                 : tr(". %1 generate no pulse yet: Enable moves them to the waiting pose at the "
                      "servos' own speed, one at a time; keep clear of the arm"))
                .arg(silent.join(QStringLiteral(", ")));
    publishState(ServoState::Connected, message);
}

void BoardController::disconnectController() {
    board_->close();
    moving_ = false;
    publishState(ServoState::Disconnected, tr("disconnected from %1").arg(board_->link()));
}

void BoardController::enable() {
    if (refuseEnable())
        return;
    if (serviceEStop())
        return; // an e-stop pressed after this Enable wins
    QString error;
    const std::optional<ServoPulses> p = readPulses(error);
    if (!p) {
        fault(error);
        return;
    }
    // Hold what is generated (no jump). Servos that generate nothing are left out of the hold and
    // started one by one below.
    GroupMove hold;
    std::vector<int> silent;
    for (std::size_t i = 0; i < std::size_t(kServoCount); ++i) {
        // The read-back has the board's resolution: where it agrees with the last command, hold
        // that exactly.
        const int known = segTo_[i];
        const int read = (*p)[i];
        hold.pulses[i] =
            known > 0 && std::abs(read - known) <= board_->readbackToleranceUs() ? known : read;
        const int start = hold.pulses[i] == 0 ? s_.restPulses[i] : hold.pulses[i];
        if (hold.pulses[i] == 0)
            silent.push_back(int(i));
        if (start < board_->minPulseUs() || start > board_->maxPulseUs()) {
            fault(tr("enable: servo %1 would be held at %2 us, outside the board's "
                     "%3 - %4 us: check the servo map's rest pulses, then press "
                     "Connect")
                      .arg(QString::fromStdString(s_.map.servos[i].name))
                      .arg(start)
                      .arg(board_->minPulseUs())
                      .arg(board_->maxPulseUs()));
            return;
        }
    }
    if (serviceEStop())
        return;
    if (silent.size() < std::size_t(kServoCount) && board_->send(hold, error) != BoardIo::Ok) {
        fault(error);
        return;
    }
    segFrom_ = segTo_ = hold.pulses;
    moving_ = false;
    for (int i : silent)
        if (!startSilentServo(i))
            return; // faulted or e-stopped, said
    publishPulses(segTo_);
    QStringList started;
    for (int i : silent)
        started << QString::fromStdString(s_.map.servos[std::size_t(i)].name);
    publishState(ServoState::Enabled,
                 started.isEmpty() ? tr("enabled on %1").arg(board_->link())
                                   : tr("enabled on %1; %2 started at the waiting pose")
                                         .arg(board_->link(), started.join(QStringLiteral(", "))));
}

bool BoardController::startSilentServo(int servo) {
    // A timed move from "no pulse" is where boards differ (the SSC-32U ignores S and T until a
    // channel has had a plain command; the older SSC-32 and some compatible firmware ramp from
    // 500 us, swinging the servo there first): a plain position command, and nothing timed until
    // the board reports the pulse.
    const std::size_t i = std::size_t(servo);
    const ServoChannel& c = s_.map.servos[i];
    GroupMove one;
    one.pulses[i] = s_.restPulses[i];
    QString error;
    if (serviceEStop())
        return false;
    if (board_->send(one, error) != BoardIo::Ok) {
        fault(error);
        return false;
    }
    QElapsedTimer waited;
    waited.start();
    std::optional<ServoPulses> now;
    while (true) {
        QThread::msleep(5);
        if (serviceEStop())
            return false;
        now = readPulses(error);
        if (!now) {
            fault(error);
            return false;
        }
        if ((*now)[i] != 0 && std::abs((*now)[i] - one.pulses[i]) <= board_->readbackToleranceUs())
            break;
        if (waited.elapsed() > s_.startTimeoutMs) {
            fault(tr("enable: servo %1 was sent %2 us on its own, but the board on %3 "
                     "still reports %4 us after %5 ms: check the board and its "
                     "firmware, then press Connect")
                      .arg(QString::fromStdString(c.name))
                      .arg(one.pulses[i])
                      .arg(board_->link())
                      .arg((*now)[i])
                      .arg(waited.elapsed()));
            return false;
        }
    }
    segTo_[i] = segFrom_[i] = one.pulses[i];
    publishPulses(segTo_);
    return true;
}

void BoardController::disable() {
    if (state() == ServoState::Enabled)
        publishState(
            ServoState::Connected,
            tr("disabled: motion refused until re-armed (Re-arm, or Enable in Connection)"));
}

void BoardController::emergencyStop() {
    estop_ = true;
    // Idle, the worker's event loop runs this at once; in a move, its wait loop sees the flag.
    QMetaObject::invokeMethod(
        this, [this] { serviceEStop(); }, Qt::QueuedConnection);
}

bool BoardController::serviceEStop() {
    if (!estop_.exchange(false))
        return false;
    const ServoState st = state();
    // Already held (a second press, or the loop's stop after the GUI's), or no link: nothing
    // more to put on the wire.
    if (!board_->isOpen() || (st != ServoState::Enabled && st != ServoState::Connected))
        return true;
    // At once: the cancel drops any half-sent command, and the hold (every servo to where the
    // trajectory has it now, without a time) stops the board's interpolation.
    const ServoPulses hold = estimatePulses();
    QString error;
    if (board_->cancel(error) != BoardIo::Ok) {
        fault(tr("e-stop could not reach the controller: ") + error);
        return true;
    }
    if (const GroupMove h = holdAt(hold);
        std::any_of(h.pulses.begin(), h.pulses.end(), [](int v) { return v > 0; }) &&
        board_->send(h, error) != BoardIo::Ok) {
        fault(tr("e-stop: the hold could not be sent: ") + error);
        return true;
    }
    moving_ = false;
    segFrom_ = segTo_ = hold;
    // Then check where the board holds.
    const std::optional<ServoPulses> p = readPulses(error);
    if (!p) {
        fault(tr("e-stop sent, but the positions could not be read back: ") + error);
        return true;
    }
    publishPulses(*p);
    publishState(ServoState::EStopped,
                 tr("E-STOP: motion cancelled, the servos hold where they are; "
                    "motion is refused until re-armed"));
    return true;
}

void BoardController::move(quint64 id, const QList<ServoSegment>& segments) {
    MoveResult r;
    r.id = id;
    serviceEStop(); // a stop requested before this move started wins
    for (const ServoSegment& s : segments)
        r.plannedMs += s.durationMs;
    r.error = checkMove(s_.map, segments, board_->minPulseUs(), board_->maxPulseUs());
    if (!r.error.isEmpty()) {
        emit moveFinished(r);
        return;
    }
    QElapsedTimer total;
    total.start();
    QString error;
    auto stopped = [&] {
        serviceEStop();
        r.stopped = true;
        r.error = tr("stopped by the e-stop");
        r.elapsedMs = double(total.nsecsElapsed()) / 1e6;
        r.readback = lastPulses();
        emit moveFinished(r);
    };
    auto failed = [&](const QString& why) {
        r.error = why;
        r.elapsedMs = double(total.nsecsElapsed()) / 1e6;
        fault(why);
        emit moveFinished(r);
    };
    // Segments follow one another on time, so a sampled line is one continuous motion; the board
    // is asked meanwhile to watch the link, and confirms the end of the last segment, finely once
    // it is due.
    qint64 scheduleMs = 0;
    for (int k = 0; k < segments.size(); ++k) {
        const ServoSegment& seg = segments[k];
        const bool last = k + 1 == segments.size();
        GroupMove cmd;
        cmd.pulses = seg.pulses;
        cmd.durationMs = seg.durationMs;
        if (estop_)
            return stopped();
        segFrom_ = estimatePulses();
        if (board_->send(cmd, error) != BoardIo::Ok)
            return failed(error);
        segTo_ = seg.pulses;
        segMs_ = seg.durationMs;
        segClock_.start();
        moving_ = true;
        r.commanded = seg.pulses;
        // The board runs a segment from when it gets it: the plan's clock follows the bytes
        // that actually went out, not the time this thread meant to send them.
        scheduleMs = std::max(scheduleMs, total.elapsed()) + seg.durationMs;
        qint64 nextPollMs = std::min(total.elapsed() + s_.pollIntervalMs, scheduleMs);
        while (true) {
            if (estop_)
                return stopped();
            const qint64 elapsed = total.elapsed();
            if (!last && elapsed >= scheduleMs) {
                if (seg.mark) // its time is over; the next segment goes out right after
                    emit segmentReached(id, k);
                break; // the next segment takes over from wherever this one is
            }
            if (elapsed >= nextPollMs) {
                bool underWay = true;
                const qint64 askedAt = total.elapsed(); // what the answer describes
                const BoardIo io = board_->moving(underWay, error);
                if (io == BoardIo::Interrupted)
                    continue;
                if (io == BoardIo::Failed)
                    return failed(error);
                const qint64 now = total.elapsed();
                if (last && !underWay)
                    break;
                if (last && askedAt > scheduleMs + s_.moveMarginMs)
                    return failed(tr("the controller on %1 still reports motion %2 ms "
                                     "after the move should have ended: check for a "
                                     "stalled servo, then press Connect")
                                      .arg(board_->link())
                                      .arg(now - scheduleMs));
                nextPollMs =
                    now >= scheduleMs ? now + 2 : std::min(now + s_.pollIntervalMs, scheduleMs);
            }
            QThread::usleep(500);
        }
    }
    moving_ = false;
    if (const QString bad = readBack(r); !bad.isEmpty())
        return failed(bad);
    r.elapsedMs = double(total.nsecsElapsed()) / 1e6;
    r.ok = true;
    emit moveFinished(r);
}

QString BoardController::readBack(MoveResult& r) {
    QString error;
    const std::optional<ServoPulses> rb = readPulses(error);
    if (!rb)
        return error;
    r.readback = *rb;
    publishPulses(*rb);
    for (int i = 0; i < kServoCount; ++i)
        if (std::abs((*rb)[std::size_t(i)] - r.commanded[std::size_t(i)]) >
            board_->readbackToleranceUs())
            return tr("servo %1 reads back %2 us after the move, but %3 us was "
                      "commanded: the board did not take the command; check the board "
                      "and its firmware, then press Connect")
                .arg(QString::fromStdString(s_.map.servos[std::size_t(i)].name))
                .arg((*rb)[std::size_t(i)])
                .arg(r.commanded[std::size_t(i)]);
    return {};
}

} // namespace sorter
