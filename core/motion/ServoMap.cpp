// The linear pulse law of hobby servos: pulse = pulse at zero + us/deg x angle.
#include "ServoMap.h"

#include "core/Angles.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sorter {

ServoMap ServoMap::defaults(const ArmModel& arm) {
    ServoMap m;
    const char* names[kServoCount] = {"base", "shoulder", "elbow", "wrist", "gripper"};
    for (int i = 0; i < kServoCount; ++i) {
        ServoChannel& s = m.servos[i];
        s.name = names[i];
        s.channel = i;
        if (i < kArmJoints) {
            s.minAngleDeg = radToDeg(arm.limits[i].minRad);
            s.maxAngleDeg = radToDeg(arm.limits[i].maxRad);
        } else {
            s.minAngleDeg = 0; // gripper: 0 open ... 90 closed
            s.maxAngleDeg = 90;
            s.maxSpeedDegPerS = 300; // a light claw servo, barely loaded until it closes
        }
    }
    return m;
}

std::string ServoMap::validate() const {
    for (const ServoChannel& s : servos) {
        std::ostringstream e;
        if (!(s.usPerDeg != 0) || !std::isfinite(s.usPerDeg))
            e << "servo " << s.name << ": us per degree must be a non-zero number";
        else if (!(s.minPulseUs < s.maxPulseUs) || s.minPulseUs < 0)
            e << "servo " << s.name << ": pulse limits must satisfy 0 <= min < max";
        else if (!(s.minAngleDeg < s.maxAngleDeg))
            e << "servo " << s.name << ": angle limits must satisfy min < max";
        else if (!(s.maxSpeedDegPerS > 0))
            e << "servo " << s.name << ": the maximum speed must be positive";
        else if (s.channel < 0 || s.channel > 31)
            e << "servo " << s.name << ": channel must be 0 - 31";
        if (!e.str().empty())
            return e.str();
    }
    return {};
}

ArmModel withinServoLimits(const ArmModel& arm, const ServoMap& map) {
    ArmModel out = arm;
    for (int i = 0; i < kArmJoints; ++i) {
        const ServoChannel& s = map.servos[std::size_t(i)];
        if (s.usPerDeg == 0)
            continue; // refused by the map's own validation
        const double a = (s.minPulseUs - s.pulseAtZeroUs) / s.usPerDeg;
        const double b = (s.maxPulseUs - s.pulseAtZeroUs) / s.usPerDeg;
        JointLimit& l = out.limits[std::size_t(i)];
        l.minRad = std::max({l.minRad, degToRad(s.minAngleDeg), degToRad(std::min(a, b))});
        l.maxRad = std::min({l.maxRad, degToRad(s.maxAngleDeg), degToRad(std::max(a, b))});
    }
    return out;
}

Result<ServoPulses> anglesToPulses(const ServoMap& map, const ServoAngles& a) {
    ServoPulses out{};
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& s = map.servos[i];
        const double deg = i < kArmJoints ? radToDeg(a.jointsRad[i]) : a.gripperDeg;
        std::ostringstream e;
        e.precision(6);
        if (!std::isfinite(deg)) {
            e << "servo " << s.name << ": the angle is not a number";
            return Result<ServoPulses>::failure(e.str());
        }
        if (deg < s.minAngleDeg - 1e-9 || deg > s.maxAngleDeg + 1e-9) {
            e << "servo " << s.name << ": " << deg << " deg is outside its limits ["
              << s.minAngleDeg << ", " << s.maxAngleDeg << "] deg";
            return Result<ServoPulses>::failure(e.str());
        }
        const double pulse = s.pulseAtZeroUs + s.usPerDeg * deg;
        const long rounded = std::lround(pulse);
        if (rounded < std::lround(s.minPulseUs) || rounded > std::lround(s.maxPulseUs)) {
            e << "servo " << s.name << ": " << deg << " deg needs " << pulse
              << " us, outside its pulse limits [" << s.minPulseUs << ", " << s.maxPulseUs
              << "] us";
            return Result<ServoPulses>::failure(e.str());
        }
        out[i] = int(rounded);
    }
    return Result<ServoPulses>::success(out);
}

Result<ServoAngles> pulsesToAngles(const ServoMap& map, const ServoPulses& p) {
    ServoAngles a;
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& s = map.servos[i];
        if (p[i] < s.minPulseUs || p[i] > s.maxPulseUs) {
            std::ostringstream e;
            e << "servo " << s.name << ": pulse " << p[i] << " us is outside its limits ["
              << s.minPulseUs << ", " << s.maxPulseUs << "] us";
            return Result<ServoAngles>::failure(e.str());
        }
        const double deg = (p[i] - s.pulseAtZeroUs) / s.usPerDeg;
        if (i < kArmJoints)
            a.jointsRad[i] = degToRad(deg);
        else
            a.gripperDeg = deg;
    }
    return Result<ServoAngles>::success(a);
}

} // namespace sorter
