// In-process simulated controller: the board gets the same group-move bytes the SSC-32 driver
// sends, and a 2 ms timer advances it.
#include "SimulatedServoController.h"

#include "servo/ssc32/Ssc32Protocol.h"

#include <QMetaObject>
#include <QMutexLocker>

namespace sorter {

SimulatedServoController::SimulatedServoController(const ServoMap& map, std::uint64_t seed,
                                                   double maxErrorDeg, QObject* parent)
    : ServoController(parent), servos_(map, seed, maxErrorDeg) {}

ServoAngles SimulatedServoController::actualAngles() const {
    QMutexLocker lock(&simMutex_);
    return servos_.actualAngles();
}

ServoAngles SimulatedServoController::actualAnglesFor(const ServoPulses& pulses) const {
    QMutexLocker lock(&simMutex_);
    return servos_.actualAnglesFor(pulses);
}

void SimulatedServoController::setArmLaw(const ServoMap& arm) {
    QMutexLocker lock(&simMutex_);
    servos_.setArmLaw(arm);
}

ServoAngles SimulatedServoController::commandedAngles() const {
    QMutexLocker lock(&simMutex_);
    return servos_.commandedAngles();
}

void SimulatedServoController::holdAt(const ServoPulses& pulses) {
    QMutexLocker lock(&simMutex_);
    std::string command;
    for (int i = 0; i < kServoCount; ++i)
        if (pulses[std::size_t(i)] > 0) // a channel never driven stays off
            command += "#" + std::to_string(servos_.map().servos[std::size_t(i)].channel) + " P" +
                       std::to_string(pulses[std::size_t(i)]) + " ";
    if (!command.empty())
        servos_.board().receive(command + "\r"); // no speed: the outputs are there at once
}

ServoPulses SimulatedServoController::generatedPulses() const {
    QMutexLocker lock(&simMutex_);
    return servos_.pulses();
}

double SimulatedServoController::servoErrorDeg(int servo) const {
    return servos_.errorDeg(servo); // fixed at construction
}

void SimulatedServoController::connectController() {
    if (!timer_) {
        timer_ = new QTimer(this); // in the controller's thread
        timer_->setTimerType(Qt::PreciseTimer);
        timer_->setInterval(2);
        connect(timer_, &QTimer::timeout, this, &SimulatedServoController::tick);
    }
    if (current_) {
        hold();
        finishMove(false, tr("the controller was reconnected during the move"));
    }
    if (!clock_.isValid()) {
        clock_.start();
        lastNs_ = 0;
    }
    timer_->start();
    publishPulses(generatedPulses());
    publishState(ServoState::Connected,
                 tr("simulated SSC-32 (%1 servos, static error up to %2 deg)")
                     .arg(kServoCount)
                     .arg(std::abs(servos_.errorDeg(0)) > 0 ? 3 : 0));
}

void SimulatedServoController::disconnectController() {
    hold(); // a real board would go limp; the simulated arm stays where it is
    if (current_)
        finishMove(false, tr("the controller was disconnected during the move"));
    if (timer_)
        timer_->stop();
    publishState(ServoState::Disconnected, tr("disconnected from the simulation"));
}

void SimulatedServoController::injectFault(const QString& message) {
    hold();
    if (current_)
        finishMove(false, message);
    if (timer_)
        timer_->stop();
    publishState(ServoState::Faulted, message);
}

void SimulatedServoController::enable() {
    if (refuseEnable())
        return;
    if (estop_)
        return; // an e-stop pressed after this Enable wins (its handler is queued behind)
    hold();     // start from where the servos are: no jump
    publishState(ServoState::Enabled, tr("enabled (simulation)"));
}

void SimulatedServoController::disable() {
    if (current_) {
        hold();
        finishMove(false, tr("the controller was disabled during the move"));
    }
    if (state() == ServoState::Enabled)
        publishState(
            ServoState::Connected,
            tr("disabled: motion refused until re-armed (Re-arm, or Enable in Connection)"));
}

void SimulatedServoController::hold() {
    advanceToNow();
    QMutexLocker lock(&simMutex_);
    std::vector<ssc32::ChannelTarget> targets;
    const ServoPulses p = servos_.pulses();
    for (int i = 0; i < kServoCount; ++i)
        targets.push_back(
            {servos_.map().servos[std::size_t(i)].channel, p[std::size_t(i)], std::nullopt});
    servos_.board().receive(ssc32::cancel() + *ssc32::groupMove(targets, std::nullopt));
}

void SimulatedServoController::emergencyStop() {
    estop_ = true;
    QMetaObject::invokeMethod(
        this,
        [this] {
            if (!estop_.exchange(false))
                return;
            const ServoState st = state();
            if (st != ServoState::Enabled && st != ServoState::Connected)
                return;
            hold();
            const bool wasMoving = current_.has_value();
            publishPulses(generatedPulses());
            publishState(ServoState::EStopped,
                         tr("E-STOP: motion cancelled, the servos hold where they "
                            "are; motion is refused until re-armed"));
            if (wasMoving) {
                current_->stopped = true;
                finishMove(false, tr("stopped by the e-stop"));
            }
        },
        Qt::QueuedConnection);
}

void SimulatedServoController::move(quint64 id, const QList<ServoSegment>& segments) {
    MoveResult r;
    r.id = id;
    for (const ServoSegment& s : segments)
        r.plannedMs += s.durationMs;
    if (current_) { // as the SSC-32 driver does: after the one under way
        queue_.append({id, segments});
        return;
    }
    r.error = checkMove(servos_.map(), segments, ssc32::kMinPulseUs, ssc32::kMaxPulseUs);
    if (!r.error.isEmpty()) {
        emit moveFinished(r);
        return;
    }
    current_ = r;
    segments_ = segments;
    next_ = 0;
    moveClock_.start();
    startSegment();
}

void SimulatedServoController::startSegment() {
    const ServoSegment& seg = segments_[next_++];
    std::vector<ssc32::ChannelTarget> targets;
    for (int i = 0; i < kServoCount; ++i)
        targets.push_back({servos_.map().servos[std::size_t(i)].channel, seg.pulses[std::size_t(i)],
                           std::nullopt});
    // The board's T is in its own (simulated) milliseconds; the time scale speeds up the clock.
    const std::string cmd = *ssc32::groupMove(targets, seg.durationMs);
    advanceToNow(); // the segment starts now, not at the last tick
    // Segments follow one another on time, as the SSC-32 driver sends them.
    segmentEndS_ = (next_ == 1 ? simTimeS_ : segmentEndS_) + seg.durationMs / 1000.0;
    QMutexLocker lock(&simMutex_);
    servos_.board().receive(cmd);
    current_->commanded = seg.pulses;
}

bool SimulatedServoController::advanceToNow() {
    const qint64 now = clock_.nsecsElapsed();
    const double dt = double(now - lastNs_) / 1e9 * timeScale_;
    lastNs_ = now;
    simTimeS_ += dt;
    QMutexLocker lock(&simMutex_);
    servos_.board().advance(dt);
    return servos_.board().moving();
}

void SimulatedServoController::tick() {
    const bool moving = advanceToNow();
    if (!current_)
        return;
    if (next_ < segments_.size()) {
        if (simTimeS_ >= segmentEndS_) {
            if (segments_[next_ - 1].mark)
                emit segmentReached(current_->id, next_ - 1);
            startSegment();
        }
        return;
    }
    if (!moving)
        finishMove(true, {});
}

void SimulatedServoController::finishMove(bool ok, const QString& error) {
    MoveResult r = *current_;
    current_.reset();
    segments_.clear();
    r.ok = ok;
    r.error = error;
    r.readback = generatedPulses();
    r.elapsedMs = double(moveClock_.nsecsElapsed()) / 1e6;
    publishPulses(r.readback);
    emit moveFinished(r);
    if (!queue_.isEmpty()) {
        const auto next = queue_.takeFirst();
        QMetaObject::invokeMethod(
            this, [this, next] { move(next.first, next.second); }, Qt::QueuedConnection);
    }
}

} // namespace sorter
