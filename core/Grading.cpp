// Grading by sensor area (paper) and by diameter (physical).
#include "Grading.h"
#include "core/Text.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace sorter {

namespace {
constexpr const char* kWords = "Grading";
} // namespace

const char* toString(GradingMode mode) {
    return mode == GradingMode::Paper ? "paper" : "physical";
}

const char* toString(SizeClass c) {
    switch (c) {
    case SizeClass::Small:
        return "small";
    case SizeClass::Medium:
        return "medium";
    case SizeClass::Large:
        return "large";
    }
    return "unknown";
}

Rgb colorOf(SizeClass c) {
    switch (c) {
    case SizeClass::Small:
        return kSmallColor;
    case SizeClass::Medium:
        return kMediumColor;
    case SizeClass::Large:
        return kLargeColor;
    }
    return kUngradedColor;
}

std::string PaperThresholds::validate() const {
    if (!std::isfinite(gMm2) || !std::isfinite(mMm2) || gMm2 <= 0)
        return said(kWords, QT_TRANSLATE_NOOP(
                                "Grading", "thresholds G and M must be positive numbers (mm^2)"));
    if (gMm2 > mMm2)
        return said(kWords, QT_TRANSLATE_NOOP("Grading", "threshold G must not exceed M"));
    return {};
}

double sensorAreaMm2(double pixelCount, double dxMm, double dyMm) {
    return pixelCount * dxMm * dyMm; // eq. (19)
}

double sphereDiameterForSensorAreaMm(double areaMm2, double focalMm, double cameraHeightMm) {
    if (!(areaMm2 > 0 && focalMm > 0 && cameraHeightMm > 0))
        return std::numeric_limits<double>::quiet_NaN();
    const double tanT = std::sqrt(areaMm2 / std::numbers::pi) / focalMm;
    const double sinT = tanT / std::sqrt(1.0 + tanT * tanT);
    return 2.0 * cameraHeightMm * sinT / (1.0 + sinT);
}

std::optional<SizeClass> gradeBySensorArea(double s, const PaperThresholds& t) {
    if (!std::isfinite(s) || s < 0)
        return std::nullopt;
    if (s < t.gMm2)
        return SizeClass::Small;
    if (s <= t.mMm2)
        return SizeClass::Medium;
    return SizeClass::Large;
}

GradeTable GradeTable::threeClass(double smallBelowMm, double largeAboveMm) {
    GradeTable t;
    t.name = "three-class";
    const double inf = std::numeric_limits<double>::infinity();
    t.grades = {{"small", 0.0, smallBelowMm, kSmallColor, 0},
                {"medium", smallBelowMm, largeAboveMm, kMediumColor, 1},
                {"large", largeAboveMm, inf, kLargeColor, 2}};
    return t;
}

std::string GradeTable::validate() const {
    if (grades.empty())
        return said(kWords, QT_TRANSLATE_NOOP("Grading", "grade table has no grades"));
    for (std::size_t i = 0; i < grades.size(); ++i) {
        const Grade& g = grades[i];
        if (g.name.empty())
            return said(kWords, QT_TRANSLATE_NOOP("Grading", "grade %1 has no name"),
                        {std::to_string(i + 1)});
        if (std::isnan(g.minMm) || std::isnan(g.maxMm) || g.minMm < 0 || !(g.maxMm > g.minMm))
            return said(kWords,
                        QT_TRANSLATE_NOOP("Grading", "grade '%1': need 0 <= min_mm < max_mm"),
                        {g.name});
        if (g.bin < 0 || g.bin >= kBinCount)
            return said(kWords,
                        QT_TRANSLATE_NOOP("Grading",
                                          "grade '%1': its bin must be 1 to %2 (the cell's bins)"),
                        {g.name, std::to_string(kBinCount)});
        if (g.colour.kind == ColourRange::Kind::Stages &&
            !(0 <= g.colour.stageFrom && g.colour.stageFrom <= g.colour.stageTo &&
              g.colour.stageTo <= 5))
            return said(kWords,
                        QT_TRANSLATE_NOOP("Grading", "grade '%1': its stages must run from green "
                                                     "to red (green, breakers, turning, pink, "
                                                     "light_red, red)"),
                        {g.name});
        if (g.colour.kind == ColourRange::Kind::Cci &&
            (std::isnan(g.colour.cciMin) || std::isnan(g.colour.cciMax) ||
             !(g.colour.cciMax > g.colour.cciMin) ||
             (std::isinf(g.colour.cciMin) && std::isinf(g.colour.cciMax))))
            return said(kWords,
                        QT_TRANSLATE_NOOP("Grading", "grade '%1': need cci_min < cci_max, one of "
                                                     "them given"),
                        {g.name});
        if (byColour()) {
            for (std::size_t j = 0; j < i; ++j) {
                const Grade& o = grades[j];
                if (g.minMm < o.maxMm && o.minMm < g.maxMm && g.colour.overlaps(o.colour))
                    return said(kWords,
                                QT_TRANSLATE_NOOP("Grading",
                                                  "grade '%1' overlaps grade '%2' (a fruit "
                                                  "may be of one grade only: part them by size "
                                                  "or by colour)"),
                                {g.name, o.name});
            }
            continue;
        }
        if (i > 0 && g.minMm < grades[i - 1].maxMm)
            return said(kWords,
                        QT_TRANSLATE_NOOP(
                            "Grading", "grade '%1' overlaps grade '%2' (grades must be sorted by "
                                       "size and must not overlap)"),
                        {g.name, grades[i - 1].name});
    }
    return {};
}

int GradeTable::binOf(int grade) const {
    return grade >= 0 && grade < int(grades.size()) ? grades[std::size_t(grade)].bin : -1;
}

std::vector<std::string> GradeTable::gradesInBin(int bin) const {
    std::vector<std::string> names;
    for (const Grade& g : grades)
        if (g.bin == bin)
            names.push_back(g.name);
    return names;
}

bool ColourRange::holds(bool measured, int stage, double cci) const {
    switch (kind) {
    case Kind::Any:
        return true;
    case Kind::Stages:
        return measured && stage >= stageFrom && stage <= stageTo;
    case Kind::Cci:
        return measured && std::isfinite(cci) && cci >= cciMin && cci < cciMax;
    }
    return false;
}

bool ColourRange::overlaps(const ColourRange& o) const {
    if (kind == Kind::Any || o.kind == Kind::Any || kind != o.kind)
        return true; // some fruit is of both (a stage and a CCI go together)
    if (kind == Kind::Stages)
        return stageFrom <= o.stageTo && o.stageFrom <= stageTo;
    return cciMin < o.cciMax && o.cciMin < cciMax;
}

bool GradeTable::byColour() const {
    for (const Grade& g : grades)
        if (!g.colour.any())
            return true;
    return false;
}

int GradeTable::classify(double d, bool colourMeasured, int stage, double cci) const {
    if (!std::isfinite(d))
        return -1;
    for (std::size_t i = 0; i < grades.size(); ++i)
        if (d >= grades[i].minMm && d < grades[i].maxMm &&
            grades[i].colour.holds(colourMeasured, stage, cci))
            return static_cast<int>(i);
    return -1;
}

int GradeTable::classify(double d) const {
    if (!std::isfinite(d))
        return -1;
    for (std::size_t i = 0; i < grades.size(); ++i)
        if (d >= grades[i].minMm && d < grades[i].maxMm)
            return static_cast<int>(i);
    return -1;
}

} // namespace sorter
