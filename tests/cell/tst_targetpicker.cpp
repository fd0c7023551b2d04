// The choice of the next target, without threads: the orders, what is skipped, places given up and
// freed, retries first and higher, and reach failures with their reason. Plans come from the real
// planner on the paper arm and the default cell.
#include "cell/CellWorld.h"
#include "cell/CycleVerdict.h"
#include "cell/TargetPicker.h"

#include <QtTest>

using namespace sorter;

namespace {

// A located fruit of grade `grade` at (x, y) on the table (mm), its centre 30 mm up.
Detection fruit(double x, double y, double diameterMm = 60, int grade = 1) {
    Detection d;
    d.tableMm = Eigen::Vector3d(x, y, diameterMm / 2);
    d.diameterMm = diameterMm;
    d.grade = grade;
    d.located = true;
    return d;
}

PickContext context() {
    PickContext c;
    c.T_base_table = CellLayout{}.T_base_table();
    c.now.jointsRad = c.pick.waitPose;
    c.binOf = [](int grade) { return grade; };
    return c;
}

double reachOf(const Detection& d) {
    return (CellLayout{}.T_base_table() * d.tableMm).head<2>().norm();
}

} // namespace

class TestTargetPicker : public QObject {
    Q_OBJECT
  private slots:
    void ordersNearestLargestLeftToRight_data();
    void ordersNearestLargestLeftToRight();
    void flaggedAndUnlocatedAreNeverChosen();
    void flaggedFruitAreLeftOnceWhenNothingElseCanBeTaken();
    void outOfGradeIsLeftOnceWithTheReasonAndJudgedAgain();
    void aPlaceGivenUpIsSkippedUntilItHasBeenEmpty();
    void reachFailuresAreLeftWithTheReasonAndGivenUp();
    void aRetryGoesFirstAndGraspsHigherThenLower();
    void aRetryWhoseFruitVanishedEndsItsTest();
    void aRetryOutOfReachEndsAsTheRetry();
    void aCycleIsHeldRetriedOrGivenUpByWhatIsSeen();
    void theFruitLeftAreCountedByWhy();
};

void TestTargetPicker::ordersNearestLargestLeftToRight_data() {
    QTest::addColumn<int>("order");
    QTest::addColumn<int>("expected");
    // Three fruit within reach: a (nearest the base, smallest, middle), b (largest, rightmost),
    // c (leftmost, farthest).
    QTest::newRow("nearest first") << int(TargetOrder::NearestFirst) << 0;
    QTest::newRow("largest first") << int(TargetOrder::LargestFirst) << 1;
    QTest::newRow("left to right") << int(TargetOrder::LeftToRight) << 2;
}

void TestTargetPicker::ordersNearestLargestLeftToRight() {
    QFETCH(int, order);
    QFETCH(int, expected);
    const std::vector<Detection> found = {fruit(0, -90, 55), fruit(50, -70, 75),
                                          fruit(-60, -60, 60)};
    QVERIFY(reachOf(found[0]) < reachOf(found[1]) && reachOf(found[0]) < reachOf(found[2]));
    PickerConfig config;
    config.order = TargetOrder(order);
    TargetPicker picker(config);
    const PickChoice c = picker.choose(found, std::nullopt, context());
    QVERIFY(c.target);
    QCOMPARE(c.target->index, expected);
    QVERIFY(c.left.empty());
    QCOMPARE(c.target->attempt, 1);
    QVERIFY(!c.target->isRetry);
    QCOMPARE(c.target->bin, 1);
    QVERIFY(!c.target->plan.steps.empty());
    // The grasp point is the detection in the base frame, at the detected height.
    const Eigen::Vector3d base = CellLayout{}.T_base_table() * found[std::size_t(expected)].tableMm;
    QVERIFY((c.target->baseMm - base).norm() < 1e-9);
}

