// The statistics as a fold over finished tests and attempts, without threads: Table 5's counts per
// bin, the tests outside every grade, the first-attempt rate, cycle times and their percentiles.
#include "cell/FruitRecords.h"
#include "cell/SortStatistics.h"

#include <QtTest>

using namespace sorter;

namespace {

CycleReport test(int bin, bool positioned, bool grasped, bool sorted, bool classified) {
    CycleReport r;
    r.countedBin = bin;
    r.positioned = positioned;
    r.grasped = grasped;
    r.sorted = sorted;
    r.classified = classified;
    return r;
}

} // namespace

class TestSortStatistics : public QObject {
    Q_OBJECT
  private slots:
    void countsEachTestUnderItsBin();
    void outsideEveryGradeIsCountedApartAndJudgedAgain();
    void flaggedFruitCountInTheirBinOrApart();
    void aFlaggedReportTakenBackLeavesNoTrace();
    void fruitAreCountedByTheirMeasuredStageAndColourIndex();
    void aWithdrawnReportLeavesTheColourCountsAsTheyWere();
    void flaggedReportsAreTakenBackOrReleasedForTheRecords();
    void flaggedReportsRecordedAtRestCanStillBeTakenBack();
    void eachEndOfATestHasItsOutcomeOnFile();
    void attemptsGiveTheFirstAttemptRateAndCycleTimes();
    void percentilesAreNearestRank();
    void emptyStatisticsAreZeroNotNan();
};

void TestSortStatistics::countsEachTestUnderItsBin() {
    SortStatistics s;
    s.addTest(test(0, true, true, true, true));
    s.addTest(test(0, true, false, false, true));   // missed after its attempts
    s.addTest(test(2, false, false, false, false)); // out of reach, misjudged
    s.addTest(test(1, true, true, false, false));   // held, dropped in the wrong bin
    QCOMPARE(s.perClass[0].tests, 2);
    QCOMPARE(s.perClass[0].grasped, 1);
    QCOMPARE(s.perClass[0].sorted, 1);
    QCOMPARE(s.perClass[0].classified, 2);
    QCOMPARE(s.perClass[1].tests, 1);
    QCOMPARE(s.perClass[1].sorted, 0);
    QCOMPARE(s.perClass[2].positioned, 0);
    const ClassCounts t = s.total();
    QCOMPARE(t.tests, 4);
    QCOMPARE(t.positioned, 3);
    QCOMPARE(t.grasped, 2);
    QCOMPARE(t.sorted, 1);
    QCOMPARE(t.classified, 2);
    QCOMPARE(s.outOfGrade, 0);
}

void TestSortStatistics::outsideEveryGradeIsCountedApartAndJudgedAgain() {
    SortStatistics s;
    for (int k = 0; k < 3; ++k) {
        s.addSkipped();
        s.addTest(test(-1, false, false, false, false));
    }
    s.addTest(test(kBinCount, false, false, false, false)); // no such bin: belongs nowhere
    QCOMPARE(s.outOfGrade, 4);
    QCOMPARE(s.total().tests, 0);
    QCOMPARE(s.skipped, 3);
    s.judgeAgain(2); // a wider grade table: two of them are sorted now
    QCOMPARE(s.outOfGrade, 2);
    QCOMPARE(s.skipped, 1);
}

void TestSortStatistics::flaggedFruitCountInTheirBinOrApart() {
    SortStatistics s;
    CycleReport inBin = test(1, true, false, false, true); // simulation: it belonged in bin 2
    inBin.flagged = true;
    CycleReport nowhere = test(-1, false, false, false, false); // hardware: no bin known
    nowhere.flagged = true;
    s.addTest(inBin);
    s.addTest(nowhere);
    s.addTest(nowhere);
    QCOMPARE(s.perClass[1].tests, 1); // a test its bin failed
    QCOMPARE(s.perClass[1].sorted, 0);
    QCOMPARE(s.flagged, 2);
    QCOMPARE(s.outOfGrade, 0); // not mistaken for fruit rightly left outside every grade
}

