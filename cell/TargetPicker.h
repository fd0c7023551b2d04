// Which fruit the arm takes next, as pure policy over one frame's detections: usable and graded
// detections only, a fruit whose grasp just failed first, then the configured order (nearest the
// base, largest, left to right); each candidate planned through the pick-and-place planner (at the
// learned grasp height and, for a retry, higher or lower). It remembers the places it left fruit
// (out of reach, not held after every attempt, outside every grade, flagged by the detector) and
// frees each once no fruit has been seen there for a few frames. No threads, no clock, no logging:
// the loop acts on what it answers.
#pragma once

#include "core/ArmModel.h"
#include "core/motion/PickPlace.h"
#include "core/motion/ServoMap.h"
#include "core/vision/Detector.h"

#include <Eigen/Geometry>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sorter {

// The order fruit are taken in. SoonestFirst: the fruit whose cycle from where the arm is takes
// least time, by the base's turn (the slowest part of the arm's travel on a table in front of
// it) from the arm to the fruit and on to the fruit's bin; nearest first: nearest the base.
enum class TargetOrder { NearestFirst, LargestFirst, LeftToRight, SoonestFirst };

struct PickerConfig {
    TargetOrder order = TargetOrder::SoonestFirst;
    double matchRadiusMm = 20; // a detection this close to a place is the fruit there
    // A retry grasps higher, then lower, by this step (attempt 2: +1 step, 3: -1, 4: +2, ...).
    double retryHeightStepMm = 10;
    int freedAfterFrames = 3; // a place left is free after this many frames without a fruit
};

// What the plan of a candidate depends on besides the detection.
struct PickContext {
    ArmModel arm = ArmModel::paper();
    ServoMap map = ServoMap::defaults(ArmModel::paper());
    PickPlaceConfig pick;
    Eigen::Isometry3d T_base_table = Eigen::Isometry3d::Identity();
    ServoAngles now;                     // where the arm is (the plan starts there)
    std::function<int(int grade)> binOf; // the grading in force
    double graspHeightCorrectionMm = 0;  // learned from retries that held
};

// The fruit whose grasp failed and is to be taken again.
struct PendingRetry {
    Eigen::Vector2d atMm = Eigen::Vector2d::Zero(); // on the table
    int attempt = 1;                                // of the grasp that failed
};

struct PickTarget {
    int index = -1; // into the detections
    Detection detection;
    Eigen::Vector3d baseMm = Eigen::Vector3d::Zero(); // the grasp point, in the base frame
    PickPlan plan;
    int attempt = 1;
    int bin = -1;
    double heightOffsetMm = 0; // added to the detected grasp height
    bool isRetry = false;
};

// A fruit the picker leaves on the table in this frame, with the reason; each ends a test.
struct LeftFruit {
    enum class Why { OutOfGrade, Unreachable, RetryVanished, Flagged };
    Why why = Why::OutOfGrade;
    Detection detection; // RetryVanished: the fruit seen there, when one is
    int attempt = 1;
    int bin = -1;       // the bin it would have gone to (Unreachable)
    bool retry = false; // it is the pending retry's fruit (whose test ends now)
    std::string reason;
};

struct PickChoice {
    std::optional<PickTarget> target;
    std::vector<LeftFruit> left;
};

class TargetPicker {
  public:
    explicit TargetPicker(const PickerConfig& config = {}) : config_(config) {}

    const PickerConfig& config() const { return config_; }
    void setOrder(TargetOrder order) { config_.order = order; }

    // The next target in this frame (or none), and the fruit left in it: outside every grade
    // (each place once), out of reach (remembered as given up), the retry's fruit gone from view;
    // and, in a frame with nothing to take, each fruit the detector flagged (once a place: a flag
    // that clears once its neighbour is taken is no test ended). Detections flagged as not a
    // fruit, and those not located, are never tests.
    PickChoice choose(const std::vector<Detection>& found, const std::optional<PendingRetry>& retry,
                      const PickContext& context);

    // A fruit still on the table after its last attempt: its place is given up.
    void giveUp(const Eigen::Vector2d& atMm) { givenUp_.push_back({atMm, 0}); }
    bool givenUpAt(const Eigen::Vector2d& atMm) const { return near(givenUp_, atMm); }
    bool leftOutOfGradeAt(const Eigen::Vector2d& atMm) const { return near(outOfGrade_, atMm); }
    bool leftFlaggedAt(const Eigen::Vector2d& atMm) const { return near(flagged_, atMm); }
    int outOfGradeCount() const { return int(outOfGrade_.size()); }
    bool anyLeft() const { return !givenUp_.empty() || !outOfGrade_.empty() || !flagged_.empty(); }
    // The grading changed (or the statistics restarted): fruit outside every grade are judged
    // again.
    void forgetOutOfGrade() { outOfGrade_.clear(); }
    // The arm changed: places given up for its reach are tried again.
    void forgetGivenUp() { givenUp_.clear(); }
    // The operator took the flagged fruit away (or separated them): their places are free.
    void forgetFlagged() { flagged_.clear(); }

    // Why the fruit of `found` that nobody will pick stay (not located, each flag, outside every
    // grade, given up), with how many: what the operator must take away by hand.
    std::map<std::string, int> whyLeft(const std::vector<Detection>& found) const;

    // Where a retry grasps: attempt 1 at the learned height, then +1, -1, +2, -2 ... steps.
    double searchOffsetMm(int attempt) const;

  private:
    struct Place {
        Eigen::Vector2d at;
        int unseen = 0;
    };
    bool near(const std::vector<Place>& places, const Eigen::Vector2d& at) const;
    void freeEmptyPlaces(const std::vector<Detection>& found);
    LeftFruit retryEnded(const std::vector<Detection>& found, const PendingRetry& retry);
    void leaveFlagged(const std::vector<Detection>& found, std::vector<LeftFruit>& left);
    std::vector<int> candidates(const std::vector<Detection>& found,
                                const std::optional<PendingRetry>& retry,
                                const PickContext& context) const;

    PickerConfig config_;
    std::vector<Place> givenUp_, outOfGrade_, flagged_;
};

} // namespace sorter