void TestTargetPicker::flaggedAndUnlocatedAreNeverChosen() {
    std::vector<Detection> found = {fruit(0, -90), fruit(40, -80), fruit(-50, -70)};
    found[0].flags = kFlagPartial;
    found[1].located = false;
    TargetPicker picker;
    const PickChoice c = picker.choose(found, std::nullopt, context());
    QVERIFY(c.target);
    QCOMPARE(c.target->index, 2);
    QVERIFY(c.left.empty()); // not yet tests: a flag may clear once a neighbour is taken
}

void TestTargetPicker::flaggedFruitAreLeftOnceWhenNothingElseCanBeTaken() {
    std::vector<Detection> found = {fruit(0, -90), fruit(40, -80), fruit(-50, -70),
                                    fruit(60, -120)};
    found[0].flags = kFlagMerged | kFlagNotRound;
    found[1].located = false;
    found[2].flags = kFlagTooLarge;
    found[3].flags = kFlagNotFruit | kFlagNotRound; // a bolt, a leaf: no fruit, no test
    TargetPicker picker;
    const PickChoice c = picker.choose(found, std::nullopt, context());
    QVERIFY(!c.target);
    QCOMPARE(c.left.size(), std::size_t(2)); // the flagged fruit that are located
    QCOMPARE(c.left[0].why, LeftFruit::Why::Flagged);
    QCOMPARE(c.left[0].detection.tableMm, found[0].tableMm);
    QVERIFY2(c.left[0].reason.find("flagged (merged, not_round)") == 0, c.left[0].reason.c_str());
    QVERIFY(c.left[0].reason.find("by hand") != std::string::npos);
    QCOMPARE(c.left[1].detection.tableMm, found[2].tableMm);
    QVERIFY(!c.left[0].retry && !c.left[1].retry);
    QVERIFY(picker.leftFlaggedAt(Eigen::Vector2d(-50, -70)));
    QVERIFY(picker.anyLeft());
    // The next frames: the same fruit are not left again, a few millimetres off included.
    found[0].tableMm.x() += 6;
    QVERIFY(picker.choose(found, std::nullopt, context()).left.empty());
    // The operator took the first away: its place is free after the frames it takes.
    const std::vector<Detection> rest = {found[2]};
    for (int i = 0; i < picker.config().freedAfterFrames; ++i)
        QVERIFY(picker.choose(rest, std::nullopt, context()).left.empty());
    QVERIFY(!picker.leftFlaggedAt(found[0].tableMm.head<2>()));
    // Laid back, it is a new test; after forgetFlagged() both are.
    QCOMPARE(picker.choose(found, std::nullopt, context()).left.size(), std::size_t(1));
    picker.forgetFlagged();
    QCOMPARE(picker.choose(found, std::nullopt, context()).left.size(), std::size_t(2));
}

void TestTargetPicker::outOfGradeIsLeftOnceWithTheReasonAndJudgedAgain() {
    const std::vector<Detection> found = {fruit(0, -90, 95, -1), fruit(40, -80)};
    TargetPicker picker;
    PickChoice c = picker.choose(found, std::nullopt, context());
    QVERIFY(c.target);
    QCOMPARE(c.target->index, 1);
    QCOMPARE(c.left.size(), std::size_t(1));
    QCOMPARE(c.left[0].why, LeftFruit::Why::OutOfGrade);
    QVERIFY2(c.left[0].reason.find("outside every grade (95.0 mm)") != std::string::npos,
             c.left[0].reason.c_str());
    QVERIFY(!c.left[0].retry);
    QCOMPARE(picker.outOfGradeCount(), 1);
    // The next frame: the same fruit is not left (nor counted) again.
    c = picker.choose(found, std::nullopt, context());
    QVERIFY(c.left.empty());
    QVERIFY(picker.leftOutOfGradeAt(Eigen::Vector2d(0, -90)));
    // The grading changed: it is judged again.
    picker.forgetOutOfGrade();
    c = picker.choose(found, std::nullopt, context());
    QCOMPARE(c.left.size(), std::size_t(1));
}

