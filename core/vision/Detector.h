// The detection pipeline: the paper's chain (equalisation, median filter, segmentation, contours,
// centroid and pixel count), made to run fast on 12 MP frames and to split touching fruit, with
// every fruit located on the table and graded.
#pragma once

#include "core/CameraModel.h"
#include "core/FruitGeometry.h"
#include "core/Grader.h"
#include "core/Grading.h"
#include "core/vision/Colour.h"
#include "core/vision/Regions.h"
#include "core/vision/TableColourModel.h"
#include "core/vision/WorkerPool.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sorter {

enum class Equalization { None, Global, Clahe };

// A colour a fruit can have: a range of CIELAB hue (deg, 0 red, 90 yellow, 180 green; the range
// may wrap through 0) at a least chroma.
struct FruitColour {
    std::string name;
    double hueFromDeg = 0, hueToDeg = 360;
    double minChroma = 0;
    bool contains(double hueDeg, double chroma) const;
    bool operator==(const FruitColour&) const = default;
};
// Tomatoes and oranges of every ripeness: red to orange, yellow, and green, each saturated.
std::vector<FruitColour> defaultFruitColours();

struct Detection;

// How likely a detection is a whole fruit of the profile: logistic in its shape, colour and
// flags, fitted to people's labels of real photos (sorter-cli eval-real --fit-confidence), so
// that of detections with confidence 0.9 about 9 in 10 are fruit.
struct ConfidenceModel {
    static constexpr int kFeatures = 7;
    // 1, aspect - 1, 1 - solidity, ellipse residual, 1 - fruit colour share, partial, too small
    // or too large.
    static std::array<double, kFeatures> features(const Detection& d);
    std::array<double, kFeatures> weights{};
    double operator()(const Detection& d) const;
    // Fitted on ../shared/real/tomatoes (198 photos): see kFittedWeights in Detector.cpp.
    static ConfidenceModel fitted();
};

struct DetectorConfig {
    // The paper's steps, each switchable. Equalisation works on the colour feature the segmentation
    // thresholds; the median filter's aperture is in pixels of the working image (0 = off).
    Equalization equalization = Equalization::None;
    int medianAperture = 3;
    // Segmentation runs on a copy reduced to about this width; areas and outlines are measured at
    // full resolution on each blob's region.
    int workingWidth = 1000;
    // Fruit against the table: the colour distance from the table's colours (Delta E in CIELAB,
    // lightness weighed down; see TableColourModel), the table's colours read off the border of
    // the frame. Below this floor nothing is fruit, whatever Otsu's threshold says (an empty table
    // has no second class).
    double minColourDistance = 12.0;
    bool separateTouching = true;
    double minSolidity = 0.95;    // below this a blob is taken for touching fruit
    double minEllipticity = 0.97; // or when its pixel count falls this short of its moment ellipse
    // What a fruit's outline can be: not elongated beyond this (major over minor axis of its
    // moment ellipse; the real plum tomatoes reach 1.67, a leaf 1.9 or more, a banana 3), and
    // about convex (pixel count over its hull, the lower of that and the ellipticity above for a
    // whole blob).
    double maxAspect = 1.85;
    double minRoundSolidity = 0.88;
    double maxEllipseResidual = 0.15; // real tomatoes reach 0.12, a banana 0.3, soil 0.5
    // A split of touching fruit holds only where each part is about the disc inscribed in it
    // (touching spheres image as nearly whole discs): a part's area at most this multiple of
    // pi r^2. A piece of a banana is far longer than wide, and the banana stays whole.
    double maxPartDiscRatio = 1.4;
    // The colours the profile's fruit can have; a detection with less than `minFruitColourShare`
    // of its pixels in them is not fruit (soil, a hand, a sticker). Empty: any colour.
    std::vector<FruitColour> colours = defaultFruitColours();
    double minFruitColourShare = 0.5;
    // Below this confidence an otherwise clean detection is flagged low_confidence (not picked).
    ConfidenceModel confidence = ConfidenceModel::fitted();
    double minConfidence = 0.5;
    double minDiameterMm = 25, maxDiameterMm = 130;
    // The same limits when the camera has no scale (pixels only), as fractions of the frame's
    // shorter side.
    double minDiameterFraction = 0.03, maxDiameterFraction = 0.95;
    int borderMarginPx = 1; // a blob this close to the frame's edge is cut by it (partial)

