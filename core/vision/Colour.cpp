// CIELAB, the black body's light, white balance and a skin's colour classes and stage.
#include "core/vision/Colour.h"

#include "core/Text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sorter {
namespace {

const std::array<float, 256>& linearTable() {
    static const std::array<float, 256> t = [] {
        std::array<float, 256> out{};
        for (int v = 0; v < 256; ++v)
            out[std::size_t(v)] = float(srgbToLinear(v / 255.0));
        return out;
    }();
    return t;
}

double labF(double t) {
    constexpr double kDelta = 6.0 / 29.0;
    return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0;
}
double labFInverse(double f) {
    constexpr double kDelta = 6.0 / 29.0;
    return f > kDelta ? f * f * f : 3 * kDelta * kDelta * (f - 4.0 / 29.0);
}

constexpr double kXn = 0.95047, kZn = 1.08883; // D65, Y = 1

float median(std::vector<float>& v) {
    if (v.empty())
        return 0;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
}

} // namespace

float srgbToLinear(int level8) {
    return linearTable()[std::size_t(std::clamp(level8, 0, 255))];
}

double srgbToLinear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linearToSrgb(double c) {
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

Lab linearRgbToLab(double r, double g, double b) {
    const double x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / kXn;
    const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    const double z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / kZn;
    const double fx = labF(x), fy = labF(y), fz = labF(z);
    return {float(116 * fy - 16), float(500 * (fx - fy)), float(200 * (fy - fz))};
}

Eigen::Vector3d labToLinearRgb(const Lab& c) {
    const double fy = (c.L + 16.0) / 116.0, fx = fy + c.a / 500.0, fz = fy - c.b / 200.0;
    const Eigen::Vector3d xyz(kXn * labFInverse(fx), labFInverse(fy), kZn * labFInverse(fz));
    Eigen::Matrix3d m;
    m << 0.4124564, 0.3575761, 0.1804375, 0.2126729, 0.7151522, 0.0721750, 0.0193339, 0.1191920,
        0.9503041;
    return m.inverse() * xyz;
}

double hueDegOf(const Lab& c) {
    double h = std::atan2(double(c.b), double(c.a)) * 180.0 / std::numbers::pi;
    return h < 0 ? h + 360.0 : h;
}

double chromaOf(const Lab& c) {
    return std::hypot(double(c.a), double(c.b));
}

double citrusColourIndex(const Lab& c) {
    if (c.L == 0 || c.b == 0)
        return std::numeric_limits<double>::quiet_NaN();
    return 1000.0 * c.a / (double(c.L) * c.b);
}

Eigen::Vector3d blackbodyGainsLinear(double kelvin) {
    const double T = std::clamp(kelvin, 1667.0, 25000.0);
    const double T2 = T * T, T3 = T2 * T;
    const double x = T <= 4000 ? -0.2661239e9 / T3 - 0.2343589e6 / T2 + 0.8776956e3 / T + 0.179910
                               : -3.0258469e9 / T3 + 2.1070379e6 / T2 + 0.2226347e3 / T + 0.240390;
    const double x2 = x * x, x3 = x2 * x;
    const double y = T <= 2222   ? -1.1063814 * x3 - 1.34811020 * x2 + 2.18555832 * x - 0.20219683
                     : T <= 4000 ? -0.9549476 * x3 - 1.37418593 * x2 + 2.09137015 * x - 0.16748867
                                 : 3.0817580 * x3 - 5.87338670 * x2 + 3.75112997 * x - 0.37001483;
    const Eigen::Vector3d xyz(x / y, 1.0, (1.0 - x - y) / y);
    Eigen::Matrix3d toRgb;
    toRgb << 3.2404542, -1.5371385, -0.4985314, -0.9692660, 1.8760108, 0.0415560, 0.0556434,
        -0.2040259, 1.0572252;
    const Eigen::Vector3d white = toRgb * Eigen::Vector3d(kXn, 1.0, kZn);
    Eigen::Vector3d g = (toRgb * xyz).cwiseQuotient(white).cwiseMax(1e-6);
    return g / g.maxCoeff();
}

const char* toString(TomatoStage stage) {
    switch (stage) {
    case TomatoStage::Green:
        return "green";
    case TomatoStage::Breakers:
        return "breakers";
    case TomatoStage::Turning:
        return "turning";
    case TomatoStage::Pink:
        return "pink";
    case TomatoStage::LightRed:
        return "light_red";
    case TomatoStage::Red:
        return "red";
    }
    return "green";
}

std::optional<TomatoStage> tomatoStageFromString(const std::string& text) {
    for (int s = 0; s < kTomatoStages; ++s)
        if (text == toString(TomatoStage(s)))
            return TomatoStage(s);
    return std::nullopt;
}

std::string ColourConfig::validate() const {
    for (const double b : hueBoundsDeg)
        if (!std::isfinite(b))
            return said("Colour",
                        QT_TRANSLATE_NOOP("Colour", "colour class bounds must be numbers"));
    if (!(0 < hueBoundsDeg[0] && hueBoundsDeg[0] < hueBoundsDeg[1] &&
          hueBoundsDeg[1] < hueBoundsDeg[2] && hueBoundsDeg[2] < 200))
        return said("Colour",
                    QT_TRANSLATE_NOOP(
                        "Colour",
                        "colour class bounds must rise from red to green, between 0 and 200 deg"));
    if (!(minChroma >= 0 && minChroma < 100))
        return said(
            "Colour",
            QT_TRANSLATE_NOOP("Colour",
                              "the least chroma of a counted colour must be between 0 and 100"));
    if (!(breakShare > 0 && breakShare < 0.1))
        return said("Colour", QT_TRANSLATE_NOOP(
                                  "Colour", "a definite break must be a share between 0 and 0.10"));
    if (tableWhite && !(tableWhite->minCoeff() > 0 && tableWhite->maxCoeff() <= 1.0))
        return said("Colour",
                    QT_TRANSLATE_NOOP(
                        "Colour", "the table's calibrated colour must be linear sRGB in (0, 1]"));
    if (greyCardPx && !(greyCardPx->width >= 4 && greyCardPx->height >= 4 && greyCardPx->x >= 0 &&
                        greyCardPx->y >= 0 && greyCardPx->x <= 100000 && greyCardPx->y <= 100000 &&
                        greyCardPx->width <= 100000 && greyCardPx->height <= 100000))
        return said("Colour", QT_TRANSLATE_NOOP("Colour", "the grey card's rectangle must lie in "
                                                          "the picture, at least 4 x 4 pixels"));
    if (!(driftWarnDeltaE > 0))
        return said(
            "Colour",
            QT_TRANSLATE_NOOP("Colour", "the table colour drift warning must be above 0 Delta E"));
    for (const std::string& n : classNames)
        if (n.empty())
            return said("Colour", QT_TRANSLATE_NOOP("Colour", "every colour class needs a name"));
    return {};
}

int ColourConfig::classOf(const Lab& c) const {
    if (chromaOf(c) < minChroma)
        return -1;
    const double h = hueDegOf(c);
    if (h >= 300 || h < hueBoundsDeg[0])
        return kClassRed;
    if (h < hueBoundsDeg[1])
        return kClassPink;
    if (h < hueBoundsDeg[2])
        return kClassYellow;
    if (h < 200)
        return kClassGreen;
    return -1;
}

ColourConfig ColourConfig::forOranges() {
    ColourConfig c;
    c.classNames = {"red", "orange", "yellow", "green"};
    return c;
}

std::array<double, kColourClasses - 1>
fitHueBounds(const std::vector<ColourSample>& samples,
             const std::array<double, kColourClasses - 1>& current) {
    std::array<std::vector<double>, kColourClasses> hues;
    for (const ColourSample& s : samples)
        if (s.colourClass >= 0 && s.colourClass < kColourClasses && std::isfinite(s.hueDeg))
            hues[std::size_t(s.colourClass)].push_back(s.hueDeg >= 300 ? s.hueDeg - 360 : s.hueDeg);
    std::array<double, kColourClasses - 1> out = current;
    auto mean = [](const std::vector<double>& v) {
        double sum = 0;
        for (double x : v)
            sum += x;
        return sum / double(v.size());
    };
    for (int k = 0; k + 1 < kColourClasses; ++k) {
        const std::vector<double>&lo = hues[std::size_t(k)], &hi = hues[std::size_t(k + 1)];
        if (lo.empty() || hi.empty())
            continue;
        const double top = *std::max_element(lo.begin(), lo.end());
        const double bottom = *std::min_element(hi.begin(), hi.end());
        out[std::size_t(k)] = top < bottom ? 0.5 * (top + bottom) : 0.5 * (mean(lo) + mean(hi));
    }
    ColourConfig check;
    check.hueBoundsDeg = out;
    return check.validate().empty() ? out : current;
}

StageShares stageShares(const std::array<double, kColourClasses>& share) {
    StageShares s;
    s.red = share[kClassRed];
    s.pinkRed = s.red + share[kClassPink];
    s.changed = s.pinkRed + share[kClassYellow];
    return s;
}

TomatoStage tomatoStage(const StageShares& s, double breakShare) {
    if (s.red > 0.90)
        return TomatoStage::Red;
    if (s.pinkRed > 0.60)
        return TomatoStage::LightRed;
    if (s.pinkRed > 0.30)
        return TomatoStage::Pink;
    if (s.changed > 0.10)
        return TomatoStage::Turning;
    if (s.changed >= breakShare)
        return TomatoStage::Breakers;
    return TomatoStage::Green;
}

double stageMargin(const StageShares& s, double breakShare) {
    // The bounds each share is held against on the way down the stages.
    double m = std::abs(s.red - 0.90);
    m = std::min(m, std::abs(s.pinkRed - 0.60));
    m = std::min(m, std::abs(s.pinkRed - 0.30));
    m = std::min(m, std::abs(s.changed - 0.10));
    m = std::min(m, std::abs(s.changed - breakShare));
    return m;
}

namespace {
double luminance(const Eigen::Vector3d& linear) {
    return 0.2126729 * linear.x() + 0.7151522 * linear.y() + 0.0721750 * linear.z();
}
} // namespace

GreyCardReading readGreyCard(const cv::Mat& bgr, const cv::Rect& cardPx) {
    GreyCardReading out;
    if (bgr.empty() || bgr.type() != CV_8UC3 || cardPx.width < 4 || cardPx.height < 4 ||
        (cardPx & cv::Rect(0, 0, bgr.cols, bgr.rows)) != cardPx) {
        out.reason = said("Colour", QT_TRANSLATE_NOOP("Colour", "the grey card's rectangle leaves "
                                                                "the picture: set it again"));
        return out;
    }
    const int dx = cardPx.width / 10, dy = cardPx.height / 10;
    const cv::Rect inner(cardPx.x + dx, cardPx.y + dy, cardPx.width - 2 * dx,
                         cardPx.height - 2 * dy);
    // At most about 2000 pixels, evenly spread, summed in linear light over a grid of 6 x 6
    // cells: whether the card is of one colour is told by the cells' means (sensor noise
    // averages out in a cell; a fruit or a hand on the card shifts whole cells).
    constexpr int kCells = 6;
    const int stride = std::max(1, int(std::sqrt(double(inner.area()) / 2000.0)));
    std::array<Eigen::Vector3d, kCells * kCells> cellSum;
    std::array<int, kCells * kCells> cellCount{};
    cellSum.fill(Eigen::Vector3d::Zero());
    int total = 0;
    for (int y = inner.y; y < inner.y + inner.height; y += stride) {
        const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
        const int cy = std::min(kCells - 1, (y - inner.y) * kCells / inner.height);
        for (int x = inner.x; x < inner.x + inner.width; x += stride) {
            ++total;
            const cv::Vec3b& p = row[x];
            if (std::min({p[0], p[1], p[2]}) == 0 || std::max({p[0], p[1], p[2]}) == 255)
                continue;
            const int cell =
                cy * kCells + std::min(kCells - 1, (x - inner.x) * kCells / inner.width);
            cellSum[std::size_t(cell)] +=
                Eigen::Vector3d(srgbToLinear(p[2]), srgbToLinear(p[1]), srgbToLinear(p[0]));
            ++cellCount[std::size_t(cell)];
            ++out.samples;
        }
    }
    if (out.samples > 0) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& c : cellSum)
            sum += c;
        out.linear = sum / double(out.samples);
        out.lab = linearRgbToLab(out.linear.x(), out.linear.y(), out.linear.z());
    }
    if (out.samples < 16 || 2 * out.samples < total) {
        out.reason =
            said("Colour", QT_TRANSLATE_NOOP("Colour", "the grey card is clipped (too dark or too "
                                                       "bright): check the exposure"));
        return out;
    }
    if (!(out.linear.minCoeff() > 1e-4)) {
        out.reason = said("Colour", QT_TRANSLATE_NOOP("Colour", "the grey card is black (a channel "
                                                                "at 0): check the exposure"));
        return out;
    }
    // The spread of the cells' colours about their mean.
    double labSum[3] = {0, 0, 0}, labSq[3] = {0, 0, 0};
    int cells = 0;
    for (std::size_t c = 0; c < cellSum.size(); ++c) {
        if (cellCount[c] == 0)
            continue;
        const Eigen::Vector3d m = cellSum[c] / double(cellCount[c]);
        const Lab lab = linearRgbToLab(m.x(), m.y(), m.z());
        const double v[3] = {lab.L, lab.a, lab.b};
        for (int k = 0; k < 3; ++k) {
            labSum[k] += v[k];
            labSq[k] += v[k] * v[k];
        }
        ++cells;
    }
    for (int k = 0; k < 3; ++k) {
        const double m = labSum[k] / cells;
        out.spread = std::max(out.spread, std::sqrt(std::max(0.0, labSq[k] / cells - m * m)));
    }
    if (out.spread > GreyCardReading::kMaxSpread) {
        out.reason = said("Colour",
                          QT_TRANSLATE_NOOP("Colour", "the grey card is not clear (something lies "
                                                      "on it, or it was moved): the table's colour "
                                                      "is used meanwhile"));
        return out;
    }
    out.usable = true;
    return out;
}

