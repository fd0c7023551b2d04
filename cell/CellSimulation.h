// The simulated cell as the loop's environment: the physics of CellWorld (the claw takes or
// misses the fruit, the bins fill) answered to the loop's move events, the table fed in batches
// for a run, and the truth behind each detection. It changes the scene the synthetic camera
// renders; the loop sees the result only through that camera, as on a real cell.
#pragma once

#include "cell/CellEnvironment.h"
#include "cell/CellWorld.h"
#include "core/CameraModel.h"
#include "core/vision/ArmOutline.h"
#include "core/vision/SyntheticScene.h"

#include <QCoreApplication>

#include <deque>
#include <memory>

namespace sorter {

class SimulatedServoController;
struct LoopConfig;

class CellSimulation final : public CellEnvironment {
    Q_DECLARE_TR_FUNCTIONS(CellSimulation)

  public:
    // `config` is the loop's own (it outlives this object and changes only in the loop's
    // thread); `scene` is the synthetic camera's, which it renders; `servos` the simulated arm;
    // `armStands` where its base really is (the cell file's place, or misplaced from it).
    CellSimulation(const LoopConfig& config, Scene& scene, const CameraModel& camera,
                   SimulatedServoController* servos, const ClawModel& claw, std::uint64_t seed,
                   const CellLayout& armStands);
    ~CellSimulation() override;

    bool knowsTruth() const override { return true; }
    bool followController(ServoController* servos) override;
    void setCell(const CellLayout& layout, const PickPlaceConfig& pick) override;

    void stepFinished(const MotionStep& step, const ServoPulses& from) override;
    // The simulated arm's time is its own: the loop's processing counts by its CPU time, which
    // does not grow with what else the machine runs.
    double processingSeconds(double /*wallS*/, double cpuS) const override { return cpuS; }
    // The arm's clock runs faster than the loop's in a run: at a mark, the arm is drawn where it
    // was as the mark passed (the frame's moment in the arm's time).
    void beforeFrame(const std::optional<ServoPulses>& armAt) override;
    std::optional<ServoAngles> armInLastFrame() const override { return frameArm_; }
    CycleOutcome cycleSoFar() const override { return cycle_; }
    // The simulated arm runs on a scaled clock: its moves count at their planned length; an
    // external board's on the wall clock.
    double moveSeconds(const MoveResult& r) const override {
        return (servos_ ? r.plannedMs : r.elapsedMs) / 1000.0;
    }
    QString missedGraspNote() const override;
    CycleOutcome takeCycle() override;
    std::optional<bool> stillOnTable(int fruitId, const CycleOutcome& c) const override;
    FruitIdentity identify(const Eigen::Vector3d& tableMm, double radiusMm) const override;
    bool returnHeld() override;

    int addFruit(int count) override;
    std::optional<Eigen::AlignedBox2d> layGreyCard(bool lay) override;
    void keepGreyCardUnder(const std::optional<cv::Rect>& px) override;
    bool refill() override;
    bool clearLeftovers(TargetPicker& picker) override;
    bool runOver() const override;

    std::optional<CellSnapshot> snapshot() const override;
    std::optional<CellLayout> layout() const override { return world_.layout(); }

  private:
    SceneSpec placementSpec() const; // within the arm's working area, clear of the bins

    const LoopConfig& config_;
    Scene& scene_;
    CameraModel camera_;
    // Where the claw is: the simulated arm's real angles, or an external board's reported pulses.
    ServoAngles armAngles() const;
    // Where the servos really are while generating `pulses` (the simulated arm's errors in; an
    // external board's arm by the map alone).
    ServoAngles actualFor(const ServoPulses& pulses) const;
    ArmBody body_;                        // the arm as the camera sees it
    std::optional<ServoAngles> frameArm_; // where it was in the last frame

    SimulatedServoController* servos_;
    ServoController* external_ = nullptr; // a board on a port: followed by what it reports
    CellWorld world_;
    CycleOutcome cycle_;
    int introduced_ = 0;
    bool classesPlanned_ = false;
    std::deque<int> pendingClasses_; // the run's fruit still to come, by class
};

} // namespace sorter
