// Detection: segment on a reduced copy by colour, then measure each blob at full resolution on its
// own region. Touching fruit are split along the radical axis of their inscribed circles (a power
// diagram of the distance transform's peaks), which is where two touching spheres' images meet.
#include "Detector.h"

#include "core/FruitGeometry.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

namespace sorter {
namespace {

// Chroma (R - B) / (R + G + B) scaled so that fruit (0.45 - 0.7) spans most of the 8-bit range.
constexpr double kChromaScale = 320.0;

// Along the outline, the stretch of image one edge point is read from: three parallel rays a pixel
// apart, each interpolated bilinearly. Edge points closer than this share their errors.
constexpr double kEdgeFootprintPx = 3.0;
// What the rim correction leaves of an edge's shift: first order in the darkening slope, it
// leaves about a tenth of a pixel (the mean diameter comes out 0.25 mm, 0.14 px of radius, short
// at 1000 x 750), and that part differs around a fruit lit from one side.
constexpr double kEdgeSystematicPx = 0.1;

// kChromaScale / (R + G + B + 3) for every possible sum: a multiply per pixel instead of a divide.
const std::array<float, 3 * 255 + 1>& chromaScaleTable() {
    static const std::array<float, 3 * 255 + 1> table = [] {
        std::array<float, 3 * 255 + 1> t{};
        for (std::size_t s = 0; s < t.size(); ++s)
            t[s] = float(kChromaScale / (double(s) + 3.0));
        return t;
    }();
    return table;
}

void chromaFeature(const cv::Mat& bgr, cv::Mat& out) {
    out.create(bgr.size(), CV_8U);
    const auto& scale = chromaScaleTable();
    cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            const auto* in = bgr.ptr<cv::Vec3b>(y);
            auto* o = out.ptr<uchar>(y);
            for (int x = 0; x < bgr.cols; ++x) {
                const int b = in[x][0], g = in[x][1], r = in[x][2];
                const int diff = r - b;
                o[x] = diff <= 0
                           ? 0
                           : static_cast<uchar>(std::min(255.0f, float(diff) * scale[r + g + b]));
            }
        }
    });
}

// The next element of `v` to fill, reset but keeping its outline buffer; appended when needed.
Detection& nextSlot(std::vector<Detection>& v, std::size_t& used) {
    if (used == v.size())
        v.emplace_back();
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
    if (medianAperture != 0 &&
        (medianAperture < 3 || medianAperture % 2 == 0 || medianAperture > 15))
        return "median aperture must be 0 (off) or an odd number from 3 to 15";
    if (workingWidth < 160)
        return "working width must be at least 160 px";
    if (!(minSolidity > 0 && minSolidity <= 1) || !(minEllipticity > 0 && minEllipticity <= 1))
        return "minimum solidity and ellipticity must be in (0, 1]";
    if (!(minChroma > 0 && minChroma < 1))
        return "minimum chroma must be between 0 and 1";
    if (!(minDiameterMm >= 0 && maxDiameterMm > minDiameterMm))
        return "diameter limits must satisfy 0 <= min < max";
    if (!(centreHeightRatio > 0 && centreHeightRatio <= 2))
        return "centre height ratio must be in (0, 2]";
    if (!(centreHeightSigma >= 0 && centreHeightSigma <= 0.5))
        return "centre height spread must be in [0, 0.5]";
    if (const std::string p = paper.validate(); !p.empty())
        return p;
    if (mode == GradingMode::Physical)
        return table.validate();
    return {};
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
    return names;
}

Detector::Detector(const CameraModel& camera, const DetectorConfig& config)
    : baseCamera_(camera), camera_(camera), config_(config) {}

void Detector::setCamera(const CameraModel& camera) {
    baseCamera_ = camera;
    camera_ = camera;
}

