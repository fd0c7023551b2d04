// The choice of the next target, as policy over values.
#include "cell/TargetPicker.h"

#include "core/Text.h"

#include <algorithm>
#include <cstdio>

namespace sorter {

namespace {

constexpr const char* kWords = "TargetPicker";

// A detector flag's name (a key of the JSON and the records) in words for a person.
std::string flagWord(const std::string& flag) {
    static const char* const kFlags[] = {QT_TRANSLATE_NOOP("TargetPicker", "partial"),
                                         QT_TRANSLATE_NOOP("TargetPicker", "too_small"),
                                         QT_TRANSLATE_NOOP("TargetPicker", "too_large"),
                                         QT_TRANSLATE_NOOP("TargetPicker", "merged"),
                                         QT_TRANSLATE_NOOP("TargetPicker", "not_round"),
                                         QT_TRANSLATE_NOOP("TargetPicker", "not_fruit"),
                                         QT_TRANSLATE_NOOP("TargetPicker", "low_confidence")};
    (void)kFlags;
    return said(kWords, flag.c_str());
}

} // namespace

bool TargetPicker::near(const std::vector<Place>& places, const Eigen::Vector2d& at) const {
    return std::any_of(places.begin(), places.end(),
                       [&](const Place& p) { return (p.at - at).norm() < config_.matchRadiusMm; });
}

void TargetPicker::freeEmptyPlaces(const std::vector<Detection>& found) {
    // The operator took the fruit away: the place is free after a few frames without it.
    for (std::vector<Place>* places : {&givenUp_, &outOfGrade_, &flagged_}) {
        for (Place& p : *places) {
            const bool seen = std::any_of(found.begin(), found.end(), [&](const Detection& d) {
                return d.located && (d.tableMm.head<2>() - p.at).norm() < config_.matchRadiusMm;
            });
            p.unseen = seen ? 0 : p.unseen + 1;
        }
        places->erase(
            std::remove_if(places->begin(), places->end(),
                           [&](const Place& p) { return p.unseen >= config_.freedAfterFrames; }),
            places->end());
    }
}

double TargetPicker::searchOffsetMm(int attempt) const {
    const int k = attempt - 1;
    return k == 0 ? 0.0 : ((k + 1) / 2) * config_.retryHeightStepMm * (k % 2 == 1 ? 1.0 : -1.0);
}

std::vector<int> TargetPicker::candidates(const std::vector<Detection>& found,
                                          const std::optional<PendingRetry>& retry,
                                          const PickContext& context) const {
    std::vector<int> order;
    for (int i = 0; i < int(found.size()); ++i)
        if (found[std::size_t(i)].usable() && found[std::size_t(i)].grade >= 0)
            order.push_back(i);
    auto reach = [&](int i) {
        return (context.T_base_table * found[std::size_t(i)].tableMm).head<2>().norm();
    };
    // The base's turn from where the arm is to the fruit, and from the fruit to its bin (rad).
    std::vector<double> turn(found.size(), 0.0);
    if (config_.order == TargetOrder::SoonestFirst)
        for (const int i : order) {
            const Detection& d = found[std::size_t(i)];
            const Eigen::Vector3d at = context.T_base_table * d.tableMm;
            const double toFruit = std::atan2(at.y(), at.x());
            double t = std::abs(toFruit - context.now.jointsRad[0]);
            const int bin = context.binOf ? context.binOf(d.grade) : -1;
            if (bin >= 0 && bin < int(context.pick.binsMm.size())) {
                const Eigen::Vector3d& b = context.pick.binsMm[std::size_t(bin)];
                t += std::abs(std::atan2(b.y(), b.x()) - toFruit);
            }
            turn[std::size_t(i)] = t;
        }
    // A fruit whose grasp just failed goes first; then the configured order.
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        const Detection& da = found[std::size_t(a)];
        const Detection& db = found[std::size_t(b)];
        if (retry) {
            const bool ia = (da.tableMm.head<2>() - retry->atMm).norm() < config_.matchRadiusMm;
            const bool ib = (db.tableMm.head<2>() - retry->atMm).norm() < config_.matchRadiusMm;
            if (ia != ib)
                return ia;
        }
        switch (config_.order) {
        case TargetOrder::NearestFirst:
            return reach(a) < reach(b);
        case TargetOrder::LargestFirst:
            return da.diameterMm > db.diameterMm;
        case TargetOrder::LeftToRight:
            return da.tableMm.x() < db.tableMm.x();
        case TargetOrder::SoonestFirst:
            return turn[std::size_t(a)] < turn[std::size_t(b)];
        }
        return false;
    });
    return order;
}