    // A fruit's colour in calibrated units: its classes, the table's calibrated colour for the
    // white balance.
    ColourConfig colour;

    // How a measured fruit is graded: its own value, applied by a Grader after measurement.
    GradingConfig grading;
    // The fruit's shape: centre height over equatorial radius (the flattening of an oblate
    // spheroid), and how much it varies between fruit (standard deviation; 0 = all alike). With a
    // spread, each fruit's own flattening is measured from its outline, weighed against this.
    FlatteningPrior shape;

    std::string validate() const;
};

enum DetectionFlag : std::uint32_t {
    kFlagNone = 0,
    kFlagPartial = 1u << 0,  // cut by the image border: area and position unreliable
    kFlagTooSmall = 1u << 1, // smaller than minDiameterMm
    kFlagTooLarge = 1u << 2, // larger than maxDiameterMm
    kFlagMerged = 1u << 3,   // not a single fruit's outline and could not be split
    kFlagNotRound = 1u << 4, // elongated or irregular: not a fruit's outline (banana, leaf, stem)
    kFlagNotFruit = 1u << 5, // of a colour the profile's fruit cannot have (soil, hand, sticker)
    kFlagLowConfidence = 1u << 6, // clean, but less likely a fruit than the profile asks
};
std::vector<std::string> flagNames(std::uint32_t flags); // "partial", "too_small", ...

struct Detection {
    Eigen::Vector2d centroidPx = Eigen::Vector2d::Zero();
    double pixels = 0;                                 // N
    double sensorAreaMm2 = 0;                          // S = N dx dy, eq. (19)
    Eigen::Vector3d tableMm = Eigen::Vector3d::Zero(); // the fruit's centre, height-corrected
    double diameterMm = 0;
    double flattening = 1;      // centre height over equatorial radius, assumed or measured
    double flatteningSigma = 0; // its standard deviation when measured from the outline
    int grade = -1; // paper mode: 0 small, 1 medium, 2 large; physical: index into the grade table
    Rgb color = kUngradedColor;
    std::uint32_t flags = kFlagNone;
    double diameterPx = 0; // equivalent diameter of the outline, 2 sqrt(N / pi)
    // The outline's shape: major over minor axis of its moment ellipse, and the pixel count over
    // the area of its convex hull.
    double aspect = 1, solidity = 1;
    // How far the outline strays from its moment ellipse: the RMS of (elliptic radius - 1) over
    // the outline, 0 for an exact ellipse (a leaf's tips, a sticker's corners stray).
    double ellipseResidual = 0;
    // Its colour: CIELAB hue (deg, 0 = red, 90 = yellow, 180 = green) and chroma of its pixels'
    // mean colour, and the share of its pixels whose colour a fruit of the profile can have.
    double hueDeg = 0, chroma = 0, fruitColourShare = 1;
    // Its skin's colour after white balance from the table: L*a*b*, hue, chroma, CCI, the share of
    // each colour class and the tomato's USDA stage.
    ColourMeasurement colour;
    double confidence = 0;          // probability that it is a whole fruit (ConfidenceModel)
    bool located = false;           // false when the blob does not invert to a fruit on the table
    std::vector<cv::Point> outline; // full-resolution contour, for overlays

    bool usable() const { return located && flags == kFlagNone; }
};

struct DetectionTimings {
    double reduceMs = 0, featureMs = 0, equalizeMs = 0, medianMs = 0, segmentMs = 0, contoursMs = 0,
           measureMs = 0, totalMs = 0;
};

