// Inverse of the perspective image of a sphere: a cone of half-angle theta around the direction at
// angle gamma from the optical axis meets the plane z = 1 in an ellipse with
//   centre offset  rho  = sin(g) cos(g) / (cos^2 g - sin^2 t)
//   area           A    = pi cos(t) sin^2 t / (cos^2 g - sin^2 t)^(3/2).
#include "FruitGeometry.h"

#include <cmath>
#include <numbers>

namespace sorter {

std::optional<FruitMeasurement> measureFruitNormalized(const CameraModel& camera,
                                                       const Eigen::Vector2d& ellipseCentre,
                                                       double areaNormalized,
                                                       double centreHeightRatio) {
    if (!ellipseCentre.allFinite() || !(areaNormalized > 0) || !std::isfinite(areaNormalized) ||
        !(centreHeightRatio > 0) || !std::isfinite(centreHeightRatio))
        return std::nullopt;
    const double rho = ellipseCentre.norm();
    const double areaOverPi = areaNormalized / std::numbers::pi;

    // Alternate the two equations: t = tan(gamma) from the centre offset given sin^2(theta) (the
    // positive root of rho s2 t^2 + t - rho (1 - s2) = 0, in cancellation-free form), and
    // s2 = sin^2(theta) from the area given gamma (a contraction: the derivative is ~1.5 s2).
    double s2 = areaOverPi / (1.0 + areaOverPi); // the on-axis answer: area = pi tan^2(theta)
    double t = rho;
    for (int it = 0; it < 100; ++it) {
        const double tNew =
            2.0 * rho * (1.0 - s2) / (1.0 + std::sqrt(1.0 + 4.0 * rho * rho * s2 * (1.0 - s2)));
        const double cos2g = 1.0 / (1.0 + tNew * tNew);
        const double margin = cos2g - s2;
        if (!(margin > 0))
            return std::nullopt; // the cone reaches the horizon: no such sphere
        const double s2New = areaOverPi * margin * std::sqrt(margin) / std::sqrt(1.0 - s2);
        const bool converged =
            std::abs(s2New - s2) <= 4e-16 * s2 && std::abs(tNew - t) <= 4e-16 * (1.0 + t);
        s2 = s2New;
        t = tNew;
        if (!(s2 > 0 && s2 < 1))
            return std::nullopt;
        if (converged)
            break;
    }
    const double sinTheta = std::sqrt(s2);
    const double cosGamma = 1.0 / std::sqrt(1.0 + t * t);
    const double sinGamma = t * cosGamma;
    // Direction to the sphere centre in the camera frame: same azimuth as the ellipse centre.
    Eigen::Vector3d dirCam(0.0, 0.0, 1.0);
    if (rho > 0)
        dirCam = Eigen::Vector3d(sinGamma * ellipseCentre.x() / rho,
                                 sinGamma * ellipseCentre.y() / rho, cosGamma);

    // Centre C = O + L w at height ratio * R = ratio * L sin(theta) above the table (z = 0).
    const Eigen::Isometry3d T = camera.T_table_cam();
    const Eigen::Vector3d origin = T.translation();
    const Eigen::Vector3d w = T.linear() * dirCam;
    const double denom = centreHeightRatio * sinTheta - w.z();
    if (!(denom > 0) || !(origin.z() > 0))
        return std::nullopt;
    const double distance = origin.z() / denom;
    FruitMeasurement m;
    m.centreTableMm = origin + distance * w;
    m.diameterMm = 2.0 * distance * sinTheta;
    m.equatorDepthMm = distance * cosGamma;
    return m;
}

std::optional<FruitMeasurement> measureFruitPixels(const CameraModel& camera,
                                                   const Eigen::Vector2d& centroidPx,
                                                   double pixelCount, double centreHeightRatio) {
    const auto centre = camera.pixelToNormalized(centroidPx);
    if (!centre || !(pixelCount > 0))
        return std::nullopt;
    const double det = camera.normalizedToPixelJacobian(*centre).determinant();
    if (!(det > 0))
        return std::nullopt;
    return measureFruitNormalized(camera, *centre, pixelCount / det, centreHeightRatio);
}

std::optional<FruitMeasurement> measureFruitOutline(const CameraModel& camera,
                                                    std::span<const Eigen::Vector2d> outlinePx,
                                                    double centreHeightRatio) {
    if (outlinePx.size() < 3)
        return std::nullopt;
    // Shoelace area and centroid, accumulated about the first vertex to keep the sums small.
    std::optional<Eigen::Vector2d> first = camera.pixelToNormalized(outlinePx[0]);
    if (!first)
        return std::nullopt;
    Eigen::Vector2d prev = Eigen::Vector2d::Zero();
    double twiceArea = 0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    for (std::size_t i = 1; i <= outlinePx.size(); ++i) {
        Eigen::Vector2d cur = Eigen::Vector2d::Zero();
        if (i < outlinePx.size()) {
            const auto n = camera.pixelToNormalized(outlinePx[i]);
            if (!n)
                return std::nullopt;
            cur = *n - *first;
        }
        const double cross = prev.x() * cur.y() - cur.x() * prev.y();
        twiceArea += cross;
        moment += (prev + cur) * cross;
        prev = cur;
    }
    if (twiceArea == 0)
        return std::nullopt;
    const Eigen::Vector2d centroid = *first + moment / (3.0 * twiceArea);
    return measureFruitNormalized(camera, centroid, std::abs(twiceArea) / 2.0, centreHeightRatio);
}

double equivalentDiameterMm(double pixelCount, double depthMm, double fxPx, double fyPx) {
    return 2.0 * std::sqrt(pixelCount / std::numbers::pi) * depthMm / std::sqrt(fxPx * fyPx);
}

} // namespace sorter
