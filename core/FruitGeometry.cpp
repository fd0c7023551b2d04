// Inverse of the perspective image of a sphere: a cone of half-angle theta around the direction at
// angle gamma from the optical axis meets the plane z = 1 in an ellipse with
//   centre offset  rho  = sin(g) cos(g) / (cos^2 g - sin^2 t)
//   area           A    = pi cos(t) sin^2 t / (cos^2 g - sin^2 t)^(3/2).
#include "FruitGeometry.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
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
    m.flattening = centreHeightRatio;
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

std::string FlatteningPrior::validate(const char* meanName, const char* sigmaName) const {
    if (!(mean > 0 && mean <= 2))
        return std::string(meanName) + " must be in (0, 2]";
    if (!(sigma >= 0 && sigma <= 0.5))
        return std::string(sigmaName) + " must be in [0, 0.5]";
    return {};
}

namespace {

constexpr int kMaxOutlinePoints = 512;
// Bounded sizes: the fit allocates nothing.
using Residuals = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOutlinePoints, 1>;

// Sampson distances (px of `scale`) of the points to the outline of the spheroid p = (x, y, a, f).
// Returns false when the spheroid is degenerate or the camera is inside it.
bool spheroidResiduals(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                       std::span<const Eigen::Vector2d> points, const Eigen::Vector4d& p,
                       double scale, Residuals& r) {
    const double a = p[2], f = p[3];
    if (!(a > 0) || !(f > 0))
        return false;
    const Eigen::Vector3d m = R * Eigen::Vector3d(p[0], p[1], f * a) + t;
    const Eigen::Vector3d axes(a * a, a * a, f * f * a * a);
    const Eigen::Matrix3d dual = R * axes.asDiagonal() * R.transpose() - m * m.transpose();
    // The camera is outside the spheroid exactly when the dual conic is indefinite; its inverse
    // is then the outline's conic (up to scale).
    if (!(m.z() > 0) || !(dual.determinant() < 0))
        return false;
    const Eigen::Matrix3d C = dual.inverse();
    r.resize(Eigen::Index(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3d x(points[i].x(), points[i].y(), 1.0);
        const Eigen::Vector3d Cx = C * x;
        const double g = 2.0 * Cx.head<2>().norm();
        if (!(g > 0))
            return false;
        r[Eigen::Index(i)] = scale * x.dot(Cx) / g;
    }
    return r.allFinite();
}

} // namespace

std::optional<FruitMeasurement> fitSpheroidOutline(const CameraModel& camera,
                                                   std::span<const Eigen::Vector2d> points,
                                                   const FruitMeasurement& start,
                                                   const FlatteningPrior& prior, double pixelScale,
                                                   const OutlineErrors& errors) {
    const bool freeShape = prior.sigma > 0;
    const int nParams = freeShape ? 4 : 3;
    if (int(points.size()) < nParams + 4 || points.size() > std::size_t(kMaxOutlinePoints) ||
        !(pixelScale > 0) || !(errors.pointsPerError >= 1) || !(errors.systematicPx >= 0) ||
        !prior.validate().empty() || !start.centreTableMm.allFinite())
        return std::nullopt;
    const Eigen::Matrix3d R = camera.T_cam_table.linear();
    const Eigen::Vector3d t = camera.T_cam_table.translation();
    Eigen::Vector4d p(start.centreTableMm.x(), start.centreTableMm.y(), 0.5 * start.diameterMm,
                      prior.mean);
    Residuals r, rTrial, rPlus, rMinus;
    if (!spheroidResiduals(R, t, points, p, pixelScale, r))
        return std::nullopt;
    const Eigen::Index n = r.size();
    // The points' scatter about the fit (px), floored so that a perfect outline does not make the
    // prior weightless; it sets how much the outline may pull f away from the prior's mean.
    auto scatter = [&](const Residuals& res) {
        return std::max(0.02, std::sqrt(res.squaredNorm() / double(n - nParams)));
    };
    // Variance of one point: its own scatter, shared by the points within one footprint, and the
    // outline's systematic error, which n points do not average away.
    auto pointVariance = [&](double sigmaPts) {
        return sigmaPts * sigmaPts * errors.pointsPerError +
               errors.systematicPx * errors.systematicPx * double(n);
    };
    auto cost = [&](const Residuals& res, const Eigen::Vector4d& q, double sigmaPts) {
        double c = res.squaredNorm() / pointVariance(sigmaPts);
        if (freeShape)
            c += ((q[3] - prior.mean) / prior.sigma) * ((q[3] - prior.mean) / prior.sigma);
        return c;
    };
    double sigmaPts = scatter(r);
    double lambda = 1e-3;
    using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxOutlinePoints, 4> J(n, nParams);
    Normal normal;
    bool converged = false;
    for (int it = 0; it < 30 && !converged; ++it) {
        // Central differences: the residuals are smooth and cheap, and this keeps the conic's
        // derivatives out of the code.
        for (int k = 0; k < nParams; ++k) {
            const double h = k == 3 ? 1e-6 : 1e-6 * p[2];
            Eigen::Vector4d plus = p, minus = p;
            plus[k] += h;
            minus[k] -= h;
            if (!spheroidResiduals(R, t, points, plus, pixelScale, rPlus) ||
                !spheroidResiduals(R, t, points, minus, pixelScale, rMinus))
                return std::nullopt;
            J.col(k) = (rPlus - rMinus) / (2 * h);
        }
        const double w = 1.0 / pointVariance(sigmaPts);
        normal = w * J.transpose() * J;
        Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> gradient = w * J.transpose() * r;
        if (freeShape) {
            normal(3, 3) += 1.0 / (prior.sigma * prior.sigma);
            gradient[3] += (p[3] - prior.mean) / (prior.sigma * prior.sigma);
        }
        const double before = cost(r, p, sigmaPts);
        bool stepped = false;
        for (int tries = 0; tries < 12 && !stepped; ++tries) {
            Normal damped = normal;
            damped.diagonal() *= 1.0 + lambda;
            const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> delta =
                damped.ldlt().solve(-gradient);
            Eigen::Vector4d trial = p;
            trial.head(nParams) += delta;
            if (spheroidResiduals(R, t, points, trial, pixelScale, rTrial) &&
                cost(rTrial, trial, sigmaPts) <= before) {
                converged = delta.head<3>().norm() <= 1e-8 * p[2] &&
                            (!freeShape || std::abs(delta[nParams - 1]) <= 1e-9);
                p = trial;
                r = rTrial;
                lambda = std::max(1e-9, lambda * 0.1);
                stepped = true;
            } else {
                lambda *= 10;
            }
        }
        if (!stepped)
            converged = true; // no step lowers the cost: at the minimum to rounding
        sigmaPts = scatter(r);
    }
    if (!(p[3] > 0.3 && p[3] < 2.0) || !(p[2] > 0))
        return std::nullopt;
    FruitMeasurement m;
    m.centreTableMm = Eigen::Vector3d(p[0], p[1], p[3] * p[2]);
    m.diameterMm = 2.0 * p[2];
    m.equatorDepthMm = (R * m.centreTableMm + t).z();
    m.flattening = p[3];
    if (freeShape) {
        const Normal covariance = normal.inverse();
        m.flatteningSigma = std::sqrt(std::max(0.0, covariance(3, 3)));
    }
    return m;
}

std::vector<Eigen::Vector2d> spheroidOutlineNormalized(const CameraModel& camera,
                                                       const Eigen::Vector2d& xyMm, double radiusMm,
                                                       double flattening, int count) {
    std::vector<Eigen::Vector2d> out;
    const Eigen::Vector3d centre(xyMm.x(), xyMm.y(), flattening * radiusMm);
    const Eigen::Vector3d scale(radiusMm, radiusMm, flattening * radiusMm);
    // In the frame where the spheroid is the unit sphere, the cone from the optical centre o
    // touches it on the circle q . o = 1: centre o / |o|^2, radius sqrt(1 - 1 / |o|^2).
    const Eigen::Vector3d o = (camera.cameraPositionInTable() - centre).cwiseQuotient(scale);
    const double d2 = o.squaredNorm();
    if (!(d2 > 1) || count < 1)
        return out;
    const Eigen::Vector3d axis = o.normalized();
    const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
    const double radius = std::sqrt(1.0 - 1.0 / d2);
    for (int i = 0; i < count; ++i) {
        const double phi = 2 * std::numbers::pi * i / count;
        const Eigen::Vector3d q = o / d2 + radius * (std::cos(phi) * u + std::sin(phi) * v);
        const Eigen::Vector3d pc = camera.T_cam_table * (centre + q.cwiseProduct(scale));
        if (pc.z() > 0)
            out.emplace_back(pc.x() / pc.z(), pc.y() / pc.z());
    }
    return out;
}

double equivalentDiameterMm(double pixelCount, double depthMm, double fxPx, double fyPx) {
    return 2.0 * std::sqrt(pixelCount / std::numbers::pi) * depthMm / std::sqrt(fxPx * fyPx);
}

} // namespace sorter
