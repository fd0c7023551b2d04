// The simulated cell's answers to the loop. Everything here runs in the loop's thread.
#include "cell/CellSimulation.h"

#include "cell/TargetPicker.h"
#include "core/Angles.h"
#include "servo/ssc32/SimulatedServoController.h"

#include <algorithm>
#include <random>

namespace sorter {

CellSimulation::CellSimulation(const LoopConfig& config, Scene& scene, const CameraModel& camera,
                               SimulatedServoController* servos, const ClawModel& claw,
                               std::uint64_t seed, const CellLayout& armStands)
    : config_(config), scene_(scene), camera_(camera), servos_(servos),
      world_(scene, config.arm, armStands, config.pick, claw, seed),
      introduced_(int(scene.fruits.size())) {
    body_ = config.body; // the arm as the loop models it, its jaws as the claw has them
    body_.jawOpenMm = claw.openingMm;
    body_.jawClosedGapMm = claw.closedGapMm;
}

CellSimulation::~CellSimulation() = default;

bool CellSimulation::followController(ServoController* servos) {
    // The physics follow the simulated arm's real angles; an external board's arm (a real one, or
    // a simulator on a port) only by the pulses the board reports: where its servos really are is
    // not known here.
    servos_ = qobject_cast<SimulatedServoController*>(servos);
    external_ = servos_ ? nullptr : servos;
    return true;
}

ServoAngles CellSimulation::armAngles() const {
    if (servos_)
        return servos_->actualAngles();
    if (external_)
        if (const Result<ServoAngles> a = pulsesToAngles(config_.map, external_->lastPulses()))
            return a.value();
    return {};
}

QString CellSimulation::missedGraspNote() const {
    if (!external_)
        return {};
    return tr(
        "the simulated table does not follow a real arm: it knows only the pulses the external "
        "board reports, not where its servos really are, so a grasp missed here may be the arm's "
        "own error rather than the fruit's. Stopped instead of trying again: sort the simulated "
        "table with the simulated controller, or the real table with a real camera");
}

void CellSimulation::setCell(const CellLayout& layout, const PickPlaceConfig& pick) {
    world_.setCell(layout, pick);
}

ServoAngles CellSimulation::actualFor(const ServoPulses& pulses) const {
    if (servos_)
        return servos_->actualAnglesFor(pulses);
    if (const Result<ServoAngles> a = pulsesToAngles(config_.map, pulses))
        return a.value();
    return armAngles();
}

void CellSimulation::stepFinished(const MotionStep& step, const ServoPulses& from) {
    if (step.pulses.empty())
        return;
    if (step.kind == StepKind::CloseGripper) {
        const GraspOutcome g = world_.closeClaw(actualFor(step.pulses.back()).jointsRad);
        cycle_.grasped = g.grasped;
        if (!g.grasped)
            log(LogLevel::Debug, tr("simulation: %1").arg(QString::fromStdString(g.reason)));
        return;
    }
    if (step.kind != StepKind::Release)
        return;
    // The opening as the board runs it: each segment's pulses interpolated over its time,
    // sampled every 2 ms, the servos' real angles at each sample.
    const double dt = 0.002;
    std::vector<ServoAngles> along;
    double total = 0;
    for (const double s : step.segmentS)
        total += s;
    std::size_t k = 0;
    double segStart = 0;
    for (int i = 0; i * dt <= total + 1e-12; ++i) { // every dt, exactly
        const double t = i * dt;
        while (k + 1 < step.pulses.size() && t > segStart + step.segmentS[k]) {
            segStart += step.segmentS[k];
            ++k;
        }
        const ServoPulses& a = k == 0 ? from : step.pulses[k - 1];
        const ServoPulses& b = step.pulses[k];
        const double f =
            step.segmentS[k] > 0 ? std::clamp((t - segStart) / step.segmentS[k], 0.0, 1.0) : 1.0;
        ServoPulses p{};
        for (std::size_t c = 0; c < p.size(); ++c)
            p[c] = int(std::lround(a[c] + (b[c] - a[c]) * f));
        along.push_back(actualFor(p));
    }
    along.push_back(actualFor(step.pulses.back())); // and where it ends
    const ReleaseOutcome o = world_.releaseAlong(along, dt);
    cycle_.releasedBin = o.bin;
    if (o.bin < 0 && !o.reason.empty() && cycle_.grasped)
        log(LogLevel::Warning, tr("simulation: %1").arg(QString::fromStdString(o.reason)));
}

void CellSimulation::beforeFrame(const std::optional<ServoPulses>& armAt) {
    // The arm where it really is, holding what it holds, in the camera's picture.
    const ServoAngles at = armAt ? actualFor(*armAt) : armAngles();
    frameArm_ = at;
    const std::optional<SceneFruit> held = world_.held();
    const PickPlaceConfig& pick = config_.pick;
    const std::vector<Capsule> parts =
        armCapsules(config_.arm, body_, at,
                    body_.openingAt(at.gripperDeg, pick.gripperOpenDeg, pick.gripperClosedDeg),
                    world_.layout().T_table_base, held ? held->diameterMm() : 0);
    scene_.arm.clear();
    for (const Capsule& c : parts) {
        SceneCapsule s;
        s.a = c.a;
        s.b = c.b;
        s.radiusMm = c.radiusMm;
        if (c.part == Capsule::Part::Jaw)
            s.color = Rgb{52, 54, 58}; // black plastic
        else if (c.part == Capsule::Part::Fruit && held)
            s.color = held->color;
        scene_.arm.push_back(s);
    }
}

CycleOutcome CellSimulation::takeCycle() {
    const CycleOutcome c = cycle_;
    cycle_ = CycleOutcome{};
    return c;
}

std::optional<bool> CellSimulation::stillOnTable(int fruitId, const CycleOutcome& c) const {
    // The truth: the fruit left the table, or it did not.
    return fruitId >= 0 ? scene_.find(fruitId) != nullptr : !c.grasped;
}

FruitIdentity CellSimulation::identify(const Eigen::Vector3d& tableMm, double radiusMm) const {
    FruitIdentity id;
    id.positioned = false;
    // The scene's fruit under the detection.
    const SceneFruit* nearest = nullptr;
    double best = 1e9;
    for (const SceneFruit& f : scene_.fruits) {
        const double dist = (f.xyMm - tableMm.head<2>()).norm();
        if (dist < best) {
            best = dist;
            nearest = &f;
        }
    }
    if (nearest && best < radiusMm) {
        id.fruitId = nearest->id;
        id.diameterMm = nearest->diameterMm();
        id.colourKnown = nearest->skinTruth.known;
        id.stage = nearest->skinTruth.stage;
        id.cci = nearest->skinTruth.cci;
        id.positioned = (nearest->centreTableMm() - tableMm).norm() < 5.0;
    }
    return id;
}

bool CellSimulation::returnHeld() {
    if (!world_.held())
        return false;
    world_.returnHeldToTable();
    return true;
}

SceneSpec CellSimulation::placementSpec() const {
    SceneSpec spec = config_.batchSpec;
    // Where the parked arm (its base column) hides the table from the camera, by the loop's
    // outline: no fruit is fed there, as no feeder drops them onto the arm's foot.
    auto parked = std::make_shared<ArmOutline>(camera_, config_.outlineMarginMm);
    parked->add(armCapsules(config_.arm, config_.body,
                            ServoAngles{config_.pick.waitPose, config_.pick.gripperOpenDeg},
                            config_.body.jawOpenMm, world_.layout().T_table_base));
    spec.placeable = [this, parked](const SceneFruit& f) {
        if (const auto px = camera_.tableToPixel(f.centreTableMm())) {
            const double pxPerMm = camera_.pxPerMmOnAxis();
            if (parked->covers(*px, f.radiusMm * pxPerMm * 1.2))
                return false;
        }
        const Eigen::Vector3d base = config_.layout.T_base_table() * f.centreTableMm();
        for (int b = 0; b < 3; ++b)
            if ((world_.binTableMm(b).head<2>() - f.xyMm).norm() <
                config_.layout.binRadiusMm + f.radiusMm + 10)
                return false;
        // The arm's working area: where it grasps steeply (tool within 30 deg of vertical), also
        // with the grasp raised by two retry steps. Fruit are fed there, as on a real line;
        // beyond it the claw comes in flat and its tips meet the table before the fruit.
        ServoAngles wait;
        wait.jointsRad = config_.pick.waitPose;
        for (const double dz : {0.0, 2 * config_.retryHeightStepMm}) {
            const Result<PickPlan> p = planPickAndPlace(config_.arm, config_.map, config_.pick,
                                                        base + Eigen::Vector3d(0, 0, dz), 1, wait);
            if (!p || p->pitchRad > degToRad(-60))
                return false;
        }
        return true;
    };
    return spec;
}

int CellSimulation::addFruit(int count) {
    if (count <= 0)
        return 0;
    const int placed = addRandomFruit(scene_, placementSpec(), camera_, count);
    introduced_ += placed;
    log(placed == count ? LogLevel::Info : LogLevel::Warning,
        tr("%1 fruit dropped on the table%2")
            .arg(placed)
            .arg(placed == count ? QString()
                                 : tr(" (no room for more where the arm can grasp "
                                      "steeply and reach a bin: sort or take some "
                                      "away)")));
    return placed;
}

std::optional<Eigen::AlignedBox2d> CellSimulation::layGreyCard(bool lay) {
    if (!lay) {
        scene_.greyCardMm.reset();
        return std::nullopt;
    }
    if (scene_.greyCardMm) // one lies there already: where the operator may have set it
        return scene_.greyCardMm;
    // A 60 mm card in the first corner of the view with no fruit on it, 15 mm in.
    const Eigen::AlignedBox2d view = visibleTableArea(camera_, 0.0);
    const Eigen::Vector2d size = Eigen::Vector2d::Constant(60),
                          inset = Eigen::Vector2d::Constant(15);
    for (const auto corner : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::BottomRight,
                              Eigen::AlignedBox2d::TopLeft, Eigen::AlignedBox2d::TopRight}) {
        const Eigen::Vector2d c = view.corner(corner);
        const Eigen::Vector2d towards = (view.center() - c).cwiseSign();
        const Eigen::Vector2d a = c + towards.cwiseProduct(inset);
        const Eigen::Vector2d b = a + towards.cwiseProduct(size);
        const Eigen::AlignedBox2d card(a.cwiseMin(b), a.cwiseMax(b));
        bool clear = true;
        for (const SceneFruit& f : scene_.fruits)
            clear = clear && !coversGreyCard(f, card, camera_, 0.0);
        Scene probe;
        probe.greyCardMm = card;
        if (clear && greyCardPixels(probe, camera_)) {
            scene_.greyCardMm = card;
            return card;
        }
    }
    return std::nullopt;
}

