// Calibration files through cv::FileStorage.
#include "CalibrationFile.h"

#include "AtomicFile.h"
#include "YamlNodes.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace sorter {

CameraModel CalibrationRecord::applyTo(const CameraModel& base) const {
    CameraModel c = base;
    if (base.imageWidth > 0 && base.imageWidth != imageWidth) {
        c.pixelPitchXMm = base.pixelPitchXMm * base.imageWidth / imageWidth;
        c.pixelPitchYMm = base.pixelPitchYMm * base.imageHeight / imageHeight;
    }
    c.imageWidth = imageWidth;
    c.imageHeight = imageHeight;
    c.fx = fx;
    c.fy = fy;
    c.cx = cx;
    c.cy = cy;
    c.skew = skew;
    c.distortion = distortion;
    if (hasTablePose)
        c.T_cam_table = T_cam_table;
    return c;
}

std::string saveCalibration(const CalibrationRecord& r, const std::string& path) {
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    const cv::Mat K = (cv::Mat_<double>(3, 3) << r.fx, r.skew, r.cx, 0, r.fy, r.cy, 0, 0, 1);
    const cv::Mat D = (cv::Mat_<double>(1, 5) << r.distortion[0], r.distortion[1], r.distortion[2],
                       r.distortion[3], r.distortion[4]);
    fs << "image_width" << r.imageWidth << "image_height" << r.imageHeight;
    fs << "camera_matrix" << K << "distortion_coefficients" << D;
    fs << "distortion_model" << r.model << "rms_px" << r.rmsPx;
    fs << "board"
       << "{"
       << "cols" << r.boardCols << "rows" << r.boardRows << "square_mm" << r.squareMm << "}";
    fs << "views"
       << "[";
    for (std::size_t i = 0; i < r.views.size(); ++i)
        fs << "{"
           << "name" << r.views[i] << "rms_px"
           << (i < r.perViewRmsPx.size() ? r.perViewRmsPx[i] : 0.0) << "}";
    fs << "]";
    fs << "date" << r.date;
    if (r.hasCovariance)
        fs << "intrinsics_covariance"
           << cv::Mat(9, 9, CV_64F, const_cast<double*>(r.covariance.data()));
    if (r.hasTablePose) {
        cv::Mat R(3, 3, CV_64F), t(3, 1, CV_64F);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
                R.at<double>(i, j) = r.T_cam_table.linear()(i, j);
            t.at<double>(i) = r.T_cam_table.translation()[i];
        }
        fs << "R_cam_table" << R << "t_cam_table_mm" << t;
    }
    return writeFileAtomically(path, fs.releaseAndGetString());
}

