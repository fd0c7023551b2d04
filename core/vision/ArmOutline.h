// What the arm hides from the overhead camera: its links and claw as capsules (a segment with a
// radius) from a pose by the forward kinematics, and their outline in the image through the
// camera model, with a margin. The synthetic camera draws the same capsules where the simulated
// arm really is; the sorting loop asks the outline, from the commanded poses, whether a fruit can
// be seen whole.
#pragma once

#include "core/ArmModel.h"
#include "core/CameraModel.h"
#include "core/motion/ServoMap.h"

#include <Eigen/Geometry>
#include <optional>
#include <utility>
#include <vector>

namespace sorter {

// The arm's body around its D-H chain (the paper arm's proportions; mm).
struct ArmBody {
    double columnRadiusMm = 30;   // the base's column, from the table up to the shoulder
    double upperArmRadiusMm = 16; // shoulder to elbow
    double forearmRadiusMm = 13;  // elbow to wrist
    double handRadiusMm = 13;     // wrist to the palm
    double palmBackMm = 26;       // the palm: this far behind the tool point along the tool axis
    double jawRadiusMm = 7;       // each jaw: from the palm to `jawReachMm` past the tool point
    double jawReachMm = 18;
    double jawOpenMm = 90;      // between the jaws at the open angle
    double jawClosedGapMm = 20; // at the closed angle with nothing between them

    // The gap between the jaws at `gripperDeg` (linear between the open and the closed angle,
    // and no wider or narrower than those).
    double openingAt(double gripperDeg, double openDeg, double closedDeg) const;
};

struct Capsule {
    enum class Part { Link, Jaw, Fruit };
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    double radiusMm = 0;
    Part part = Part::Link;
};

// The arm at `pose` in the table frame: column, upper arm, forearm, hand, palm, the two jaws
// `openingMm` apart (across the arm's vertical plane) and, when `heldDiameterMm` > 0, the fruit
// they hold at the tool point.
std::vector<Capsule> armCapsules(const ArmModel& arm, const ArmBody& body, const ServoAngles& pose,
                                 double openingMm, const Eigen::Isometry3d& T_table_base,
                                 double heldDiameterMm = 0);

// The union of capsules seen through a camera, each widened by a margin: a set of tapered
// strokes in the image (the projected segment, with the projected radius at each end).
class ArmOutline {
  public:
    explicit ArmOutline(const CameraModel& camera, double marginMm = 0);

    struct Stroke {
        Eigen::Vector2d a, b; // px
        double radiusA = 0, radiusB = 0;
    };

    void add(const std::vector<Capsule>& capsules);
    void clear() { strokes_.clear(); }
    bool empty() const { return strokes_.empty(); }
    const std::vector<Stroke>& strokes() const { return strokes_; }
    double marginMm() const { return marginMm_; }

    // Whether the outline reaches within `radiusPx` of `px`: a disc there is (partly) hidden.
    bool covers(const Eigen::Vector2d& px, double radiusPx) const;
    // Whether any of it falls inside the image.
    bool inView() const;

  private:
    std::optional<std::pair<Eigen::Vector2d, double>> project(const Eigen::Vector3d& c,
                                                              double r) const;
    CameraModel camera_;
    double marginMm_ = 0;
    std::vector<Stroke> strokes_;
};

// Poses along the joint-space line from `from` to `to`, both ends included, no joint turning
// more than `stepDeg` between two (the path a synchronised move sweeps).
std::vector<ServoAngles> sweptPoses(const ServoAngles& from, const ServoAngles& to,
                                    double stepDeg = 3);

} // namespace sorter
