// The claw's contact model and the bins: simple geometry, stated in ClawModel's numbers.
#include "CellWorld.h"

#include "core/Angles.h"
#include "core/Kinematics.h"
#include "core/Text.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace sorter {

namespace {
constexpr const char* kWords = "CellWorld";
} // namespace

Eigen::Isometry3d CellLayout::defaultTableBase() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d R;
    R << 0, -1, 0, //
        1, 0, 0,   //
        0, 0, 1;
    T.linear() = R; // base x = table +y, base y = table -x
    T.translation() = Eigen::Vector3d(0, -250, 0);
    return T;
}

CellLayout CellLayout::misplaced(double mm, double deg, std::uint64_t seed) const {
    std::mt19937_64 rng(seed ^ 0x5A17B45Eull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double r = mm * std::sqrt(u(rng)), a = 2 * std::numbers::pi * u(rng);
    const double turn = deg * (2 * u(rng) - 1);
    CellLayout out = *this;
    out.T_table_base.translation() += Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0);
    out.T_table_base.linear() =
        Eigen::AngleAxisd(degToRad(turn), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        T_table_base.linear();
    return out;
}

CellWorld::CellWorld(Scene& scene, const ArmModel& arm, const CellLayout& layout,
                     const PickPlaceConfig& pick, const ClawModel& claw, std::uint64_t seed)
    : scene_(scene), arm_(arm), layout_(layout), pick_(pick), claw_(claw), rng_(seed) {}

void CellWorld::setCell(const CellLayout& layout, const PickPlaceConfig& pick) {
    layout_.binRadiusMm = layout.binRadiusMm;
    pick_ = pick;
}

Eigen::Vector3d CellWorld::binTableMm(int bin) const {
    return layout_.T_table_base * pick_.binsMm[std::size_t(bin)];
}

GraspOutcome CellWorld::closeClaw(const JointVector& actual) {
    GraspOutcome out;
    if (held_) {
        out.reason = said(kWords, QT_TRANSLATE_NOOP("CellWorld", "the claw already holds a fruit"));
        return out;
    }
    const Eigen::Isometry3d T = forwardKinematics(arm_, actual);
    Eigen::Vector3d claw = layout_.T_table_base * T.translation();
    // The pads' tips go no lower than the table: an arm that would go lower is stopped there.
    const Eigen::Vector3d toolAxis = layout_.T_table_base.linear() * T.linear().col(0);
    const double halfPadDrop = claw_.padLengthMm / 2 * std::max(0.0, -toolAxis.z());
    if (claw.z() - halfPadDrop < 0)
        claw.z() = halfPadDrop;
    // The arm's plane through the base: across it is the jaws' closing direction.
    const Eigen::Vector3d along = layout_.T_table_base.linear() *
                                  Eigen::Vector3d(std::cos(actual[0]), std::sin(actual[0]), 0);
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);

    // The fruit nearest the claw's centre, if any is within the open jaws' reach.
    int best = -1;
    double bestDist = 0;
    for (std::size_t i = 0; i < scene_.fruits.size(); ++i) {
        const double d = (scene_.fruits[i].xyMm - claw.head<2>()).norm();
        if (d < claw_.openingMm / 2 + scene_.fruits[i].radiusMm && (best < 0 || d < bestDist)) {
            best = int(i);
            bestDist = d;
        }
    }
    if (best < 0) {
        out.reason = said(kWords, QT_TRANSLATE_NOOP("CellWorld", "the claw closed on nothing"));
        return out;
    }
    SceneFruit& f = scene_.fruits[std::size_t(best)];
    const Eigen::Vector3d e = f.centreTableMm() - claw;
    out.offsetMm = Eigen::Vector3d(e.dot(across), e.dot(along), e.z());
    const double r = f.radiusMm;
    const double acrossRoom = (claw_.openingMm - 2 * r) / 2;
    if (acrossRoom <= 0) {
        out.reason = said(
            kWords,
            QT_TRANSLATE_NOOP("CellWorld", "the fruit (%1 mm) is wider than the open claw (%2 mm)"),
            {fixed(2 * r, 1), fixed(claw_.openingMm, 0)});
    } else if (std::abs(out.offsetMm.x()) > acrossRoom) {
        // A jaw came down on the fruit and pushed it away from the claw.
        out.reason = said(
            kWords,
            QT_TRANSLATE_NOOP(
                "CellWorld", "a jaw landed on the fruit: %1 mm off across the claw, %2 mm allowed"),
            {fixed(std::abs(out.offsetMm.x()), 1), fixed(acrossRoom, 1)});
        std::uniform_real_distribution<double> push(0.3 * claw_.knockMm, claw_.knockMm);
        f.xyMm += (out.offsetMm.x() > 0 ? 1.0 : -1.0) * push(rng_) * across.head<2>();
    } else if (std::abs(out.offsetMm.y()) > claw_.padWidthMm / 2 + claw_.radialToleranceRatio * r) {
        out.reason = said(
            kWords,
            QT_TRANSLATE_NOOP("CellWorld",
                              "the pads closed %1 mm off the fruit's centre along the arm (%2 mm "
                              "allowed)"),
            {fixed(std::abs(out.offsetMm.y()), 1),
             fixed(claw_.padWidthMm / 2 + claw_.radialToleranceRatio * r, 1)});
    } else if (const double span =
                   claw_.padLengthMm / 2 * std::abs(toolAxis.z()) - claw_.gripMarginMm;
               std::abs(out.offsetMm.z()) > span) {
        out.reason =
            out.offsetMm.z() > 0
                ? said(kWords,
                       QT_TRANSLATE_NOOP(
                           "CellWorld",
                           "the pads closed %1 mm below the fruit's equator (%2 mm allowed)"),
                       {fixed(std::abs(out.offsetMm.z()), 1), fixed(span, 1)})
                : said(kWords,
                       QT_TRANSLATE_NOOP(
                           "CellWorld",
                           "the pads closed %1 mm above the fruit's equator (%2 mm allowed)"),
                       {fixed(std::abs(out.offsetMm.z()), 1), fixed(span, 1)});
    } else {
        out.grasped = true;
        held_ = f;
        scene_.fruits.erase(scene_.fruits.begin() + best);
    }
    return out;
}

