// Detection: segment on a reduced copy by colour, then measure each blob at full resolution on its
// own region. Touching fruit are split along the radical axis of their inscribed circles (a power
// diagram of the distance transform's peaks), which is where two touching spheres' images meet.
#include "Detector.h"
#include "core/Text.h"

#include "core/FruitGeometry.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <thread>

namespace sorter {

namespace {
constexpr const char* kWords = "Detector";
} // namespace
namespace {

// Along the outline, the stretch of image one edge point is read from: three parallel rays a pixel
// apart, each interpolated bilinearly. Edge points closer than this share their errors.
constexpr double kEdgeFootprintPx = 3.0;
// What the rim correction leaves of an edge's shift: first order in the darkening slope, it
// leaves about a tenth of a pixel (the mean diameter comes out 0.25 mm, 0.14 px of radius, short
// at 1000 x 750), and that part differs around a fruit lit from one side.
constexpr double kEdgeSystematicPx = 0.1;

// Detections kept room for from the first frame on (the caller's and each thread's).
constexpr std::size_t kTypicalFruit = 32;
// Threads of the detector's pool at most.
constexpr int kMaxThreads = 16;

// A row or column of the frame's edge whose every channel spans at most this many levels is a
// letterbox bar or a flat margin (a camera's noise alone spreads a table's row wider than this).
constexpr int kFlatRange = 6;
// Bars are cut off only up to this share of the frame on each side, and only where the picture
// begins after them: a flat table filling the frame is the table, not a bar.
constexpr double kMaxBarShare = 0.4;

// Table colour samples from the border ring, at most about this many.
constexpr std::size_t kTableSamples = 2000;

// Row chunks per pool thread: enough that a thread held up elsewhere does not hold up the rest.
int rowChunks(const WorkerPool& pool) {
    return 4 * pool.threads();
}

// Rows [0, rows) in rowChunks(pool) about equal parts, run in parallel as body(chunk, begin, end).
template <class Body> void forRowChunks(WorkerPool& pool, int rows, Body&& body) {
    const int chunks = rowChunks(pool);
    auto run = [&](int chunk) {
        body(chunk, int(std::int64_t(rows) * chunk / chunks),
             int(std::int64_t(rows) * (chunk + 1) / chunks));
    };
    pool.run(chunks, run);
}

// The histogram of an 8-bit image, by row chunks in parallel (one partial histogram per chunk,
// kept in `partial`), summed into its first.
std::array<double, 256>& histogram(WorkerPool& pool, const cv::Mat& image,
                                   std::vector<std::array<double, 256>>& partial) {
    const int chunks = rowChunks(pool);
    if (int(partial.size()) < chunks)
        partial.resize(std::size_t(chunks));
    forRowChunks(pool, image.rows, [&](int chunk, int begin, int end) {
        // Four interleaved integer histograms: consecutive equal values do not wait on each other.
        std::array<std::array<std::uint32_t, 256>, 4> counts{};
        for (int y = begin; y < end; ++y) {
            const uchar* p = image.ptr<uchar>(y);
            int x = 0;
            for (; x + 4 <= image.cols; x += 4) {
                ++counts[0][p[x]];
                ++counts[1][p[x + 1]];
                ++counts[2][p[x + 2]];
                ++counts[3][p[x + 3]];
            }
            for (; x < image.cols; ++x)
                ++counts[0][p[x]];
        }
        std::array<double, 256>& h = partial[std::size_t(chunk)];
        for (int v = 0; v < 256; ++v)
            h[v] = double(counts[0][v]) + counts[1][v] + counts[2][v] + counts[3][v];
    });
    for (int c = 1; c < chunks; ++c)
        for (int v = 0; v < 256; ++v)
            partial[0][v] += partial[std::size_t(c)][v];
    return partial[0];
}

// Clears from `mask` every region of `runs` (findComponents' scratch) but the one labelled
// `label`.
void keepOnly(cv::Mat& mask, const regions::RunScratch& runs, int label) {
    for (std::size_t r = 0; r < runs.runs.size(); ++r)
        if (runs.flag[r] != label) {
            const regions::Run& run = runs.runs[r];
            std::fill(mask.ptr<uchar>(run.y) + run.x0, mask.ptr<uchar>(run.y) + run.x1, uchar(0));
        }
}

// A feature of every factor-th pixel of every factor-th row, inside `valid` (working pixels);
// 0 outside it. `feature(pixel, fullRow, offset)` gets the pixel's BGR bytes, its full-resolution
// row and its byte offset in that row.
template <class PixelFeature>
void sampledFeature(WorkerPool& pool, const cv::Mat& bgr, int factor, const cv::Rect& valid,
                    cv::Mat& out, const PixelFeature& feature) {
    out.create(bgr.rows / factor, bgr.cols / factor, CV_8U);
    const int step = 3 * factor;
    forRowChunks(pool, out.rows, [&](int, int begin, int end) {
        for (int y = begin; y < end; ++y) {
            auto* o = out.ptr<uchar>(y);
            if (y < valid.y || y >= valid.y + valid.height) {
                std::fill_n(o, out.cols, uchar(0));
                continue;
            }
            std::fill_n(o, valid.x, uchar(0));
            std::fill(o + valid.x + valid.width, o + out.cols, uchar(0));
            const uchar* row = bgr.ptr<uchar>(y * factor);
            std::size_t at = std::size_t(valid.x) * std::size_t(step);
            for (int x = valid.x; x < valid.x + valid.width; ++x, at += std::size_t(step))
                o[x] = feature(row + at, y * factor, at);
        }
    });
}

// The colour feature against the learned empty table, pixel by pixel.
void backgroundFeature(WorkerPool& pool, const cv::Mat& bgr, const cv::Mat& background, int factor,
                       const cv::Rect& valid, cv::Mat& out) {
    sampledFeature(
        pool, bgr, factor, valid, out, [&](const uchar* in, int fullRow, std::size_t at) {
            const uchar* bg = background.ptr<uchar>(fullRow) + at;
            return TableColourModel::featureBetween(bgrToLabQuantised(in[0], in[1], in[2]),
                                                    bgrToLabQuantised(bg[0], bg[1], bg[2]));
        });
}

// The colour feature against the table's colours: one lookup per pixel.
void colourFeature(WorkerPool& pool, const cv::Mat& bgr, int factor, const TableColourModel& table,
                   const cv::Rect& valid, cv::Mat& out) {
    sampledFeature(pool, bgr, factor, valid, out, [&](const uchar* in, int, std::size_t) {
        return table.feature(in[0], in[1], in[2]);
    });
}

// Whether working row `y` (columns [x0, x1)) or column of the sampled frame is flat.
bool flatLine(const cv::Mat& bgr, int factor, bool row, int at, int from, int to) {
    int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
    for (int k = from; k < to; ++k) {
        const cv::Vec3b& p = row ? bgr.at<cv::Vec3b>(at * factor, k * factor)
                                 : bgr.at<cv::Vec3b>(k * factor, at * factor);
        for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], int(p[c]));
            hi[c] = std::max(hi[c], int(p[c]));
        }
    }
    return hi[0] - lo[0] <= kFlatRange && hi[1] - lo[1] <= kFlatRange &&
           hi[2] - lo[2] <= kFlatRange;
}

// The picture within the frame, in working pixels: flat rows and columns at the edges (letterbox
// bars, a flat margin) cut off where the picture begins within kMaxBarShare of each side.
cv::Rect pictureArea(const cv::Mat& bgr, int factor) {
    const int w = bgr.cols / factor, h = bgr.rows / factor;
    int x0 = 0, x1 = w, y0 = 0, y1 = h;
    const int maxRows = int(kMaxBarShare * h), maxCols = int(kMaxBarShare * w);
    // How many lines from this side are flat; the bar is kept only if the picture follows.
    auto bar = [&](bool row, bool fromStart, int limit, int from, int to) {
        int n = 0;
        while (n <= limit) {
            const int at =
                row ? (fromStart ? y0 + n : y1 - 1 - n) : (fromStart ? x0 + n : x1 - 1 - n);
            if (!flatLine(bgr, factor, row, at, from, to))
                return n;
            ++n;
        }
        return 0; // flat beyond the limit: no bar, a flat table
    };
    y0 += bar(true, true, maxRows, x0, x1);
    y1 -= bar(true, false, maxRows, x0, x1);
    x0 += bar(false, true, maxCols, y0, y1);
    x1 -= bar(false, false, maxCols, y0, y1);
    return {x0, y0, x1 - x0, y1 - y0};
}

// The ellipse of a region's second moments: the variances along its axes (l1 >= l2 > 0), the
// major axis's angle, and their ratio's square root, the aspect.
struct MomentEllipse {
    double l1 = 1, l2 = 1, angle = 0;
    double aspect() const { return std::sqrt(l1 / l2); }
};
MomentEllipse momentEllipse(const cv::Moments& m) {
    const double cxx = m.mu20 / m.m00, cyy = m.mu02 / m.m00, cxy = m.mu11 / m.m00;
    const double mean = 0.5 * (cxx + cyy),
                 diff = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    return {mean + diff, std::max(mean - diff, 1e-12), 0.5 * std::atan2(2 * cxy, cxx - cyy)};
}

// The next element of `v` to fill, reset but keeping its outline buffer; appended when needed.
Detection& nextSlot(std::vector<Detection>& v, std::size_t& used) {
    if (used == v.size()) {
        // Several at once, each with room for the largest outline so far and a quarter more.
        std::size_t room = 64;
        for (const Detection& d : v)
            room = std::max(room, d.outline.capacity());
        v.resize(v.size() + 4);
        for (std::size_t i = used; i < v.size(); ++i)
            v[i].outline.reserve(room + room / 4);
    }
    Detection& d = v[used++];
    std::vector<cv::Point> outline = std::move(d.outline);
    d = Detection{};
    outline.clear();
    d.outline = std::move(outline);
    return d;
}

double msSince(std::chrono::steady_clock::time_point& t) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return ms;
}

} // namespace

