// A fruit seen from above: from the centroid and area of its image to the centre of the fruit on
// the table and its equatorial diameter, correct anywhere in the image and at any camera height.
#pragma once

#include "CameraModel.h"

#include <Eigen/Core>
#include <optional>
#include <span>

namespace sorter {

struct FruitMeasurement {
    Eigen::Vector3d centreTableMm = Eigen::Vector3d::Zero(); // the grasp point
    double diameterMm = 0;
    double equatorDepthMm = 0; // depth of the fruit's centre along the optical axis
};

// The fruit is modelled as a sphere resting on the table, its centre `centreHeightRatio` radii
// above the table (1 for a sphere; below 1 for a flattened fruit). A sphere images as an ellipse
// whose centre lies outward of the projected sphere centre and whose area grows away from the
// optical axis; both effects are inverted exactly here, in the ideal (undistorted) normalised image
// plane.
std::optional<FruitMeasurement> measureFruitNormalized(const CameraModel& camera,
                                                       const Eigen::Vector2d& ellipseCentre,
                                                       double areaNormalized,
                                                       double centreHeightRatio = 1.0);

// The same from a blob in the distorted image: centroid (px) and pixel count N. The area is taken
// to the ideal image plane with the local Jacobian of the lens model at the centroid.
std::optional<FruitMeasurement> measureFruitPixels(const CameraModel& camera,
                                                   const Eigen::Vector2d& centroidPx,
                                                   double pixelCount,
                                                   double centreHeightRatio = 1.0);

// The same from the fruit's outline in the distorted image (a closed polygon, px). Each vertex is
// undistorted, so area and centroid are measured in the ideal image plane: exact for any lens.
std::optional<FruitMeasurement> measureFruitOutline(const CameraModel& camera,
                                                    std::span<const Eigen::Vector2d> outlinePx,
                                                    double centreHeightRatio = 1.0);

// The on-axis textbook estimate D = 2 sqrt(A / pi) Z / f for comparison (A in px^2, Z in mm).
double equivalentDiameterMm(double pixelCount, double depthMm, double fxPx, double fyPx);

} // namespace sorter
