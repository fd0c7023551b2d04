// Fruit profiles (tomato, orange, ...) as OpenCV YAML files: the fruit, the grading mode, the
// paper's thresholds and the grade table (a file next to the profile). An operator switches
// profile when the line changes fruit.
#pragma once

#include "core/FruitGeometry.h"
#include "core/Grader.h"
#include "core/Grading.h"
#include "core/Result.h"
#include "core/vision/Detector.h"
#include "core/vision/SyntheticScene.h"

#include <array>
#include <string>
#include <vector>

namespace sorter {

struct Profile {
    std::string name;
    FruitKind fruit = FruitKind::Tomato;
    GradingConfig grading; // the mode, the paper's thresholds and the grade table
    // The fruit's shape (optional keys; a sphere when absent): centre height over equatorial
    // radius, and its spread from fruit to fruit.
    FlatteningPrior shape;
    // What the fruit can look like (optional keys; the defaults when absent): its colours
    // (`colours`: each `name`, `hue_from_deg`, `hue_to_deg`, `min_chroma`, CIELAB), its most
    // elongated outline (`max_aspect`) and the least confidence the loop picks (`min_confidence`).
    std::vector<FruitColour> colours = defaultFruitColours();
    double maxAspect = DetectorConfig{}.maxAspect;
    double minConfidence = DetectorConfig{}.minConfidence;
    std::string gradeTableFile; // as written in the profile (relative to its folder)
    // The colour classes' hue bounds (red | pink, pink | yellow, yellow | green, deg) as taught
    // by example (`colour_bounds_deg`, optional: the defaults when absent).
    std::array<double, kColourClasses - 1> colourBoundsDeg = ColourConfig{}.hueBoundsDeg;
};

Result<Profile> loadProfile(const std::string& path);
// Writes the profile and its grade table (`<stem>-grades.yaml` beside it), both atomically.
std::string saveProfile(const Profile& profile, const std::string& path);
// The profiles (*.yaml with a 'fruit' key) in these folders, by name; later folders win. A file
// that cannot be read as a profile is left out; with `skipped`, its reason is added there.
std::vector<std::pair<std::string, std::string>>
findProfiles(const std::vector<std::string>& folders,
             std::vector<std::string>* skipped = nullptr); // (name, path)

} // namespace sorter