void CellWorld::returnHeldToTable() {
    if (held_)
        scene_.fruits.push_back(*held_);
    held_.reset();
}

double CellWorld::jawGapMm(double gripperDeg) const {
    const double open = pick_.gripperOpenDeg, closed = pick_.gripperClosedDeg;
    if (closed == open)
        return claw_.openingMm;
    const double f = std::clamp((gripperDeg - open) / (closed - open), 0.0, 1.0);
    return claw_.openingMm + f * (claw_.closedGapMm - claw_.openingMm);
}

ReleaseOutcome CellWorld::openClaw(const JointVector& actual) {
    ServoAngles at;
    at.jointsRad = actual;
    at.gripperDeg = pick_.gripperOpenDeg;
    return releaseAlong({at}, 0.0);
}

ReleaseOutcome CellWorld::releaseAlong(const std::vector<ServoAngles>& actual, double dtS) {
    ReleaseOutcome out;
    if (!held_) {
        out.reason = said(kWords, QT_TRANSLATE_NOOP("CellWorld", "the claw held nothing"));
        return out;
    }
    if (actual.empty())
        return out;
    const double need = held_->diameterMm() + claw_.letGoMarginMm;
    std::size_t k = 0;
    while (k + 1 < actual.size() && jawGapMm(actual[k].gripperDeg) < need)
        ++k; // still held (at the last pose the claw lets go whatever it holds)
    auto toolAt = [&](std::size_t i) {
        return Eigen::Vector3d(layout_.T_table_base *
                               forwardKinematics(arm_, actual[i].jointsRad).translation());
    };
    const Eigen::Vector3d claw = toolAt(k);
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(); // mm/s, over the sample about k
    if (dtS > 0 && actual.size() > 1) {
        const std::size_t a = k > 0 ? k - 1 : 0, b = k > 0 ? k : 1;
        velocity = (toolAt(b) - toolAt(a)) / (double(b - a) * dtS);
    }
    out.speedMmS = velocity.norm();
    // Free fall from where it hangs (its bottom at the claw's height less its radius) to the
    // table: the horizontal speed it left with carries it on meanwhile.
    const double dropMm = std::max(0.0, claw.z() - held_->radiusMm);
    const double g = 9810.0; // mm/s^2
    const double vz = velocity.z();
    const double fallS = (vz + std::sqrt(vz * vz + 2 * g * dropMm)) / g;
    out.landedMm = claw.head<2>() + velocity.head<2>() * fallS;
    for (int b = 0; b < 3; ++b)
        if ((binTableMm(b).head<2>() - out.landedMm).norm() <= layout_.binRadiusMm) {
            out.bin = b;
            bins_[std::size_t(b)].push_back(*held_);
            held_.reset();
            return out;
        }
    out.reason =
        out.speedMmS > 1
            ? said(kWords,
                   QT_TRANSLATE_NOOP("CellWorld",
                                     "the fruit fell outside every bin (let go at %1 mm/s, "
                                     "it landed at (%2, %3) mm)"),
                   {fixed(out.speedMmS, 0), fixed(out.landedMm.x(), 1), fixed(out.landedMm.y(), 1)})
            : said(kWords, QT_TRANSLATE_NOOP("CellWorld", "the fruit fell outside every bin"));
    ++dropped_;
    held_.reset();
    return out;
}

} // namespace sorter
