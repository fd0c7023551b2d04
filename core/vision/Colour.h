// Colour in calibrated units: sRGB to CIE L*a*b* (D65), white balance from the table, the colour
// classes of a fruit's skin and the USDA ripeness stages of tomatoes, and the citrus colour index.
// A fruit's colour is measured on its visible skin (the mask less its rim, highlights and the
// calyx or stem end) after the frame has been white-balanced so that the table shows the colour it
// had at calibration: a change of light then does not change a grade.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sorter {

struct Lab {
    float L = 0, a = 0, b = 0; // CIELAB, D65: L in [0, 100]
};

// The sRGB transfer function undone for an 8-bit level (a lookup), and exactly for [0, 1].
float srgbToLinear(int level8);
double srgbToLinear(double encoded);
double linearToSrgb(double linear);
// CIELAB (D65) of linear sRGB (1 = white), and back.
Lab linearRgbToLab(double r, double g, double b);
Eigen::Vector3d labToLinearRgb(const Lab& c);
double hueDegOf(const Lab& c); // in [0, 360): 0 red, 90 yellow, 180 green
double chromaOf(const Lab& c);
// The citrus colour index CCI = 1000 a* / (L* b*): negative green, about 0 yellow, positive
// orange (NaN where L* or b* is 0).
double citrusColourIndex(const Lab& c);

// The colour of the light of a black body at `kelvin` (1667 - 25000 K, the CIE 1931 Planckian
// locus by Kim et al.'s cubic fit), as gains of linear sRGB against D65 (which is 1, 1, 1), the
// largest gain 1: a camera white-balanced for daylight sees a lamp of 3000 K as orange.
Eigen::Vector3d blackbodyGainsLinear(double kelvin);

// The four colour classes of a fruit's skin by CIELAB hue, redest first, as the USDA's colour
// chart for tomatoes names them: red, pink (reddish-pink to orange-red), yellow (the tannish
// yellow of a break in colour) and green. Between red and green the bounds are hues; a hue of
// 200 - 300 deg (blue, purple) and a colour of less chroma than `minChroma` (grey, white, black)
// is of no class and not counted.
inline constexpr int kColourClasses = 4;
enum ColourClassIndex { kClassRed = 0, kClassPink = 1, kClassYellow = 2, kClassGreen = 3 };

// The USDA colour classification of fresh tomatoes by the share of the surface that shows a
// change of colour: green (none), breakers (a definite break, at most 10 %), turning (over 10 %,
// at most 30 %), pink (over 30 % pink or red, at most 60 %), light red (over 60 % reddish-pink or
// red, at most 90 % red), red (over 90 % red).
enum class TomatoStage { Green, Breakers, Turning, Pink, LightRed, Red };
inline constexpr int kTomatoStages = 6;
const char*
toString(TomatoStage stage); // "green", "breakers", "turning", "pink", "light_red", "red"
std::optional<TomatoStage> tomatoStageFromString(const std::string& text);

struct ColourConfig {
    std::array<std::string, kColourClasses> classNames{"red", "pink", "yellow", "green"};
    // Hue bounds (deg) between red | pink, pink | yellow and yellow | green; red also above 300.
    // Colorimetry of ripening tomatoes puts a red skin at about 40 deg, a pink one at about 60,
    // the yellow of a break at 85 - 95 and green at 115 - 125: each bound lies between two.
    std::array<double, kColourClasses - 1> hueBoundsDeg{47.0, 70.0, 104.0};
    double minChroma = 10.0;
    // The least share of changed colour that is a "definite break" (specks and sensor noise stay
    // below it); the standard's own shares above it.
    double breakShare = 0.03;
    // The table's mean colour at calibration, linear sRGB: the white balance brings each frame's
    // table back to it. Without it the table is taken for neutral grey.
    std::optional<Eigen::Vector3d> tableWhite;
    // The table's colour drifting further than this from calibration (Delta E) is reported.
    double driftWarnDeltaE = 5.0;
    // A neutral grey card lying on the table, where the camera sees it (full-frame pixels, the
    // rectangle inside its edges): while it shows clear, the skin's colour is balanced so that the
    // card is neutral (the table's calibrated colour still balances the frame for detection, and
    // its drift is still reported). The card is left out of detection.
    std::optional<cv::Rect> greyCardPx;

    std::string validate() const; // empty when usable
    // The class of a white-balanced colour, -1 for none.
    int classOf(const Lab& c) const;
    static ColourConfig forOranges(); // the same bands named red, orange, yellow, green
};

// Teaching the classes by example: fruit an operator labelled with a class, by their skin's hue.
struct ColourSample {
    double hueDeg = 0;
    int colourClass = 0; // ColourClassIndex
};
// The hue bounds the samples give: between two neighbouring classes, midway between the last
// sample of the redder and the first of the greener where they stand apart, else midway between
// their means. A bound whose classes lack samples stays as in `current`; bounds that would not
// rise from red to green leave all of `current` as it is. Hues of 300 deg and more count as red
// below 0.
std::array<double, kColourClasses - 1>
fitHueBounds(const std::vector<ColourSample>& samples,
             const std::array<double, kColourClasses - 1>& current);

