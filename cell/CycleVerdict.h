// After a pick and place, what the next frame (or the simulated world) says of it: the fruit was
// held, it is to be tried again, or it is given up. Pure: no clock, no threads.
#pragma once

#include "core/vision/Detector.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace sorter {

struct CycleRules {
    int maxAttempts = 3;
    bool learnGraspHeight = true;
    double matchRadiusMm = 20; // a detection this close to where the fruit was is that fruit
};

struct CycleVerdict {
    enum class Kind { Held, TryAgain, GiveUp };
    Kind kind = Kind::Held;
    // Held on a retry at another height: that height offset is the grasp-height correction now.
    std::optional<double> learnedCorrectionMm;
    int seenAt = -1;    // TryAgain: the detection where the fruit is now (a jaw may have pushed it)
    std::string reason; // GiveUp
};

// The fruit was at `at` (table, mm), tried for the `attempt`-th time with the grasp raised by
// `heightOffsetMm` while the learned correction was `correctionMm`. `known`: the world's answer
// whether it is still on the table, when there is one (simulation); otherwise a detection of
// `found` within the match radius says it is.
CycleVerdict judgeCycle(const Eigen::Vector2d& at, int attempt, double heightOffsetMm,
                        double correctionMm, std::optional<bool> known,
                        const std::vector<Detection>& found, const CycleRules& rules);

} // namespace sorter
