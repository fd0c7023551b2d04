// The simulated arm's servos: an SSC-32 board generating pulses, and each servo's static error (the
// paper's servos miss their command by up to +-3 deg), so that where the arm really is differs from
// what it was told, as on the real cell. No I/O and no clock: callers advance it.
#pragma once

#include "Ssc32Protocol.h"
#include "core/motion/ServoMap.h"
#include "servo/SimulatedDevice.h"

#include <cstdint>
#include <optional>

namespace sorter {

ServoAngles anglesWithErrors(const ServoMap& map, const ServoPulses& pulses,
                             const std::array<double, kServoCount>& errorDeg);

class SimulatedServos {
  public:
    SimulatedServos(const ServoMap& map, std::uint64_t seed, double maxErrorDeg = 3.0,
                    ssc32::Firmware firmware = {});

    ssc32::Board& board() { return board_; }
    const ssc32::Board& board() const { return board_; }
    const ServoMap& map() const { return map_; }

    // The pulses being generated on the map's five channels, rounded to whole us (0: none).
    ServoPulses pulses() const;
    // Where the servos really are: the angle each pulse stands for by the arm's law (the map's,
    // unless setArmLaw() gave another) plus that servo's error. Angles of pulses outside the
    // map's limits are still reported (the arm is wherever it is).
    ServoAngles actualAngles() const;
    // Where the servos would really be while generating `pulses` (the same law and errors).
    ServoAngles actualAnglesFor(const ServoPulses& pulses) const {
        return anglesWithErrors(arm_ ? *arm_ : map_, pulses, errorDeg_);
    }
    void setArmLaw(const ServoMap& arm) { arm_ = arm; }
    // The angle the pulses command, without the error.
    ServoAngles commandedAngles() const;
    double errorDeg(int servo) const { return errorDeg_[std::size_t(servo)]; }

  private:
    ServoMap map_;
    std::optional<ServoMap> arm_;
    ssc32::Board board_;
    std::array<double, kServoCount> errorDeg_{};
};

// The SSC-32 board as a simulator serves it: commands logged by line (and each lone <esc>).
class Ssc32Device final : public SimulatedDevice {
  public:
    Ssc32Device(const ServoMap& map, std::uint64_t seed, const ssc32::Firmware& firmware = {})
        : servos_(map, seed, 3.0, firmware) {}
    std::string receive(const std::string& bytes, std::vector<std::string>& commands) override;
    void advance(double dtS) override { servos_.board().advance(dtS); }
    // A blank line and a lone <esc> are no command (as the simulator counted them before).
    bool isCommand(const std::string& received) const override {
        return received != "\r" && received != std::string(1, ssc32::kCancel);
    }
    ServoPulses pulses() const override { return servos_.pulses(); }
    ServoAngles actualAngles() const override { return servos_.actualAngles(); }
    double servoErrorDeg(int servo) const override { return servos_.errorDeg(servo); }
    int commandsIgnored() const override { return servos_.board().commandsIgnored(); }

  private:
    SimulatedServos servos_;
    std::string partial_; // the command being typed
};

// Seeded static errors of the servos, up to maxErrorDeg each (the paper's +-3 deg), and the
// angles a map's pulses stand for with them.
std::array<double, kServoCount> drawServoErrors(std::uint64_t seed, double maxErrorDeg);
ServoAngles anglesWithErrors(const ServoMap& map, const ServoPulses& pulses,
                             const std::array<double, kServoCount>& errorDeg);

} // namespace sorter
