// State publication and the checks every controller applies before a move goes out.
#include "ServoController.h"

#include <QCoreApplication>
#include <QMutexLocker>

#include <algorithm>
#include <cmath>

namespace sorter {

const char* servoStateName(ServoState state) {
    switch (state) {
    case ServoState::Disconnected:
        return QT_TRANSLATE_NOOP("ServoState", "disconnected");
    case ServoState::Connected:
        return QT_TRANSLATE_NOOP("ServoState", "connected");
    case ServoState::Enabled:
        return QT_TRANSLATE_NOOP("ServoState", "enabled");
    case ServoState::EStopped:
        return QT_TRANSLATE_NOOP("ServoState", "e-stopped");
    case ServoState::Faulted:
        return QT_TRANSLATE_NOOP("ServoState", "faulted");
    }
    return "unknown";
}

QString servoStateWord(ServoState state) {
    return QCoreApplication::translate("ServoState", servoStateName(state));
}

QString ServoController::lastMessage() const {
    QMutexLocker lock(&mutex_);
    return message_;
}

ServoPulses ServoController::lastPulses() const {
    QMutexLocker lock(&mutex_);
    return pulses_;
}

void ServoController::publishState(ServoState state, const QString& message) {
    {
        QMutexLocker lock(&mutex_);
        message_ = message;
    }
    state_ = state;
    emit stateChanged(state, message);
}

void ServoController::publishPulses(const ServoPulses& pulses) {
    {
        QMutexLocker lock(&mutex_);
        pulses_ = pulses;
    }
    emit pulsesChanged(pulses);
}

bool ServoController::refuseEnable() {
    const ServoState st = state();
    if (st == ServoState::Connected || st == ServoState::EStopped)
        return false;
    publishState(st, tr("enable refused: the controller is %1; %2")
                         .arg(servoStateWord(st), st == ServoState::Enabled ? tr("already enabled")
                                                                            : tr("Connect first")));
    return true;
}

QString ServoController::checkMove(const ServoMap& map, const QList<ServoSegment>& segments,
                                   int boardMinUs, int boardMaxUs) const {
    switch (state()) {
    case ServoState::Enabled:
        break;
    case ServoState::EStopped:
        return tr("motion refused: the arm is e-stopped; clear the cause, then Enable");
    case ServoState::Connected:
        return tr("motion refused: the controller is not enabled; press Enable");
    case ServoState::Disconnected:
        return tr("motion refused: no controller is connected; Connect first");
    case ServoState::Faulted:
        return tr("motion refused: the controller faulted (%1); press Connect").arg(lastMessage());
    }
    if (segments.isEmpty())
        return tr("motion refused: the move has no segments");
    for (int k = 0; k < segments.size(); ++k) {
        const ServoSegment& s = segments[k];
        if (s.durationMs < 1 || s.durationMs > 65535)
            return tr("motion refused: segment %1 lasts %2 ms; it must be 1 - 65535")
                .arg(k + 1)
                .arg(s.durationMs);
        // The servo map's own check (pulsesToAngles refuses a pulse outside a servo's
        // limits, naming it), then the board's range.
        if (const Result<ServoAngles> a = pulsesToAngles(map, s.pulses); !a)
            return tr("motion refused: segment %1: %2")
                .arg(k + 1)
                .arg(QString::fromStdString(a.error()));
        for (const int p : s.pulses)
            if (p < boardMinUs || p > boardMaxUs)
                return tr("motion refused: segment %1 sends %2 us; the board takes "
                          "%3 - %4 us")
                    .arg(k + 1)
                    .arg(p)
                    .arg(boardMinUs)
                    .arg(boardMaxUs);
    }
    return {};
}

namespace {

int durationMs(double seconds) {
    return std::max(1, int(std::ceil(seconds * 1000.0 - 1e-9)));
}

} // namespace

QList<ServoSegment> segmentsOf(const MotionStep& step) {
    QList<ServoSegment> out;
    for (std::size_t k = 0; k < step.pulses.size(); ++k)
        out.append(ServoSegment{step.pulses[k], durationMs(step.segmentS[k])});
    return out;
}

QList<ServoSegment> segmentsOf(const PickPlan& plan, const StepRun& run) {
    QList<ServoSegment> out;
    for (std::size_t k = run.first; k <= run.last; ++k) {
        out.append(segmentsOf(plan.steps[k]));
        if (k < run.last && !out.isEmpty())
            out.back().mark = true;
    }
    return out;
}

Result<ServoSegment> segmentTo(const ServoMap& map, const ServoPulses& now,
                               const ServoAngles& target) {
    const Result<ServoPulses> p = anglesToPulses(map, target);
    if (!p)
        return Result<ServoSegment>::failure(p.error());
    const Result<ServoAngles> from = pulsesToAngles(map, now);
    const double seconds = from ? synchronizedDurationS(map, from.value(), target)
                                : 180.0 / map.servos[0].maxSpeedDegPerS;
    return Result<ServoSegment>::success(ServoSegment{p.value(), durationMs(seconds)});
}

void registerServoMetaTypes() {
    qRegisterMetaType<ServoState>();
    qRegisterMetaType<ServoSegment>();
    qRegisterMetaType<MoveResult>();
    qRegisterMetaType<ServoPulses>();
    qRegisterMetaType<QList<ServoSegment>>();
}

} // namespace sorter