void CellSimulation::keepGreyCardUnder(const std::optional<cv::Rect>& px) {
    // A card set before (restored with the grading) lies where its rectangle is: the table
    // under the rectangle's corners, 5 mm more each way.
    if (!px || scene_.greyCardMm)
        return;
    Eigen::AlignedBox2d card;
    for (const auto& [u, v] :
         {std::pair{px->x, px->y}, std::pair{px->x + px->width, px->y},
          std::pair{px->x, px->y + px->height}, std::pair{px->x + px->width, px->y + px->height}}) {
        const auto at = camera_.pixelToTable(u, v, 0.0);
        if (!at)
            return;
        card.extend(at->head<2>());
    }
    scene_.greyCardMm = Eigen::AlignedBox2d(card.min() - Eigen::Vector2d::Constant(5),
                                            card.max() + Eigen::Vector2d::Constant(5));
}

bool CellSimulation::refill() {
    if (config_.totalFruit <= 0)
        return false;
    // The run's fruit, a third of each class, in a seeded order; what finds no room now comes
    // with the next batch.
    if (!classesPlanned_) {
        classesPlanned_ = true;
        std::mt19937_64 rng(config_.batchSpec.seed ^ 0xC1A55E5ull);
        for (int k = introduced_; k < config_.totalFruit; k += 3) {
            std::vector<int> triple{0, 1, 2};
            std::shuffle(triple.begin(), triple.end(), rng);
            for (int c : triple)
                if (int(pendingClasses_.size()) + introduced_ < config_.totalFruit)
                    pendingClasses_.push_back(c);
        }
    }
    if (pendingClasses_.empty())
        return false;
    const std::size_t n =
        std::min<std::size_t>(std::size_t(config_.batchSize), pendingClasses_.size());
    std::vector<int> batch(pendingClasses_.begin(), pendingClasses_.begin() + std::ptrdiff_t(n));
    pendingClasses_.erase(pendingClasses_.begin(), pendingClasses_.begin() + std::ptrdiff_t(n));
    const int placed = addFruitOfClasses(scene_, placementSpec(), camera_, batch);
    introduced_ += placed;
    pendingClasses_.insert(pendingClasses_.begin(), batch.begin(), batch.end()); // no room yet
    if (placed > 0)
        log(LogLevel::Info, tr("%1 fruit dropped on the table").arg(placed));
    else if (scene_.fruits.empty())
        log(LogLevel::Warning,
            tr("simulation: the run's next %1 fruit find no room on the table: "
               "nowhere on it can the arm grasp steeply and reach a bin (check the "
               "cell file's servo limits, bins and base)")
                .arg(pendingClasses_.size()));
    return placed > 0;
}

