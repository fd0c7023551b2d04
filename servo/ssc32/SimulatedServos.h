// The simulated arm's servos: an SSC-32 board generating pulses, and each servo's static error (the
// paper's servos miss their command by up to +-3 deg), so that where the arm really is differs from
// what it was told, as on the real cell. No I/O and no clock: callers advance it.
#pragma once

#include "Ssc32Protocol.h"
#include "core/motion/ServoMap.h"

#include <cstdint>

namespace sorter {

class SimulatedServos {
  public:
    SimulatedServos(const ServoMap& map, std::uint64_t seed, double maxErrorDeg = 3.0);

    ssc32::Board& board() { return board_; }
    const ssc32::Board& board() const { return board_; }
    const ServoMap& map() const { return map_; }

    // The pulses being generated on the map's five channels, rounded to whole us.
    ServoPulses pulses() const;
    // Where the servos really are: the angle each pulse stands for plus that servo's error. Angles
    // of pulses outside the map's limits are still reported (the arm is wherever it is).
    ServoAngles actualAngles() const;
    // The angle the pulses command, without the error.
    ServoAngles commandedAngles() const;
    double errorDeg(int servo) const { return errorDeg_[std::size_t(servo)]; }

  private:
    ServoMap map_;
    ssc32::Board board_;
    std::array<double, kServoCount> errorDeg_{};
};

} // namespace sorter
