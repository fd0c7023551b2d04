// The simulated controller in-process: the same ServoController life and answers as the SSC-32
// driver, over SimulatedServos advanced by a timer in the controller's thread (optionally faster
// than real time). It exposes where the simulated arm really is, servo error included, for drawing
// and for the cell simulation.
#pragma once

#include "servo/ServoController.h"
#include "servo/ssc32/SimulatedServos.h"

#include <QElapsedTimer>
#include <QPair>
#include <QTimer>

#include <optional>

namespace sorter {

class SimulatedServoController : public ServoController {
    Q_OBJECT
  public:
    SimulatedServoController(const ServoMap& map, std::uint64_t seed, double maxErrorDeg = 3.0,
                             QObject* parent = nullptr);

    void emergencyStop() override;

    // Thread-safe views of the simulated arm.
    ServoAngles actualAngles() const;
    ServoAngles actualAnglesFor(const ServoPulses& pulses) const; // see SimulatedServos
    ServoAngles commandedAngles() const;
    ServoPulses generatedPulses() const;
    double servoErrorDeg(int servo) const;
    // 1 is real time; 10 runs moves ten times faster (for demonstrations and tests).
    void setTimeScale(double scale) { timeScale_ = scale > 0 ? scale : 1.0; }
    // Before it connects: the board already puts out these pulses (servo i on the map's channel
    // i), as when it replaces another controller on the same arm. The arm stays where it is.
    void holdAt(const ServoPulses& pulses);
    // Before it connects: the arm's servos turn by `arm`'s law (see ControllerSpec::simulatedArm).
    void setArmLaw(const ServoMap& arm);

  public slots:
    void connectController() override;
    void disconnectController() override;
    void enable() override;
    void disable() override;
    void move(quint64 id, const QList<sorter::ServoSegment>& segments) override;
    // The simulated link breaks (for demonstrating and testing fault handling).
    void injectFault(const QString& message);

  private:
    void tick();
    bool advanceToNow(); // true while the board is moving
    void startSegment();
    void finishMove(bool ok, const QString& error);
    void hold();

    mutable QMutex simMutex_;
    SimulatedServos servos_;
    std::atomic<double> timeScale_{1.0};
    std::atomic<bool> estop_{false};
    QTimer* timer_ = nullptr;
    QElapsedTimer clock_;
    qint64 lastNs_ = 0;
    double simTimeS_ = 0, segmentEndS_ = 0; // simulated time (scaled)
    // The move under way.
    std::optional<MoveResult> current_;
    QList<ServoSegment> segments_;
    QList<QPair<quint64, QList<ServoSegment>>> queue_; // moves sent while one is under way
    int next_ = 0;
    QElapsedTimer moveClock_;
};

} // namespace sorter