WhiteBalance whiteBalanceFor(const Eigen::Vector3d& tableLinear, const ColourConfig& config,
                             const GreyCardReading* card) {
    WhiteBalance wb;
    if (card)
        wb.card = *card;
    // A "card" of the table's own colour is the table: the card was moved off its rectangle (or
    // the rectangle was set beside it). Using the table then is what would happen anyway.
    if (card && card->usable && tableLinear.allFinite() && tableLinear.minCoeff() > 1e-4) {
        const Lab t = linearRgbToLab(tableLinear.x(), tableLinear.y(), tableLinear.z());
        const double dL = card->lab.L - t.L, da = card->lab.a - t.a, db = card->lab.b - t.b;
        if (std::sqrt(dL * dL + da * da + db * db) < GreyCardReading::kMinFromTable) {
            wb.card.usable = false;
            wb.card.reason =
                said("Colour",
                     QT_TRANSLATE_NOOP("Colour",
                                       "the grey card's rectangle shows the table's own colour "
                                       "(the card was moved, or it is of the table's grey): "
                                       "the table balances; lay the card back, or use one "
                                       "that stands out from the table"));
        }
    }
    if (card && wb.card.usable) {
        // The card is neutral: the gains bring it to a grey of its own luminance.
        wb.fromCard = wb.valid = true;
        wb.gains = Eigen::Vector3d::Constant(luminance(card->linear)).cwiseQuotient(card->linear);
    }
    if (!(tableLinear.minCoeff() > 1e-4) || !tableLinear.allFinite())
        return wb; // no table seen (or black): leave the colours as they are
    wb.valid = true;
    wb.table = linearRgbToLab(tableLinear.x(), tableLinear.y(), tableLinear.z());
    if (config.tableWhite) {
        wb.fromReference = true;
        wb.tableGains = config.tableWhite->cwiseQuotient(tableLinear);
        const Eigen::Vector3d& w = *config.tableWhite;
        const Lab ref = linearRgbToLab(w.x(), w.y(), w.z());
        wb.driftDeltaE = std::sqrt(double(wb.table.L - ref.L) * (wb.table.L - ref.L) +
                                   double(wb.table.a - ref.a) * (wb.table.a - ref.a) +
                                   double(wb.table.b - ref.b) * (wb.table.b - ref.b));
    } else {
        wb.tableGains =
            Eigen::Vector3d::Constant(luminance(tableLinear)).cwiseQuotient(tableLinear);
    }
    if (!wb.fromCard)
        wb.gains = wb.tableGains;
    return wb;
}

