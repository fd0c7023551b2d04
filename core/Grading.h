// Size grading: the paper's sensor-area thresholds (eq. (19)) and a physical mode by equatorial
// diameter with a grade table.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sorter {

enum class GradingMode { Paper, Physical };
const char* toString(GradingMode mode); // "paper" / "physical"

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    bool operator==(const Rgb&) const = default;
};
// The overlay colours of the paper (Fig. 13): small red, medium green, large blue.
inline constexpr Rgb kSmallColor{255, 0, 0};
inline constexpr Rgb kMediumColor{0, 255, 0};
inline constexpr Rgb kLargeColor{0, 0, 255};
inline constexpr Rgb kUngradedColor{255, 255, 0};

enum class SizeClass { Small, Medium, Large };
const char* toString(SizeClass c); // "small" / "medium" / "large"
Rgb colorOf(SizeClass c);

// Paper mode: S = N dx dy in mm^2 on the sensor, eq. (19); S < G small, G <= S <= M medium, S > M
// large.
struct PaperThresholds {
    double gMm2 = 0.05;
    double mMm2 = 0.07;
    std::string validate() const; // empty when usable
};
double sensorAreaMm2(double pixelCount, double dxMm, double dyMm);
// The diameter of the sphere resting on the table on the optical axis whose silhouette covers
// `areaMm2` of the sensor, seen from `cameraHeightMm` through a lens of `focalMm`: what a paper
// threshold means in mm at that height. The silhouette's half-angle t has tan t = sqrt(S / pi) / f,
// and a sphere of radius R centred R above the table is seen under sin t = R / (H - R), so
// R = H sin t / (1 + sin t). NaN for a non-positive input.
double sphereDiameterForSensorAreaMm(double areaMm2, double focalMm, double cameraHeightMm);
// Empty for an area that is not a finite, non-negative number.
std::optional<SizeClass> gradeBySensorArea(double sensorAreaMm2, const PaperThresholds& thresholds);

// Physical mode: a table of grades by equatorial diameter, each holding minMm <= D < maxMm (max may
// be infinite). Only paper mode keeps the paper's closed medium interval G <= S <= M.
// The cell has three bins (small, medium and large in the paper); every grade names the one that
// takes it, so a table of more grades than bins says which grades share a bin.
inline constexpr int kBinCount = 3;

// The colour a grade takes: any, a run of the USDA tomato stages (0 green ... 5 red, see
// TomatoStage), or a range of the citrus colour index CCI = 1000 a* / (L* b*), min <= CCI < max.
struct ColourRange {
    enum class Kind { Any, Stages, Cci };
    Kind kind = Kind::Any;
    int stageFrom = 0, stageTo = 5;
    double cciMin = -std::numeric_limits<double>::infinity();
    double cciMax = std::numeric_limits<double>::infinity();

    bool any() const { return kind == Kind::Any; }
    // Whether a fruit of this stage and CCI is in the range (a fruit whose colour was not
    // measured is in no range but Any).
    bool holds(bool measured, int stage, double cci) const;
    // Whether some fruit would be in both.
    bool overlaps(const ColourRange& other) const;
    bool operator==(const ColourRange&) const = default;
};

struct Grade {
    Grade() = default;
    Grade(std::string name_, double minMm_, double maxMm_, Rgb color_ = {}, int bin_ = 0,
          ColourRange colour_ = {})
        : name(std::move(name_)), minMm(minMm_), maxMm(maxMm_), color(color_), bin(bin_),
          colour(colour_) {}

    std::string name;
    double minMm = 0;
    double maxMm = 0;
    Rgb color;
    int bin = 0;        // 0-based here; files and screens count bins from 1
    ColourRange colour; // by default any colour: a grade by size alone
};

struct GradeTable {
    std::string name;
    // By size alone: sorted by minMm, non-overlapping. With colour: no two grades hold the same
    // fruit (their sizes or their colours apart).
    std::vector<Grade> grades;

    // small / medium / large with the paper's colours and diameter thresholds that match the
    // paper's G and M on the optical axis at the default camera height (see
    // CameraModel::kDefaultHeightMm).
    static GradeTable threeClass(double smallBelowMm = 50.0, double largeAboveMm = 59.0);

    std::string validate() const; // empty when usable (also: every bin is one of the cell's)
    // Index of the grade that holds `diameterMm`, or -1 when it is outside every grade.
    int classify(double diameterMm) const;
    // The same for a fruit's size and colour (its USDA stage and CCI, when measured).
    int classify(double diameterMm, bool colourMeasured, int stage, double cci) const;
    // Whether a grade asks for a colour.
    bool byColour() const;
    // The bin (0-based) of grade `grade`; -1 for no such grade.
    int binOf(int grade) const;
    // The names of the grades that go to `bin`, smallest first.
    std::vector<std::string> gradesInBin(int bin) const;
};

} // namespace sorter
