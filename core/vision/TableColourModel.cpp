// The table's colours by medians of the samples, split while a large share lies far from every
// colour found; the distance lookup over the 6-bit colour cube.
#include "TableColourModel.h"

#include <algorithm>
#include <cmath>

namespace sorter {
namespace {

constexpr int kCells = 1 << (3 * TableColourModel::kBits);

// CIELAB of the centre of every cell of the cube, indexed as the feature lookup.
const std::vector<Lab>& cubeLab() {
    static const std::vector<Lab> cube = [] {
        std::vector<Lab> out(kCells);
        auto level = [](int q) {
            // The cell's mean 8-bit level, through the transfer function.
            double sum = 0;
            constexpr int kLevels = 1 << TableColourModel::kShift;
            for (int k = 0; k < kLevels; ++k)
                sum += srgbToLinear(kLevels * q + k);
            return sum / kLevels;
        };
        constexpr int kSide = 1 << TableColourModel::kBits, kBits = TableColourModel::kBits;
        std::array<double, kSide> lin{};
        for (int q = 0; q < kSide; ++q)
            lin[std::size_t(q)] = level(q);
        for (int b = 0; b < kSide; ++b)
            for (int g = 0; g < kSide; ++g)
                for (int r = 0; r < kSide; ++r)
                    out[std::size_t(b << (2 * kBits) | g << kBits | r)] = linearRgbToLab(
                        lin[std::size_t(r)], lin[std::size_t(g)], lin[std::size_t(b)]);
        return out;
    }();
    return cube;
}

double weightedDistance(const Lab& p, const Lab& q) {
    const double dL = TableColourModel::kLightnessWeight * (p.L - q.L);
    const double da = p.a - q.a, db = p.b - q.b;
    const double direct = std::sqrt(dL * dL + da * da + db * db);
    // The colour as it would be at mid lightness: a fruit's shaded side keeps its hue and loses
    // chroma with lightness, so in a, b alone its dark rim comes close to a grey table. Below
    // kDarkL the scaling stops, so that the noise of black surfaces is not magnified without
    // bound.
    constexpr double kMidL = 50.0, kDarkL = 12.0;
    const double sp = kMidL / std::max(double(p.L), kDarkL),
                 sq = kMidL / std::max(double(q.L), kDarkL);
    const double na = p.a * sp - q.a * sq, nb = p.b * sp - q.b * sq;
    return std::max(direct, std::sqrt(na * na + nb * nb));
}

float medianOf(std::vector<float>& v, std::size_t n) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(n / 2), v.begin() + std::ptrdiff_t(n));
    return v[n / 2];
}

} // namespace

Lab bgrToLab(int b, int g, int r) {
    return linearRgbToLab(srgbToLinear(r), srgbToLinear(g), srgbToLinear(b));
}

const Lab& bgrToLabQuantised(int b, int g, int r) {
    return cubeLab()[TableColourModel::cellOf(b, g, r)];
}

TableColourModel::TableColourModel() : lut_(kCells, 0) {
    (void)cubeLab(); // built here, not inside the first frame
}

void TableColourModel::setColours(const std::vector<Lab>& colours) {
    count_ = int(std::min<std::size_t>(colours.size(), kMaxColours));
    for (int i = 0; i < count_; ++i)
        colours_[std::size_t(i)] = colours[std::size_t(i)];
    rebuild();
}

int TableColourModel::fit(const std::uint8_t* bgr, std::size_t count) {
    if (count == 0) {
        count_ = 0;
        rebuild();
        return 0;
    }
    const auto& cube = cubeLab();
    if (scratchL_.size() < count) {
        // Grows once to the frames' sample count.
        for (std::vector<float>* v : {&scratchL_, &scratchA_, &scratchB_})
            v->resize(count + count / 4);
        assigned_.resize(count + count / 4);
    }
    auto labAt = [&](std::size_t i) -> const Lab& {
        const std::uint8_t* p = bgr + 3 * i;
        return cube[TableColourModel::cellOf(p[0], p[1], p[2])];
    };
    // Median of the samples assigned to `colour` (every sample for -1).
    auto medianOfAssigned = [&](int colour, Lab& out) {
        std::size_t n = 0;
        for (std::size_t i = 0; i < count; ++i)
            if (colour < 0 || assigned_[i] == colour) {
                const Lab& c = labAt(i);
                scratchL_[n] = c.L;
                scratchA_[n] = c.a;
                scratchB_[n] = c.b;
                ++n;
            }
        if (n == 0)
            return std::size_t(0);
        out = {medianOf(scratchL_, n), medianOf(scratchA_, n), medianOf(scratchB_, n)};
        return n;
    };
    int found = 0;
    medianOfAssigned(-1, colours_[0]);
    found = 1;
    const std::size_t minCount = std::size_t(std::ceil(kMinShare * double(count)));
    while (found < kMaxColours) {
        // The samples far from every colour so far: another colour of the table if they are many.
        std::size_t far = 0;
        for (std::size_t i = 0; i < count; ++i) {
            const Lab& c = labAt(i);
            bool near = false;
            for (int k = 0; k < found && !near; ++k)
                near = weightedDistance(c, colours_[std::size_t(k)]) <= kNewColourDeltaE;
            assigned_[i] = near ? 0 : 1;
            far += !near;
        }
        if (far < minCount)
            break;
        medianOfAssigned(1, colours_[std::size_t(found)]);
        ++found;
    }
    // One refinement: each colour the median of the samples nearest to it, so that a second
    // colour does not pull the first.
    if (found > 1) {
        for (std::size_t i = 0; i < count; ++i) {
            const Lab& c = labAt(i);
            int best = 0;
            double bestD = weightedDistance(c, colours_[0]);
            for (int k = 1; k < found; ++k)
                if (const double d = weightedDistance(c, colours_[std::size_t(k)]); d < bestD) {
                    bestD = d;
                    best = k;
                }
            assigned_[i] = std::uint8_t(best);
        }
        std::array<Lab, kMaxColours> refined = colours_;
        int kept = 0;
        for (int k = 0; k < found; ++k) {
            Lab m;
            const std::size_t n = medianOfAssigned(k, m);
            if (n >= minCount || (k == 0 && n > 0))
                refined[std::size_t(kept++)] = m;
            else if (k == 0)
                refined[std::size_t(kept++)] = colours_[0]; // none nearest: the first estimate
        }
        colours_ = refined;
        found = kept;
    }
    count_ = found;
    rebuild();
    return count_;
}

double TableColourModel::distanceBetween(const Lab& p, const Lab& q) {
    return weightedDistance(p, q);
}

double TableColourModel::distance(const Lab& c) const {
    if (count_ == 0)
        return 0;
    double best = INFINITY;
    for (int k = 0; k < count_; ++k)
        best = std::min(best, weightedDistance(c, colours_[std::size_t(k)]));
    return best;
}

void TableColourModel::rebuild() {
    // Within a tenth of the feature's resolution of the colours it was built for: keep it.
    bool same = builtCount_ == count_;
    for (int k = 0; k < count_ && same; ++k)
        same = weightedDistance(built_[std::size_t(k)], colours_[std::size_t(k)]) <
               0.5; // Delta E: a sixth of the 12 the segmentation needs at least
    if (same)
        return;
    const auto& cube = cubeLab();
    for (int i = 0; i < kCells; ++i) {
        const double d = count_ == 0 ? 0.0 : distance(cube[std::size_t(i)]);
        lut_[std::size_t(i)] = std::uint8_t(std::min(255.0, std::lround(d * kFeatureScale) * 1.0));
    }
    built_ = colours_;
    builtCount_ = count_;
}

} // namespace sorter