bool CellSimulation::clearLeftovers(TargetPicker& picker) {
    // A run in batches: the fruit the arm left are taken off by the operator, as on a line, so
    // that the run goes on with room for the next batch. Otherwise they stay, and the loop says
    // why when it stops.
    if (config_.totalFruit <= 0 || !picker.anyLeft())
        return false;
    std::vector<SceneFruit>& fruits = scene_.fruits;
    const std::size_t before = fruits.size();
    fruits.erase(std::remove_if(fruits.begin(), fruits.end(),
                                [&](const SceneFruit& f) {
                                    return picker.givenUpAt(f.xyMm) ||
                                           picker.leftOutOfGradeAt(f.xyMm) ||
                                           picker.leftFlaggedAt(f.xyMm);
                                }),
                 fruits.end());
    picker.forgetGivenUp();
    picker.forgetOutOfGrade();
    picker.forgetFlagged();
    const std::size_t removed = before - fruits.size();
    if (removed > 0)
        log(LogLevel::Info,
            tr("simulation: the operator took away %1 fruit the arm left").arg(removed));
    return removed > 0;
}

bool CellSimulation::runOver() const {
    return config_.totalFruit > 0 && classesPlanned_ && pendingClasses_.empty();
}

std::optional<CellSnapshot> CellSimulation::snapshot() const {
    CellSnapshot s;
    s.actual = armAngles();
    s.held = world_.held();
    for (int b = 0; b < 3; ++b) {
        s.binCounts[std::size_t(b)] = int(world_.bins()[std::size_t(b)].size());
        s.inBins[std::size_t(b)] = world_.bins()[std::size_t(b)];
    }
    s.onTable = scene_.fruits;
    s.dropped = world_.dropped();
    return s;
}

} // namespace sorter