class Detector {
  public:
    Detector(const CameraModel& camera, const DetectorConfig& config);

    const DetectorConfig& config() const { return config_; }
    // Grading settings may change between frames (the operator's sliders); the camera too.
    void setConfig(const DetectorConfig& config) {
        config_ = config;
        grader_ = config.grading.grader();
    }
    void setCamera(const CameraModel& camera);
    const CameraModel& camera() const { return camera_; }

    // Finds, measures, locates and grades every fruit. Returns an empty string, or the reason the
    // frame cannot be processed (empty, not 3-channel colour, a size the camera cannot be scaled
    // to).
    std::string detect(const cv::Mat& bgr, std::vector<Detection>& out);
    const DetectionTimings& timings() const { return timings_; }
    // The table's colours found in the last frame.
    const TableColourModel& tableColours() const { return table_; }
    // The last frame's white balance from the table: its gains, the table's colour and how far it
    // has drifted from its calibrated colour.
    const WhiteBalance& whiteBalance() const { return whiteBalance_; }
    // The table's mean colour in a frame (linear sRGB), as the white balance reads it: what to
    // keep as the calibrated colour (ColourConfig::tableWhite). Empty for a frame that is not
    // 8-bit colour.
    std::optional<Eigen::Vector3d> measureTableWhite(const cv::Mat& bgr);
    // The empty table, learned from a frame with no fruit (a fixed camera): each pixel is then
    // measured against the same pixel of it, so the table's texture, soil and a lamp's steady
    // reflection are table. An empty image forgets it. Refused (with the reason, nothing
    // changed) unless 8-bit colour; frames of another size are measured against the table's
    // colours instead.
    std::string setBackground(const cv::Mat& emptyTableBgr);
    bool hasBackground() const { return !background_.empty(); }
    // Whether detect() uses the empty table (on by default when there is one): off, the table's
    // colours alone decide, as without one.
    void setUseBackground(bool use) { useBackground_ = use; }
    // Whether the last frame was measured against the learned empty table.
    bool usedBackground() const { return usedBackground_; }
    // The CPU time the detector's worker threads have spent so far (the calling thread's own
    // share is its thread's CPU time: threadCpuSeconds()).
    double workerCpuSeconds() const { return pool_ ? pool_->workersCpuSeconds() : 0.0; }

    // Re-applies the current grading to detections (no image work).
    void grade(Detection& d) const;
    std::string gradeName(const Detection& d) const;