void TestSortStatistics::aFlaggedReportTakenBackLeavesNoTrace() {
    // A fruit left flagged (merged with its neighbour), clear a few frames later and taken: the
    // report is taken back, whichever count it went to, and the target's test stands alone.
    SortStatistics s;
    s.addTest(test(0, true, true, true, true));
    const SortStatistics before = s;
    CycleReport inBin = test(1, true, false, false, true);
    inBin.flagged = true;
    CycleReport nowhere = test(-1, false, false, false, false);
    nowhere.flagged = true;
    CycleReport noFruit = nowhere; // simulation: nothing lay there (a piece of a split)
    noFruit.simulated = true;
    noFruit.fruitId = -1;
    for (const CycleReport& r : {inBin, nowhere, noFruit}) {
        s.addSkipped();
        s.addTest(r);
    }
    QCOMPARE(s.flagged, 1);
    QCOMPARE(s.flaggedNoFruit, 1);
    QCOMPARE(s.perClass[1].tests, 1);
    for (const CycleReport& r : {inBin, nowhere, noFruit})
        s.withdraw(r);
    QCOMPARE(s.flagged, before.flagged);
    QCOMPARE(s.flaggedNoFruit, 0);
    QCOMPARE(s.skipped, before.skipped);
    for (int b = 0; b < kBinCount; ++b) {
        QCOMPARE(s.perClass[std::size_t(b)].tests, before.perClass[std::size_t(b)].tests);
        QCOMPARE(s.perClass[std::size_t(b)].positioned, before.perClass[std::size_t(b)].positioned);
        QCOMPARE(s.perClass[std::size_t(b)].classified, before.perClass[std::size_t(b)].classified);
    }
}

namespace {
CycleReport coloured(int bin, bool sorted, TomatoStage stage, double cci, int trueStage = -1) {
    CycleReport r = test(bin, true, sorted, sorted, true);
    r.colourMeasured = true;
    r.stage = int(stage);
    r.cci = cci;
    if (trueStage >= 0) {
        r.simulated = true;
        r.fruitId = 1;
        r.trueColourKnown = true;
        r.trueStage = trueStage;
    }
    return r;
}
} // namespace

void TestSortStatistics::fruitAreCountedByTheirMeasuredStageAndColourIndex() {
    SortStatistics s;
    s.addTest(coloured(2, true, TomatoStage::Red, 10, int(TomatoStage::Red)));
    s.addTest(coloured(2, false, TomatoStage::Red, 20, int(TomatoStage::LightRed)));
    s.addTest(coloured(-1, false, TomatoStage::Green, -6));        // left outside every grade
    s.addTest(coloured(1, true, TomatoStage::Pink, std::nan(""))); // no CCI (L* b* near 0)
    CycleReport grey = test(0, true, true, true, true);            // its colour not measured
    s.addTest(grey);
    const StageCounts& red = s.perStage[std::size_t(TomatoStage::Red)];
    QCOMPARE(red.fruit, 2);
    QCOMPARE(red.sorted, 1);
    QCOMPARE(red.stageKnown, 2); // simulated, truth known: one at the stage, one light red
    QCOMPARE(red.stageRight, 1);
    QCOMPARE(s.perStage[std::size_t(TomatoStage::Green)].fruit, 1);      // counted, though left
    QCOMPARE(s.perStage[std::size_t(TomatoStage::Green)].stageKnown, 0); // hardware: no truth
    QCOMPARE(s.perStage[std::size_t(TomatoStage::Pink)].sorted, 1);
    QCOMPARE(s.perStage[std::size_t(TomatoStage::Breakers)].fruit, 0);
    QCOMPARE(s.colourMeasured, 4);
    // The colour index over the three that have one: 10, 20, -6.
    QCOMPARE(s.cciCount, 3);
    QCOMPARE(s.meanCci(), 8.0);
    // Sample sd: deviations 2, 12, -14; (4 + 144 + 196) / 2 = 172.
    QVERIFY(std::abs(s.sdCci() - std::sqrt(172.0)) < 1e-12);
}

