// The statistics as a fold over finished tests and attempts.
#include "cell/SortStatistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sorter {

void SortStatistics::addTest(const CycleReport& r) {
    if (r.countedBin < 0 || r.countedBin >= kBinCount) {
        if (r.flagged)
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

void SortStatistics::addAttempt(double cycleTimeS, int attempt, bool fruitLeftTable) {
    cycleTimesS.push_back(cycleTimeS);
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
    if (cycleTimesS.empty())
        return 0;
    std::vector<double> v = cycleTimesS;
    std::sort(v.begin(), v.end());
    // Nearest rank.
    const std::size_t k =
        std::size_t(std::clamp(std::ceil(p / 100.0 * double(v.size())), 1.0, double(v.size())));
    return v[k - 1];
}

double SortStatistics::fruitPerMinute() const {
    const double t = std::accumulate(cycleTimesS.begin(), cycleTimesS.end(), 0.0);
    return t > 0 ? total().sorted * 60.0 / t : 0;
}

} // namespace sorter