  private:
    std::string prepareCamera(const cv::Size& size);
    // Scratch of one blob's measurement; one per blob so that blobs are measured in parallel.
    // Images are views into buffers that only grow (regions::viewOf).
    struct BlobWork {
        cv::Mat insideBuf, inside, gateBuf, maskBuf, filteredBuf, distBuf, partsBuf, partBuf,
            peaksBuf;
        cv::Mat gate, mask, filtered, dist, parts, part, peaks;
        std::vector<regions::Component> components;
        std::vector<cv::Point> hull, hullScratch, contour, partContour;
        regions::RunScratch runs;
        regions::DistanceScratch distScratch;
        std::vector<cv::Vec3f> circles, kept; // (x, y, radius) of distance-transform peaks
        std::vector<cv::Point2f> edges;
        std::vector<Eigen::Vector2d> edgesNormalized;
        double edgeSpacingPx = 1; // along the outline, between consecutive edge points
        std::vector<float> residual, sorted;
        ColourScratch colour;
        std::vector<uchar> medianScratch;
        // This frame's detections, `used` of them, each with the blob it came from.
        std::vector<Detection> found;
        std::vector<int> foundBlob;
        std::size_t used = 0;
        int blob = -1; // being measured
    };
    // The steps of a frame, in order: checks; the table's colours from the picture's border; the
    // colour feature (against the table, or the learned empty table) and its median; the
    // segmentation into mask_ (returns the full-resolution threshold of the raw feature); the
    // blobs, each measured at full resolution into `out`.
    std::string detectInto(const cv::Mat& bgr, std::vector<Detection>& out, std::size_t& used);
    std::string checkFrame(const cv::Mat& bgr) const;
    void fitTableColours(const cv::Mat& bgr, int factor);
    const cv::Mat& filterFeature();
    double segment(const cv::Mat& raw, std::chrono::steady_clock::time_point& t);
    // Which cells of the colour cube a fruit of the profile can have (on a change of colours).
    void updateFruitColourCells();
    void measureBlobs(const cv::Mat& bgr, double thresholdRaw, std::vector<Detection>& out,
                      std::size_t& used);
    // The next element of the caller's `out` to fill: an outline buffer of its own or a spare.
    Detection& outSlot(std::vector<Detection>& out, std::size_t& used);
    // Outline buffers for a table of fruit up to the largest allowed, in every thread's results
    // and for the caller's: from the first frame on, outlines do not allocate.
    void reserveOutlines();
    // Every buffer of `w` ready for a blob in a rectangle of `roi` (full resolution).
    static void prepareBlobWork(BlobWork& w, cv::Size roi, int factor);
    // Measures working contour `blob` of contours_ into w.found: the gate from the working
    // region, the blob's full-resolution mask through it, then its outline and shape, split into
    // touching fruit where the shape says so.
    void measureBlob(BlobWork& w, const cv::Mat& bgr, int blob, double thresholdRaw) const;
    // Into w.gate over the returned rectangle (working pixels): 2 inside the region, 1 in the
    // band around its boundary where the colour decides, 0 outside.
    cv::Rect buildGate(BlobWork& w, const regions::Component& region, const cv::Rect& roi) const;
    // Into w.mask (over `roi`, full resolution): the gate, with the colour deciding in the band.
    void fullResolutionMask(BlobWork& w, const cv::Mat& bgr, const cv::Rect& roi,
                            const cv::Rect& gateRect, double thresholdRaw) const;
    void measureMask(BlobWork& w, const cv::Mat& bgr, const cv::Rect& roi) const;
    // The inscribed circles of the mask's distance-transform peaks into w.kept; their number,
    // or -1 when the peaks never separate (one peak).
    int peakCircles(BlobWork& w) const;
    // Into w.parts: each fruit pixel to the circle of least power. False when a part is far
    // larger than its circle's disc (no set of touching fruit).
    bool assignParts(BlobWork& w, int n) const;
    void measureParts(BlobWork& w, const cv::Mat& bgr, const cv::Rect& roi, int n) const;
    // `shapeFlags`: what the blob's split already found (merged, not round).
    void measurePart(BlobWork& w, const cv::Mat& bgr, const cv::Mat& partMask,
                     const std::vector<cv::Point>& contour, const cv::Mat& blobMask,
                     const cv::Rect& roi, double solidity, std::uint32_t shapeFlags) const;
    // The steps of measurePart. The part's colour (hue, chroma, the share of fruit colours);
    // returns the unit direction from the table's colour to the fruit's, for the edges.
    std::array<float, 3> measureColour(Detection& d, const cv::Mat& bgr, const cv::Mat& partMask,
                                       const cv::Mat& blobMask, const cv::Rect& roi,
                                       double pixels) const;
    // The outline in frame pixels, cut by the picture's edge or not, the equivalent diameter.
    void placeOutline(Detection& d, const std::vector<cv::Point>& contour,
                      const cv::Rect& roi) const;
    // The fruit from its sub-pixel edges (an ellipse, then the spheroid), when they suffice.
    std::optional<FruitMeasurement> fitEdges(BlobWork& w, const cv::Mat& bgr,
                                             const std::vector<cv::Point>& contour,
                                             const cv::Mat& blobMask, const cv::Rect& roi,
                                             const Detection& d,
                                             const std::array<float, 3>& towards) const;
    // The fruit from the ellipse of equal moments of the mask (where the edges do not suffice).
    std::optional<FruitMeasurement> momentOutline(const cv::Moments& m, const Detection& d) const;
    // Where the fruit lies and its size, and the size flags.
    void applySize(Detection& d, std::optional<FruitMeasurement> fruit) const;
    // The skin's colour, on the fruit's disc less its rim and its top (the calyx or stem end).
    void measureSkin(BlobWork& w, Detection& d, const cv::Mat& bgr, const cv::Mat& partMask,
                     const cv::Rect& roi) const;
    // The frame white-balanced for the light's colour against the table's calibrated colour
    // (only with one, and when it is off by more than kBalanceTolerance): the frame itself, or
    // balanced_.
    const cv::Mat& balanceFrame(const cv::Mat& input, int factor);
    static constexpr double kBalanceTolerance = 0.015;
    static constexpr int kSkinSamples = 3000; // of a fruit's skin, for its colour
    // The table's mean linear colour from the border samples near its main colour.
    Eigen::Vector3d tableMeanLinear() const;
    int cardCells_ = 0; // working-resolution cells of the grey card, left out of the feature
    // The flag of a suspicious blob left whole: not round when its outline is no fruit's, else
    // merged (fruit that could not be told apart).
    // `onePeak`: its distance transform has a single peak, so no split was possible.
    std::uint32_t wholeBlobFlag(const cv::Moments& m, double solidity, double ellipticity,
                                bool onePeak = false) const;
    // Sub-pixel edge points of a part's outline where it borders the table, in ideal (undistorted)
    // pixel coordinates, into w.edges: steepest change of the colour along `towards` (unit, BGR:
    // from the table's colour to the fruit's). Returns how many were found.
    int edgePoints(BlobWork& w, const cv::Mat& bgr, const std::vector<cv::Point>& contour,
                   const cv::Mat& blobMask, const cv::Rect& roi, const Eigen::Vector2d& centroid,
                   const std::array<float, 3>& towards) const;