void TestSortStatistics::aWithdrawnReportLeavesTheColourCountsAsTheyWere() {
    SortStatistics s;
    s.addTest(coloured(2, true, TomatoStage::Red, 10, int(TomatoStage::Red)));
    const SortStatistics before = s;
    CycleReport left = coloured(1, false, TomatoStage::Turning, 4, int(TomatoStage::Turning));
    left.flagged = true;
    CycleReport noFruit = left; // simulation: nothing lay there
    noFruit.fruitId = -1;
    noFruit.countedBin = -1;
    for (const CycleReport& r : {left, noFruit}) {
        s.addSkipped();
        s.addTest(r);
    }
    QCOMPARE(s.perStage[std::size_t(TomatoStage::Turning)].fruit, 1); // not the piece
    for (const CycleReport& r : {left, noFruit})
        s.withdraw(r);
    for (int k = 0; k < kTomatoStages; ++k) {
        QCOMPARE(s.perStage[std::size_t(k)].fruit, before.perStage[std::size_t(k)].fruit);
        QCOMPARE(s.perStage[std::size_t(k)].stageRight, before.perStage[std::size_t(k)].stageRight);
    }
    QCOMPARE(s.colourMeasured, before.colourMeasured);
    QCOMPARE(s.cciCount, 1);
    QCOMPARE(s.meanCci(), 10.0);
    QCOMPARE(s.sdCci(), 0.0); // one value: no spread
}

namespace {
// Two fruit left flagged, at (100, 50) and (-80, 10) mm.
std::pair<CycleReport, CycleReport> twoLeftFlagged() {
    CycleReport a = test(-1, false, false, false, false);
    a.flagged = true;
    CycleReport b = a;
    a.tableMm = {100, 50, 20};
    b.tableMm = {-80, 10, 20};
    return {a, b};
}
} // namespace

void TestSortStatistics::flaggedReportsAreTakenBackOrReleasedForTheRecords() {
    // Two fruit left flagged: one taken three targets later where it lay (taken back: never
    // recorded), the other not taken in kMemory targets (released: recorded once).
    const auto [a, b] = twoLeftFlagged();
    FlaggedReports held;
    held.hold(a);
    held.hold(b);
    std::vector<CycleReport> released;
    const double radius = 15;
    for (int k = 0; k < 2; ++k)
        QVERIFY(!held.target({0, -100}, radius, released));     // other fruit
    const auto back = held.target({104, 47}, radius, released); // 5 mm off
    QVERIFY(back);
    QCOMPARE(back->report.tableMm.x(), 100.0);
    QVERIFY(!back->recorded);
    QCOMPARE(held.size(), std::size_t(1));
    QVERIFY(released.empty());
    // b has aged 3 targets; 7 more keep it, the 8th releases it (older than kMemory = 10).
    for (int k = 0; k < FlaggedReports::kMemory - 3; ++k)
        QVERIFY(!held.target({0, -100}, radius, released));
    QVERIFY(released.empty());
    QVERIFY(!held.target({-80, 10}, 0.0, released)); // a radius of 0 matches nothing
    QCOMPARE(released.size(), std::size_t(1));
    QCOMPARE(released[0].tableMm.x(), -80.0);
    QCOMPARE(held.size(), std::size_t(0));
    // Released all at once (the table cleared): each once.
    held.hold(a);
    held.hold(b);
    QCOMPARE(held.releaseAll().size(), std::size_t(2));
    QCOMPARE(held.releaseAll().size(), std::size_t(0));
}

void TestSortStatistics::flaggedReportsRecordedAtRestCanStillBeTakenBack() {
    // The loop at rest (a Stop): both recorded, both still held. Started again, a is taken: its
    // report comes out of the statistics and it says it was recorded; b ages out without being
    // recorded a second time.
    const auto [a, b] = twoLeftFlagged();
    FlaggedReports held;
    held.hold(a);
    held.hold(b);
    QCOMPARE(held.recordAll().size(), std::size_t(2));
    QCOMPARE(held.recordAll().size(), std::size_t(0)); // once
    QCOMPARE(held.size(), std::size_t(2));
    held.hold(a); // a third, left after the Stop: not yet recorded
    std::vector<CycleReport> released;
    const auto back = held.target({100, 50}, 15, released);
    QVERIFY(back && back->recorded); // the first match: the one recorded at rest
    for (int k = 0; k <= FlaggedReports::kMemory; ++k)
        held.target({0, -100}, 15, released);
    QCOMPARE(released.size(), std::size_t(1)); // the third only: b was recorded at rest
    QCOMPARE(held.size(), std::size_t(0));
}