void TestTargetPicker::aPlaceGivenUpIsSkippedUntilItHasBeenEmpty() {
    const Detection kept = fruit(0, -90), other = fruit(40, -80);
    TargetPicker picker;
    picker.giveUp(kept.tableMm.head<2>());
    // A detection within the match radius of the place is that fruit: skipped.
    Detection moved = kept;
    moved.tableMm.x() += 8;
    PickChoice c = picker.choose({moved, other}, std::nullopt, context());
    QVERIFY(c.target);
    QCOMPARE(c.target->index, 1);
    QVERIFY(c.left.empty());
    // Two frames without a fruit there keep the place; the third frees it.
    for (int k = 0; k < 2; ++k) {
        picker.choose({other}, std::nullopt, context());
        QVERIFY(picker.givenUpAt(kept.tableMm.head<2>()));
    }
    picker.choose({other}, std::nullopt, context());
    QVERIFY(!picker.givenUpAt(kept.tableMm.head<2>()));
    c = picker.choose({kept, other}, std::nullopt, context());
    QCOMPARE(c.target->index, 0); // a fruit put there again is taken
}

void TestTargetPicker::reachFailuresAreLeftWithTheReasonAndGivenUp() {
    // 500 mm from the base: beyond the paper arm's reach.
    const std::vector<Detection> found = {fruit(0, 250, 60, 2), fruit(40, -80)};
    PickerConfig config;
    config.order = TargetOrder::LargestFirst; // the far one is tried first
    TargetPicker picker(config);
    QVERIFY(found[0].diameterMm == found[1].diameterMm); // same size: the order keeps the input's
    QVERIFY(reachOf(found[0]) > 400);
    PickChoice c = picker.choose(found, std::nullopt, context());
    QVERIFY(c.target);
    QCOMPARE(c.target->index, 1);
    QCOMPARE(c.left.size(), std::size_t(1));
    QCOMPARE(c.left[0].why, LeftFruit::Why::Unreachable);
    QCOMPARE(c.left[0].bin, 2);
    QVERIFY2(c.left[0].reason.rfind("cannot be reached: ", 0) == 0 &&
                 c.left[0].reason.size() > std::string("cannot be reached: ").size(),
             c.left[0].reason.c_str());
    QVERIFY(picker.givenUpAt(found[0].tableMm.head<2>()));
    // Counted once: the next frame skips it without a test.
    c = picker.choose(found, std::nullopt, context());
    QVERIFY(c.left.empty());
    // The arm changed: tried (and counted) again.
    picker.forgetGivenUp();
    c = picker.choose(found, std::nullopt, context());
    QCOMPARE(c.left.size(), std::size_t(1));
}

void TestTargetPicker::aRetryGoesFirstAndGraspsHigherThenLower() {
    PickerConfig config;
    config.retryHeightStepMm = 10;
    TargetPicker picker(config);
    QCOMPARE(picker.searchOffsetMm(1), 0.0);
    QCOMPARE(picker.searchOffsetMm(2), 10.0);
    QCOMPARE(picker.searchOffsetMm(3), -10.0);
    QCOMPARE(picker.searchOffsetMm(4), 20.0);
    QCOMPARE(picker.searchOffsetMm(5), -20.0);
    // The missed fruit is farther than the other, yet goes first; a jaw pushed it 6 mm.
    const std::vector<Detection> found = {fruit(0, -90), fruit(-60, -60)};
    QVERIFY(reachOf(found[0]) < reachOf(found[1]));
    PickContext ctx = context();
    ctx.graspHeightCorrectionMm = -3;
    const PendingRetry retry{Eigen::Vector2d(-60, -66), 1};
    const PickChoice c = picker.choose(found, retry, ctx);
    QVERIFY(c.target);
    QCOMPARE(c.target->index, 1);
    QVERIFY(c.target->isRetry);
    QCOMPARE(c.target->attempt, 2);
    QCOMPARE(c.target->heightOffsetMm, -3 + 10.0); // the learned height, one step higher
    const Eigen::Vector3d base = ctx.T_base_table * found[1].tableMm;
    QVERIFY((c.target->baseMm - base - Eigen::Vector3d(0, 0, 7)).norm() < 1e-9);
    QVERIFY(c.left.empty());
    // Attempt 3 goes lower.
    const PickChoice third = picker.choose(found, PendingRetry{retry.atMm, 2}, ctx);
    QCOMPARE(third.target->attempt, 3);
    QCOMPARE(third.target->heightOffsetMm, -3 - 10.0);
}