ColourMeasurement measureSkinColour(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& roi,
                                    const SkinRegion& region, const WhiteBalance& balance,
                                    const ColourConfig& config, ColourScratch& scratch,
                                    int targetSamples) {
    ColourMeasurement out;
    const double rKeep = SkinRegion::kRimKept * region.radiusPx;
    const double keepArea = std::numbers::pi * rKeep * rKeep;
    if (!(rKeep > 1) || mask.empty())
        return out;
    const int stride = std::max(1, int(std::sqrt(keepArea / std::max(1, targetSamples))));
    const auto& lin = linearTable();
    const float gr = float(balance.gains.x()), gg = float(balance.gains.y()),
                gb = float(balance.gains.z());
    scratch.lab.clear();
    scratch.lightness.clear();
    scratch.chroma.clear();
    const double r2 = rKeep * rKeep, s2 = region.stemRadiusPx * region.stemRadiusPx,
                 c2 = region.stemCoreRadiusPx * region.stemCoreRadiusPx;
    const int y0 = std::max(0, int(std::floor(region.centrePx.y() - rKeep)) - roi.y);
    const int y1 = std::min(mask.rows - 1, int(std::ceil(region.centrePx.y() + rKeep)) - roi.y);
    const int x0 = std::max(0, int(std::floor(region.centrePx.x() - rKeep)) - roi.x);
    const int x1 = std::min(mask.cols - 1, int(std::ceil(region.centrePx.x() + rKeep)) - roi.x);
    for (int y = y0; y <= y1; y += stride) {
        const uchar* m = mask.ptr<uchar>(y);
        const cv::Vec3b* px = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
        const double dy = roi.y + y - region.centrePx.y(), sy = roi.y + y - region.stemPx.y();
        for (int x = x0; x <= x1; x += stride) {
            if (!m[x])
                continue;
            const double dx = roi.x + x - region.centrePx.x(), sx = roi.x + x - region.stemPx.x();
            if (dx * dx + dy * dy > r2)
                continue;
            // About the top: the stem and its scar always left out, the calyx's green sepals
            // around them (a fruit lying on its side shows its skin there).
            const double st = sx * sx + sy * sy;
            if (st < c2)
                continue;
            const bool nearStem = st < s2;
            const cv::Vec3b& p = px[x];
            if (std::max({p[0], p[1], p[2]}) >= 250)
                continue; // clipped: a highlight, its colour lost
            // The mean of its 3 x 3 neighbours on the fruit of about its colour, in linear light: a
            // pixel's own noise, made large in a channel the light lacks by the balance that
            // restores it, would scatter the hues of one patch over its neighbours' classes; the
            // neighbours across a patch's edge are left out, or red and green would make yellow.
            constexpr int kNear = 12; // levels: twice the sensor noise of a poor camera
            float sr = 0, sg = 0, sb = 0;
            int nn = 0;
            for (int ny = std::max(0, y - 1); ny <= std::min(mask.rows - 1, y + 1); ++ny) {
                const uchar* mm = mask.ptr<uchar>(ny);
                const cv::Vec3b* pp = bgr.ptr<cv::Vec3b>(roi.y + ny) + roi.x;
                for (int nx = std::max(0, x - 1); nx <= std::min(mask.cols - 1, x + 1); ++nx)
                    if (mm[nx] && std::abs(pp[nx][0] - p[0]) <= kNear &&
                        std::abs(pp[nx][1] - p[1]) <= kNear &&
                        std::abs(pp[nx][2] - p[2]) <= kNear) {
                        sb += lin[pp[nx][0]];
                        sg += lin[pp[nx][1]];
                        sr += lin[pp[nx][2]];
                        ++nn;
                    }
            }
            const Lab c = linearRgbToLab(std::min(1.0f, sr / float(nn) * gr),
                                         std::min(1.0f, sg / float(nn) * gg),
                                         std::min(1.0f, sb / float(nn) * gb));
            if (nearStem && config.classOf(c) == kClassGreen)
                continue;
            scratch.lab.push_back(c);
            scratch.lightness.push_back(c.L);
            scratch.chroma.push_back(float(chromaOf(c)));
        }
    }
    if (scratch.lab.size() < 12)
        return out;
    // A highlight: far lighter than the skin and far paler (the lamp's white mixed in).
    const float medL = median(scratch.lightness), medC = median(scratch.chroma);
    // (A yellow or pink patch on a red fruit is lighter and paler than the red too, but keeps
    // more than half its chroma.)
    auto highlight = [&](const Lab& c) { return c.L > medL + 15.0 && chromaOf(c) < 0.5 * medC; };
    // The skin's own lightness: that of its side facing the light (the 90th percentile of the
    // skin's samples). Shading scales L* + 16, a* and b* alike (Y, and so the cube roots, by one
    // factor), so each sample's a* and b* are brought to that lightness before they are averaged:
    // the mean colour, and CCI, are the lit skin's whatever the shading.
    scratch.lightness.clear();
    for (const Lab& c : scratch.lab)
        if (!highlight(c))
            scratch.lightness.push_back(c.L);
    if (scratch.lightness.empty())
        return out;
    const std::size_t q =
        std::min(scratch.lightness.size() - 1, std::size_t(0.9 * double(scratch.lightness.size())));
    std::nth_element(scratch.lightness.begin(), scratch.lightness.begin() + std::ptrdiff_t(q),
                     scratch.lightness.end());
    const double litL = scratch.lightness[q];
    std::array<int, kColourClasses> count{};
    double sumA = 0, sumB = 0;
    int counted = 0, coloured = 0;
    for (const Lab& c : scratch.lab) {
        if (highlight(c))
            continue;
        const double toLit = (litL + 16.0) / std::max(1.0, c.L + 16.0);
        sumA += c.a * toLit;
        sumB += c.b * toLit;
        ++counted;
        const int k = config.classOf(c);
        if (k >= 0) {
            ++count[std::size_t(k)];
            ++coloured;
        }
    }
    // A skin of no colour class at all (grey, white, blue, or too dark to tell) has no stage.
    if (counted == 0 || coloured == 0)
        return out;
    out.measured = true;
    out.samples = counted;
    out.lab = {float(litL), float(sumA / counted), float(sumB / counted)};
    out.hueDeg = hueDegOf(out.lab);
    out.chroma = chromaOf(out.lab);
    out.cci = citrusColourIndex(out.lab);
    for (int k = 0; k < kColourClasses; ++k)
        out.share[std::size_t(k)] = coloured ? double(count[std::size_t(k)]) / coloured : 0.0;
    out.stage = tomatoStage(stageShares(out.share), config.breakShare);
    return out;
}

} // namespace sorter