PickChoice TargetPicker::choose(const std::vector<Detection>& found,
                                const std::optional<PendingRetry>& retry,
                                const PickContext& context) {
    PickChoice out;
    const std::vector<int> order = candidates(found, retry, context);
    bool retryOpen = retry.has_value(); // its test has not ended in this frame
    auto isRetryFruit = [&](const Eigen::Vector2d& at) {
        return retry && (at - retry->atMm).norm() < config_.matchRadiusMm;
    };

    freeEmptyPlaces(found);
    // A fruit outside every grade has no bin: it is left once, with the reason.
    for (const Detection& d : found) {
        const Eigen::Vector2d at = d.tableMm.head<2>();
        if (!d.usable() || d.grade >= 0 || leftOutOfGradeAt(at) || givenUpAt(at))
            continue;
        outOfGrade_.push_back({at, 0});
        LeftFruit left;
        left.why = LeftFruit::Why::OutOfGrade;
        left.detection = d;
        left.reason =
            said(kWords,
                 QT_TRANSLATE_NOOP("TargetPicker",
                                   "outside every grade (%1 mm): take it away, or widen the "
                                   "grade table to sort it"),
                 {fixed(d.diameterMm, 1)});
        // The fruit of a failed grasp, out of grade now (pushed, or the grading changed): that
        // test ends here.
        if (retryOpen && isRetryFruit(at)) {
            left.retry = true;
            left.attempt = retry->attempt;
            retryOpen = false;
        }
        out.left.push_back(left);
    }

    for (const int i : order) {
        const Detection& d = found[std::size_t(i)];
        if (givenUpAt(d.tableMm.head<2>()))
            continue;
        PickTarget t;
        t.index = i;
        t.detection = d;
        t.isRetry = isRetryFruit(d.tableMm.head<2>());
        t.attempt = t.isRetry ? retry->attempt + 1 : 1;
        t.bin = context.binOf ? context.binOf(d.grade) : d.grade;
        const Eigen::Vector3d base = context.T_base_table * d.tableMm;
        // At the edge of the reach a shifted grasp may be out of it: then nearer the detected
        // height.
        const double learned = context.graspHeightCorrectionMm;
        Result<PickPlan> plan = Result<PickPlan>::failure(
            said(kWords, QT_TRANSLATE_NOOP("TargetPicker", "no grasp height tried")));
        for (const double offset : {learned + searchOffsetMm(t.attempt), learned, 0.0}) {
            t.heightOffsetMm = offset;
            t.baseMm = base + Eigen::Vector3d(0, 0, offset);
            Result<PickPlan> p = planPickAndPlace(context.arm, context.map, context.pick, t.baseMm,
                                                  t.bin, context.now);
            if (p || offset == 0.0) {
                plan = std::move(p);
                break;
            }
        }
        if (!plan) {
            // It counts: a fruit the cell cannot take is a test it failed.
            giveUp(d.tableMm.head<2>());
            LeftFruit left;
            left.why = LeftFruit::Why::Unreachable;
            left.detection = d;
            left.attempt = t.attempt;
            left.bin = t.bin;
            left.retry = t.isRetry;
            left.reason = said(kWords, QT_TRANSLATE_NOOP("TargetPicker", "cannot be reached: %1"),
                               {plan.error()});
            if (t.isRetry)
                retryOpen = false;
            out.left.push_back(left);
            continue;
        }
        t.plan = plan.value();
        if (t.isRetry)
            retryOpen = false;
        out.target = t;
        break;
    }
    // The failed grasp's fruit is not taken again in this frame: its test ends, with why.
    if (retryOpen)
        out.left.push_back(retryEnded(found, *retry));
    if (!out.target)
        leaveFlagged(found, out.left);
    return out;
}