void TestTargetPicker::aRetryWhoseFruitVanishedEndsItsTest() {
    TargetPicker picker;
    const PickChoice c =
        picker.choose({fruit(40, -80)}, PendingRetry{Eigen::Vector2d(-60, -60), 2}, context());
    QVERIFY(c.target);
    QVERIFY(!c.target->isRetry);
    QCOMPARE(c.target->attempt, 1);
    QCOMPARE(c.left.size(), std::size_t(1));
    QCOMPARE(c.left[0].why, LeftFruit::Why::RetryVanished);
    QVERIFY(c.left[0].retry);
    QCOMPARE(c.left[0].attempt, 2);
    QVERIFY(c.left[0].reason.find("left the view") != std::string::npos);
    // Still there but cut by the image border now: not taken, and the test says why.
    TargetPicker second;
    Detection cut = fruit(-60, -60);
    cut.flags = kFlagPartial;
    const PickChoice flagged =
        second.choose({cut, fruit(40, -80)}, PendingRetry{Eigen::Vector2d(-60, -60), 2}, context());
    QCOMPARE(flagged.left.size(), std::size_t(1));
    QVERIFY2(flagged.left[0].reason.find("no longer taken: partial") != std::string::npos,
             flagged.left[0].reason.c_str());
    // Its test has ended: the same fruit usable again in the next frame is not a second test
    // (its place is given up until it has been gone for a few frames).
    const PickChoice next =
        second.choose({fruit(-60, -60), fruit(40, -80)}, std::nullopt, context());
    QVERIFY(next.target);
    QCOMPARE(next.target->index, 1);
    QVERIFY(next.left.empty());
    QVERIFY(second.givenUpAt(Eigen::Vector2d(-60, -60)));
    // With nothing else there, the same.
    TargetPicker third;
    const PickChoice empty =
        third.choose({}, PendingRetry{Eigen::Vector2d(-60, -60), 2}, context());
    QVERIFY(!empty.target);
    QCOMPARE(empty.left.size(), std::size_t(1));
    // Out of grade now (the grading changed): the retry's test ends as out of grade, once.
    TargetPicker fourth;
    const PickChoice out = fourth.choose({fruit(-60, -60, 95, -1)},
                                         PendingRetry{Eigen::Vector2d(-60, -60), 2}, context());
    QCOMPARE(out.left.size(), std::size_t(1));
    QCOMPARE(out.left[0].why, LeftFruit::Why::OutOfGrade);
    QVERIFY(out.left[0].retry);
}

void TestTargetPicker::aRetryOutOfReachEndsAsTheRetry() {
    // A grasp at the edge of the reach pushed the fruit out of it.
    TargetPicker picker;
    const Detection far = fruit(0, 250);
    const PickChoice c = picker.choose({far}, PendingRetry{far.tableMm.head<2>(), 1}, context());
    QVERIFY(!c.target);
    QCOMPARE(c.left.size(), std::size_t(1)); // not also "vanished"
    QCOMPARE(c.left[0].why, LeftFruit::Why::Unreachable);
    QVERIFY(c.left[0].retry);
    QCOMPARE(c.left[0].attempt, 2);
}

