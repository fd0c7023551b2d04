// Reading and writing grade tables with cv::FileStorage. An open upper end is written as max_mm: -1
// (YAML has no portable infinity through cv::FileStorage).
#include "GradeTableFile.h"

#include "AtomicFile.h"
#include "YamlNodes.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <limits>

namespace sorter {

namespace {

const char* const kStageNames[] = {"green", "breakers", "turning", "pink", "light_red", "red"};

int stageIndex(const std::string& name) {
    for (int s = 0; s < 6; ++s)
        if (name == kStageNames[s])
            return s;
    return -1;
}

// A grade's colour: `stage: red`, `stage: [light_red, red]` (a run of stages), or `cci_min` and
// `cci_max` (either may be left out for an open end). Returns an empty string or the reason.
std::string readColourRange(const cv::FileNode& g, const std::string& where, ColourRange& out) {
    const cv::FileNode stage = g["stage"];
    const bool cci = !g["cci_min"].empty() || !g["cci_max"].empty();
    if (!stage.empty() && cci)
        return where + ": give a stage or a CCI range, not both";
    if (!stage.empty()) {
        std::vector<std::string> names;
        if (stage.isString())
            names = {stage.string(), stage.string()};
        else if (stage.isSeq() && stage.size() == 2 && stage[0].isString() && stage[1].isString())
            names = {stage[0].string(), stage[1].string()};
        else
            return where + ": stage must be a stage or a list of the first and last stage";
        const int from = stageIndex(names[0]), to = stageIndex(names[1]);
        if (from < 0 || to < 0)
            return where + ": stage must be green, breakers, turning, pink, light_red or red";
        out.kind = ColourRange::Kind::Stages;
        out.stageFrom = from;
        out.stageTo = to;
    }
    if (cci) {
        out.kind = ColourRange::Kind::Cci;
        std::string err;
        if (!g["cci_min"].empty() && !yaml::number(g, "cci_min", out.cciMin, where, err))
            return err;
        if (!g["cci_max"].empty() && !yaml::number(g, "cci_max", out.cciMax, where, err))
            return err;
    }
    return {};
}

Result<GradeTable> readGradeTable(cv::FileStorage& fs, const std::string& path) {
    std::string err;
    try {
        GradeTable t;
        const cv::FileNode root = fs.root();
        if (!yaml::text(root, "name", t.name, path, err))
            return Result<GradeTable>::failure(err);
        const cv::FileNode grades = root["grades"];
        if (!grades.isSeq() || grades.size() == 0)
            return Result<GradeTable>::failure(path + ": 'grades' must be a non-empty list");
        int i = 0;
        for (const cv::FileNode& g : grades) {
            const std::string where = path + ": grade " + std::to_string(++i);
            if (!g.isMap())
                return Result<GradeTable>::failure(where + ": must be a mapping");
            Grade grade;
            std::vector<double> rgb;
            if (const std::string bad = readColourRange(g, where, grade.colour); !bad.empty())
                return Result<GradeTable>::failure(bad);
            // A grade by colour may leave its size out: any size.
            const bool anySize = !grade.colour.any() && g["min_mm"].empty() && g["max_mm"].empty();
            if (anySize)
                grade.maxMm = -1;
            if (!yaml::text(g, "name", grade.name, where, err) ||
                (!anySize && (!yaml::number(g, "min_mm", grade.minMm, where, err) ||
                              !yaml::number(g, "max_mm", grade.maxMm, where, err))) ||
                !yaml::numbers(g["color"], 3, rgb, where + ": color", err))
                return Result<GradeTable>::failure(err);
            if (grade.maxMm == -1)
                grade.maxMm = std::numeric_limits<double>::infinity();
            for (double c : rgb)
                if (c < 0 || c > 255 || c != std::floor(c))
                    return Result<GradeTable>::failure(
                        where + ": color must be three integers 0-255 (R, G, B)");
            grade.color = {static_cast<std::uint8_t>(rgb[0]), static_cast<std::uint8_t>(rgb[1]),
                           static_cast<std::uint8_t>(rgb[2])};
            // Bins count from 1 in the file. Up to three grades may leave it out: grade i, bin i.
            if (!g["bin"].empty()) {
                int bin = 0;
                if (!yaml::integer(g, "bin", bin, where, err))
                    return Result<GradeTable>::failure(err);
                if (bin < 1 || bin > kBinCount)
                    return Result<GradeTable>::failure(where + ": bin must be 1 to " +
                                                       std::to_string(kBinCount) +
                                                       " (the cell's bins, small to large)");
                grade.bin = bin - 1;
            } else if (int(grades.size()) > kBinCount) {
                return Result<GradeTable>::failure(
                    where + ": missing key 'bin': a table of more than " +
                    std::to_string(kBinCount) + " grades must say which bin (1 to " +
                    std::to_string(kBinCount) + ") takes each grade");
            } else {
                grade.bin = i - 1;
            }
            t.grades.push_back(grade);
        }
        if (const std::string invalid = t.validate(); !invalid.empty())
            return Result<GradeTable>::failure(path + ": " + invalid);
        return Result<GradeTable>::success(t);
    } catch (const cv::Exception& e) {
        return Result<GradeTable>::failure(path + ": malformed file: " + e.err);
    } catch (const std::exception& e) { // OpenCV's nodes let std::length_error and others out
        return Result<GradeTable>::failure(path + ": malformed file: " + e.what());
    }
}

} // namespace

Result<GradeTable> loadGradeTable(const std::string& path) {
    cv::FileStorage fs;
    std::string err;
    if (!yaml::openForRead(path, fs, err))
        return Result<GradeTable>::failure(err);
    return readGradeTable(fs, path);
}

Result<GradeTable> gradeTableFromYaml(const std::string& text, const std::string& where) {
    cv::FileStorage fs;
    std::string err;
    if (!yaml::openText(text, where, true, fs, err))
        return Result<GradeTable>::failure(err);
    return readGradeTable(fs, where);
}

std::string gradeTableToYaml(const GradeTable& table) {
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "name" << table.name;
    fs << "grades"
       << "[";
    for (const Grade& g : table.grades) {
        fs << "{:"
           << "name" << g.name << "min_mm" << g.minMm << "max_mm"
           << (std::isinf(g.maxMm) ? -1.0 : g.maxMm) << "color"
           << "[:" << int(g.color.r) << int(g.color.g) << int(g.color.b) << "]"
           << "bin" << g.bin + 1;
        if (g.colour.kind == ColourRange::Kind::Stages)
            fs << "stage"
               << "[:" << kStageNames[g.colour.stageFrom] << kStageNames[g.colour.stageTo] << "]";
        if (g.colour.kind == ColourRange::Kind::Cci) {
            if (std::isfinite(g.colour.cciMin))
                fs << "cci_min" << g.colour.cciMin;
            if (std::isfinite(g.colour.cciMax))
                fs << "cci_max" << g.colour.cciMax;
        }
        fs << "}";
    }
    fs << "]";
    return fs.releaseAndGetString();
}

std::string saveGradeTable(const GradeTable& table, const std::string& path) {
    if (const std::string invalid = table.validate(); !invalid.empty())
        return "not saving an invalid grade table: " + invalid;
    return writeFileAtomically(path, gradeTableToYaml(table));
}

} // namespace sorter