namespace {

// Each reader fills its part of `r` from the file's root and answers false, with `err` saying
// why, when that part is malformed.

// The image size, K and the distortion.
bool readIntrinsics(const cv::FileNode& root, const std::string& path, CalibrationRecord& r,
                    std::string& err) {
    if (!yaml::integer(root, "image_width", r.imageWidth, path, err) ||
        !yaml::integer(root, "image_height", r.imageHeight, path, err))
        return false;
    if (r.imageWidth < 16 || r.imageHeight < 16 || r.imageWidth > 30000 || r.imageHeight > 30000) {
        err = path + ": image_width and image_height must be within 16 to 30000 px";
        return false;
    }
    cv::Mat K, D;
    if (!yaml::matrix(root, "camera_matrix", 3, 3, 3, false, K, path, err))
        return false;
    // (k1, k2, p1, p2[, k3]) as a row or a column.
    const cv::FileNode dn = root["distortion_coefficients"];
    const bool column = dn.isMap() && dn["cols"].isInt() && int(dn["cols"]) == 1;
    if (column ? !yaml::matrix(root, "distortion_coefficients",
                               int(dn["rows"]) >= 4 && int(dn["rows"]) <= 5 ? int(dn["rows"]) : 5,
                               1, 1, false, D, path, err)
               : !yaml::matrix(root, "distortion_coefficients", 1, -1, 5, false, D, path, err))
        return false;
    if (D.total() < 4 || D.total() > 5) {
        err = path + ": 'distortion_coefficients' must hold 4 or 5 numbers (k1, k2, p1, p2[, k3])";
        return false;
    }
    K.convertTo(K, CV_64F);
    if (K.at<double>(1, 0) != 0 || K.at<double>(2, 0) != 0 || K.at<double>(2, 1) != 0 ||
        K.at<double>(2, 2) != 1) {
        err = path + ": 'camera_matrix' must be [fx s cx; 0 fy cy; 0 0 1]";
        return false;
    }
    D.convertTo(D, CV_64F);
    r.fx = K.at<double>(0, 0);
    r.skew = K.at<double>(0, 1);
    r.cx = K.at<double>(0, 2);
    r.fy = K.at<double>(1, 1);
    r.cy = K.at<double>(1, 2);
    for (std::size_t i = 0; i < D.total(); ++i)
        r.distortion[i] = D.at<double>(int(i));
    return true;
}

bool isNumber(const cv::FileNode& n) {
    return n.isReal() || n.isInt();
}

// What the file says of how it was made: optional, and never refused.
void readProvenance(const cv::FileNode& root, CalibrationRecord& r) {
    if (isNumber(root["rms_px"]))
        r.rmsPx = root["rms_px"].real();
    if (root["distortion_model"].isString())
        r.model = root["distortion_model"].string();
    if (root["date"].isString())
        r.date = root["date"].string();
    const cv::FileNode board = root["board"];
    if (board.isMap()) {
        r.boardCols = board["cols"].isInt() ? int(board["cols"]) : 0;
        r.boardRows = board["rows"].isInt() ? int(board["rows"]) : 0;
        r.squareMm = isNumber(board["square_mm"]) ? board["square_mm"].real() : 0;
    }
    for (const cv::FileNode& v : root["views"]) {
        r.views.push_back(v["name"].isString() ? v["name"].string() : std::string());
        r.perViewRmsPx.push_back(isNumber(v["rms_px"]) ? v["rms_px"].real() : 0.0);
    }
}

// The intrinsics' 9 x 9 covariance, when the file has it.
bool readCovariance(const cv::FileNode& root, const std::string& path, CalibrationRecord& r,
                    std::string& err) {
    cv::Mat cov;
    if (!yaml::matrix(root, "intrinsics_covariance", 9, 9, 9, true, cov, path, err))
        return false;
    if (cov.empty())
        return true;
    cov.convertTo(cov, CV_64F);
    for (int i = 0; i < 9; ++i)
        if (!std::isfinite(cov.at<double>(i, i)) || cov.at<double>(i, i) < 0) {
            err = path + ": 'intrinsics_covariance' must have finite, non-negative variances on "
                         "its diagonal";
            return false;
        }
    const double scale = cv::norm(cov, cv::NORM_INF);
    if (cv::norm(cov - cov.t(), cv::NORM_INF) > 1e-9 * std::max(scale, 1e-300)) {
        err = path + ": 'intrinsics_covariance' must be symmetric";
        return false;
    }
    r.hasCovariance = true;
    for (int i = 0; i < 81; ++i)
        r.covariance[std::size_t(i)] = cov.at<double>(i / 9, i % 9);
    return true;
}

// The table's pose in the camera, when the file has it.
bool readTablePose(const cv::FileNode& root, const std::string& path, CalibrationRecord& r,
                   std::string& err) {
    cv::Mat R, t;
    if (!yaml::matrix(root, "R_cam_table", 3, 3, 3, true, R, path, err))
        return false;
    const cv::FileNode tn = root["t_cam_table_mm"];
    const bool tColumn = tn.isMap() && tn["cols"].isInt() && int(tn["cols"]) == 1;
    if (!yaml::matrix(root, "t_cam_table_mm", tColumn ? 3 : 1, tColumn ? 1 : 3, 3, true, t, path,
                      err))
        return false;
    if (R.empty() && t.empty())
        return true;
    if (R.rows != 3 || R.cols != 3 || t.total() != 3) {
        err = path + ": 'R_cam_table' must be 3 x 3 and 't_cam_table_mm' hold 3 numbers";
        return false;
    }
    R.convertTo(R, CV_64F);
    t.convertTo(t, CV_64F);
    r.hasTablePose = true;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            r.T_cam_table.linear()(i, j) = R.at<double>(i, j);
        r.T_cam_table.translation()[i] = t.at<double>(i);
    }
    return true;
}

} // namespace

Result<CalibrationRecord> loadCalibration(const std::string& path) {
    cv::FileStorage fs;
    std::string err;
    if (!yaml::openForRead(path, fs, err))
        return Result<CalibrationRecord>::failure(err);
    try {
        CalibrationRecord r;
        const cv::FileNode root = fs.root();
        if (!readIntrinsics(root, path, r, err))
            return Result<CalibrationRecord>::failure(err);
        readProvenance(root, r);
        if (!readCovariance(root, path, r, err) || !readTablePose(root, path, r, err))
            return Result<CalibrationRecord>::failure(err);
        // The model must be usable, whatever else the file says.
        const CameraModel check = r.applyTo(CameraModel::paper());
        if (const std::string bad = check.validate(); !bad.empty())
            return Result<CalibrationRecord>::failure(path + ": not a usable calibration: " + bad);
        return Result<CalibrationRecord>::success(r);
    } catch (const cv::Exception& e) {
        return Result<CalibrationRecord>::failure(path + ": malformed file: " + e.err);
    } catch (const std::exception& e) { // OpenCV's nodes let std::length_error and others out
        return Result<CalibrationRecord>::failure(path + ": malformed file: " + e.what());
    }
}

} // namespace sorter
