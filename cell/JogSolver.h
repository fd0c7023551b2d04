// The jog panel's arithmetic, off the GUI thread: a Cartesian jog through the IK (the target joint
// angles, or why the target cannot be reached), and the arm's pose from the pulses the controller
// reports (forward kinematics). The application moves it to a worker thread; the panel sends it
// requests and shows its answers.
#pragma once

#include "cell/CellTypes.h"
#include "core/ArmModel.h"
#include "core/motion/ServoMap.h"
#include "servo/ServoController.h" // ServoPulses as a meta-type

#include <QObject>
#include <QString>

namespace sorter {

class JogSolver : public QObject {
    Q_OBJECT
  public:
    JogSolver(const ArmModel& arm, const ServoMap& map, QObject* parent = nullptr);

    // The answers themselves, for the slots and for tests.
    CartesianJogAnswer answer(const CartesianJog& jog) const;
    ArmPose poseOf(const ServoPulses& pulses) const;

  public slots:
    void solve(const sorter::CartesianJog& jog);
    void describePulses(const sorter::ServoPulses& pulses);
    void setMap(const sorter::ServoMap& map);

  signals:
    void solved(const sorter::CartesianJogAnswer& answer);
    void poseChanged(const sorter::ArmPose& pose);

  private:
    ArmModel arm_;
    ServoMap map_;
};

} // namespace sorter
