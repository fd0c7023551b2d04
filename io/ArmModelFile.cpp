// Reading and writing the arm model with cv::FileStorage.
#include "ArmModelFile.h"

#include "AtomicFile.h"
#include "YamlNodes.h"
#include "core/Angles.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace sorter {

namespace {
constexpr double kMaxLinkMm = 2000; // |a|, |d| of a D-H row: a 2 m link is no desk arm
} // namespace

Result<ArmModel> loadArmModel(const std::string& path) {
    cv::FileStorage fs;
    std::string err;
    if (!yaml::openForRead(path, fs, err))
        return Result<ArmModel>::failure(err);
    try {
        ArmModel arm;
        const cv::FileNode root = fs.root();
        if (!yaml::text(root, "name", arm.name, path, err) ||
            !yaml::integer(root, "servo_count", arm.servoCount, path, err))
            return Result<ArmModel>::failure(err);

        const cv::FileNode dh = root["dh"];
        if (!dh.isSeq() || dh.size() != kArmJoints)
            return Result<ArmModel>::failure(path + ": 'dh' must be a list of " +
                                             std::to_string(kArmJoints) + " rows");
        int i = 0;
        for (const cv::FileNode& row : dh) {
            const std::string where = path + ": dh row " + std::to_string(i + 1);
            double a, d, alpha, offset;
            if (!row.isMap())
                return Result<ArmModel>::failure(where + ": must be a mapping");
            // A desk arm's links are a few hundred mm; angles within a turn either way.
            if (!yaml::numberIn(row, "a_mm", -kMaxLinkMm, kMaxLinkMm, "mm", a, where, err) ||
                !yaml::numberIn(row, "d_mm", -kMaxLinkMm, kMaxLinkMm, "mm", d, where, err) ||
                !yaml::numberIn(row, "alpha_deg", -360, 360, "deg", alpha, where, err) ||
                !yaml::numberIn(row, "theta_offset_deg", -360, 360, "deg", offset, where, err))
                return Result<ArmModel>::failure(err);
            arm.dh[i] = {a, d, degToRad(alpha), degToRad(offset)};
            ++i;
        }

        const cv::FileNode limits = root["joint_limits_deg"];
        if (!limits.isSeq() || limits.size() != kArmJoints)
            return Result<ArmModel>::failure(path + ": 'joint_limits_deg' must be a list of " +
                                             std::to_string(kArmJoints) + " [min, max] pairs");
        i = 0;
        for (const cv::FileNode& pair : limits) {
            std::vector<double> v;
            if (!yaml::numbers(pair, 2, v, path + ": joint_limits_deg " + std::to_string(i + 1),
                               err))
                return Result<ArmModel>::failure(err);
            if (std::abs(v[0]) > 360 || std::abs(v[1]) > 360)
                return Result<ArmModel>::failure(path + ": joint_limits_deg " +
                                                 std::to_string(i + 1) +
                                                 ": each limit must be within -360 to 360 deg");
            arm.limits[i] = {degToRad(v[0]), degToRad(v[1])};
            ++i;
        }

        const cv::FileNode pitch = root["pitch_search_deg"];
        const std::string where = path + ": pitch_search_deg";
        if (!pitch.isMap())
            return Result<ArmModel>::failure(where + ": must be a mapping with min, max and step");
        double lo, hi, step;
        if (!yaml::numberIn(pitch, "min", -180, 180, "deg", lo, where, err) ||
            !yaml::numberIn(pitch, "max", -180, 180, "deg", hi, where, err) ||
            !yaml::numberIn(pitch, "step", 0.01, 90, "deg", step, where, err))
            return Result<ArmModel>::failure(err);
        arm.pitchSearchMinRad = degToRad(lo);
        arm.pitchSearchMaxRad = degToRad(hi);
        arm.pitchSearchStepRad = degToRad(step);

        if (const std::string invalid = arm.validate(); !invalid.empty())
            return Result<ArmModel>::failure(path + ": " + invalid);
        return Result<ArmModel>::success(arm);
    } catch (const cv::Exception& e) {
        return Result<ArmModel>::failure(path + ": malformed file: " + e.err);
    } catch (const std::exception& e) { // OpenCV's nodes let std::length_error and others out
        return Result<ArmModel>::failure(path + ": malformed file: " + e.what());
    }
}

std::string armModelToYaml(const ArmModel& arm) {
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "name" << arm.name;
    fs << "servo_count" << arm.servoCount;
    fs << "dh"
       << "[";
    for (const DhRow& r : arm.dh)
        fs << "{:"
           << "a_mm" << r.aMm << "d_mm" << r.dMm << "alpha_deg" << radToDeg(r.alphaRad)
           << "theta_offset_deg" << radToDeg(r.thetaOffsetRad) << "}";
    fs << "]";
    fs << "joint_limits_deg"
       << "[";
    for (const JointLimit& l : arm.limits)
        fs << "[:" << radToDeg(l.minRad) << radToDeg(l.maxRad) << "]";
    fs << "]";
    fs << "pitch_search_deg"
       << "{:"
       << "min" << radToDeg(arm.pitchSearchMinRad) << "max" << radToDeg(arm.pitchSearchMaxRad)
       << "step" << radToDeg(arm.pitchSearchStepRad) << "}";
    return fs.releaseAndGetString();
}

std::string saveArmModel(const ArmModel& arm, const std::string& path) {
    if (const std::string invalid = arm.validate(); !invalid.empty())
        return "not saving an invalid arm model: " + invalid;
    return writeFileAtomically(path, armModelToYaml(arm));
}

} // namespace sorter