void TargetPicker::leaveFlagged(const std::vector<Detection>& found, std::vector<LeftFruit>& left) {
    for (const Detection& d : found) {
        const Eigen::Vector2d at = d.tableMm.head<2>();
        if (!d.located || d.flags == kFlagNone || (d.flags & kFlagNotFruit) || leftFlaggedAt(at) ||
            leftOutOfGradeAt(at) || givenUpAt(at))
            continue;
        flagged_.push_back({at, 0});
        std::string flags;
        for (const std::string& f : flagNames(d.flags))
            flags += (flags.empty() ? "" : said(kWords, QT_TRANSLATE_NOOP("TargetPicker", ", "))) +
                     flagWord(f);
        LeftFruit l;
        l.why = LeftFruit::Why::Flagged;
        l.detection = d;
        l.reason = said(kWords,
                        QT_TRANSLATE_NOOP("TargetPicker",
                                          "flagged (%1): its size or place cannot be trusted; "
                                          "separate it from its neighbours or take it away by "
                                          "hand"),
                        {flags});
        left.push_back(l);
    }
}

LeftFruit TargetPicker::retryEnded(const std::vector<Detection>& found, const PendingRetry& retry) {
    // Its test ends here, once: the place is given up, so that the same fruit seen again (a
    // frame that missed it, a flag that clears) is not a new test, until it has been gone for a
    // few frames.
    giveUp(retry.atMm);
    LeftFruit left;
    left.why = LeftFruit::Why::RetryVanished;
    left.attempt = retry.attempt;
    left.retry = true;
    left.reason = said(
        kWords, QT_TRANSLATE_NOOP("TargetPicker", "the fruit left the view after a failed grasp"));
    for (const Detection& d : found) {
        if ((d.tableMm.head<2>() - retry.atMm).norm() >= config_.matchRadiusMm)
            continue;
        // Still there, but no longer a fruit to take (cut by the border, merged with another...).
        std::string why = d.located
                              ? std::string()
                              : said(kWords, QT_TRANSLATE_NOOP("TargetPicker", "not located"));
        for (const std::string& f : flagNames(d.flags))
            why += (why.empty() ? "" : said(kWords, QT_TRANSLATE_NOOP("TargetPicker", ", "))) +
                   flagWord(f);
        if (!why.empty()) {
            left.detection = d;
            left.reason =
                said(kWords,
                     QT_TRANSLATE_NOOP("TargetPicker",
                                       "after a failed grasp the fruit is no longer taken: %1"),
                     {why});
        }
        break;
    }
    return left;
}

std::map<std::string, int> TargetPicker::whyLeft(const std::vector<Detection>& found) const {
    std::map<std::string, int> why;
    for (const Detection& d : found) {
        if (!d.located)
            ++why[said(kWords, QT_TRANSLATE_NOOP("TargetPicker", "not located"))];
        else if (d.flags != kFlagNone)
            for (const std::string& f : flagNames(d.flags))
                ++why[flagWord(f)];
        else if (d.grade < 0)
            ++why[said(kWords, QT_TRANSLATE_NOOP(
                                   "TargetPicker",
                                   "outside every grade (widen the grade table to sort them)"))];
        else if (givenUpAt(d.tableMm.head<2>()))
            ++why[said(kWords, QT_TRANSLATE_NOOP(
                                   "TargetPicker",
                                   "given up (out of reach, or not held after every attempt)"))];
    }
    return why;
}

} // namespace sorter
