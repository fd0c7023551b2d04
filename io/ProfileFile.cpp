// Profiles with cv::FileStorage; the grade table through GradeTableFile.
#include "ProfileFile.h"

#include "AtomicFile.h"
#include "GradeTableFile.h"
#include "YamlNodes.h"

#include <opencv2/core.hpp>

#include <filesystem>
#include <map>

namespace sorter {

Result<Profile> loadProfile(const std::string& path) {
    cv::FileStorage fs;
    std::string err;
    if (!yaml::openForRead(path, fs, err))
        return Result<Profile>::failure(err);
    try {
        Profile p;
        const cv::FileNode root = fs.root();
        std::string fruit, mode;
        if (!yaml::text(root, "name", p.name, path, err) ||
            !yaml::text(root, "fruit", fruit, path, err) ||
            !yaml::text(root, "mode", mode, path, err) ||
            !yaml::number(root, "g_mm2", p.grading.paper.gMm2, path, err) ||
            !yaml::number(root, "m_mm2", p.grading.paper.mMm2, path, err) ||
            !yaml::text(root, "grade_table", p.gradeTableFile, path, err))
            return Result<Profile>::failure(err);
        const auto kind = fruitKindFromString(fruit);
        if (!kind)
            return Result<Profile>::failure(path + ": fruit must be tomato or orange, not '" +
                                            fruit + "'");
        p.fruit = *kind;
        if (mode == "paper")
            p.grading.mode = GradingMode::Paper;
        else if (mode == "physical")
            p.grading.mode = GradingMode::Physical;
        else
            return Result<Profile>::failure(path + ": mode must be paper or physical, not '" +
                                            mode + "'");
        if (const std::string bad = p.grading.paper.validate(); !bad.empty())
            return Result<Profile>::failure(path + ": " + bad);
        if (!root["centre_height_ratio"].empty() &&
            !yaml::number(root, "centre_height_ratio", p.shape.mean, path, err))
            return Result<Profile>::failure(err);
        if (!root["centre_height_sigma"].empty() &&
            !yaml::number(root, "centre_height_sigma", p.shape.sigma, path, err))
            return Result<Profile>::failure(err);
        if (const std::string bad = p.shape.validate("centre_height_ratio", "centre_height_sigma");
            !bad.empty())
            return Result<Profile>::failure(path + ": " + bad);
        if (!root["max_aspect"].empty() &&
            !yaml::number(root, "max_aspect", p.maxAspect, path, err))
            return Result<Profile>::failure(err);
        if (!root["min_confidence"].empty() &&
            !yaml::number(root, "min_confidence", p.minConfidence, path, err))
            return Result<Profile>::failure(err);
        if (!(p.maxAspect >= 1 && p.maxAspect <= 10))
            return Result<Profile>::failure(path + ": max_aspect must be between 1 and 10");
        if (!(p.minConfidence >= 0 && p.minConfidence < 1))
            return Result<Profile>::failure(path + ": min_confidence must be in [0, 1)");
        if (const cv::FileNode bounds = root["colour_bounds_deg"]; !bounds.empty()) {
            std::vector<double> b;
            if (!yaml::numbers(bounds, kColourClasses - 1, b, path + ": colour_bounds_deg", err))
                return Result<Profile>::failure(err);
            ColourConfig check;
            std::copy(b.begin(), b.end(), check.hueBoundsDeg.begin());
            if (const std::string bad = check.validate(); !bad.empty())
                return Result<Profile>::failure(path + ": colour_bounds_deg: " + bad);
            p.colourBoundsDeg = check.hueBoundsDeg;
        }
        if (const cv::FileNode colours = root["colours"]; !colours.empty()) {
            if (!colours.isSeq() || colours.size() == 0)
                return Result<Profile>::failure(
                    path + ": colours must be a list of {name, hue_from_deg, hue_to_deg, "
                           "min_chroma}");
            p.colours.clear();
            for (const cv::FileNode& c : colours) {
                FruitColour fc;
                if (!yaml::text(c, "name", fc.name, path, err) ||
                    !yaml::number(c, "hue_from_deg", fc.hueFromDeg, path, err) ||
                    !yaml::number(c, "hue_to_deg", fc.hueToDeg, path, err) ||
                    !yaml::number(c, "min_chroma", fc.minChroma, path, err))
                    return Result<Profile>::failure(err);
                if (fc.hueFromDeg < 0 || fc.hueFromDeg > 360 || fc.hueToDeg < 0 ||
                    fc.hueToDeg > 360 || fc.minChroma < 0)
                    return Result<Profile>::failure(path + ": colour '" + fc.name +
                                                    "': hues in [0, 360] deg, chroma >= 0");
                p.colours.push_back(fc);
            }
        }
        const std::filesystem::path table =
            std::filesystem::path(path).parent_path() / p.gradeTableFile;
        const Result<GradeTable> t = loadGradeTable(table.string());
        if (!t)
            return Result<Profile>::failure(path + ": its grade table: " + t.error());
        p.grading.table = t.value();
        return Result<Profile>::success(p);
    } catch (const cv::Exception& e) {
        return Result<Profile>::failure(path + ": malformed file: " + e.err);
    } catch (const std::exception& e) { // OpenCV's nodes let std::length_error and others out
        return Result<Profile>::failure(path + ": malformed file: " + e.what());
    }
}

std::string saveProfile(const Profile& p, const std::string& path) {
    if (const std::string bad = p.grading.paper.validate(); !bad.empty())
        return bad;
    if (const std::string bad = p.shape.validate(); !bad.empty())
        return bad;
    if (const std::string bad = p.grading.table.validate(); !bad.empty())
        return bad;
    const std::filesystem::path file(path);
    const std::string tableName = file.stem().string() + "-grades.yaml";
    if (const std::string e =
            saveGradeTable(p.grading.table, (file.parent_path() / tableName).string());
        !e.empty())
        return e;
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "name" << p.name;
    fs << "fruit" << toString(p.fruit);
    fs << "mode" << toString(p.grading.mode);
    fs << "g_mm2" << p.grading.paper.gMm2;
    fs << "m_mm2" << p.grading.paper.mMm2;
    fs << "grade_table" << tableName;
    fs << "centre_height_ratio" << p.shape.mean;
    fs << "centre_height_sigma" << p.shape.sigma;
    fs << "max_aspect" << p.maxAspect;
    fs << "min_confidence" << p.minConfidence;
    fs << "colour_bounds_deg"
       << "[:" << p.colourBoundsDeg[0] << p.colourBoundsDeg[1] << p.colourBoundsDeg[2] << "]";
    fs << "colours"
       << "[";
    for (const FruitColour& c : p.colours)
        fs << "{"
           << "name" << c.name << "hue_from_deg" << c.hueFromDeg << "hue_to_deg" << c.hueToDeg
           << "min_chroma" << c.minChroma << "}";
    fs << "]";
    return writeFileAtomically(path, fs.releaseAndGetString());
}

std::vector<std::pair<std::string, std::string>>
findProfiles(const std::vector<std::string>& folders, std::vector<std::string>* skipped) {
    std::map<std::string, std::string> byName;
    for (const std::string& folder : folders) {
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
            if (entry.path().extension() != ".yaml" ||
                entry.path().stem().string().ends_with("-grades"))
                continue;
            const Result<Profile> p = loadProfile(entry.path().string());
            if (p)
                byName[p->name] = entry.path().string();
            else if (skipped)
                skipped->push_back(p.error());
        }
    }
    return {byName.begin(), byName.end()};
}

} // namespace sorter