std::string Detector::prepareCamera(const cv::Size& size) {
    if (size.width == camera_.imageWidth && size.height == camera_.imageHeight)
        return {};
    // Same sensor, other resolution (binning or scaling): the aspect ratio must agree.
    const double aspectFrame = double(size.width) / size.height;
    const double aspectCamera = double(baseCamera_.imageWidth) / baseCamera_.imageHeight;
    if (std::abs(aspectFrame / aspectCamera - 1.0) > 0.005)
        return "the frame is " + std::to_string(size.width) + " x " + std::to_string(size.height) +
               " but the camera model is " + std::to_string(baseCamera_.imageWidth) + " x " +
               std::to_string(baseCamera_.imageHeight) +
               " (another aspect ratio): use the calibration of this camera mode";
    camera_ = baseCamera_.scaledTo(size.width, size.height);
    return {};
}

std::string Detector::detect(const cv::Mat& bgr, std::vector<Detection>& out) {
    // `out` keeps its elements (and their outline buffers) from frame to frame: it is only resized.
    std::size_t used = 0;
    std::string err = detectInto(bgr, out, used);
    out.resize(err.empty() ? used : 0);
    return err;
}

std::string Detector::detectInto(const cv::Mat& bgr, std::vector<Detection>& out,
                                 std::size_t& used) {
    timings_ = {};
    if (bgr.empty())
        return "the frame is empty (no image data)";
    if (bgr.type() != CV_8UC3)
        return bgr.channels() == 1
                   ? "the frame has one channel: sorting by colour needs a colour (BGR) image"
                   : "the frame must be an 8-bit, 3-channel BGR image";
    if (bgr.cols < 64 || bgr.rows < 48)
        return "the frame is too small (at least 64 x 48 px)";
    if (const std::string bad = config_.validate(); !bad.empty())
        return "detector settings: " + bad;
    if (const std::string bad = prepareCamera(bgr.size()); !bad.empty())
        return bad;

    const auto start = std::chrono::steady_clock::now();
    auto t = start;
    factor_ = std::max(1, int(std::lround(double(bgr.cols) / config_.workingWidth)));
    const int factor = factor_;
    const cv::Mat* working = &bgr;
    if (factor > 1) {
        // Every factor-th pixel: segmentation only has to find the blobs (the median filter takes
        // the sampling noise); measuring happens at full resolution. Averaging would read every
        // pixel.
        cv::resize(bgr, small_, cv::Size(bgr.cols / factor, bgr.rows / factor), 0, 0,
                   cv::INTER_NEAREST);
        working = &small_;
    }
    timings_.reduceMs = msSince(t);

    chromaFeature(*working, feature_);
    timings_.featureMs = msSince(t);

    const cv::Mat* raw = &feature_;
    if (config_.medianAperture > 0) {
        cv::medianBlur(feature_, filtered_, config_.medianAperture);
        raw = &filtered_;
    }
    timings_.medianMs = msSince(t);

    const cv::Mat* segmentOn = raw;
    if (config_.equalization == Equalization::Global) {
        cv::equalizeHist(*raw, featureEq_);
        segmentOn = &featureEq_;
    } else if (config_.equalization == Equalization::Clahe) {
        cv::Ptr<cv::CLAHE> clahe = cv::createCLAHE(2.0, cv::Size(8, 8));
        clahe->apply(*raw, featureEq_);
        segmentOn = &featureEq_;
    }
    timings_.equalizeMs = msSince(t);

    // Otsu on the (equalised) feature, gated by the chroma floor on the raw feature. The
    // full-resolution threshold sits midway between fruit and table in raw chroma, which keeps
    // blurred edges at their true place whatever the equalisation did.
    const double floorRaw = config_.minChroma * kChromaScale;
    double fruitMean = 0, tableMean = 0;
    const double otsu =
        cv::threshold(*segmentOn, mask_, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    if (segmentOn == raw) {
        // One threshold: mask and both means follow from the histogram of the feature.
        const double level = std::max(otsu, floorRaw);
        if (level > otsu)
            cv::threshold(*raw, mask_, level, 255, cv::THRESH_BINARY);
        std::array<double, 256> hist{};
        for (int y = 0; y < raw->rows; ++y) {
            const uchar* p = raw->ptr<uchar>(y);
            for (int x = 0; x < raw->cols; ++x)
                hist[p[x]] += 1;
        }
        double nf = 0, sf = 0, nt = 0, st = 0;
        for (int v = 0; v < 256; ++v)
            (v > level ? nf : nt) += hist[v], (v > level ? sf : st) += v * hist[v];
        fruitMean = nf > 0 ? sf / nf : 0;
        tableMean = nt > 0 ? st / nt : 0;
    } else {
        cv::threshold(*raw, floorMask_, floorRaw, 255, cv::THRESH_BINARY);
        cv::bitwise_and(mask_, floorMask_, mask_);
        fruitMean = cv::mean(*raw, mask_)[0];
        cv::bitwise_not(mask_, floorMask_); // now the table
        tableMean = cv::mean(*raw, floorMask_)[0];
    }
    const double thresholdRaw = std::max(floorRaw, 0.5 * (fruitMean + tableMean));
    timings_.segmentMs = msSince(t);

    contours_.clear();
    cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    timings_.contoursMs = msSince(t);

    if (cv::countNonZero(mask_) > 0) {
        // Blobs smaller than a quarter of the smallest fruit's image at this scale are noise.
        const double mmPerPx = camera_.heightAboveTableMm() / camera_.fx * factor;
        const double minBlobPx =
            0.25 * std::numbers::pi * std::pow(0.5 * config_.minDiameterMm / mmPerPx, 2) * 0.25;
        blobs_.clear();
        for (std::vector<cv::Point>& c : contours_) {
            if (cv::contourArea(c) < minBlobPx)
                continue;
            if (factor > 1)
                for (cv::Point& p : c)
                    p = p * factor; // nearest sampling took the block's first pixel
            blobs_.push_back(int(&c - contours_.data()));
        }
        // Blobs are measured in parallel, each with scratch of its own kept from frame to frame;
        // results are joined in blob order, so the output does not depend on the scheduling.
        if (work_.size() < blobs_.size())
            work_.resize(blobs_.size());
        cv::parallel_for_(cv::Range(0, int(blobs_.size())), [&](const cv::Range& r) {
            for (int i = r.start; i < r.end; ++i) {
                work_[i].used = 0;
                measureBlob(work_[i], bgr, blobs_[i], thresholdRaw);
            }
        });
        for (std::size_t i = 0; i < blobs_.size(); ++i)
            for (std::size_t j = 0; j < work_[i].used; ++j)
                nextSlot(out, used) = work_[i].found[j]; // copy-assign: reuses the outline buffer
    }
    timings_.measureMs = msSince(t);
    timings_.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return {};
}

void Detector::measureBlob(BlobWork& w, const cv::Mat& bgr, int blob, double thresholdRaw) const {
    const std::vector<cv::Point>& contour = contours_[blob];
    const int factor = factor_; // set by detectInto for this frame
    const int pad = 2 * factor + 4;
    cv::Rect roi = cv::boundingRect(contour);
    roi.x -= pad;
    roi.y -= pad;
    roi.width += 2 * pad;
    roi.height += 2 * pad;
    roi &= cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (roi.empty())
        return;

    // Full-resolution mask of this blob. The working contour is good to a working pixel and a
    // half: inside a band that wide around it the chroma decides; within the band's inner side the
    // pixel is fruit (holes would be filled anyway); beyond its outer side it is not this blob's
    // (a neighbour reaching into the rectangle is not counted). Chroma is computed in the band
    // only.
    const int band = 3 * factor + 2;
    w.gate.create(roi.size(), CV_8U);
    w.gate.setTo(0);
    cv::drawContours(w.gate, contours_, blob, 2, cv::FILLED, cv::LINE_8, cv::noArray(), INT_MAX,
                     -roi.tl());
    cv::drawContours(w.gate, contours_, blob, 1, band, cv::LINE_8, cv::noArray(), INT_MAX,
                     -roi.tl());
    w.mask.create(roi.size(), CV_8U);
    const auto& scale = chromaScaleTable();
    const float cut = float(thresholdRaw);
    for (int y = 0; y < roi.height; ++y) {
        const uchar* g = w.gate.ptr<uchar>(y);
        const auto* in = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
        uchar* m = w.mask.ptr<uchar>(y);
        for (int x = 0; x < roi.width; ++x) {
            if (g[x] != 1) {
                m[x] = g[x] == 2 ? 255 : 0;
                continue;
            }
            const int b = in[x][0], gg = in[x][1], r = in[x][2];
            const int diff = r - b;
            m[x] = diff > 0 && std::min(255.0f, float(diff) * scale[r + gg + b]) > cut ? 255 : 0;
        }
    }
    if (factor > 1) {
        cv::medianBlur(w.mask, w.filtered, 3); // sensor noise at full resolution; not in place
        std::swap(w.mask, w.filtered);
    }

    // Fill holes (highlight, calyx) by filling the outer contours; drop specks.
    w.contours.clear();
    cv::findContours(w.mask, w.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (w.contours.empty())
        return;
    double largest = 0;
    int largestIndex = 0;
    for (std::size_t i = 0; i < w.contours.size(); ++i) {
        const double a = cv::contourArea(w.contours[i]);
        if (a > largest) {
            largest = a;
            largestIndex = int(i);
        }
    }
    w.mask.setTo(0);
    cv::drawContours(w.mask, w.contours, largestIndex, 255, cv::FILLED);
    cv::convexHull(w.contours[largestIndex], w.hull);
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
        measurePart(w, bgr, w.mask, w.mask, roi, std::min(solidity, ellipticity), suspicious);
        return;
    }

    // Touching fruit: one inscribed circle per distance-transform peak region.
    cv::distanceTransform(w.mask, w.dist, cv::DIST_L2, cv::DIST_MASK_5);
    double maxDist = 0;
    cv::minMaxLoc(w.dist, nullptr, &maxDist);
    // Raise the level until the peaks separate: overlapping images (one fruit partly hiding its
    // neighbour) have a high saddle between their peaks.
    int n = 0;
    for (double level : {0.45, 0.55, 0.65, 0.75, 0.85}) {
        cv::compare(w.dist, level * maxDist, w.peaks, cv::CMP_GT);
        n = cv::connectedComponents(w.peaks, w.peakLabels, 8, CV_32S) - 1;
        if (n >= 2)
            break;
    }
    if (n < 2) {
        measurePart(w, bgr, w.mask, w.mask, roi, solidity, true);
        return;
    }
    // One circle (x, y, radius) per peak region: its highest point.
    w.circles.assign(n, cv::Vec3f(0, 0, 0));
    for (int y = 0; y < w.dist.rows; ++y) {
        const float* dd = w.dist.ptr<float>(y);
        const int* l = w.peakLabels.ptr<int>(y);
        for (int x = 0; x < w.dist.cols; ++x)
            if (l[x] > 0 && dd[x] > w.circles[l[x] - 1][2])
                w.circles[l[x] - 1] = cv::Vec3f(float(x), float(y), dd[x]);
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
    n = int(w.kept.size());
    if (n < 2) {
        measurePart(w, bgr, w.mask, w.mask, roi, solidity, true);
        return;
    }
    // Power diagram: each fruit pixel goes to the circle of least |p - c|^2 - r^2.
    w.parts.create(w.mask.size(), CV_8U);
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
        }
    }
    for (int k = 0; k < n; ++k) {
        cv::compare(w.parts, k + 1, w.part, cv::CMP_EQ);
        cv::findContours(w.part, w.partContours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        if (w.partContours.empty())
            continue;
        std::size_t big = 0;
        for (std::size_t i = 1; i < w.partContours.size(); ++i)
            if (cv::contourArea(w.partContours[i]) > cv::contourArea(w.partContours[big]))
                big = i;
        cv::convexHull(w.partContours[big], w.hull);
        const double partHull = cv::contourArea(w.hull);
        const double s = partHull > 0 ? cv::contourArea(w.partContours[big]) / partHull : 0;
        measurePart(w, bgr, w.part, w.mask, roi, s, s < config_.minSolidity - 0.03);
    }
}

namespace {

// R - B at a sub-pixel position (bilinear): linear in how much of a pixel the fruit covers, so a
// blurred edge is a blurred step of this feature whatever the fruit's shading.
float redMinusBlue(const cv::Mat& bgr, float x, float y) {
    const int x0 = std::clamp(int(std::floor(x)), 0, bgr.cols - 2);
    const int y0 = std::clamp(int(std::floor(y)), 0, bgr.rows - 2);
    const float fx = std::clamp(x - x0, 0.0f, 1.0f), fy = std::clamp(y - y0, 0.0f, 1.0f);
    const cv::Vec3b* r0 = bgr.ptr<cv::Vec3b>(y0) + x0;
    const cv::Vec3b* r1 = bgr.ptr<cv::Vec3b>(y0 + 1) + x0;
    auto f = [](const cv::Vec3b& p) { return float(p[2]) - float(p[0]); };
    return (f(r0[0]) * (1 - fx) + f(r0[1]) * fx) * (1 - fy) +
           (f(r1[0]) * (1 - fx) + f(r1[1]) * fx) * fy;
}

} // namespace

int Detector::edgePoints(BlobWork& w, const cv::Mat& bgr, const std::vector<cv::Point>& contour,
                         const cv::Mat& blobMask, const cv::Rect& roi,
                         const Eigen::Vector2d& centroid) const {
    w.edges.clear();
    if (contour.size() < 8)
        return 0;
    constexpr int kMaxPoints = 180;
    constexpr float kHalfSpan = 6.0f, kStep = 0.5f; // profile: +-6 px in half-pixel steps
    constexpr int kSamples = int(2 * kHalfSpan / kStep) + 1;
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
                sum += redMinusBlue(bgr, px + s * dir.x() + t * across.x(),
                                    py + s * dir.y() + t * across.y());
            profile[k] = sum / 3.0f;
        }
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
                acc +=
                    kernel[j + kTaps] * profile[k - j]; // positive where the feature falls outward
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
            continue;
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
        const auto ideal = camera_.pixelToNormalized({px + s * dir.x(), py + s * dir.y()});
        if (!ideal)
            continue;
        // Ideal pinhole pixels: the sphere's outline is an exact ellipse here.
        w.edges.emplace_back(
            float(camera_.fx * ideal->x() + camera_.skew * ideal->y() + camera_.cx),
            float(camera_.fy * ideal->y() + camera_.cy));
    }
    return int(w.edges.size());
}

