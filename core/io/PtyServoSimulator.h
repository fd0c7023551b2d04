// The simulated servo controller as a real serial device: a pseudo-terminal whose other end speaks
// the SSC-32 protocol (ssc32::Board), with faults that can be switched on. Any program opens the
// printed device path as it would open /dev/ttyUSB0.
#pragma once

#include "core/servo/Ssc32Protocol.h"

#include <atomic>
#include <cstdint>
#include <string>

namespace sorter {

enum class SimFault { None, Drop, Delay, Garbage, Hangup };
bool simFaultFromString(const std::string& text, SimFault& fault);

class PtyServoSimulator {
  public:
    PtyServoSimulator(std::uint64_t seed, SimFault fault);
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

    // The simulated servos' static error (deg), drawn from the seed: where the arm really is.
    double servoErrorDeg(int channel) const { return error_deg_[std::size_t(channel) % 32]; }

  private:
    std::uint64_t seed_;
    SimFault fault_;
    int master_ = -1;
    std::string path_, error_;
    std::atomic<bool> stop_{false};
    ssc32::Board board_;
    double error_deg_[32] = {};
};

} // namespace sorter