    CameraModel baseCamera_;
    CameraModel camera_; // scaled to the frames seen
    DetectorConfig config_;
    std::shared_ptr<const Grader> grader_; // config_.grading's (shared: the detector is copied)
    DetectionTimings timings_;
    // Scratch, reused from frame to frame.
    int factor_ = 1; // working-image reduction of the current frame
    cv::Mat feature_, featureEq_, filtered_, mask_;
    TableColourModel table_;
    cv::Mat background_; // the learned empty table (BGR, full resolution), or empty
    // 1 for the cells of the colour cube in config_.colours (all 1 when it is empty), and the
    // colours it was made for.
    std::vector<std::uint8_t> fruitColourCells_;
    bool useBackground_ = true;
    std::vector<FruitColour> fruitColourCellsFor_;
    bool usedBackground_ = false;
    std::vector<std::uint8_t> tableSamples_; // b, g, r of the frame's border ring
    WhiteBalance whiteBalance_;
    Eigen::Vector3d frameGains_ = Eigen::Vector3d::Ones(); // applied to balanced_
    cv::Mat balanced_;
    // The part of the frame that holds the picture (letterbox bars and flat margins cut off), in
    // working pixels and at full resolution: its edge is the frame's edge for the partial flag.
    cv::Rect valid_, validFull_;
    std::vector<regions::Component> components_; // of the working mask, holes filled
    regions::RunScratch runs_;
    std::vector<int> blobs_;                // indices into components_ of the blobs worth measuring
    std::vector<int> dispatch_;             // the same, largest first
    std::vector<std::array<int, 3>> merge_; // (region, thread, index in its results)
    std::vector<BlobWork> work_;            // one per thread of the pool
    std::vector<std::vector<cv::Point>> spareOutlines_; // of detections the caller no longer has
    cv::Ptr<cv::CLAHE> clahe_;
    std::vector<std::array<double, 256>> histChunks_;
    std::vector<std::vector<uchar>> medianScratch_;
    std::unique_ptr<WorkerPool> pool_; // made on the first frame
};

} // namespace sorter