std::string DetectorConfig::validate() const {
    if (std::string c = colour.validate(); !c.empty())
        return c;
    if (medianAperture != 0 &&
        (medianAperture < 3 || medianAperture % 2 == 0 || medianAperture > 15))
        return said(kWords, QT_TRANSLATE_NOOP(
                                "Detector",
                                "median aperture must be 0 (off) or an odd number from 3 to 15"));
    if (workingWidth < 160)
        return said(kWords, QT_TRANSLATE_NOOP("Detector", "working width must be at least 160 px"));
    if (!(minSolidity > 0 && minSolidity <= 1) || !(minEllipticity > 0 && minEllipticity <= 1) ||
        !(minRoundSolidity > 0 && minRoundSolidity <= 1))
        return said(
            kWords,
            QT_TRANSLATE_NOOP(
                "Detector", "minimum solidity, ellipticity and round solidity must be in (0, 1]"));
    if (!(minFruitColourShare >= 0 && minFruitColourShare <= 1))
        return said(kWords, QT_TRANSLATE_NOOP(
                                "Detector", "the least share of fruit colours must be in [0, 1]"));
    for (const FruitColour& c : colours)
        if (!(c.minChroma >= 0) || !std::isfinite(c.hueFromDeg) || !std::isfinite(c.hueToDeg) ||
            c.hueFromDeg < 0 || c.hueFromDeg > 360 || c.hueToDeg < 0 || c.hueToDeg > 360)
            return said(kWords,
                        QT_TRANSLATE_NOOP("Detector",
                                          "fruit colour '%1': hues must be in [0, 360] deg and the "
                                          "chroma at least 0"),
                        {c.name});
    if (!(minConfidence >= 0 && minConfidence < 1))
        return said(kWords,
                    QT_TRANSLATE_NOOP("Detector", "the least confidence must be in [0, 1)"));
    if (!(maxEllipseResidual > 0))
        return said(kWords,
                    QT_TRANSLATE_NOOP("Detector", "the largest ellipse residual must be positive"));
    if (!(maxAspect >= 1) || !(maxPartDiscRatio >= 1))
        return said(
            kWords,
            QT_TRANSLATE_NOOP(
                "Detector", "the largest aspect ratio and part-to-disc ratio must be at least 1"));
    if (!(minColourDistance > 0 && minColourDistance <= 80))
        return said(
            kWords,
            QT_TRANSLATE_NOOP("Detector", "minimum colour distance must be in (0, 80] (Delta E)"));
    if (!(minDiameterFraction >= 0 && maxDiameterFraction > minDiameterFraction &&
          maxDiameterFraction <= 2))
        return said(kWords, QT_TRANSLATE_NOOP(
                                "Detector", "diameter fractions must satisfy 0 <= min < max <= 2"));
    if (!(minDiameterMm >= 0 && maxDiameterMm > minDiameterMm))
        return said(kWords,
                    QT_TRANSLATE_NOOP("Detector", "diameter limits must satisfy 0 <= min < max"));
    if (const std::string s = shape.validate(); !s.empty())
        return s;
    return grading.validate();
}

namespace {

// Fitted by sorter-cli eval-real ../shared/real/tomatoes --fit-confidence (logistic regression,
// ridge 1, on every detection of the 198 photos, a fruit where it matches a label).
constexpr std::array<double, ConfidenceModel::kFeatures> kFittedWeights{
    3.336754, -2.522151, -1.917550, -1.726485, -2.376531, -2.362555, -4.885991};

} // namespace

std::array<double, ConfidenceModel::kFeatures> ConfidenceModel::features(const Detection& d) {
    return {1.0,
            d.aspect - 1.0,
            1.0 - d.solidity,
            d.ellipseResidual,
            1.0 - d.fruitColourShare,
            (d.flags & kFlagPartial) ? 1.0 : 0.0,
            (d.flags & (kFlagTooSmall | kFlagTooLarge)) ? 1.0 : 0.0};
}

double ConfidenceModel::operator()(const Detection& d) const {
    const auto x = features(d);
    double z = 0;
    for (int i = 0; i < kFeatures; ++i)
        z += weights[std::size_t(i)] * x[std::size_t(i)];
    return 1.0 / (1.0 + std::exp(-z));
}

ConfidenceModel ConfidenceModel::fitted() {
    ConfidenceModel m;
    m.weights = kFittedWeights;
    return m;
}

bool FruitColour::contains(double hueDeg, double chroma) const {
    if (chroma < minChroma)
        return false;
    const double h =
        hueDeg >= 0 && hueDeg < 360 ? hueDeg : std::fmod(std::fmod(hueDeg, 360.0) + 360.0, 360.0);
    return hueFromDeg <= hueToDeg ? h >= hueFromDeg && h <= hueToDeg
                                  : h >= hueFromDeg || h <= hueToDeg;
}

std::vector<FruitColour> defaultFruitColours() {
    return {{"red to orange", 345, 75, 28}, {"yellow", 75, 105, 28}, {"green", 105, 150, 20}};
}

std::vector<std::string> flagNames(std::uint32_t flags) {
    std::vector<std::string> names;
    if (flags & kFlagPartial)
        names.emplace_back("partial");
    if (flags & kFlagTooSmall)
        names.emplace_back("too_small");
    if (flags & kFlagTooLarge)
        names.emplace_back("too_large");
    if (flags & kFlagMerged)
        names.emplace_back("merged");
    if (flags & kFlagNotRound)
        names.emplace_back("not_round");
    if (flags & kFlagNotFruit)
        names.emplace_back("not_fruit");
    if (flags & kFlagLowConfidence)
        names.emplace_back("low_confidence");
    return names;
}

Detector::Detector(const CameraModel& camera, const DetectorConfig& config)
    : baseCamera_(camera), camera_(camera), config_(config), grader_(config.grading.grader()) {}

std::string Detector::setBackground(const cv::Mat& emptyTableBgr) {
    if (emptyTableBgr.empty()) {
        background_.release();
        return {};
    }
    if (emptyTableBgr.type() != CV_8UC3)
        return said(kWords, QT_TRANSLATE_NOOP(
                                "Detector", "the empty table must be an 8-bit colour (BGR) image"));
    emptyTableBgr.copyTo(background_);
    return {};
}

void Detector::setCamera(const CameraModel& camera) {
    baseCamera_ = camera;
    camera_ = camera;
}

std::string Detector::prepareCamera(const cv::Size& size) {
    if (size.width == camera_.imageWidth && size.height == camera_.imageHeight)
        return {};
    if (baseCamera_.generic) {
        // Nothing to disagree with: the generic model is built for whatever frame comes.
        camera_ = baseCamera_.scaledTo(size.width, size.height);
        return {};
    }
    // Same sensor, other resolution (binning or scaling): the aspect ratio must agree.
    const double aspectFrame = double(size.width) / size.height;
    const double aspectCamera = double(baseCamera_.imageWidth) / baseCamera_.imageHeight;
    if (std::abs(aspectFrame / aspectCamera - 1.0) > 0.005)
        return said(
            kWords,
            QT_TRANSLATE_NOOP("Detector",
                              "the frame is %1 x %2 but the camera model is %3 x %4 (another "
                              "aspect ratio): use the calibration of this camera mode"),
            {std::to_string(size.width), std::to_string(size.height),
             std::to_string(baseCamera_.imageWidth), std::to_string(baseCamera_.imageHeight)});
    camera_ = baseCamera_.scaledTo(size.width, size.height);
    return {};
}

std::string Detector::detect(const cv::Mat& bgr, std::vector<Detection>& out) {
    // `out` keeps its elements (and their outline buffers) from frame to frame: it is only resized.
    std::size_t used = 0;
    // Room for a full table at once, so that a frame with more fruit than the last does not
    // allocate.
    if (out.capacity() < kTypicalFruit)
        out.reserve(kTypicalFruit);
    std::string err;
    try {
        err = detectInto(bgr, out, used);
    } catch (const std::exception& e) {
        // A frame the pipeline cannot take loses that frame only.
        err = said(kWords, QT_TRANSLATE_NOOP("Detector", "detection failed on this frame: %1"),
                   {e.what()});
    }
    if (!err.empty())
        used = 0;
    // Detections the caller no longer gets leave their outline buffers for the next frame's.
    for (std::size_t i = used; i < out.size(); ++i)
        if (out[i].outline.capacity() > 0)
            spareOutlines_.push_back(std::move(out[i].outline));
    out.resize(used);
    return err;
}

void Detector::prepareBlobWork(BlobWork& w, cv::Size roi, int factor) {
    cv::Mat view;
    for (cv::Mat* buffer : {&w.maskBuf, &w.filteredBuf, &w.partsBuf, &w.partBuf, &w.peaksBuf})
        regions::viewOf(*buffer, view, roi, CV_8U);
    regions::viewOf(w.distBuf, view, roi, CV_32F);
    const cv::Size gate(roi.width / factor + 2, roi.height / factor + 2);
    regions::viewOf(w.gateBuf, view, gate, CV_8U);
    regions::viewOf(w.insideBuf, view, gate, CV_8U);
    const std::size_t side = std::size_t(std::max(roi.width, roi.height));
    const std::size_t perimeter = 4 * (std::size_t(roi.width) + std::size_t(roi.height));
    // The skin's colour samples: at most four times the target (the stride rounds down).
    regions::reserveFor(w.colour.lab, 4 * std::size_t(kSkinSamples) + 64);
    regions::reserveFor(w.colour.lightness, 4 * std::size_t(kSkinSamples) + 64);
    regions::reserveFor(w.colour.chroma, 4 * std::size_t(kSkinSamples) + 64);
    regions::reserveFor(w.distScratch.f, side + 1);
    regions::reserveFor(w.distScratch.d, side + 1);
    regions::reserveFor(w.distScratch.z, side + 2);
    regions::reserveFor(w.distScratch.v, side + 1);
    // Runs: a few per row of a fruit's mask; its outline: no longer than four times the box's.
    regions::reserveFor(w.runs.runs, 8 * std::size_t(roi.height));
    regions::reserveFor(w.runs.parent, 8 * std::size_t(roi.height));
    regions::reserveFor(w.runs.flag, 8 * std::size_t(roi.height));
    for (std::vector<cv::Point>* v : {&w.contour, &w.partContour, &w.hullScratch})
        regions::reserveFor(*v, perimeter);
    regions::reserveFor(w.hull, 2 * perimeter);
    regions::reserveFor(w.medianScratch, 3 * (std::size_t(roi.width) + 2));
    regions::reserveFor(w.components, 64);
    regions::reserveFor(w.circles, 64);
    regions::reserveFor(w.kept, 64);
    for (std::vector<float>* v : {&w.residual, &w.sorted})
        regions::reserveFor(*v, 512);
    regions::reserveFor(w.edges, 512);
    regions::reserveFor(w.edgesNormalized, 512);
}

