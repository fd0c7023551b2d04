// The one interface to the arm's servo controller, real or simulated. A controller object lives in
// a worker thread (its owner moves it there); callers reach it through queued calls and hear back
// through signals, so nothing waits on it. Its life: Disconnected -> Connected (reading, motion
// refused) -> Enabled (moving); an e-stop leaves it EStopped until enabled again; an I/O fault
// leaves it Faulted with a message until reconnected.
#pragma once

#include "core/motion/PickPlace.h"
#include "core/motion/ServoMap.h"

#include <QList>
#include <QMetaType>
#include <QMutex>
#include <QObject>
#include <QString>

#include <atomic>
#include <cstdint>

namespace sorter {

enum class ServoState { Disconnected, Connected, Enabled, EStopped, Faulted };
// The state's name for files, JSON and logs read by programs ("e-stopped"), and the same word for
// a person in the window's language.
const char* servoStateName(ServoState state);
QString servoStateWord(ServoState state);

// One synchronised move: every servo reaches its pulse after the same time.
struct ServoSegment {
    ServoPulses pulses{};
    int durationMs = 1;
    // Tell the caller when this segment's time is over and the next one has taken over
    // (segmentReached); the last segment of a move is told by moveFinished instead.
    bool mark = false;
};

struct MoveResult {
    std::uint64_t id = 0;
    bool ok = false;
    bool stopped = false; // cut short by an e-stop
    QString error;
    ServoPulses commanded{}; // the last segment's pulses
    ServoPulses readback{};  // what the controller reports it generates afterwards
    int plannedMs = 0;       // sum of the segments' durations
    double elapsedMs = 0;    // from the first byte sent to the move confirmed
};

class ServoController : public QObject {
    Q_OBJECT
  public:
    using QObject::QObject;

    // Thread-safe: read from any thread. The state is published after it is true.
    ServoState state() const { return state_.load(); }
    QString lastMessage() const;
    ServoPulses lastPulses() const; // the last pulses known to be generated

    // Thread-safe, from any thread: the stop reaches the controller at once (cancel, then hold
    // where the servos are), and motion is refused until enable().
    virtual void emergencyStop() = 0;

  public slots:
    virtual void connectController() = 0;
    virtual void disconnectController() = 0;
    // From Connected or EStopped. Starts from the pulses the board generates, so the arm does not
    // jump; servos that generate none are started at their rest pulse (the waiting pose) one at a
    // time, each by a plain position command that the board reports before anything is timed.
    virtual void enable() = 0;
    // Back to Connected: the servos hold, further motion is refused.
    virtual void disable() = 0;
    // Runs the segments in order and reports with moveFinished(); refused (nothing sent) unless
    // Enabled and every pulse is within the servo map's limits.
    virtual void move(quint64 id, const QList<sorter::ServoSegment>& segments) = 0;

  signals:
    void stateChanged(sorter::ServoState state, const QString& message);
    void moveFinished(const sorter::MoveResult& result);
    // A marked segment of move `id` is over (`index` into its segments): the arm is there, and
    // on its way on into the next segment without a stop.
    void segmentReached(quint64 id, int index);
    void pulsesChanged(const sorter::ServoPulses& pulses);

  protected:
    void publishState(ServoState state, const QString& message);
    void publishPulses(const ServoPulses& pulses);

    // True (with the reason published) unless the state allows enabling: Connected or EStopped.
    bool refuseEnable();
    // Refusal text for a move, or empty: state, the servo map's limits and the board's pulse
    // range [boardMinUs, boardMaxUs] checked before anything is sent.
    QString checkMove(const ServoMap& map, const QList<ServoSegment>& segments, int boardMinUs,
                      int boardMaxUs) const;

  private:
    std::atomic<ServoState> state_{ServoState::Disconnected};
    mutable QMutex mutex_;
    QString message_;
    ServoPulses pulses_{};
};

// A planned step as controller segments (whole milliseconds, at least 1).
QList<ServoSegment> segmentsOf(const MotionStep& step);
// The steps of one move of a plan, back to back; the last segment of every step but the move's
// last is marked, so that the caller hears as the arm passes each step's end.
QList<ServoSegment> segmentsOf(const PickPlan& plan, const StepRun& run);
// One synchronised move from the pulses generated now to `target`, timed by the slowest servo at
// its speed limit (a full sweep of the base when the present pose is unknown). Refused, with the
// servo and why, when the target is outside the map.
Result<ServoSegment> segmentTo(const ServoMap& map, const ServoPulses& now,
                               const ServoAngles& target);

void registerServoMetaTypes();

} // namespace sorter

Q_DECLARE_METATYPE(sorter::ServoState)
Q_DECLARE_METATYPE(sorter::ServoSegment)
Q_DECLARE_METATYPE(sorter::MoveResult)
Q_DECLARE_METATYPE(sorter::ServoPulses)
