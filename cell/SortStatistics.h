// The paper's Table 5 and the cycle times, built from the cell's finished tests: a value with no
// threads and no clock, which the loop feeds and publishes as copies.
#pragma once

#include "core/Grading.h"
#include "core/vision/Colour.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sorter {

// A cycle's time: the arm's motion, and the processing the arm stood waiting for (a frame taken
// on the arm's way to the bin is processed while it moves: only what outlasts the rest of the
// motion counts). cycle = motion + processing. Also all of that processing, and the cycle's lower
// bound (cycleLowerBoundS: the unavoidable legs at the servos' speed limits).
struct CycleTiming {
    double motionS = 0;
    double processingS = 0;    // waited for
    double processingAllS = 0; // all of it, overlapped or not
    double lowerBoundS = 0;
    double cycleS() const { return motionS + processingS; }
};

// One finished test: a fruit sorted, missed after its attempts, or left (out of reach, outside
// every grade).
struct CycleReport {
    int fruitId = -1;                         // simulation: the scene's id
    int trueGrade = -1;                       // simulation
    double trueDiameterMm = 0;                // simulation
    int grade = -1;                           // as detected
    double diameterMm = 0, sensorAreaMm2 = 0; // as measured
    double flattening = 1;                    // centre height over equatorial radius, as taken
    // Its colour as the detector measured it: CIELAB hue (deg) and chroma of its mean colour, and
    // the share of its pixels in the profile's fruit colours.
    double hueDeg = 0, chroma = 0, fruitColourShare = 0;
    // Its skin's colour after white balance, where measured: the USDA stage (0 green ... 5 red)
    // and CCI.
    bool colourMeasured = false;
    int stage = 0;
    double cci = 0, skinHueDeg = 0;
    bool trueColourKnown = false; // simulation: the skin's true stage below holds
    int trueStage = 0;
    std::vector<std::uint8_t> thumbnailJpeg; // the fruit as chosen, when thumbnails are kept
    Eigen::Vector3d tableMm = Eigen::Vector3d::Zero();
    int attempt = 1;
    bool positioned = false, grasped = false, sorted = false;
    // Whether the detected grade was the true one (simulation; on hardware it cannot be checked
    // and counts as classified).
    bool classified = false;
    // The bin it is counted under: where it belongs (simulation; where it was sent when it
    // belongs nowhere) or where it was sent (hardware). -1: it belongs in no bin, and was rightly
    // left.
    int countedBin = -1;
    int bin = -1;             // where it was put (-1: nowhere)
    int trueBin = -1;         // simulation: where it belongs (-1: in none, or not known)
    bool simulated = false;   // whether the truth fields hold
    bool flagged = false;     // left because the detector flagged it (merged, partial, ...)
    bool unreachable = false; // left because no plan reaches it (the reason says why)
    std::string reason;
    double cycleTimeS = 0; // timing.cycleS()
    CycleTiming timing;
    std::int64_t endedMsUtc = 0; // when the test ended, ms since 1970 UTC (0: not known)
};

struct ClassCounts {
    int tests = 0, positioned = 0, grasped = 0, sorted = 0, classified = 0;
};

// The fruit at one tomato stage, as measured: finished tests (sorted or left), those sorted, and
// in simulation those whose measured stage was the true one (of those whose truth is known).
struct StageCounts {
    int fruit = 0, sorted = 0, stageKnown = 0, stageRight = 0;
};

struct SortStatistics {
    std::array<ClassCounts, kBinCount> perClass{};
    // By the skin's colour as measured, over every finished test whose colour was measured
    // (flagged detections where no fruit lay aside): per tomato stage, and the colour index's
    // sum and sum of squares (its mean and spread; kept as sums so a withdrawn test can be
    // taken out).
    std::array<StageCounts, kTomatoStages> perStage{};
    int colourMeasured = 0, cciCount = 0;
    double cciSum = 0, cciSumSq = 0;
    std::vector<double> cycleTimesS;  // every cycle, failed attempts included
    std::vector<CycleTiming> timings; // the same cycles, in parts
    int attempts = 0, firstAttemptGrasps = 0, skipped = 0;
    int outOfGrade = 0; // fruit left on the table because they are outside every grade (and are)
    // Fruit left flagged by the detector that are counted in no bin (on hardware; in simulation
    // only those that belong in none): the others are tests their bin failed.
    int flagged = 0;
    // In simulation: flagged detections left where no fruit lay (a piece of a split, the table):
    // no fruit, so in no count of fruit.
    int flaggedNoFruit = 0;
    double graspHeightCorrectionMm = 0;
    bool simulated = false;

    // A test ended.
    void addTest(const CycleReport& report);
    // A grasp was made and its outcome seen: its cycle's time, and whether the fruit left the
    // table.
    void addAttempt(const CycleTiming& timing, int attempt, bool fruitLeftTable);
    // A fruit left without an attempt (out of reach, outside every grade).
    void addSkipped() { ++skipped; }
    // A fruit reported left (flagged) was clear in a later frame and taken as a target: that
    // report is taken back (its test is the target's).
    void withdraw(const CycleReport& r);
    // `count` fruit left as outside every grade are judged again (the grading changed): they no
    // longer count as left.
    void judgeAgain(int count);

    ClassCounts total() const;
    double meanCycleS() const;
    double percentileCycleS(double p) const; // nearest rank; 0 without cycles
    // The same of one part of the cycles' timings.
    double mean(double CycleTiming::*part) const;
    double percentile(double CycleTiming::*part, double p) const;
    double fruitPerMinute() const; // sorted fruit over the time of all cycles
    double meanCci() const;        // 0 without a measured CCI
    double sdCci() const;          // sample standard deviation; 0 under two

  private:
    void countColour(const CycleReport& r, int sign); // sign +1: add, -1: withdraw
};

// Reports of fruit left flagged (merged, cut by the arm's outline...), held while the same fruit
// may yet be taken: a target within the match radius of one, within the next kMemory targets, is
// that fruit (its report is taken back); one not taken since is left for good (released: for
// the records). The loop at rest records them all but keeps them (after a Stop the fruit may
// still be taken: its report then comes out of the statistics, its record stays); a table
// cleared or the statistics reset release and forget them.
class FlaggedReports {
  public:
    static constexpr int kMemory = 10;
    void hold(const CycleReport& report) { held_.push_back({report, 0, false}); }
    struct Taken {
        CycleReport report;
        bool recorded = false; // its record was written already (at rest)
    };
    // A target chosen at `tableXy`: the held report it takes back, if any. Each other held
    // report ages by one target; those older than kMemory leave, the unrecorded ones appended
    // to `released`.
    std::optional<Taken> target(const Eigen::Vector2d& tableXy, double matchRadiusMm,
                                std::vector<CycleReport>& released);
    // The reports not yet recorded, now marked recorded; all stay held.
    std::vector<CycleReport> recordAll();
    // The reports not yet recorded; none stays held.
    std::vector<CycleReport> releaseAll();
    std::size_t size() const { return held_.size(); }

  private:
    struct Held {
        CycleReport report;
        int targetsSince = 0;
        bool recorded = false;
    };
    std::vector<Held> held_;
};

} // namespace sorter
