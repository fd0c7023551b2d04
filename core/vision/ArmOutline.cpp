// The arm's capsules by the forward kinematics, and their outline through the camera.
#include "ArmOutline.h"

#include "core/Angles.h"
#include "core/Kinematics.h"

#include <algorithm>
#include <cmath>

namespace sorter {

double ArmBody::openingAt(double gripperDeg, double openDeg, double closedDeg) const {
    if (closedDeg == openDeg)
        return jawOpenMm;
    const double f = std::clamp((gripperDeg - openDeg) / (closedDeg - openDeg), 0.0, 1.0);
    return jawOpenMm + f * (jawClosedGapMm - jawOpenMm);
}

std::vector<Capsule> armCapsules(const ArmModel& arm, const ArmBody& body, const ServoAngles& pose,
                                 double openingMm, const Eigen::Isometry3d& T_table_base,
                                 double heldDiameterMm) {
    // The joints' origins in the base frame: base, shoulder, elbow, wrist, tool.
    std::vector<Eigen::Vector3d> p{Eigen::Vector3d::Zero()};
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; i < kArmJoints; ++i) {
        T = T * dhTransform(arm.dh[std::size_t(i)], pose.jointsRad[i]);
        p.push_back(T.translation());
    }
    const Eigen::Vector3d tool = p.back();
    const Eigen::Vector3d axis = T.linear().col(0); // the gripper points along x4
    const double q0 = pose.jointsRad[0];
    const Eigen::Vector3d across(-std::sin(q0), std::cos(q0), 0);
    const Eigen::Vector3d palm = tool - body.palmBackMm * axis;
    const double half = std::max(0.0, std::max(openingMm, heldDiameterMm) / 2);

    std::vector<Capsule> out;
    auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, Capsule::Part k) {
        out.push_back({T_table_base * a, T_table_base * b, r, k});
    };
    add(p[0], p[1], body.columnRadiusMm, Capsule::Part::Link);
    add(p[1], p[2], body.upperArmRadiusMm, Capsule::Part::Link);
    add(p[2], p[3], body.forearmRadiusMm, Capsule::Part::Link);
    add(p[3], palm, body.handRadiusMm, Capsule::Part::Link);
    add(palm - half * across, palm + half * across, body.jawRadiusMm, Capsule::Part::Jaw);
    for (const double side : {-1.0, 1.0})
        add(palm + side * half * across, tool + body.jawReachMm * axis + side * half * across,
            body.jawRadiusMm, Capsule::Part::Jaw);
    if (heldDiameterMm > 0)
        add(tool, tool, heldDiameterMm / 2, Capsule::Part::Fruit);
    return out;
}

ArmOutline::ArmOutline(const CameraModel& camera, double marginMm)
    : camera_(camera), marginMm_(marginMm) {}

std::optional<std::pair<Eigen::Vector2d, double>> ArmOutline::project(const Eigen::Vector3d& c,
                                                                      double r) const {
    // The sphere of radius r about c as the lens images it: the largest distance from the
    // centre's pixel to the pixel of a point of its silhouette (the rim of the tangent cone from
    // the optical centre), so that an oblique view and the lens's distortion are taken in.
    const Eigen::Vector3d eye = camera_.cameraPositionInTable();
    const Eigen::Vector3d sight = c - eye;
    const double D = sight.norm();
    const auto centre = camera_.tableToPixel(c);
    if (!centre || !((camera_.T_cam_table * c).z() > r) || !(D > r))
        return std::nullopt; // at or behind the camera: it hides nothing on the table
    const Eigen::Vector3d l = sight / D;
    const Eigen::Vector3d u1 = l.unitOrthogonal(), u2 = l.cross(u1);
    const double rim = r * D / std::sqrt(D * D - r * r); // radius of the rim in c's plane
    double most = 0;
    for (int k = 0; k < 8; ++k) {
        const double a = k * 0.7853981633974483;
        const auto p = camera_.tableToPixel(c + rim * (std::cos(a) * u1 + std::sin(a) * u2));
        if (!p)
            return std::nullopt;
        most = std::max(most, (*p - *centre).norm());
    }
    return std::make_pair(*centre, most);
}

void ArmOutline::add(const std::vector<Capsule>& capsules) {
    for (const Capsule& c : capsules) {
        const double r = c.radiusMm + marginMm_;
        const auto pa = project(c.a, r), pb = project(c.b, r);
        if (!pa || !pb)
            continue;
        strokes_.push_back({pa->first, pb->first, pa->second, pb->second});
    }
}

bool ArmOutline::covers(const Eigen::Vector2d& px, double radiusPx) const {
    for (const Stroke& s : strokes_) {
        const Eigen::Vector2d ab = s.b - s.a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0 ? std::clamp((px - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const double reach = s.radiusA + t * (s.radiusB - s.radiusA) + radiusPx;
        if ((px - (s.a + t * ab)).squaredNorm() < reach * reach)
            return true;
    }
    return false;
}

bool ArmOutline::inView() const {
    const double w = camera_.imageWidth, h = camera_.imageHeight;
    for (const Stroke& s : strokes_) {
        const double r = std::max(s.radiusA, s.radiusB);
        const double minX = std::min(s.a.x(), s.b.x()) - r, maxX = std::max(s.a.x(), s.b.x()) + r;
        const double minY = std::min(s.a.y(), s.b.y()) - r, maxY = std::max(s.a.y(), s.b.y()) + r;
        if (maxX >= 0 && minX < w && maxY >= 0 && minY < h)
            return true;
    }
    return false;
}

std::vector<ServoAngles> sweptPoses(const ServoAngles& from, const ServoAngles& to,
                                    double stepDeg) {
    double most = std::abs(to.gripperDeg - from.gripperDeg);
    for (int i = 0; i < kArmJoints; ++i)
        most = std::max(most, std::abs(radToDeg(to.jointsRad[i] - from.jointsRad[i])));
    const int n = std::max(1, int(std::ceil(most / std::max(stepDeg, 1e-3))));
    std::vector<ServoAngles> out;
    out.reserve(std::size_t(n) + 1);
    for (int k = 0; k <= n; ++k) {
        const double f = double(k) / n;
        out.push_back({from.jointsRad + f * (to.jointsRad - from.jointsRad),
                       from.gripperDeg + f * (to.gripperDeg - from.gripperDeg)});
    }
    return out;
}

} // namespace sorter