void Detector::reserveOutlines() {
    // The outline of the largest fruit allowed, at the table, stretched off the axis: a chain of
    // pixels no longer than its perimeter.
    const double heightMm = camera_.heightAboveTableMm();
    const double diameterPx =
        camera_.metric
            ? config_.maxDiameterMm * std::max(camera_.fx, camera_.fy) /
                  std::max(1.0, heightMm - config_.maxDiameterMm)
            : config_.maxDiameterFraction * std::min(camera_.imageWidth, camera_.imageHeight);
    const std::size_t room = std::size_t(std::ceil(std::numbers::pi * diameterPx * 1.3)) + 16;
    work_.resize(std::size_t(pool_->threads()));
    for (BlobWork& w : work_) {
        w.found.resize(kTypicalFruit);
        w.foundBlob.resize(kTypicalFruit);
        for (Detection& d : w.found)
            d.outline.reserve(room);
    }
    spareOutlines_.reserve(2 * kTypicalFruit);
    dispatch_.reserve(4 * kTypicalFruit);
    merge_.reserve(4 * kTypicalFruit);
    while (spareOutlines_.size() < kTypicalFruit) {
        spareOutlines_.emplace_back();
        spareOutlines_.back().reserve(room);
    }
}

Detection& Detector::outSlot(std::vector<Detection>& out, std::size_t& used) {
    if (used == out.size()) {
        out.emplace_back();
        if (!spareOutlines_.empty()) {
            out.back().outline = std::move(spareOutlines_.back());
            spareOutlines_.pop_back();
        }
    }
    return out[used++];
}

std::string Detector::checkFrame(const cv::Mat& bgr) const {
    if (bgr.empty())
        return said(kWords, QT_TRANSLATE_NOOP("Detector", "the frame is empty (no image data)"));
    if (bgr.type() != CV_8UC3)
        return bgr.channels() == 1
                   ? said(kWords, QT_TRANSLATE_NOOP("Detector",
                                                    "the frame has one channel: sorting by colour "
                                                    "needs a colour (BGR) image"))
                   : said(kWords,
                          QT_TRANSLATE_NOOP("Detector",
                                            "the frame must be an 8-bit, 3-channel BGR image"));
    if (bgr.cols < 64 || bgr.rows < 48)
        return said(kWords,
                    QT_TRANSLATE_NOOP("Detector", "the frame is too small (at least 64 x 48 px)"));
    if (const std::string bad = config_.validate(); !bad.empty())
        return said(kWords, QT_TRANSLATE_NOOP("Detector", "detector settings: %1"), {bad});
    return {};
}

std::string Detector::detectInto(const cv::Mat& input, std::vector<Detection>& out,
                                 std::size_t& used) {
    timings_ = {};
    if (const std::string bad = checkFrame(input); !bad.empty())
        return bad;
    if (const std::string bad = prepareCamera(input.size()); !bad.empty())
        return bad;

    if (!pool_) {
        // One thread per core, at most kMaxThreads (the merge below and the per-thread scratch).
        pool_ = std::make_unique<WorkerPool>(
            int(std::clamp(std::thread::hardware_concurrency(), 1u, unsigned(kMaxThreads))));
        reserveOutlines();
    }
    const auto start = std::chrono::steady_clock::now();
    auto t = start;
    factor_ = std::max(1, int(std::lround(double(input.cols) / config_.workingWidth)));
    const int factor = factor_;
    // The table's colours from a ring along the picture's border, where the table shows; the
    // frame white-balanced against the table's calibrated colour when the light has changed.
    valid_ = pictureArea(input, factor);
    fitTableColours(input, factor);
    // A grey card, where one is set, is read as the camera saw it.
    if (config_.colour.greyCardPx) {
        const GreyCardReading card = readGreyCard(input, *config_.colour.greyCardPx);
        whiteBalance_ = whiteBalanceFor(tableMeanLinear(), config_.colour, &card);
    } else {
        whiteBalance_ = whiteBalanceFor(tableMeanLinear(), config_.colour);
    }
    // Against a learned empty table each pixel is compared with the same pixel as the camera saw
    // it: that frame is not balanced (the colour measurement takes the whole balance).
    const bool againstBackground = useBackground_ && background_.size() == input.size();
    if (config_.colour.tableWhite && !againstBackground)
        balanced_.create(input.size(), CV_8UC3); // in the first frame, not when the light turns
    const cv::Mat& bgr = againstBackground ? input : balanceFrame(input, factor);
    if (againstBackground)
        frameGains_ = Eigen::Vector3d::Ones();
    // The colour feature of every factor-th pixel of every factor-th row, in one pass:
    // segmentation only has to find the blobs (the median filter takes the sampling noise);
    // measuring happens at full resolution. Averaging would read every pixel.
    timings_.reduceMs = 0;
    validFull_ = cv::Rect(valid_.x * factor, valid_.y * factor, valid_.width * factor,
                          valid_.height * factor) &
                 cv::Rect(0, 0, bgr.cols, bgr.rows);
    usedBackground_ = useBackground_ && background_.size() == bgr.size();
    if (usedBackground_)
        backgroundFeature(*pool_, bgr, background_, factor, valid_, feature_);
    else
        colourFeature(*pool_, bgr, factor, table_, valid_, feature_);
    // The grey card is no fruit: as if outside the picture.
    cardCells_ = 0;
    if (const auto& card = config_.colour.greyCardPx) {
        // Every cell a pixel of the card falls in.
        const int x0 = card->x / factor, y0 = card->y / factor;
        const int x1 = (card->x + card->width + factor - 1) / factor;
        const int y1 = (card->y + card->height + factor - 1) / factor;
        const cv::Rect cells = cv::Rect(x0, y0, x1 - x0, y1 - y0) & valid_;
        if (!cells.empty()) {
            feature_(cells).setTo(0);
            cardCells_ = cells.area();
        }
    }
    timings_.featureMs = msSince(t);

    const cv::Mat& raw = filterFeature();
    timings_.medianMs = msSince(t);
    const double thresholdRaw = segment(raw, t);
    timings_.segmentMs = msSince(t);

    // Blobs: the mask's 8-connected regions. Their holes (highlight, calyx) are filled at full
    // resolution, in each blob's own rectangle; flooding the whole table here would cost more
    // than all the rest.
    const int regionCount = regions::findComponents(mask_, components_, runs_);
    timings_.contoursMs = msSince(t);
    updateFruitColourCells();
    if (regionCount > 0)
        measureBlobs(bgr, thresholdRaw, out, used);
    timings_.measureMs = msSince(t);
    timings_.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return {};
}

void Detector::fitTableColours(const cv::Mat& bgr, int factor) {
    {
        const int ring = std::max(2, std::min(valid_.width, valid_.height) / 12);
        const double ringArea = 2.0 * ring * (valid_.width + valid_.height);
        const int stride = std::max(1, int(std::sqrt(ringArea / double(kTableSamples))));
        regions::reserveFor(tableSamples_,
                            3 * (std::size_t(ringArea) / std::size_t(stride * stride) +
                                 std::size_t(4 * (valid_.width + valid_.height))));
        tableSamples_.clear();
        const int x1 = valid_.x + valid_.width, y1 = valid_.y + valid_.height;
        for (int y = valid_.y; y < y1; y += stride) {
            const bool rowInRing = y - valid_.y < ring || y1 - 1 - y < ring;
            for (int x = valid_.x; x < x1; x += stride)
                if (rowInRing || x - valid_.x < ring || x1 - 1 - x < ring) {
                    const cv::Vec3b& p = bgr.at<cv::Vec3b>(y * factor, x * factor);
                    tableSamples_.insert(tableSamples_.end(), {p[0], p[1], p[2]});
                }
        }
        table_.fit(tableSamples_.data(), tableSamples_.size() / 3);
    }
}

