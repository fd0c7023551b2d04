// The table's colour and each pixel's perceptual distance from it: the feature the detector
// segments. Fruit of every ripeness (red, orange, yellow, green) differs from a table of concrete,
// granite, wood or cloth in colour far more than in brightness, and a shadow is the same table
// darker: so the distance is CIE76 Delta E in CIELAB with the lightness difference weighed down.
// The table may show up to three colours (concrete with soil, granite with the lamp's reflection,
// a photo's white frame); each pixel is measured against the nearest. The distance of every
// colour is a lookup in a table of the 6-bit colour cube, rebuilt only when the table's colours
// move: nothing is allocated per frame.
#pragma once

#include "core/vision/Colour.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace sorter {

// CIELAB of an 8-bit sRGB colour (exact, not quantised), and of its cell of the 6-bit colour cube
// (a lookup, within about 1 Delta E).
Lab bgrToLab(int b, int g, int r);
const Lab& bgrToLabQuantised(int b, int g, int r);

class TableColourModel {
  public:
    static constexpr int kBits = 6;          // per channel in the lookup
    static constexpr int kShift = 8 - kBits; // of an 8-bit level to its cell
    // The lookup's cell of an 8-bit colour.
    static constexpr std::size_t cellOf(int b, int g, int r) {
        return std::size_t((b >> kShift) << (2 * kBits) | (g >> kShift) << kBits | (r >> kShift));
    }
    static constexpr int kMaxColours = 3;           // of the table
    static constexpr double kFeatureScale = 3.0;    // feature units (8 bits) per Delta E
    static constexpr double kLightnessWeight = 0.3; // a shadow is darker table, not fruit
    // A second or third table colour counts when it covers at least this share of the samples.
    static constexpr double kMinShare = 0.2;
    // Samples further than this (Delta E) from the table colours found so far start another.
    static constexpr double kNewColourDeltaE = 10.0;

    TableColourModel();

    // The table's colours from pixels known to show the table (BGR, 8 bit), `count` of them
    // packed as b, g, r triples. Returns the number of colours found (0 without samples).
    int fit(const std::uint8_t* bgr, std::size_t count);
    // Sets the table's colours directly (a learned empty table).
    void setColours(const std::vector<Lab>& colours);

    int colourCount() const { return count_; }
    const std::array<Lab, kMaxColours>& colours() const { return colours_; }

    // The weighted distance to the nearest table colour, in Delta E (exact, slow) and as the
    // 8-bit feature (kFeatureScale per Delta E, saturated; the lookup).
    double distance(const Lab& c) const;
    // The same weighted distance between two colours, and as the 8-bit feature.
    static double distanceBetween(const Lab& p, const Lab& q);
    static std::uint8_t featureBetween(const Lab& p, const Lab& q) {
        const double d = distanceBetween(p, q) * kFeatureScale;
        return d >= 255.0 ? std::uint8_t(255) : std::uint8_t(d + 0.5);
    }
    std::uint8_t feature(int b, int g, int r) const { return lut_[cellOf(b, g, r)]; }

  private:
    void rebuild();

    std::array<Lab, kMaxColours> colours_{};
    int count_ = 0;
    std::array<Lab, kMaxColours> built_{}; // the colours lut_ was made for
    int builtCount_ = -1;
    std::vector<std::uint8_t> lut_;
    std::vector<float> scratchL_, scratchA_, scratchB_;
    std::vector<std::uint8_t> assigned_;
};

} // namespace sorter
