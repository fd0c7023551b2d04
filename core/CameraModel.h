// The camera: pinhole intrinsics with Brown-Conrady distortion (k1, k2, p1, p2, k3, OpenCV's
// model), the sensor's pixel pitch, and the pose of the table in the camera frame; eq. (10)-(18).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <optional>
#include <string>

namespace sorter {

struct CameraModel {
    // Intrinsics in pixels (OpenCV camera matrix [fx skew cx; 0 fy cy; 0 0 1]).
    double fx = 0, fy = 0, cx = 0, cy = 0, skew = 0;
    // k1, k2, p1, p2, k3: Bouguet's kc, in OpenCV's order.
    std::array<double, 5> distortion{};
    // Size of one pixel on the sensor, mm (the paper's dx, dy).
    double pixelPitchXMm = 0, pixelPitchYMm = 0;
    int imageWidth = 0, imageHeight = 0;
    // The table frame (x, y on the table, z up, origin under the optical axis by default) expressed
    // in the camera frame (x right, y down in the image, z along the optical axis).
    Eigen::Isometry3d T_cam_table = Eigen::Isometry3d::Identity();

    // A generic model knows only the frame: principal point at the centre, square pixels, no
    // distortion, the focal length from the lens's 35 mm-equivalent focal length (`focal35Mm`,
    // from the photo's EXIF or assumed). It stands for a frame of any size and orientation: the
    // detector builds it again for each frame size instead of refusing another aspect ratio.
    bool generic = false;
    double focal35Mm = 0;
    // False when the table pose is nominal (a generic camera with no scale given): lengths in mm
    // then mean nothing and only pixels are measurements.
    bool metric = true;

    // Camera height above the table that the defaults use (mm). Chosen so that the paper's area
    // thresholds G and M separate fruit of about 50 mm and 59 mm on the optical axis, with the
    // whole reach of the arm in view.
    static constexpr double kDefaultHeightMm = 712.0;

    // The paper's calibrated 12 MP camera (fc, cc, alpha, kc; dx = dy = 1.12 um, 4000 x 3000),
    // looking straight down from `heightMm` with its optical axis through the table origin. The
    // paper writes this pose as R = I; with the table's z up (the robot base's convention) the
    // camera's axes are parallel to the table's but y and z point the other way: R_cam_table =
    // diag(1, -1, -1).
    static CameraModel paper(double heightMm = kDefaultHeightMm);

    // A phone's main camera (26 - 28 mm equivalent): the field of view a generic model assumes when
    // the photo does not say (about 75 deg across the diagonal).
    static constexpr double kAssumedFocal35Mm = 28.0;
    // The diagonal of the 35 mm frame (36 x 24 mm) that the equivalent focal length refers to.
    static constexpr double kFullFrameDiagonalMm = 43.266615305567875;
    // The generic model of a `width` x `height` frame (see `generic`), looking straight down at a
    // nominal height: not metric until withScale() gives it a scale.
    static CameraModel genericFor(int width, int height, double focal35Mm = kAssumedFocal35Mm);
    // This generic camera seeing the table at `pxPerMm` on its optical axis (metric from then on).
    CameraModel withScale(double pxPerMm) const;
    // Pixels per mm on the table plane where the optical axis meets it.
    double pxPerMmOnAxis() const { return std::sqrt(fx * fy) / heightAboveTableMm(); }

    // Looking straight down from `heightMm` above the table origin (as in paper()).
    static Eigen::Isometry3d lookingDown(double heightMm);

    // The same camera delivering `width` x `height` frames (binned or scaled sensor): focal
    // lengths, principal point and pixel pitch scale with the image; the optics and the pose stay.
    // A generic camera is rebuilt for the frame instead (any aspect ratio, same field of view
    // across the diagonal and the same height).
    CameraModel scaledTo(int width, int height) const;

    // Empty when usable; otherwise what is wrong.
    std::string validate() const;

    Eigen::Matrix3d cameraMatrix() const;
    Eigen::Isometry3d T_table_cam() const { return T_cam_table.inverse(); }
    Eigen::Vector3d cameraPositionInTable() const { return T_table_cam().translation(); }
    // Height of the optical centre above the table plane, mm.
    double heightAboveTableMm() const { return cameraPositionInTable().z(); }

    // Ideal (undistorted) normalised image point (x/z, y/z) to the pixel it is imaged at, eq.
    // (10)-(11).
    Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& xy) const;
    // The same without distortion: the pinhole's pixel, eq. (11) alone, and its inverse.
    Eigen::Vector2d normalizedToIdealPixel(const Eigen::Vector2d& xy) const {
        return {fx * xy.x() + skew * xy.y() + cx, fy * xy.y() + cy};
    }
    Eigen::Vector2d idealPixelToNormalized(const Eigen::Vector2d& uv) const {
        const double y = (uv.y() - cy) / fy;
        return {(uv.x() - cx - skew * y) / fx, y};
    }
    // The inverse: removes skew and distortion (Newton's method, converged to machine precision).
    // Empty where the distortion model folds over and has no unique inverse.
    std::optional<Eigen::Vector2d> pixelToNormalized(const Eigen::Vector2d& uv) const;
    // d(pixel)/d(normalised point) at an ideal normalised point.
    Eigen::Matrix2d normalizedToPixelJacobian(const Eigen::Vector2d& xy) const;

    // Pixel to the point on the plane `heightAboveTableMm` above the table, in the table frame:
    // back-project the undistorted pixel to a ray through the optical centre and intersect it with
    // the plane (eq. (13)-(18), for any camera pose). Empty when the ray misses the plane (parallel
    // to it, or the plane is behind the camera).
    std::optional<Eigen::Vector3d> pixelToTable(double u, double v,
                                                double heightAboveTableMm) const;
    // Table-frame point to pixel. Empty when the point is not in front of the camera.
    std::optional<Eigen::Vector2d> tableToPixel(const Eigen::Vector3d& pTable) const;

    // Pixel to image (sensor) coordinates in mm relative to the principal point, eq. (17).
    Eigen::Vector2d pixelToSensorMm(double u, double v) const;
};

} // namespace sorter
