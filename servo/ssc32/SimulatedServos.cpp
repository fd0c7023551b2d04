// Simulated servos: pulses from the board, angles by the servo map's linear law, static errors
// drawn once from the seed.
#include "SimulatedServos.h"

#include "core/Angles.h"

#include <cmath>
#include <random>

namespace sorter {

SimulatedServos::SimulatedServos(const ServoMap& map, std::uint64_t seed, double maxErrorDeg)
    : map_(map) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> err(-maxErrorDeg, maxErrorDeg);
    for (double& e : errorDeg_)
        e = maxErrorDeg > 0 ? err(rng) : 0.0;
}

ServoPulses SimulatedServos::pulses() const {
    ServoPulses p{};
    for (int i = 0; i < kServoCount; ++i)
        p[std::size_t(i)] = int(std::lround(board_.pulseUs(map_.servos[std::size_t(i)].channel)));
    return p;
}

ServoAngles SimulatedServos::commandedAngles() const {
    ServoAngles a;
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& s = map_.servos[std::size_t(i)];
        const double deg = (board_.pulseUs(s.channel) - s.pulseAtZeroUs) / s.usPerDeg;
        if (i < kArmJoints)
            a.jointsRad[i] = degToRad(deg);
        else
            a.gripperDeg = deg;
    }
    return a;
}

ServoAngles SimulatedServos::actualAngles() const {
    ServoAngles a = commandedAngles();
    for (int i = 0; i < kArmJoints; ++i)
        a.jointsRad[i] += degToRad(errorDeg_[std::size_t(i)]);
    a.gripperDeg += errorDeg_[kGripperServo];
    return a;
}

} // namespace sorter
