// What the sorting loop learns about the cell beyond its camera and its controller. The loop
// reports its move events here and asks the few questions only a world model can answer. On a
// real cell there is no such model: this base class answers "unknown" and does nothing, and the
// frames are the only truth. The simulated cell (CellSimulation) overrides it: it makes the claw
// take or miss the fruit, carries and drops it, feeds the table and knows where each fruit
// really is and belongs.
//
// Called in the loop's thread only.
#pragma once

#include "cell/CellLayout.h"
#include "cell/CellTypes.h"
#include "core/motion/PickPlace.h"
#include "servo/ServoController.h"

#include <QString>

#include <functional>
#include <optional>

namespace sorter {

class TargetPicker;

// Who the world says a detected fruit is.
struct FruitIdentity {
    int fruitId = -1;      // -1: unknown (hardware), or no fruit there (simulation)
    double diameterMm = 0; // its true diameter, when known
    // Its skin's true colour, when known: the USDA stage (0 green ... 5 red) and CCI.
    bool colourKnown = false;
    int stage = 0;
    double cci = 0;
    bool positioned = true; // located within the positioning tolerance (unknown: assumed)
};

// What the world saw of one pick and place.
struct CycleOutcome {
    bool grasped = false; // the claw took the fruit
    int releasedBin = -1; // where it landed; -1 no bin
};

class CellEnvironment {
  public:
    using Log = std::function<void(LogLevel, const QString&)>;
    virtual ~CellEnvironment() = default;
    CellEnvironment() = default;
    CellEnvironment(const CellEnvironment&) = delete;
    CellEnvironment& operator=(const CellEnvironment&) = delete;

    void setLog(Log log) { log_ = std::move(log); }

    // Whether the world knows where each fruit really goes (statistics count by that truth).
    virtual bool knowsTruth() const { return false; }
    // The controller changed: false if this world cannot follow it at all (it is then replaced by
    // a plain one).
    virtual bool followController(ServoController* /*servos*/) { return true; }
    // Another cell file: the arm's base and the bins are elsewhere.
    virtual void setCell(const CellLayout& /*layout*/, const PickPlaceConfig& /*pick*/) {}

    // The arm has gone through a step of a plan (from the pulses `from`: where the step began):
    // it may be on its way into the next without a stop.
    virtual void stepFinished(const MotionStep& /*step*/, const ServoPulses& /*from*/) {}
    // The seconds the move took, for the cycle time: on the wall clock by default.
    virtual double moveSeconds(const MoveResult& r) const { return r.elapsedMs / 1000.0; }
    // The seconds the loop's processing of a frame counts for (its wall time `wallS`, or the CPU
    // time `cpuS` its threads spent): on the wall clock by default, as the arm waits on a real
    // cell.
    virtual double processingSeconds(double wallS, double /*cpuS*/) const { return wallS; }
    // A frame is about to be taken: the world as the camera sees it now (the simulated arm drawn
    // where it really is; `armAt`: the pulses it generates at the frame's moment, when the loop
    // knows them better than the controller's clock does).
    virtual void beforeFrame(const std::optional<ServoPulses>& /*armAt*/) {}
    // Where the arm really was in the last frame, when the world knows it (simulation).
    virtual std::optional<ServoAngles> armInLastFrame() const { return std::nullopt; }
    // What the world has seen of the cycle under way so far (the grasp, before the release).
    virtual CycleOutcome cycleSoFar() const { return {}; }
    // What the world saw of the cycle that just ended (and forget it).
    virtual CycleOutcome takeCycle() { return {}; }
    // After a cycle: whether the fruit is still on the table, when the world knows; otherwise the
    // loop judges from the next frame.
    virtual std::optional<bool> stillOnTable(int /*fruitId*/, const CycleOutcome& /*c*/) const {
        return std::nullopt;
    }
    // The fruit behind a detection at `tableMm`, within `radiusMm`.
    virtual FruitIdentity identify(const Eigen::Vector3d& /*tableMm*/, double /*radiusMm*/) const {
        return {};
    }
    // Why a missed grasp says nothing about the fruit here, when it does not (a world that cannot
    // see where the arm really is): the loop then stops instead of trying again. Empty: retry.
    virtual QString missedGraspNote() const { return {}; }
    // After an e-stop: the fruit in the claw is put back on the table. True if there was one.
    virtual bool returnHeld() { return false; }

    // Feeding the table (simulation). The number placed.
    virtual int addFruit(int /*count*/) { return 0; }
    // A grey card laid on the table (simulation: in a corner of the view clear of fruit; where,
    // in mm) or taken away; nullopt on hardware or without room.
    virtual std::optional<Eigen::AlignedBox2d> layGreyCard(bool /*lay*/) { return std::nullopt; }
    // The grading's grey card, where it is set (simulation: a card is laid under it if none
    // lies on the table, as the operator left it).
    virtual void keepGreyCardUnder(const std::optional<cv::Rect>& /*framePx*/) {}
    // The next batch of the run: true if fruit came.
    virtual bool refill() { return false; }
    // The operator takes away what the arm left (the picker's places), for room: true if any.
    virtual bool clearLeftovers(TargetPicker& /*picker*/) { return false; }
    // A run of a given size: no target and nothing more to come means the run is over, not
    // that fruit were left.
    virtual bool runOver() const { return false; }

    // The cell as the world has it (to draw), when there is a model.
    virtual std::optional<CellSnapshot> snapshot() const { return std::nullopt; }
    virtual std::optional<CellLayout> layout() const { return std::nullopt; }

  protected:
    void log(LogLevel level, const QString& text) const {
        if (log_)
            log_(level, text);
    }

  private:
    Log log_;
};

} // namespace sorter