void TestTargetPicker::aCycleIsHeldRetriedOrGivenUpByWhatIsSeen() {
    CycleRules rules; // 3 attempts, learning, 20 mm
    const Eigen::Vector2d at(-100, -150);
    // Nothing within 20 mm of where it was: held. On a first attempt nothing is learned; on a
    // retry at another height, that height is.
    const std::vector<Detection> elsewhere{fruit(-100, -125)}; // 25 mm away
    CycleVerdict v = judgeCycle(at, 1, 0, 0, std::nullopt, elsewhere, rules);
    QCOMPARE(v.kind, CycleVerdict::Kind::Held);
    QVERIFY(!v.learnedCorrectionMm);
    v = judgeCycle(at, 2, 10, 0, std::nullopt, {}, rules);
    QCOMPARE(v.kind, CycleVerdict::Kind::Held);
    QCOMPARE(v.learnedCorrectionMm.value_or(-1), 10.0);
    v = judgeCycle(at, 2, 10, 10, std::nullopt, {}, rules); // already that height
    QVERIFY(!v.learnedCorrectionMm);
    rules.learnGraspHeight = false;
    QVERIFY(!judgeCycle(at, 2, 10, 0, std::nullopt, {}, rules).learnedCorrectionMm);
    rules.learnGraspHeight = true;

    // Still there (19 mm off, pushed by a jaw): tried again where it is now, the nearest one.
    const std::vector<Detection> pushed{fruit(0, 0), fruit(-100, -131), fruit(-100, -172)};
    v = judgeCycle(at, 1, 0, 0, std::nullopt, pushed, rules);
    QCOMPARE(v.kind, CycleVerdict::Kind::TryAgain);
    QCOMPARE(v.seenAt, 1);
    // ... until the last attempt: given up, saying after how many.
    v = judgeCycle(at, 3, -10, 0, std::nullopt, pushed, rules);
    QCOMPARE(v.kind, CycleVerdict::Kind::GiveUp);
    QCOMPARE(v.reason, std::string("still on the table after 3 attempts"));

    // The world's answer wins over the frame (simulation): held although a fruit is seen there
    // (another one rolled in), and missed although none is seen (hidden).
    QCOMPARE(judgeCycle(at, 1, 0, 0, false, pushed, rules).kind, CycleVerdict::Kind::Held);
    v = judgeCycle(at, 1, 0, 0, true, {}, rules);
    QCOMPARE(v.kind, CycleVerdict::Kind::TryAgain);
    QCOMPARE(v.seenAt, -1); // nothing seen: tried again where it was
}

void TestTargetPicker::theFruitLeftAreCountedByWhy() {
    TargetPicker picker;
    Detection unlocated = fruit(0, 0);
    unlocated.located = false;
    Detection merged = fruit(10, 10);
    merged.flags = kFlagMerged;
    Detection partialSmall = fruit(20, 20);
    partialSmall.flags = kFlagPartial | kFlagTooSmall;
    const Detection outside = fruit(30, 30, 60, -1);
    const Detection givenUp = fruit(-100, -150);
    const Detection pickable = fruit(-50, -150);
    picker.giveUp({-100, -150});
    const std::map<std::string, int> why =
        picker.whyLeft({unlocated, merged, partialSmall, outside, givenUp, pickable});
    QCOMPARE(why.at("not located"), 1);
    QCOMPARE(why.at("merged"), 1);
    QCOMPARE(why.at("partial"), 1);
    QCOMPARE(why.at("too_small"), 1);
    QCOMPARE(why.at("outside every grade (widen the grade table to sort them)"), 1);
    QCOMPARE(why.at("given up (out of reach, or not held after every attempt)"), 1);
    QCOMPARE(why.size(), std::size_t(6)); // the pickable one is not "left"
}

QTEST_GUILESS_MAIN(TestTargetPicker)
#include "tst_targetpicker.moc"