// The standard's shares of a skin from the share of each class among the counted colours.
struct StageShares {
    double changed = 0; // not green: yellow, pink or red
    double pinkRed = 0; // pink or red
    double red = 0;
};
StageShares stageShares(const std::array<double, kColourClasses>& share);
TomatoStage tomatoStage(const StageShares& s, double breakShare);
// How far the shares lie from the nearest bound the stage is decided by (share points): under
// about 0.03 the stage is a matter of measurement noise.
double stageMargin(const StageShares& s, double breakShare);

// A grey card as a frame shows it: the mean linear sRGB of its rectangle's inner part (a tenth in
// from each side), clipped pixels (a channel at 0 or 255) left out. Not usable when the rectangle
// leaves the frame, half of it or more is clipped, or it is not of one colour (something lies on
// it): the colours of a 6 x 6 grid of cells spread by more than kMaxSpread in L*, a* or b*; and
// (whiteBalanceFor) when it shows the table's own colour (the card was moved off it).
struct GreyCardReading {
    static constexpr double kMaxSpread = 4.0;    // standard deviation of the cells' means
    static constexpr double kMinFromTable = 3.0; // Delta E from the table's colour
    bool usable = false;
    Eigen::Vector3d linear = Eigen::Vector3d::Zero(); // r, g, b
    Lab lab;                                          // of the mean, before any balance
    double spread = 0;  // the largest of L*, a*, b*'s standard deviations
    int samples = 0;    // pixels read
    std::string reason; // why it is not usable
};
GreyCardReading readGreyCard(const cv::Mat& bgr, const cv::Rect& cardPx);

// The frame's white balance: gains of linear sRGB that bring the table's colour back to its
// calibrated colour (or, without one, to a neutral grey of its own luminance); with a grey card
// in view, those that make the card neutral.
struct WhiteBalance {
    Eigen::Vector3d gains = Eigen::Vector3d::Ones();      // r, g, b: for the skin's colour
    Eigen::Vector3d tableGains = Eigen::Vector3d::Ones(); // the table's alone (the frame's)
    Lab table;                  // the table as this frame shows it (before the gains)
    double driftDeltaE = 0;     // from its calibrated colour (0 without one)
    bool fromReference = false; // the table against its calibrated colour
    bool fromCard = false;      // the gains from a grey card
    GreyCardReading card;       // when a card is set
    bool valid = false;         // a table (or a card) was seen
};
WhiteBalance whiteBalanceFor(const Eigen::Vector3d& tableLinear, const ColourConfig& config,
                             const GreyCardReading* card = nullptr);

// A fruit's colour, measured on its visible skin.
struct ColourMeasurement {
    bool measured = false;
    // The lit skin's colour after white balance: L* of the side facing the light, a* and b*
    // the mean of the samples brought to that lightness.
    Lab lab;
    double hueDeg = 0, chroma = 0;
    double cci = 0;                             // of the mean colour
    std::array<double, kColourClasses> share{}; // of the counted skin, per class
    TomatoStage stage = TomatoStage::Green;
    int samples = 0; // skin pixels counted
};

// Where to look: the fruit's image disc and the place of its calyx or stem end (the fruit's top
// as the camera sees it), to be left out.
struct SkinRegion {
    Eigen::Vector2d centrePx = Eigen::Vector2d::Zero();
    double radiusPx = 0; // of the disc of the fruit's area
    Eigen::Vector2d stemPx = Eigen::Vector2d::Zero();
    double stemRadiusPx = 0;     // green within it is the calyx (0: no stem end to leave out)
    double stemCoreRadiusPx = 0; // all within it is stem or its scar
    // The share of the disc's radius kept: the last pixel or so shows table through the blur.
    static constexpr double kRimKept = 0.95;
    // Of the disc's radius about the top: a tomato's calyx reaches about 25 deg from the stem,
    // 0.43 of the radius; its stem and scar a quarter.
    static constexpr double kStemFraction = 0.46;
    static constexpr double kStemCoreFraction = 0.25;
};

// Scratch of one measurement (kept to avoid allocating per fruit).
struct ColourScratch {
    std::vector<Lab> lab;
    std::vector<float> lightness, chroma;
};

// Measures the skin of the fruit whose pixels are `mask` (8-bit, the size of `roi`) in `bgr`,
// within `region` (full-frame pixels), about `targetSamples` pixels of it.
ColourMeasurement measureSkinColour(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& roi,
                                    const SkinRegion& region, const WhiteBalance& balance,
                                    const ColourConfig& config, ColourScratch& scratch,
                                    int targetSamples = 3000);

} // namespace sorter
