// The jog panel's arithmetic, off the GUI thread: a Cartesian jog through the IK (the target joint
// angles, or why the target cannot be reached), and the arm's pose from the pulses the controller
// reports (forward kinematics). The application moves it to a worker thread; the panel sends it
// requests and shows its answers.
#pragma once

#include "core/ArmModel.h"
#include "core/motion/ServoMap.h"
#include "servo/ServoController.h" // ServoPulses as a meta-type

#include <QObject>
#include <QString>

namespace sorter {

struct CartesianJog {
    quint64 id = 0;
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero(); // tool point, base frame
    double pitchDeg = -90;
    ServoAngles from; // where the arm is: seeds the IK's choice; the gripper stays as it is
};

struct CartesianJogAnswer {
    quint64 id = 0;
    bool ok = false;
    ServoAngles target;
    double reachedPitchDeg = 0;
    QString message; // why not (ok == false), or a note on what was reached instead
};

struct ArmPose {
    bool known = false;
    QString why; // when not known
    ServoAngles angles;
    Eigen::Vector3d toolMm = Eigen::Vector3d::Zero();
    double toolPitchDeg = 0;
};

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

void registerJogMetaTypes();

} // namespace sorter

Q_DECLARE_METATYPE(sorter::CartesianJog)
Q_DECLARE_METATYPE(sorter::CartesianJogAnswer)
Q_DECLARE_METATYPE(sorter::ArmPose)
