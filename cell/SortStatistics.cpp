// The statistics as a fold over finished tests and attempts.
#include "cell/SortStatistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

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

void SortStatistics::addTest(const CycleReport& r) {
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

double SortStatistics::fruitPerMinute() const {
    const double t = std::accumulate(cycleTimesS.begin(), cycleTimesS.end(), 0.0);
    return t > 0 ? total().sorted * 60.0 / t : 0;
}

} // namespace sorter
