// Waits in tests are bounds for "this happens", not measurements. A sanitizer build runs the same
// code 2-5 times slower and a loaded machine stretches it too, so every such wait is multiplied
// by SORTER_TEST_TIME_FACTOR (a positive number, default 1; the sanitizer run sets it). Bounds
// that are a promise of the product (a fault within its time) are not scaled.
#pragma once

#include <cstdlib>

namespace sorter::testing {

inline double timeFactor() {
    static const double factor = [] {
        const char* text = std::getenv("SORTER_TEST_TIME_FACTOR");
        const double f = text ? std::atof(text) : 1.0;
        return f >= 1.0 && f <= 100.0 ? f : 1.0;
    }();
    return factor;
}

inline int scaledMs(int ms) {
    return int(ms * timeFactor());
}

} // namespace sorter::testing