const cv::Mat& Detector::balanceFrame(const cv::Mat& input, int factor) {
    frameGains_ = Eigen::Vector3d::Ones();
    if (!whiteBalance_.fromReference || !whiteBalance_.valid)
        return input;
    // The colour of the light only: its level stays (the detector's thresholds are relative to
    // the table), the colour measurement takes it.
    const Eigen::Vector3d table = labToLinearRgb(whiteBalance_.table);
    const Eigen::Vector3d luma(0.2126729, 0.7151522, 0.0721750);
    const Eigen::Vector3d& g = whiteBalance_.tableGains;
    const Eigen::Vector3d chroma = g * (luma.dot(table) / luma.dot(table.cwiseProduct(g)));
    if ((chroma - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff() <= kBalanceTolerance)
        return input;
    frameGains_ = chroma;
    std::array<std::array<uchar, 256>, 3> lut{}; // b, g, r
    for (int c = 0; c < 3; ++c)
        for (int v = 0; v < 256; ++v) {
            const double lin = std::min(1.0, srgbToLinear(v) * chroma[2 - c]);
            lut[std::size_t(c)][std::size_t(v)] =
                uchar(std::clamp(std::lround(255.0 * linearToSrgb(lin)), 0L, 255L));
        }
    balanced_.create(input.size(), CV_8UC3);
    forRowChunks(*pool_, input.rows, [&](int, int begin, int end) {
        for (int y = begin; y < end; ++y) {
            const cv::Vec3b* in = input.ptr<cv::Vec3b>(y);
            cv::Vec3b* o = balanced_.ptr<cv::Vec3b>(y);
            for (int x = 0; x < input.cols; ++x)
                o[x] = {lut[0][in[x][0]], lut[1][in[x][1]], lut[2][in[x][2]]};
        }
    });
    fitTableColours(balanced_, factor);
    return balanced_;
}

Eigen::Vector3d Detector::tableMeanLinear() const {
    // The samples of the main colour (a fruit, soil or a reflection at the border left out),
    // averaged in linear light.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    if (table_.colourCount() == 0)
        return sum;
    const Lab& main = table_.colours()[0];
    for (std::size_t i = 0; i + 2 < tableSamples_.size(); i += 3) {
        const std::uint8_t* p = &tableSamples_[i];
        if (TableColourModel::distanceBetween(bgrToLabQuantised(p[0], p[1], p[2]), main) > 8.0)
            continue;
        sum += Eigen::Vector3d(srgbToLinear(p[2]), srgbToLinear(p[1]), srgbToLinear(p[0]));
        ++n;
    }
    return n ? Eigen::Vector3d(sum / double(n)) : sum;
}

std::optional<Eigen::Vector3d> Detector::measureTableWhite(const cv::Mat& bgr) {
    if (bgr.empty() || bgr.type() != CV_8UC3)
        return std::nullopt;
    const int factor = std::max(1, int(std::lround(double(bgr.cols) / config_.workingWidth)));
    valid_ = pictureArea(bgr, factor);
    fitTableColours(bgr, factor);
    const Eigen::Vector3d w = tableMeanLinear();
    if (!(w.minCoeff() > 0))
        return std::nullopt;
    return w;
}

void Detector::measureSkin(BlobWork& w, Detection& d, const cv::Mat& bgr, const cv::Mat& partMask,
                           const cv::Rect& roi) const {
    SkinRegion region;
    region.centrePx = d.centroidPx;
    region.radiusPx = std::sqrt(d.pixels / std::numbers::pi);
    // The calyx or stem end lies at the fruit's top: where the camera sees it when the fruit is
    // located; at the middle of its outline when it is not.
    region.stemPx = d.centroidPx;
    if (d.located) {
        const Eigen::Vector3d top = d.tableMm + Eigen::Vector3d(0, 0, d.tableMm.z());
        if (const auto p = camera_.tableToPixel(top))
            region.stemPx = *p;
    }
    // Located, the top is where a stem-up calyx shows: the green about it is left out too. Not
    // located, the middle stands in for the top, and only its core is left out (leaving out the
    // green of a ring about a guessed place would read a mottled fruit riper than it is).
    region.stemCoreRadiusPx = SkinRegion::kStemCoreFraction * region.radiusPx;
    region.stemRadiusPx =
        d.located ? SkinRegion::kStemFraction * region.radiusPx : region.stemCoreRadiusPx;
    // What is left of the balance after the frame's own (its level, or all of it).
    WhiteBalance rest = whiteBalance_;
    rest.gains = whiteBalance_.gains.cwiseQuotient(frameGains_);
    d.colour =
        measureSkinColour(bgr, partMask, roi, region, rest, config_.colour, w.colour, kSkinSamples);
}

const cv::Mat& Detector::filterFeature() {
    if (config_.medianAperture > 0) {
        if (config_.medianAperture == 3) {
            // Ours, in the pool: OpenCV's runs on its own threads, which then spin against ours.
            filtered_.create(feature_.size(), CV_8U);
            // One scratch per chunk: the same chunks every frame, whichever thread runs them.
            medianScratch_.resize(std::size_t(rowChunks(*pool_)));
            forRowChunks(*pool_, feature_.rows, [&](int chunk, int begin, int end) {
                regions::median3x3(feature_, filtered_, begin, end,
                                   medianScratch_[std::size_t(chunk)]);
            });
        } else {
            cv::medianBlur(feature_, filtered_, config_.medianAperture);
        }
        return filtered_;
    }
    return feature_;
}

double Detector::segment(const cv::Mat& raw, std::chrono::steady_clock::time_point& t) {

    // Otsu on the (equalised) feature, gated by the chroma floor on the raw feature. The
    // full-resolution threshold sits midway between fruit and table in raw chroma, which keeps
    // blurred edges at their true place whatever the equalisation did. Without equalisation or
    // with the global one, whether a pixel is fruit depends on its raw value alone: the mask and
    // both means follow from one histogram of the raw feature.
    const double floorRaw = config_.minColourDistance * TableColourModel::kFeatureScale;
    double fruitMean = 0, tableMean = 0;
    mask_.create(raw.size(), CV_8U);
    if (config_.equalization != Equalization::Clahe) {
        std::array<double, 256>& hist = histogram(*pool_, raw, histChunks_);
        // Outside the picture the feature is 0 by decree, not table: not counted.
        hist[0] = std::max(0.0, hist[0] - (double(raw.total()) - double(valid_.area())) -
                                    double(cardCells_));
        std::array<uchar, 256> table{};
        for (int v = 0; v < 256; ++v)
            table[v] = uchar(v);
        if (config_.equalization == Equalization::Global)
            table = regions::equalizationTable(hist);
        std::array<double, 256> equalized{};
        for (int v = 0; v < 256; ++v)
            equalized[table[v]] += hist[v];
        timings_.equalizeMs = msSince(t);
        const int otsu = regions::otsuLevel(equalized);
        std::array<uchar, 256> fruit{};
        double nf = 0, sf = 0, nt = 0, st = 0;
        for (int v = 0; v < 256; ++v) {
            fruit[v] = table[v] > otsu && v > floorRaw ? 255 : 0;
            (fruit[v] ? nf : nt) += hist[v];
            (fruit[v] ? sf : st) += v * hist[v];
        }
        fruitMean = nf > 0 ? sf / nf : 0;
        tableMean = nt > 0 ? st / nt : 0;
        // Without equalisation the table is a threshold, which vectorises; otherwise a lookup.
        int level = 256;
        while (level > 0 && fruit[level - 1])
            --level;
        bool isThreshold = true;
        for (int v = 0; v < 256; ++v)
            isThreshold = isThreshold && (fruit[v] != 0) == (v >= level);
        forRowChunks(*pool_, raw.rows, [&](int, int begin, int end) {
            for (int y = begin; y < end; ++y) {
                const uchar* r = raw.ptr<uchar>(y);
                uchar* m = mask_.ptr<uchar>(y);
                if (isThreshold)
                    for (int x = 0; x < raw.cols; ++x)
                        m[x] = r[x] >= level ? 255 : 0;
                else
                    for (int x = 0; x < raw.cols; ++x)
                        m[x] = fruit[r[x]];
            }
        });
    } else {
        // Local equalisation: through OpenCV, which allocates for it.
        if (!clahe_)
            clahe_ = cv::createCLAHE(2.0, cv::Size(8, 8));
        clahe_->apply(raw, featureEq_);
        timings_.equalizeMs = msSince(t);
        const int otsu = regions::otsuLevel(histogram(*pool_, featureEq_, histChunks_));
        double nf = 0, sf = 0, nt = 0, st = 0;
        for (int y = 0; y < raw.rows; ++y) {
            const uchar* r = raw.ptr<uchar>(y);
            const uchar* e = featureEq_.ptr<uchar>(y);
            uchar* m = mask_.ptr<uchar>(y);
            for (int x = 0; x < raw.cols; ++x) {
                const bool isFruit = e[x] > otsu && r[x] > floorRaw;
                m[x] = isFruit ? 255 : 0;
                (isFruit ? nf : nt) += 1;
                (isFruit ? sf : st) += r[x];
            }
        }
        fruitMean = nf > 0 ? sf / nf : 0;
        tableMean = nt > 0 ? st / nt : 0;
    }
    return std::max(floorRaw, 0.5 * (fruitMean + tableMean));
}

void Detector::updateFruitColourCells() {
    // Which cells of the colour cube a fruit of the profile can have: a lookup per pixel for the
    // blobs' colour checks, made again only when the profile's colours change.
    if (fruitColourCells_.empty() || fruitColourCellsFor_ != config_.colours) {
        fruitColourCells_.assign(std::size_t(1) << (3 * TableColourModel::kBits), 1);
        if (!config_.colours.empty())
            for (int b = 0; b < 256; b += 1 << TableColourModel::kShift)
                for (int g = 0; g < 256; g += 1 << TableColourModel::kShift)
                    for (int r = 0; r < 256; r += 1 << TableColourModel::kShift) {
                        const Lab& c = bgrToLabQuantised(b, g, r);
                        double hue = std::atan2(c.b, c.a) * (180.0 / std::numbers::pi);
                        if (hue < 0)
                            hue += 360.0;
                        const double chroma = std::hypot(c.a, c.b);
                        bool any = false;
                        for (const FruitColour& fc : config_.colours)
                            any = any || fc.contains(hue, chroma);
                        fruitColourCells_[TableColourModel::cellOf(b, g, r)] = any;
                    }
        fruitColourCellsFor_ = config_.colours;
    }
}

void Detector::measureBlobs(const cv::Mat& bgr, double thresholdRaw, std::vector<Detection>& out,
                            std::size_t& used) {
    const int factor = factor_;
    {
        // Blobs smaller than a quarter of the smallest fruit's image at this scale are noise.
        const double minDiameterWorkingPx =
            camera_.metric
                ? config_.minDiameterMm * camera_.fx / camera_.heightAboveTableMm() / factor
                : config_.minDiameterFraction * std::min(valid_.width, valid_.height);
        const double minBlobPx =
            0.25 * std::numbers::pi * std::pow(0.5 * minDiameterWorkingPx, 2) * 0.25;
        blobs_.clear();
        for (std::size_t i = 0; i < components_.size(); ++i)
            if (components_[i].area >= minBlobPx)
                blobs_.push_back(int(i));
        // Blobs are measured in parallel, each with scratch of its own kept from frame to frame;
        // results are joined in blob order, so the output does not depend on the scheduling.
        // Scratch is per thread, and which thread measures which blob is up to the scheduler: every
        // thread's buffers are made ready for this frame's largest blob first.
        cv::Size largest(0, 0);
        for (int b : blobs_) {
            const cv::Rect& box = components_[std::size_t(b)].box;
            largest.width = std::max(largest.width, box.width * factor + 4 * factor + 8);
            largest.height = std::max(largest.height, box.height * factor + 4 * factor + 8);
        }
        for (BlobWork& w : work_) {
            w.used = 0;
            prepareBlobWork(w, largest, factor);
        }
        // Largest blobs first, so that the threads finish together.
        dispatch_.assign(blobs_.begin(), blobs_.end());
        std::sort(dispatch_.begin(), dispatch_.end(), [&](int a, int b) {
            return components_[std::size_t(a)].area > components_[std::size_t(b)].area;
        });
        auto body = [&](int i, int thread) {
            BlobWork& w = work_[std::size_t(thread)];
            w.blob = dispatch_[std::size_t(i)]; // its place in blobs_ order: the region's index
            measureBlob(w, bgr, dispatch_[std::size_t(i)], thresholdRaw);
        };
        pool_->runPerThread(int(dispatch_.size()), body);
        // The detections in region order (then in the order a blob gave them), whichever thread
        // measured them.
        merge_.clear();
        for (std::size_t k = 0; k < work_.size(); ++k)
            for (std::size_t j = 0; j < work_[k].used; ++j)
                merge_.push_back({work_[k].foundBlob[j], int(k), int(j)});
        std::sort(merge_.begin(), merge_.end());
        for (const std::array<int, 3>& m : merge_) {
            const Detection& found = work_[std::size_t(m[1])].found[std::size_t(m[2])];
            Detection& slot = outSlot(out, used);
            regions::reserveFor(slot.outline, found.outline.size());
            slot = found; // copy-assign: into the outline buffer it has
        }
    }
}

void Detector::measureBlob(BlobWork& w, const cv::Mat& bgr, int blob, double thresholdRaw) const {
    const regions::Component& region = components_[blob];
    const int factor = factor_; // set by detectInto for this frame
    const int pad = 2 * factor + 4;
    // The region's pixels at full resolution: working pixel (x, y) took the full-resolution pixel
    // (factor x, factor y) and stands for the block from there.
    cv::Rect roi(region.box.x * factor - pad, region.box.y * factor - pad,
                 region.box.width * factor + 2 * pad, region.box.height * factor + 2 * pad);
    roi &= cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (roi.empty())
        return;
    const cv::Rect gateRect = buildGate(w, region, roi);
    fullResolutionMask(w, bgr, roi, gateRect, thresholdRaw);
    measureMask(w, bgr, roi);
}

cv::Rect Detector::buildGate(BlobWork& w, const regions::Component& region,
                             const cv::Rect& roi) const {
    const int factor = factor_;
    // Full-resolution mask of this blob. The working region is good to a working pixel and a
    // half: within a band that wide around its boundary the chroma decides; inside the band the
    // pixel is fruit (holes would be filled anyway); outside it is not this blob's (a neighbour
    // reaching into the rectangle is not counted). Chroma is computed in the band only.
    // The gate, in working pixels over the rectangle: 2 inside, 1 in the band, 0 outside.
    const cv::Rect gateRect = cv::Rect(cv::Point(roi.x / factor, roi.y / factor),
                                       cv::Point((roi.x + roi.width - 1) / factor + 1,
                                                 (roi.y + roi.height - 1) / factor + 1)) &
                              cv::Rect(0, 0, mask_.cols, mask_.rows);
    // The band: the boundary pixels on both sides of the edge, and one more working pixel each
    // way: two working pixels either side of the edge.
    constexpr int reach = 1;
    regions::viewOf(w.gateBuf, w.gate, gateRect.size(), CV_8U);
    regions::viewOf(w.peaksBuf, w.peaks, gateRect.size(), CV_8U); // boundary, then band
    // The region's pixels over the rectangle, from its runs.
    regions::viewOf(w.insideBuf, w.inside, gateRect.size(), CV_8U);
    for (int gy = 0; gy < gateRect.height; ++gy)
        std::fill_n(w.inside.ptr<uchar>(gy), gateRect.width, uchar(0));
    const auto& runs = runs_.runs;
    const auto firstRun = std::lower_bound(runs.begin(), runs.end(), gateRect.y,
                                           [](const regions::Run& r, int y) { return r.y < y; });
    for (auto it = firstRun; it != runs.end() && it->y < gateRect.y + gateRect.height; ++it) {
        if (runs_.flag[std::size_t(it - runs.begin())] != region.label)
            continue;
        const int x0 = std::max(it->x0, gateRect.x),
                  x1 = std::min(it->x1, gateRect.x + gateRect.width);
        if (x0 < x1)
            std::fill(w.inside.ptr<uchar>(it->y - gateRect.y) + (x0 - gateRect.x),
                      w.inside.ptr<uchar>(it->y - gateRect.y) + (x1 - gateRect.x), uchar(1));
    }
    auto inRegion = [&](int gx, int gy) {
        return gx >= 0 && gy >= 0 && gx < gateRect.width && gy < gateRect.height &&
               w.inside.ptr<uchar>(gy)[gx] != 0;
    };
    for (int gy = 0; gy < gateRect.height; ++gy) {
        uchar* b = w.peaks.ptr<uchar>(gy);
        for (int gx = 0; gx < gateRect.width; ++gx) {
            const bool in = inRegion(gx, gy);
            b[gx] = in != inRegion(gx - 1, gy) || in != inRegion(gx + 1, gy) ||
                    in != inRegion(gx, gy - 1) || in != inRegion(gx, gy + 1);
        }
    }
    // The band: boundary pixels grown by `reach` (a square), rows then columns.
    for (int gy = 0; gy < gateRect.height; ++gy) {
        const uchar* b = w.peaks.ptr<uchar>(gy);
        uchar* g = w.gate.ptr<uchar>(gy);
        for (int gx = 0; gx < gateRect.width; ++gx) {
            bool near = false;
            for (int k = std::max(0, gx - reach);
                 k <= std::min(gateRect.width - 1, gx + reach) && !near; ++k)
                near = b[k] != 0;
            g[gx] = near;
        }
    }
    for (int gx = 0; gx < gateRect.width; ++gx)
        for (int gy = 0; gy < gateRect.height; ++gy) {
            bool near = false;
            for (int k = std::max(0, gy - reach);
                 k <= std::min(gateRect.height - 1, gy + reach) && !near; ++k)
                near = w.gate.ptr<uchar>(k)[gx] & 1;
            // Bit 1: in the band; bit 2 is set below from the region.
            w.peaks.ptr<uchar>(gy)[gx] = near;
        }
    for (int gy = 0; gy < gateRect.height; ++gy) {
        const uchar* band = w.peaks.ptr<uchar>(gy);
        uchar* g = w.gate.ptr<uchar>(gy);
        for (int gx = 0; gx < gateRect.width; ++gx)
            g[gx] = band[gx] ? 1 : inRegion(gx, gy) ? 2 : 0;
    }
    return gateRect;
}

void Detector::fullResolutionMask(BlobWork& w, const cv::Mat& bgr, const cv::Rect& roi,
                                  const cv::Rect& gateRect, double thresholdRaw) const {
    const int factor = factor_;
    regions::viewOf(w.maskBuf, w.mask, roi.size(), CV_8U);
    const int cut = int(std::floor(thresholdRaw));
    for (int y = 0; y < roi.height; ++y) {
        const int gy = (roi.y + y) / factor - gateRect.y;
        const uchar* grow = gy >= 0 && gy < gateRect.height ? w.gate.ptr<uchar>(gy) : nullptr;
        const auto* in = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
        const auto* bgRow = usedBackground_ ? background_.ptr<cv::Vec3b>(roi.y + y) + roi.x : in;
        uchar* m = w.mask.ptr<uchar>(y);
        // Whole working pixels at a time: inside and outside the band, a run of `factor`
        // full-resolution pixels takes the gate's value; in the band the colour decides.
        int gx = roi.x / factor - gateRect.x;
        int spanEnd = factor - roi.x % factor; // where the next working column starts
        for (int x = 0; x < roi.width; x = spanEnd, spanEnd += factor, ++gx) {
            const int end = std::min(spanEnd, roi.width);
            const uchar g = grow && gx >= 0 && gx < gateRect.width ? grow[gx] : 0;
            if (g != 1) {
                std::memset(m + x, g == 2 ? 255 : 0, std::size_t(end - x));
                continue;
            }
            for (int xi = x; xi < end; ++xi) {
                const uchar f =
                    usedBackground_
                        ? TableColourModel::featureBetween(
                              bgrToLabQuantised(in[xi][0], in[xi][1], in[xi][2]),
                              bgrToLabQuantised(bgRow[xi][0], bgRow[xi][1], bgRow[xi][2]))
                        : table_.feature(in[xi][0], in[xi][1], in[xi][2]);
                m[xi] = f > cut ? 255 : 0;
            }
        }
    }
    {
        // Sensor noise and the table's texture at full resolution (specks of a textured table
        // would notch the outline); not in place.
        regions::viewOf(w.filteredBuf, w.filtered, roi.size(), CV_8U);
        regions::median3x3(w.mask, w.filtered, 0, w.mask.rows, w.medianScratch);
        w.mask = w.filtered; // a header: each buffer keeps its role
    }
}

void Detector::measureMask(BlobWork& w, const cv::Mat& bgr, const cv::Rect& roi) const {
    // Fill holes (highlight, calyx); keep the largest region, drop specks.
    regions::fillHoles(w.mask, w.runs);
    const int regionCount = regions::findComponents(w.mask, w.components, w.runs);
    if (regionCount == 0)
        return;
    const regions::Component largestRegion =
        *std::max_element(w.components.begin(), w.components.end(),
                          [](const auto& a, const auto& b) { return a.area < b.area; });
    if (regionCount > 1)
        keepOnly(w.mask, w.runs, largestRegion.label);
    // A trace on the mask stays on the component it starts on: the others are not 8-adjacent.
    regions::traceOuterBoundary(w.mask, 0, largestRegion.first, w.contour);
    const double largest = cv::contourArea(w.contour);
    regions::convexHull(w.contour, w.hullScratch, w.hull);
    const double hullArea = cv::contourArea(w.hull);
    const double solidity = hullArea > 0 ? largest / hullArea : 0;

    // One fruit images as an ellipse: its pixel count equals the area of the ellipse of equal
    // second moments. Two touching fruit, even when one hides part of the other and their outline
    // is nearly convex, fall short of it (two equal discs side by side: 0.89).
    const cv::Moments bm = cv::moments(w.mask, true);
    const double det = bm.mu20 * bm.mu02 - bm.mu11 * bm.mu11;
    const double ellipticity =
        det > 0 ? bm.m00 / (4.0 * std::numbers::pi * std::sqrt(det) / bm.m00) : 0.0;
    const bool suspicious = solidity < config_.minSolidity || ellipticity < config_.minEllipticity;
    if (!suspicious || !config_.separateTouching) {
        const double shape = std::min(solidity, ellipticity);
        measurePart(w, bgr, w.mask, w.contour, w.mask, roi, shape,
                    !suspicious                 ? kFlagNone
                    : !config_.separateTouching ? kFlagMerged
                                                : wholeBlobFlag(bm, solidity, ellipticity));
        return;
    }

    const std::uint32_t whole = wholeBlobFlag(bm, solidity, ellipticity);
    const double shape = std::min(solidity, ellipticity);
    // Touching fruit: one inscribed circle per distance-transform peak region.
    const int n = peakCircles(w);
    if (n < 0) {
        // One peak: one fruit whose outline a highlight, the calyx or the table's texture
        // roughened, unless its shape says otherwise.
        measurePart(w, bgr, w.mask, w.contour, w.mask, roi, shape,
                    wholeBlobFlag(bm, solidity, ellipticity, true));
        return;
    }
    if (n < 2 || !assignParts(w, n)) {
        measurePart(w, bgr, w.mask, w.contour, w.mask, roi, shape, whole);
        return;
    }
    measureParts(w, bgr, roi, n);
}

int Detector::peakCircles(BlobWork& w) const {
    regions::distanceTransform(w.mask, w.distBuf, w.dist, w.distScratch);
    double maxDist = 0;
    cv::minMaxLoc(w.dist, nullptr, &maxDist);
    // Raise the level until the peaks separate: overlapping images (one fruit partly hiding its
    // neighbour) have a high saddle between their peaks.
    int n = 0;
    regions::viewOf(w.peaksBuf, w.peaks, w.mask.size(), CV_8U);
    for (double level : {0.45, 0.55, 0.65, 0.75, 0.85}) {
        const float cutDist = float(level * maxDist);
        for (int y = 0; y < w.dist.rows; ++y) {
            const float* dd = w.dist.ptr<float>(y);
            uchar* pk = w.peaks.ptr<uchar>(y);
            for (int x = 0; x < w.dist.cols; ++x)
                pk[x] = dd[x] > cutDist ? 255 : 0;
        }
        n = regions::findComponents(w.peaks, w.components, w.runs);
        if (n >= 2)
            break;
    }
    if (n < 2)
        return -1;
    // One circle (x, y, radius) per peak region: its highest point.
    w.circles.assign(n, cv::Vec3f(0, 0, 0));
    for (std::size_t r = 0; r < w.runs.runs.size(); ++r) {
        const regions::Run& run = w.runs.runs[r];
        cv::Vec3f& circle = w.circles[std::size_t(w.runs.flag[r]) - 1];
        const float* dd = w.dist.ptr<float>(run.y);
        for (int x = run.x0; x < run.x1; ++x)
            if (dd[x] > circle[2])
                circle = cv::Vec3f(float(x), float(run.y), dd[x]);
    }
    // A peak whose circle lies mostly inside a larger one is a bump or the neck between two fruit,
    // not a fruit of its own: touching fruit have their centres about r1 + r2 apart.
    std::sort(w.circles.begin(), w.circles.end(),
              [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[2] > b[2]; });
    w.kept.clear();
    for (const cv::Vec3f& c : w.circles) {
        bool inside = false;
        for (const cv::Vec3f& k : w.kept)
            inside = inside || std::hypot(c[0] - k[0], c[1] - k[1]) < k[2] + 0.5f * c[2];
        if (!inside)
            w.kept.push_back(c);
    }
    return std::min(int(w.kept.size()), 254); // part labels are bytes
}

bool Detector::assignParts(BlobWork& w, int n) const {
    // Power diagram: each fruit pixel goes to the circle of least |p - c|^2 - r^2.
    std::array<int, 256> partArea{};
    regions::viewOf(w.partsBuf, w.parts, w.mask.size(), CV_8U);
    regions::viewOf(w.partBuf, w.part, w.mask.size(), CV_8U);
    for (int y = 0; y < w.mask.rows; ++y) {
        const uchar* m = w.mask.ptr<uchar>(y);
        uchar* p = w.parts.ptr<uchar>(y);
        for (int x = 0; x < w.mask.cols; ++x) {
            if (!m[x]) {
                p[x] = 0;
                continue;
            }
            int best = 0;
            float bestPower = INFINITY;
            for (int k = 0; k < n; ++k) {
                const float dx = x - w.kept[k][0], dy = y - w.kept[k][1];
                const float power = dx * dx + dy * dy - w.kept[k][2] * w.kept[k][2];
                if (power < bestPower) {
                    bestPower = power;
                    best = k;
                }
            }
            p[x] = static_cast<uchar>(best + 1);
            ++partArea[std::size_t(best)];
        }
    }
    // Each part about the disc inscribed in it, or the blob is no set of touching fruit.
    for (int k = 0; k < n; ++k) {
        const double r = w.kept[std::size_t(k)][2];
        if (partArea[std::size_t(k)] > config_.maxPartDiscRatio * std::numbers::pi * r * r)
            return false;
    }
    return true;
}

void Detector::measureParts(BlobWork& w, const cv::Mat& bgr, const cv::Rect& roi, int n) const {
    for (int k = 0; k < n; ++k) {
        for (int y = 0; y < w.parts.rows; ++y) {
            const uchar* p = w.parts.ptr<uchar>(y);
            uchar* q = w.part.ptr<uchar>(y);
            for (int x = 0; x < w.parts.cols; ++x)
                q[x] = p[x] == k + 1 ? 255 : 0;
        }
        // The part's outline: its largest piece's outer boundary.
        if (regions::findComponents(w.part, w.components, w.runs) == 0)
            continue;
        const regions::Component& big =
            *std::max_element(w.components.begin(), w.components.end(),
                              [](const auto& a, const auto& b) { return a.area < b.area; });
        regions::traceOuterBoundary(w.part, 0, big.first, w.partContour);
        regions::convexHull(w.partContour, w.hullScratch, w.hull);
        const double partHull = cv::contourArea(w.hull);
        const double s = partHull > 0 ? cv::contourArea(w.partContour) / partHull : 0;
        measurePart(w, bgr, w.part, w.partContour, w.mask, roi, s,
                    s < config_.minSolidity - 0.03 ? kFlagMerged : kFlagNone);
    }
}

std::uint32_t Detector::wholeBlobFlag(const cv::Moments& m, double solidity, double ellipticity,
                                      bool onePeak) const {
    const double aspect = momentEllipse(m).aspect();
    // Elongated or concave; or convex but no ellipse (a square images at 0.955 of its moment
    // ellipse, a sticker or a box): no fruit's outline. Otherwise fruit not told apart.
    const bool polygon = solidity >= config_.minSolidity && ellipticity < config_.minEllipticity;
    // A single peak and nearly an ellipse (two fruit overlapping so far that they make one peak
    // fall well short of their moment ellipse): one fruit.
    constexpr double kOneFruitEllipticity = 0.96; // a rectangle, a sticker, makes 0.955
    if (onePeak && !polygon && aspect <= config_.maxAspect &&
        std::min(solidity, ellipticity) >= std::max(config_.minRoundSolidity, 0.9) &&
        ellipticity >= kOneFruitEllipticity)
        return kFlagNone;
    return aspect > config_.maxAspect ||
                   std::min(solidity, ellipticity) < config_.minRoundSolidity || polygon
               ? kFlagNotRound
               : kFlagMerged;
}

namespace {

// The colour at a sub-pixel position (bilinear), projected on the direction from the table's
// colour to the fruit's: linear in how much of a pixel the fruit covers, so a blurred edge is a
// blurred step of this feature whatever the fruit's colour (red, orange, green) and the table's.
float towardsFruit(const cv::Mat& bgr, float x, float y, const std::array<float, 3>& dir) {
    const int x0 = std::clamp(int(std::floor(x)), 0, bgr.cols - 2);
    const int y0 = std::clamp(int(std::floor(y)), 0, bgr.rows - 2);
    const float fx = std::clamp(x - x0, 0.0f, 1.0f), fy = std::clamp(y - y0, 0.0f, 1.0f);
    const cv::Vec3b* r0 = bgr.ptr<cv::Vec3b>(y0) + x0;
    const cv::Vec3b* r1 = bgr.ptr<cv::Vec3b>(y0 + 1) + x0;
    auto f = [&](const cv::Vec3b& p) {
        return dir[0] * float(p[0]) + dir[1] * float(p[1]) + dir[2] * float(p[2]);
    };
    return (f(r0[0]) * (1 - fx) + f(r0[1]) * fx) * (1 - fy) +
           (f(r1[0]) * (1 - fx) + f(r1[1]) * fx) * fy;
}

constexpr float kHalfSpan = 6.0f, kStep = 0.5f; // edge profiles: +-6 px in half-pixel steps
constexpr int kSamples = int(2 * kHalfSpan / kStep) + 1;

// The edge along a profile of the colour feature (kSamples samples kStep px apart, from kHalfSpan
// px inside the outline to kHalfSpan px outside): where it falls most steeply, to a fraction of a
// sample, corrected for the blur's pull inwards; px from the outline pixel, outward. None when the
// profile shows no edge of enough contrast.
std::optional<float> edgeAlong(const float (&profile)[kSamples]) {
    // Derivative of Gaussian (sigma 0.5 px = 1 sample): its extremum stays on the edge of a
    // blurred step whatever the step's height; the smoothing keeps noise from moving it.
    constexpr int kTaps = 4;
    static const std::array<float, 2 * kTaps + 1> kernel = [] {
        std::array<float, 2 * kTaps + 1> k{};
        for (int j = -kTaps; j <= kTaps; ++j)
            k[j + kTaps] = float(j) * std::exp(-0.5f * float(j * j));
        return k;
    }();
    // sum j^2 w_j: turns the kernel's response to a ramp into a slope per sample.
    static const float kSlopeNorm = [] {
        float n = 0;
        for (int j = -kTaps; j <= kTaps; ++j)
            n += float(j) * kernel[j + kTaps];
        return n;
    }();
    float slopeAt[kSamples] = {};
    for (int k = kTaps; k + kTaps < kSamples; ++k) {
        float acc = 0;
        for (int j = -kTaps; j <= kTaps; ++j)
            acc += kernel[j + kTaps] * profile[k - j]; // positive where the feature falls outward
        slopeAt[k] = acc;
    }
    int best = -1;
    float bestSlope = 0;
    for (int k = kTaps + 1; k + kTaps + 1 < kSamples; ++k)
        if (slopeAt[k] > bestSlope) {
            bestSlope = slopeAt[k];
            best = k;
        }
    const float contrast = profile[0] - profile[kSamples - 1];
    if (best < 0 || contrast < 25.0f)
        return std::nullopt;
    const float sm = slopeAt[best - 1], s0 = bestSlope, sp = slopeAt[best + 1];
    const float denom = sm - 2 * s0 + sp;
    const float offset = denom < 0 ? std::clamp(0.5f * (sm - sp) / denom, -0.5f, 0.5f) : 0.0f;
    float s = -kHalfSpan + (best + offset) * kStep;
    // The fruit darkens towards its rim, so the feature inside the edge slopes up inwards; the
    // blur then moves the steepest point inwards by a1 sigma^2 / step (a step of height `step`
    // with interior slope a1, blurred by a Gaussian of sigma). All three are read off the
    // profile itself: the table level beyond the edge, a line fitted just inside it, and sigma
    // from the peak slope (step / (sqrt(2 pi) sigma)).
    {
        const float edgeIndex = best + offset;
        float outside = 0;
        int nOut = 0;
        for (int k = int(std::ceil(edgeIndex + 3.0f / kStep)); k < kSamples; ++k, ++nOut)
            outside += profile[k];
        // Least-squares line over [edge - 5 px, edge - 2 px] against s (px).
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        int nIn = 0;
        for (int k = std::max(0, int(std::floor(edgeIndex - 5.0f / kStep)));
             k <= int(edgeIndex - 2.0f / kStep); ++k, ++nIn) {
            const double x = (k - edgeIndex) * kStep;
            sx += x;
            sy += profile[k];
            sxx += x * x;
            sxy += x * profile[k];
        }
        const double det = nIn * sxx - sx * sx;
        if (nOut >= 2 && nIn >= 4 && det > 0) {
            const double slope = (nIn * sxy - sx * sy) / det; // d(feature)/ds, s outward
            const double atEdge = (sy - slope * sx) / nIn;    // the line's value at the edge
            const double step = atEdge - outside / nOut;
            const double a1 = -slope; // rise per px inwards
            const double peakPerPx = bestSlope / (kSlopeNorm * kStep);
            if (step > 10 && peakPerPx > 0 && a1 > 0) {
                const double sigma = step / (std::sqrt(2 * std::numbers::pi) * peakPerPx);
                s += float(std::min(1.0, a1 * sigma * sigma / step));
            }
        }
    }
    return s;
}

} // namespace

int Detector::edgePoints(BlobWork& w, const cv::Mat& bgr, const std::vector<cv::Point>& contour,
                         const cv::Mat& blobMask, const cv::Rect& roi,
                         const Eigen::Vector2d& centroid,
                         const std::array<float, 3>& towards) const {
    w.edges.clear();
    regions::reserveFor(w.edges, std::min<std::size_t>(contour.size(), 2 * 180));
    if (contour.size() < 8)
        return 0;
    constexpr int kMaxPoints = 180;
    const std::size_t stride = std::max<std::size_t>(1, contour.size() / kMaxPoints);
    w.edgeSpacingPx = double(stride);
    float profile[kSamples];
    for (std::size_t i = 0; i < contour.size(); i += stride) {
        const cv::Point& p = contour[i];
        Eigen::Vector2f dir(float(p.x + roi.x - centroid.x()), float(p.y + roi.y - centroid.y()));
        if (dir.norm() < 2)
            continue;
        dir.normalize();
        // Only where the outline borders the table: just outside must be background in the blob
        // mask.
        const int ox = int(std::lround(p.x + 2.5f * dir.x())),
                  oy = int(std::lround(p.y + 2.5f * dir.y()));
        if (ox < 0 || oy < 0 || ox >= blobMask.cols || oy >= blobMask.rows ||
            blobMask.at<uchar>(oy, ox))
            continue;
        const float px = float(p.x + roi.x), py = float(p.y + roi.y);
        if (px - kHalfSpan < 0 || py - kHalfSpan < 0 || px + kHalfSpan >= bgr.cols - 1 ||
            py + kHalfSpan >= bgr.rows - 1)
            continue;
        // Three parallel rays a pixel apart, averaged, against sensor noise.
        const Eigen::Vector2f across(-dir.y(), dir.x());
        for (int k = 0; k < kSamples; ++k) {
            const float s = -kHalfSpan + k * kStep;
            float sum = 0;
            for (float t : {-1.0f, 0.0f, 1.0f})
                sum += towardsFruit(bgr, px + s * dir.x() + t * across.x(),
                                    py + s * dir.y() + t * across.y(), towards);
            profile[k] = sum / 3.0f;
        }
        const std::optional<float> edge = edgeAlong(profile);
        if (!edge)
            continue;
        const float s = *edge;
        const auto ideal = camera_.pixelToNormalized({px + s * dir.x(), py + s * dir.y()});
        if (!ideal)
            continue;
        // Ideal pinhole pixels: the sphere's outline is an exact ellipse here.
        const Eigen::Vector2d pinhole = camera_.normalizedToIdealPixel(*ideal);
        w.edges.emplace_back(float(pinhole.x()), float(pinhole.y()));
    }
    return int(w.edges.size());
}

// The outline's RMS distance from the moment ellipse scaled to the pixel count, in units of its
// elliptic radius.
static double ellipseResidual(const cv::Moments& m, const std::vector<cv::Point>& contour);

void Detector::measurePart(BlobWork& w, const cv::Mat& bgr, const cv::Mat& partMask,
                           const std::vector<cv::Point>& contour, const cv::Mat& blobMask,
                           const cv::Rect& roi, double solidity, std::uint32_t shapeFlags) const {
    const cv::Moments m = cv::moments(partMask, true);
    if (m.m00 <= 0)
        return;
    if (w.foundBlob.size() < w.used + 1)
        w.foundBlob.resize(w.used + 16);
    w.foundBlob[w.used] = w.blob;
    Detection& d = nextSlot(w.found, w.used);
    d.pixels = m.m00;
    d.centroidPx = {roi.x + m.m10 / m.m00, roi.y + m.m01 / m.m00};
    d.sensorAreaMm2 = sensorAreaMm2(d.pixels, camera_.pixelPitchXMm, camera_.pixelPitchYMm);
    d.solidity = solidity;
    d.aspect = momentEllipse(m).aspect();
    d.ellipseResidual = ellipseResidual(m, contour);
    if (d.aspect > config_.maxAspect || solidity < config_.minRoundSolidity ||
        d.ellipseResidual > config_.maxEllipseResidual)
        d.flags |= kFlagNotRound;
    const std::array<float, 3> towards = measureColour(d, bgr, partMask, blobMask, roi, m.m00);
    d.flags |= shapeFlags;
    placeOutline(d, contour, roi);

    // The outline's sub-pixel edge points, undistorted, fitted by an ellipse: for a sphere that is
    // exact, and it does not depend on where a threshold cuts the blurred edge. Where the edge
    // cannot be measured (too few points), the ellipse of equal moments of the mask stands in.
    std::optional<FruitMeasurement> fruit = fitEdges(w, bgr, contour, blobMask, roi, d, towards);
    if (!fruit)
        fruit = momentOutline(m, d);
    applySize(d, fruit);
    measureSkin(w, d, bgr, partMask, roi);
    d.confidence = config_.confidence(d);
    if (d.flags == kFlagNone && d.confidence < config_.minConfidence)
        d.flags |= kFlagLowConfidence;
    grade(d);
}

static double ellipseResidual(const cv::Moments& m, const std::vector<cv::Point>& contour) {
    {
        const MomentEllipse me = momentEllipse(m);
        // The moment ellipse scaled to the pixel count, and the outline's elliptic radius on it.
        const double l1 = me.l1, l2 = me.l2, angle = me.angle;
        const double k = std::sqrt(m.m00 / (std::numbers::pi * 4 * std::sqrt(l1 * l2)));
        const double a = 2 * std::sqrt(l1) * k, b = 2 * std::sqrt(l2) * k;
        const double ca = std::cos(angle), sa = std::sin(angle);
        const double mx = m.m10 / m.m00, my = m.m01 / m.m00;
        const std::size_t step = std::max<std::size_t>(1, contour.size() / 360);
        double sum = 0;
        int count = 0;
        for (std::size_t i = 0; i < contour.size(); i += step) {
            // Outline pixels are centres of boundary pixels: half a pixel inside the edge.
            const double dx = contour[i].x - mx, dy = contour[i].y - my;
            const double u = (ca * dx + sa * dy) / a, v = (-sa * dx + ca * dy) / b;
            const double r = std::sqrt(u * u + v * v) + 0.5 / std::sqrt(a * b);
            sum += (r - 1) * (r - 1);
            ++count;
        }
        return count > 0 ? std::sqrt(sum / count) : 0;
    }
}

std::array<float, 3> Detector::measureColour(Detection& d, const cv::Mat& bgr,
                                             const cv::Mat& partMask, const cv::Mat& blobMask,
                                             const cv::Rect& roi, double pixels) const {
    // The colour direction from the table to the fruit, for the sub-pixel edges: R - B (unit)
    // where neither is measured.
    std::array<float, 3> towards{-0.70710678f, 0.0f, 0.70710678f};
    {
        // The colour of its pixels, about 1500 of them (the share of fruit colours to 1.3 %).
        const int stride = std::max(1, int(std::sqrt(pixels / 1500.0)));
        std::array<double, 3> fruitSum{};
        int n = 0, inFruit = 0;
        for (int y = 0; y < partMask.rows; y += stride) {
            const uchar* pm = partMask.ptr<uchar>(y);
            const cv::Vec3b* px = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
            for (int x = 0; x < partMask.cols; x += stride) {
                if (!pm[x])
                    continue;
                for (int k = 0; k < 3; ++k)
                    fruitSum[std::size_t(k)] += px[x][k];
                ++n;
                inFruit +=
                    fruitColourCells_[TableColourModel::cellOf(px[x][0], px[x][1], px[x][2])];
            }
        }
        // The table's colour around it: the rectangle's pixels outside the blob.
        std::array<double, 3> tableSum{};
        int nt = 0;
        for (int y = 0; y < blobMask.rows; y += stride) {
            const uchar* bm = blobMask.ptr<uchar>(y);
            const cv::Vec3b* px = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
            for (int x = 0; x < blobMask.cols; x += stride)
                if (!bm[x]) {
                    for (int k = 0; k < 3; ++k)
                        tableSum[std::size_t(k)] += px[x][k];
                    ++nt;
                }
        }
        if (n > 0 && nt > 0) {
            double norm = 0;
            for (int k = 0; k < 3; ++k) {
                const double diff = fruitSum[std::size_t(k)] / n - tableSum[std::size_t(k)] / nt;
                towards[std::size_t(k)] = float(diff);
                norm += diff * diff;
            }
            norm = std::sqrt(norm);
            for (float& v : towards)
                v = norm > 1 ? float(v / norm) : 0.0f;
        }
        if (n > 0) {
            // Of its mean colour.
            const Lab c =
                bgrToLab(int(std::lround(fruitSum[0] / n)), int(std::lround(fruitSum[1] / n)),
                         int(std::lround(fruitSum[2] / n)));
            d.hueDeg = std::atan2(c.b, c.a) * 180.0 / std::numbers::pi;
            if (d.hueDeg < 0)
                d.hueDeg += 360;
            d.chroma = std::hypot(c.a, c.b);
            d.fruitColourShare = config_.colours.empty() ? 1.0 : double(inFruit) / n;
            if (d.fruitColourShare < config_.minFruitColourShare)
                d.flags |= kFlagNotFruit;
        }
    }
    return towards;
}

void Detector::placeOutline(Detection& d, const std::vector<cv::Point>& contour,
                            const cv::Rect& roi) const {
    regions::reserveFor(d.outline, contour.size());
    d.outline.resize(contour.size());
    for (std::size_t i = 0; i < contour.size(); ++i)
        d.outline[i] = contour[i] + roi.tl();
    const cv::Rect box =
        d.outline.empty() ? cv::Rect(roi.tl(), cv::Size(1, 1)) : cv::boundingRect(d.outline);
    // Cut by the edge of the picture (the frame's, or a letterbox bar's).
    const int margin = config_.borderMarginPx;
    const cv::Rect& picture = validFull_;
    if (box.x <= picture.x + margin || box.y <= picture.y + margin ||
        box.x + box.width >= picture.x + picture.width - margin ||
        box.y + box.height >= picture.y + picture.height - margin)
        d.flags |= kFlagPartial;
    d.diameterPx = 2.0 * std::sqrt(d.pixels / std::numbers::pi);
}

std::optional<FruitMeasurement> Detector::fitEdges(BlobWork& w, const cv::Mat& bgr,
                                                   const std::vector<cv::Point>& contour,
                                                   const cv::Mat& blobMask, const cv::Rect& roi,
                                                   const Detection& d,
                                                   const std::array<float, 3>& towards) const {
    std::optional<FruitMeasurement> fruit;
    if (edgePoints(w, bgr, contour, blobMask, roi, d.centroidPx, towards) >= 16) {
        regions::Ellipse e = regions::fitEllipseDirect(w.edges);
        // One pass of outlier rejection: points far off the first fit (a stem at the rim, a
        // neighbour's shadow) are dropped and the ellipse fitted again.
        if (e.valid) {
            const float ca = float(std::cos(e.angleRad)), sa = float(std::sin(e.angleRad));
            const float ax = float(e.a), ay = float(e.b);
            std::vector<float>& residual = w.residual;
            regions::reserveFor(residual, w.edges.size());
            regions::reserveFor(w.sorted, w.edges.size());
            residual.resize(w.edges.size());
            for (std::size_t i = 0; i < w.edges.size(); ++i) {
                const float dx = w.edges[i].x - float(e.cx), dy = w.edges[i].y - float(e.cy);
                const float u = (ca * dx + sa * dy) / ax, v = (-sa * dx + ca * dy) / ay;
                residual[i] = std::abs(std::sqrt(u * u + v * v) - 1.0f) * 0.5f * (ax + ay); // ~px
            }
            std::vector<float>& sorted = w.sorted;
            sorted = residual;
            std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
            const float limit = std::max(0.5f, 4.0f * sorted[sorted.size() / 2]);
            std::size_t kept = 0;
            for (std::size_t i = 0; i < w.edges.size(); ++i)
                if (residual[i] <= limit)
                    w.edges[kept++] = w.edges[i];
            if (kept >= 16 && kept < w.edges.size()) {
                w.edges.resize(kept);
                e = regions::fitEllipseDirect(w.edges);
            }
        }
        const Eigen::Vector2d centre = camera_.idealPixelToNormalized({e.cx, e.cy});
        const double area = std::numbers::pi * e.a * e.b / (camera_.fx * camera_.fy);
        const double ratio = e.a / std::max(1e-6, e.b);
        if (e.valid && std::isfinite(area) && area > 0 && ratio < 2.0)
            fruit = measureFruitNormalized(camera_, centre, area, config_.shape.mean);
        // The sphere inversion is exact for spheres only; the spheroid fitted to the edge points
        // is exact for the shape of a fruit, and measures each fruit's flattening where the
        // outline shows it.
        if (fruit && w.edges.size() <= 512) {
            w.edgesNormalized.clear();
            regions::reserveFor(w.edgesNormalized, w.edges.size());
            for (const cv::Point2f& q : w.edges)
                w.edgesNormalized.push_back(camera_.idealPixelToNormalized({q.x, q.y}));
            const auto spheroid = fitSpheroidOutline(
                camera_, w.edgesNormalized, *fruit, config_.shape,
                std::sqrt(camera_.fx * camera_.fy),
                {std::max(1.0, kEdgeFootprintPx / w.edgeSpacingPx), kEdgeSystematicPx});
            if (spheroid)
                fruit = spheroid;
        }
    }
    return fruit;
}

std::optional<FruitMeasurement> Detector::momentOutline(const cv::Moments& m,
                                                        const Detection& d) const {
    {
        const MomentEllipse me = momentEllipse(m);
        const double l1 = me.l1, l2 = me.l2, angle = me.angle;
        // Semi-axes of the uniform ellipse with these second moments, scaled to the pixel count.
        double a = 2 * std::sqrt(l1), b = 2 * std::sqrt(l2);
        const double k = std::sqrt(d.pixels / (std::numbers::pi * a * b));
        a *= k;
        b *= k;
        constexpr int kOutline = 72;
        // A polygon inscribed in the ellipse loses a fraction of its area: circumscribe it instead.
        const double grow = 1.0 / std::sqrt(std::sin(2 * std::numbers::pi / kOutline) * kOutline /
                                            (2 * std::numbers::pi));
        std::array<Eigen::Vector2d, kOutline> ellipse;
        const double ca = std::cos(angle), sa = std::sin(angle);
        for (int i = 0; i < kOutline; ++i) {
            const double t = 2 * std::numbers::pi * i / kOutline;
            const double ex = grow * a * std::cos(t), ey = grow * b * std::sin(t);
            ellipse[i] = d.centroidPx + Eigen::Vector2d(ca * ex - sa * ey, sa * ex + ca * ey);
        }
        return measureFruitOutline(camera_, ellipse, config_.shape.mean);
    }
}

void Detector::applySize(Detection& d, std::optional<FruitMeasurement> fruit) const {
    if (!camera_.metric) {
        // No scale: the outline in pixels is the measurement; sizes against the frame.
        const double shorter = std::min(validFull_.width, validFull_.height);
        if (d.diameterPx < config_.minDiameterFraction * shorter)
            d.flags |= kFlagTooSmall;
        if (d.diameterPx > config_.maxDiameterFraction * shorter)
            d.flags |= kFlagTooLarge;
        fruit.reset();
    }
    if (fruit) {
        d.located = true;
        d.tableMm = fruit->centreTableMm;
        d.diameterMm = fruit->diameterMm;
        d.flattening = fruit->flattening;
        d.flatteningSigma = fruit->flatteningSigma;
        if (d.diameterMm < config_.minDiameterMm)
            d.flags |= kFlagTooSmall;
        if (d.diameterMm > config_.maxDiameterMm)
            d.flags |= kFlagTooLarge;
    }
}

void Detector::grade(Detection& d) const {
    Measurement m;
    m.located = d.located;
    m.scaled = !camera_.generic;
    m.diameterMm = d.diameterMm;
    m.sensorAreaMm2 = d.sensorAreaMm2;
    m.flattening = d.flattening;
    m.hueDeg = d.hueDeg;
    m.chroma = d.chroma;
    m.colourMeasured = d.colour.measured;
    m.stage = int(d.colour.stage);
    m.cci = d.colour.cci;
    const GradeResult r = grader_->grade(m);
    d.grade = r.grade;
    d.color = r.colour;
}

std::string Detector::gradeName(const Detection& d) const {
    return grader_->gradeName(d.grade, d.located);
}

} // namespace sorter