void Detector::measurePart(BlobWork& w, const cv::Mat& bgr, const cv::Mat& partMask,
                           const cv::Mat& blobMask, const cv::Rect& roi, double solidity,
                           bool merged) const {
    const cv::Moments m = cv::moments(partMask, true);
    if (m.m00 <= 0)
        return;
    const cv::Size frame = bgr.size();
    Detection& d = nextSlot(w.found, w.used);
    d.pixels = m.m00;
    d.centroidPx = {roi.x + m.m10 / m.m00, roi.y + m.m01 / m.m00};
    d.sensorAreaMm2 = sensorAreaMm2(d.pixels, camera_.pixelPitchXMm, camera_.pixelPitchYMm);
    d.confidence = std::clamp(solidity, 0.0, 1.0);
    if (merged)
        d.flags |= kFlagMerged;

    cv::findContours(partMask, w.partContours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    w.contour.clear();
    if (!w.partContours.empty())
        w.contour =
            *std::max_element(w.partContours.begin(), w.partContours.end(),
                              [](const auto& a, const auto& b) { return a.size() < b.size(); });
    const std::vector<cv::Point>& contour = w.contour;
    d.outline.resize(contour.size());
    for (std::size_t i = 0; i < contour.size(); ++i)
        d.outline[i] = contour[i] + roi.tl();
    const cv::Rect box =
        d.outline.empty() ? cv::Rect(roi.tl(), cv::Size(1, 1)) : cv::boundingRect(d.outline);
    const int margin = config_.borderMarginPx;
    if (box.x <= margin || box.y <= margin || box.x + box.width >= frame.width - margin ||
        box.y + box.height >= frame.height - margin)
        d.flags |= kFlagPartial;

    // The outline's sub-pixel edge points, undistorted, fitted by an ellipse: for a sphere that is
    // exact, and it does not depend on where a threshold cuts the blurred edge. Where the edge
    // cannot be measured (too few points), the ellipse of equal moments of the mask stands in.
    std::optional<FruitMeasurement> fruit;
    if (edgePoints(w, bgr, contour, blobMask, roi, d.centroidPx) >= 16) {
        cv::RotatedRect e = cv::fitEllipseDirect(w.edges);
        // One pass of outlier rejection: points far off the first fit (a stem at the rim, a
        // neighbour's shadow) are dropped and the ellipse fitted again.
        {
            const float ca = std::cos(e.angle * float(CV_PI / 180)),
                        sa = std::sin(e.angle * float(CV_PI / 180));
            const float ax = 0.5f * e.size.width, ay = 0.5f * e.size.height;
            std::vector<float>& residual = w.residual;
            residual.resize(w.edges.size());
            for (std::size_t i = 0; i < w.edges.size(); ++i) {
                const float dx = w.edges[i].x - e.center.x, dy = w.edges[i].y - e.center.y;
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
                e = cv::fitEllipseDirect(w.edges);
            }
        }
        const double yn = (e.center.y - camera_.cy) / camera_.fy;
        const Eigen::Vector2d centre((e.center.x - camera_.cx - camera_.skew * yn) / camera_.fx,
                                     yn);
        const double area =
            std::numbers::pi * 0.25 * e.size.width * e.size.height / (camera_.fx * camera_.fy);
        const double ratio = std::max(e.size.width, e.size.height) /
                             std::max(1e-6f, std::min(e.size.width, e.size.height));
        if (std::isfinite(area) && area > 0 && ratio < 2.0)
            fruit = measureFruitNormalized(camera_, centre, area, config_.centreHeightRatio);
        // The sphere inversion is exact for spheres only; the spheroid fitted to the edge points
        // is exact for the shape of a fruit, and measures each fruit's flattening where the
        // outline shows it.
        if (fruit && w.edges.size() <= 512) {
            w.edgesNormalized.clear();
            for (const cv::Point2f& q : w.edges) {
                const double y = (q.y - camera_.cy) / camera_.fy;
                w.edgesNormalized.emplace_back((q.x - camera_.cx - camera_.skew * y) / camera_.fx,
                                               y);
            }
            const auto spheroid = fitSpheroidOutline(
                camera_, w.edgesNormalized, *fruit,
                {config_.centreHeightRatio, config_.centreHeightSigma},
                std::sqrt(camera_.fx * camera_.fy),
                {std::max(1.0, kEdgeFootprintPx / w.edgeSpacingPx), kEdgeSystematicPx});
            if (spheroid)
                fruit = spheroid;
        }
    }
    if (!fruit) {
        const double cxx = m.mu20 / m.m00, cyy = m.mu02 / m.m00, cxy = m.mu11 / m.m00;
        const double mean = 0.5 * (cxx + cyy),
                     diff = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
        const double l1 = mean + diff, l2 = std::max(mean - diff, 1e-12);
        const double angle = 0.5 * std::atan2(2 * cxy, cxx - cyy);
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
        fruit = measureFruitOutline(camera_, ellipse, config_.centreHeightRatio);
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
    grade(d);
}

void Detector::grade(Detection& d) const {
    if (config_.mode == GradingMode::Paper) {
        const auto c = gradeBySensorArea(d.sensorAreaMm2, config_.paper);
        d.grade = c ? static_cast<int>(*c) : -1;
        d.color = c ? colorOf(*c) : kUngradedColor;
    } else {
        d.grade = d.located ? config_.table.classify(d.diameterMm) : -1;
        d.color = d.grade >= 0 ? config_.table.grades[d.grade].color : kUngradedColor;
    }
}

std::string Detector::gradeName(const Detection& d) const {
    if (config_.mode == GradingMode::Paper)
        return d.grade >= 0 && d.grade <= 2 ? toString(static_cast<SizeClass>(d.grade))
                                            : "ungraded";
    return d.grade >= 0 && d.grade < int(config_.table.grades.size())
               ? config_.table.grades[d.grade].name
               : "out_of_grade";
}

} // namespace sorter