void TestSortStatistics::eachEndOfATestHasItsOutcomeOnFile() {
    CycleReport r = test(0, true, true, true, true);
    r.grade = 0;
    r.bin = 0;
    QCOMPARE(outcomeOf(r), QStringLiteral("sorted"));
    r.grasped = false;
    r.bin = -1;
    r.reason = "not held after 3 attempts";
    QCOMPARE(outcomeOf(r), QStringLiteral("missed"));
    r.reason = "cannot be reached: beyond the arm's reach";
    QCOMPARE(outcomeOf(r), QStringLiteral("missed")); // the words do not decide: the flag does
    r.unreachable = true;
    QCOMPARE(outcomeOf(r), QStringLiteral("unreachable"));
    r.unreachable = false;
    r.flagged = true;
    r.reason = "flagged (merged): ...";
    QCOMPARE(outcomeOf(r), QStringLiteral("flagged"));
    r.grade = -1; // flagged wins over the grade it was measured at
    QCOMPARE(outcomeOf(r), QStringLiteral("flagged"));
    r.flagged = false;
    QCOMPARE(outcomeOf(r), QStringLiteral("out_of_grade"));
    GradeTable table = GradeTable::threeClass();
    r.flagged = true;
    const FruitRecord f = recordOf(r, table, QStringLiteral("cell-2"));
    QCOMPARE(f.outcome, QStringLiteral("flagged"));
    QCOMPARE(f.bin, -1);
    QCOMPARE(f.cell, QStringLiteral("cell-2"));
    QCOMPARE(f.reason, QStringLiteral("flagged (merged): ..."));
}

void TestSortStatistics::attemptsGiveTheFirstAttemptRateAndCycleTimes() {
    SortStatistics s;
    // Motion and the processing the arm waited for (of all the processing, the bound).
    auto timing = [](double motion, double waited, double all, double bound) {
        return CycleTiming{motion, waited, all, bound};
    };
    s.addAttempt(timing(1.75, 0.25, 0.25, 1.5), 1, true); // taken at once
    s.addAttempt(timing(1.5, 0, 0.125, 1.25), 1, false);  // missed ...
    s.addAttempt(timing(2.5, 0, 0.0625, 2.0), 2, true);   // ... taken at the second attempt
    s.addAttempt(timing(0.75, 0.25, 0.5, 0.5), 1, false);
    QCOMPARE(s.attempts, 4);
    QCOMPARE(s.firstAttemptGrasps, 1);
    QCOMPARE(s.cycleTimesS.size(), std::size_t(4));
    // The cycle is the motion and the processing waited for; what overlapped the motion is not
    // in it.
    QCOMPARE(s.meanCycleS(), 7.0 / 4);
    QCOMPARE(s.mean(&CycleTiming::motionS), 6.5 / 4);
    QCOMPARE(s.mean(&CycleTiming::processingS), 0.5 / 4);
    QCOMPARE(s.mean(&CycleTiming::processingAllS), 0.9375 / 4);
    QCOMPARE(s.mean(&CycleTiming::lowerBoundS), 5.25 / 4);
    QCOMPARE(s.percentile(&CycleTiming::lowerBoundS, 50), 1.25);
    // Two sorted fruit over 7 s of cycles: 60 * 2 / 7 a minute.
    s.addTest(test(0, true, true, true, true));
    s.addTest(test(1, true, true, true, true));
    QCOMPARE(s.fruitPerMinute(), 120.0 / 7);
}

void TestSortStatistics::percentilesAreNearestRank() {
    SortStatistics s;
    for (int k = 20; k >= 1; --k) // out of order on purpose
        s.addAttempt(CycleTiming{double(k), 0, 0, 0}, 1, true);
    QCOMPARE(s.percentileCycleS(95), 19.0); // rank ceil(0.95 * 20) = 19
    QCOMPARE(s.percentileCycleS(50), 10.0);
    QCOMPARE(s.percentileCycleS(100), 20.0);
    QCOMPARE(s.percentileCycleS(0), 1.0); // the rank is at least 1
}

void TestSortStatistics::emptyStatisticsAreZeroNotNan() {
    const SortStatistics s;
    QCOMPARE(s.meanCycleS(), 0.0);
    QCOMPARE(s.percentileCycleS(95), 0.0);
    QCOMPARE(s.fruitPerMinute(), 0.0);
    QCOMPARE(s.total().tests, 0);
    QCOMPARE(s.meanCci(), 0.0);
    QCOMPARE(s.sdCci(), 0.0);
}

QTEST_GUILESS_MAIN(TestSortStatistics)
#include "tst_sortstatistics.moc"
