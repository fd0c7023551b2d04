// The simulated servo controller as a real serial device: a pseudo-terminal whose other end speaks
// the SSC-32 protocol (ssc32::Board driving SimulatedServos), with faults that can be switched on,
// also while it runs. Any program opens the printed device path as it would open /dev/ttyUSB0.
#pragma once

#include "core/motion/ServoMap.h"
#include "servo/ssc32/SimulatedServos.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace sorter {

// drop: the board stays silent; delay: answers 0.8 s late; garbage: random bytes instead of
// answers; hangup: the device goes away after three commands; stall: after three commands the
// line stops taking bytes (writes to it block).
enum class SimFault { None, Drop, Delay, Garbage, Hangup, Stall };
bool simFaultFromString(const std::string& text, SimFault& fault);

class PtyServoSimulator {
  public:
    using Clock = std::chrono::steady_clock;
    struct Received {
        Clock::time_point at;
        std::string command; // one command with its '\r', or the lone <esc>
    };

    PtyServoSimulator(std::uint64_t seed, SimFault fault,
                      const ServoMap& map = ServoMap::defaults(ArmModel::paper()));
    ~PtyServoSimulator();
    PtyServoSimulator(const PtyServoSimulator&) = delete;
    PtyServoSimulator& operator=(const PtyServoSimulator&) = delete;

    // Opens the pseudo-terminal. False with the reason in error() when the system refuses.
    bool open();
    const std::string& devicePath() const { return path_; }
    const std::string& error() const { return error_; }

    // Serves until stop() (from a signal handler or another thread). Returns the exit code.
    int serve();
    void stop() { stop_ = true; }
    // Faults can change while serving (counted from the change).
    void setFault(SimFault fault);

    // Thread-safe views for tests and benchmarks.
    std::vector<Received> received() const;
    void clearReceived();
    ServoPulses pulses() const;
    ServoAngles actualAngles() const;
    int commandsIgnored() const;
    double servoErrorDeg(int servo) const { return servos_.errorDeg(servo); }

  private:
    void closeFds();

    SimFault fault_;
    std::atomic<int> pendingFault_{-1};
    std::uint64_t seed_;
    int master_ = -1, slave_ = -1; // the slave is held open so that clients may come and go
    std::string path_, error_;
    std::atomic<bool> stop_{false};
    mutable std::mutex mutex_; // guards servos_ and log_
    SimulatedServos servos_;
    std::vector<Received> log_;
};

} // namespace sorter
