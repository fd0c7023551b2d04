// Degree/radian conversion and angle wrapping: degrees at interfaces, radians inside the math.
#pragma once

#include <cmath>
#include <numbers>

namespace sorter {

constexpr double degToRad(double deg) {
    return deg * (std::numbers::pi / 180.0);
}
constexpr double radToDeg(double rad) {
    return rad * (180.0 / std::numbers::pi);
}

// Wraps to (-pi, pi]. Exact for inputs already in range, so wrapping never perturbs a solution.
inline double wrapAngle(double rad) {
    constexpr double pi = std::numbers::pi;
    if (rad > -pi && rad <= pi)
        return rad;
    double w = std::remainder(rad, 2.0 * pi); // in [-pi, pi]
    return w <= -pi ? w + 2.0 * pi : w;
}

// Smallest signed difference a - b, wrapped to (-pi, pi].
inline double angleDiff(double a, double b) {
    return wrapAngle(a - b);
}

} // namespace sorter
