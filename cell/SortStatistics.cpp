// The statistics as a fold over finished tests and attempts.
#include "cell/SortStatistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace sorter {

namespace {
double nearestRank(std::vector<double> v, double p) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    const std::size_t k =
        std::size_t(std::clamp(std::ceil(p / 100.0 * double(v.size())), 1.0, double(v.size())));
    return v[k - 1];
}
} // namespace

void SortStatistics::countColour(const CycleReport& r, int sign) {
    if (!r.colourMeasured || (r.flagged && r.simulated && r.fruitId < 0))
        return;
    colourMeasured += sign;
    if (r.stage >= 0 && r.stage < kTomatoStages) {
        StageCounts& s = perStage[std::size_t(r.stage)];
        s.fruit += sign;
        s.sorted += r.sorted ? sign : 0;
        if (r.simulated && r.trueColourKnown) {
            s.stageKnown += sign;
            s.stageRight += r.stage == r.trueStage ? sign : 0;
        }
    }
    if (std::isfinite(r.cci)) {
        cciCount += sign;
        cciSum += sign * r.cci;
        cciSumSq += sign * r.cci * r.cci;
    }
}

void SortStatistics::addTest(const CycleReport& r) {
    countColour(r, +1);
    if (r.countedBin < 0 || r.countedBin >= kBinCount) {
        if (r.flagged && r.simulated && r.fruitId < 0)
            ++flaggedNoFruit;
        else if (r.flagged)
            ++flagged; // left, and its grade not known
        else
            ++outOfGrade; // left, and rightly: it belongs in no bin
        return;
    }
    ClassCounts& c = perClass[std::size_t(r.countedBin)];
    ++c.tests;
    c.positioned += r.positioned;
    c.grasped += r.grasped;
    c.sorted += r.sorted;
    c.classified += r.classified;
}

void SortStatistics::withdraw(const CycleReport& r) {
    --skipped;
    countColour(r, -1);
    if (r.countedBin < 0 || r.countedBin >= kBinCount) {
        --(r.flagged && r.simulated && r.fruitId < 0 ? flaggedNoFruit
           : r.flagged                               ? flagged
                                                     : outOfGrade);
        return;
    }
    ClassCounts& c = perClass[std::size_t(r.countedBin)];
    --c.tests;
    c.positioned -= r.positioned;
    c.grasped -= r.grasped;
    c.sorted -= r.sorted;
    c.classified -= r.classified;
}

void SortStatistics::addAttempt(const CycleTiming& timing, int attempt, bool fruitLeftTable) {
    cycleTimesS.push_back(timing.cycleS());
    timings.push_back(timing);
    ++attempts;
    if (fruitLeftTable && attempt == 1)
        ++firstAttemptGrasps;
}

void SortStatistics::judgeAgain(int count) {
    outOfGrade -= count;
    skipped -= count;
}

ClassCounts SortStatistics::total() const {
    ClassCounts t;
    for (const ClassCounts& c : perClass) {
        t.tests += c.tests;
        t.positioned += c.positioned;
        t.grasped += c.grasped;
        t.sorted += c.sorted;
        t.classified += c.classified;
    }
    return t;
}

double SortStatistics::meanCycleS() const {
    if (cycleTimesS.empty())
        return 0;
    return std::accumulate(cycleTimesS.begin(), cycleTimesS.end(), 0.0) /
           double(cycleTimesS.size());
}

double SortStatistics::percentileCycleS(double p) const {
    return nearestRank(cycleTimesS, p);
}

double SortStatistics::mean(double CycleTiming::*part) const {
    if (timings.empty())
        return 0;
    double sum = 0;
    for (const CycleTiming& t : timings)
        sum += t.*part;
    return sum / double(timings.size());
}

double SortStatistics::percentile(double CycleTiming::*part, double p) const {
    std::vector<double> v;
    v.reserve(timings.size());
    for (const CycleTiming& t : timings)
        v.push_back(t.*part);
    return nearestRank(std::move(v), p);
}

double SortStatistics::meanCci() const {
    return cciCount > 0 ? cciSum / cciCount : 0;
}

double SortStatistics::sdCci() const {
    if (cciCount < 2)
        return 0;
    const double m = meanCci();
    return std::sqrt(std::max(0.0, (cciSumSq - cciCount * m * m) / (cciCount - 1)));
}

double SortStatistics::fruitPerMinute() const {
    const double t = std::accumulate(cycleTimesS.begin(), cycleTimesS.end(), 0.0);
    return t > 0 ? total().sorted * 60.0 / t : 0;
}

std::optional<FlaggedReports::Taken> FlaggedReports::target(const Eigen::Vector2d& tableXy,
                                                            double matchRadiusMm,
                                                            std::vector<CycleReport>& released) {
    std::optional<Taken> taken;
    for (auto it = held_.begin(); it != held_.end(); ++it)
        if ((it->report.tableMm.head<2>() - tableXy).norm() < matchRadiusMm) {
            taken = Taken{std::move(it->report), it->recorded};
            held_.erase(it);
            break;
        }
    for (Held& h : held_)
        ++h.targetsSince;
    std::erase_if(held_, [&](Held& h) {
        if (h.targetsSince <= kMemory)
            return false;
        if (!h.recorded)
            released.push_back(std::move(h.report));
        return true;
    });
    return taken;
}

std::vector<CycleReport> FlaggedReports::recordAll() {
    std::vector<CycleReport> out;
    for (Held& h : held_)
        if (!std::exchange(h.recorded, true))
            out.push_back(h.report);
    return out;
}

std::vector<CycleReport> FlaggedReports::releaseAll() {
    std::vector<CycleReport> out = recordAll();
    held_.clear();
    return out;
}

} // namespace sorter
