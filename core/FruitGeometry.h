// A fruit seen from above: from the centroid and area of its image to the centre of the fruit on
// the table and its equatorial diameter, correct anywhere in the image and at any camera height.
#pragma once

#include "CameraModel.h"

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace sorter {

struct FruitMeasurement {
    Eigen::Vector3d centreTableMm = Eigen::Vector3d::Zero(); // the grasp point
    double diameterMm = 0;
    double equatorDepthMm = 0;  // depth of the fruit's centre along the optical axis
    double flattening = 1.0;    // polar over equatorial semi-axis that was assumed or measured
    double flatteningSigma = 0; // its standard deviation when measured (0: assumed)
};

// What is known of a fruit's shape before it is seen: the centre height over the equatorial radius
// (the flattening of an oblate spheroid, c / a) and how much it varies from fruit to fruit.
struct FlatteningPrior {
    double mean = 1.0;
    double sigma = 0; // 0: every fruit is taken to have the mean

    // Empty when usable: mean in (0, 2], sigma in [0, 0.5]. The message names the two values as
    // the caller's user knows them (file keys, command-line options). Allocates only to refuse.
    std::string validate(const char* meanName = "centre height ratio",
                         const char* sigmaName = "centre height spread") const;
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

// How far the outline points may be trusted, besides their scatter about the fit.
struct OutlineErrors {
    // Points closer than their measurements' footprint share their errors: this many of them
    // count as one independent measurement.
    double pointsPerError = 1.0;
    // An error of the whole outline's shape (px) that no number of points averages away: a
    // lighting-dependent shift of the edge that differs around the fruit.
    double systematicPx = 0;
};

// The fruit as an oblate spheroid (equatorial semi-axis a, polar f a) resting on the table, fitted
// to points of its outline in the ideal normalised image plane. The outline of a quadric is exact
// here: the dual conic is R diag(a^2, a^2, f^2 a^2) R^T - m m^T, m the centre in the camera frame.
// Position, a and f are adjusted to put every point on that conic (Gauss-Newton on the points'
// Sampson distances, in px of `pixelScale`), f held to `prior` with the weight its sigma gives
// against the points' errors (OutlineErrors). Off the optical axis the outline's elongation carries
// f (its vertical extent shows); near the axis it does not, and f stays near the prior's mean.
// `start` is a first estimate (the sphere inversion). Empty when the fit does not converge to a
// fruit in front of the camera.
std::optional<FruitMeasurement>
fitSpheroidOutline(const CameraModel& camera, std::span<const Eigen::Vector2d> pointsNormalized,
                   const FruitMeasurement& start, const FlatteningPrior& prior, double pixelScale,
                   const OutlineErrors& errors = {});

// Points on the outline of that spheroid (centre on the table at xy, equatorial radius a,
// flattening f) in the ideal normalised image plane, computed from the circle where the cone from
// the optical centre touches it. Independent of the conic above; for tests and simulation.
std::vector<Eigen::Vector2d> spheroidOutlineNormalized(const CameraModel& camera,
                                                       const Eigen::Vector2d& xyMm, double radiusMm,
                                                       double flattening, int count);

// The on-axis textbook estimate D = 2 sqrt(A / pi) Z / f for comparison (A in px^2, Z in mm).
double equivalentDiameterMm(double pixelCount, double depthMm, double fxPx, double fyPx);

} // namespace sorter
