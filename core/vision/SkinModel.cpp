// The skin of the synthetic camera's fruit: colours, patterns and their truth.
#include "SkinModel.h"

#include "Colour.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace sorter {
namespace {

std::uint32_t hash3(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
    std::uint32_t h = seed ^ 0x811C9DC5u;
    for (std::int32_t v : {x, y, z}) {
        h ^= static_cast<std::uint32_t>(v);
        h *= 0x01000193u;
        h ^= h >> 15;
        h *= 0x2C1B3C6Du;
        h ^= h >> 12;
    }
    return h;
}

} // namespace

float valueNoise(float x, float y, float z, std::uint32_t seed) {
    const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
    const float tx = x - fx, ty = y - fy, tz = z - fz;
    const float sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty),
                sz = tz * tz * (3 - 2 * tz);
    auto at = [&](int dx, int dy, int dz) {
        return static_cast<float>(hash3(ix + dx, iy + dy, iz + dz, seed) & 0xFFFF) / 32767.5f -
               1.0f;
    };
    const float x00 = at(0, 0, 0) + (at(1, 0, 0) - at(0, 0, 0)) * sx;
    const float x10 = at(0, 1, 0) + (at(1, 1, 0) - at(0, 1, 0)) * sx;
    const float x01 = at(0, 0, 1) + (at(1, 0, 1) - at(0, 0, 1)) * sx;
    const float x11 = at(0, 1, 1) + (at(1, 1, 1) - at(0, 1, 1)) * sx;
    const float y0 = x00 + (x10 - x00) * sy, y1 = x01 + (x11 - x01) * sy;
    return y0 + (y1 - y0) * sz;
}

namespace {

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

Eigen::Vector3f bgrOf(const Rgb& c) {
    return {float(c.b), float(c.g), float(c.r)};
}

// The ripening field of a mottled skin at s: smooth patches of a few per fruit, with finer
// mottling at their edges.
float ripeningField(const Eigen::Vector3f& s, std::uint32_t seed) {
    return 0.6f * valueNoise(2.2f * s.x() + 7.1f, 2.2f * s.y(), 2.2f * s.z(), seed + 11) +
           0.3f * valueNoise(5.5f * s.x(), 5.5f * s.y() + 3.3f, 5.5f * s.z(), seed + 12) +
           0.1f * valueNoise(14.0f * s.x(), 14.0f * s.y(), 14.0f * s.z() + 1.7f, seed + 13);
}

constexpr float kPatchEdge = 0.035f; // half-width of the blend between two patch colours

Eigen::Vector3f patternColour(const SkinPattern& p, const Eigen::Vector3f& s, std::uint32_t seed) {
    if (p.kind == SkinPattern::Kind::Patches) {
        const float n = ripeningField(s, seed);
        Eigen::Vector3f c = bgrOf(p.colours[0]);
        for (int k = 0; k < 3; ++k) {
            const float t = smoothstep(-kPatchEdge, kPatchEdge, n - p.levels[std::size_t(k)]);
            c += t * (bgrOf(p.colours[std::size_t(k + 1)]) - c);
        }
        return c;
    }
    // Gradient: along the path, mottled by about a sixth of a step.
    const float at = std::clamp(p.ripeness + 0.25f * ripeningField(s, seed), 0.0f, 3.0f);
    const int k = std::min(2, int(at));
    const float t = at - float(k);
    return bgrOf(p.colours[std::size_t(k)]) * (1 - t) + bgrOf(p.colours[std::size_t(k + 1)]) * t;
}

} // namespace

Eigen::Vector3f skinAlbedo(const SceneFruit& f, const Eigen::Vector3f& s, float phi, bool* calyx) {
    const std::uint32_t seed = static_cast<std::uint32_t>(f.textureSeed);
    if (calyx)
        *calyx = false;
    const bool plain = f.skin.kind == SkinPattern::Kind::Plain;
    const Eigen::Vector3f base = plain ? bgrOf(f.color) : patternColour(f.skin, s, seed);
    if (f.kind == FruitKind::Tomato) {
        // The five-pointed calyx about the stem.
        const float star = 0.935f + 0.035f * std::cos(5.0f * phi);
        if (s.z() > star) {
            if (calyx)
                *calyx = true;
            return s.z() > 0.993f ? Eigen::Vector3f(30, 70, 60) : Eigen::Vector3f(40, 120, 70);
        }
        return base * (1.0f + 0.05f * valueNoise(2 * s.x(), 2 * s.y(), 2 * s.z(), seed));
    }
    if (s.z() > 0.996f) {
        if (calyx)
            *calyx = true;
        return {40, 95, 90};
    }
    return base * (1.0f + 0.07f * valueNoise(45 * s.x(), 45 * s.y(), 45 * s.z(), seed) +
                   0.03f * valueNoise(4 * s.x(), 4 * s.y(), 4 * s.z(), seed + 1)); // dimpled peel
}

namespace {

// Points of the half of the unit sphere facing `view`, each standing for an equal area of its
// silhouette: a grid over the disc lifted onto the sphere.
template <typename F> void forVisibleSkin(const Eigen::Vector3f& view, int steps, F&& f) {
    const Eigen::Vector3f v = view.normalized();
    const Eigen::Vector3f e1 =
        (std::abs(v.z()) > 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ())
            .cross(v)
            .normalized();
    const Eigen::Vector3f e2 = v.cross(e1);
    for (int i = 0; i < steps; ++i)
        for (int j = 0; j < steps; ++j) {
            const float x = -1 + (2 * i + 1) / float(steps), y = -1 + (2 * j + 1) / float(steps);
            const float rr = x * x + y * y;
            if (rr >= 1)
                continue;
            f(Eigen::Vector3f(x * e1 + y * e2 + std::sqrt(1 - rr) * v));
        }
}

constexpr int kTruthSteps = 72; // about 4000 points of the visible skin

} // namespace

SkinTruth skinTruthOf(const SceneFruit& f, const Eigen::Vector3f& view) {
    SkinTruth t;
    const ColourConfig classes =
        f.kind == FruitKind::Tomato ? ColourConfig{} : ColourConfig::forOranges();
    std::array<int, kColourClasses> count{};
    int coloured = 0, n = 0;
    double sum[3] = {0, 0, 0};
    forVisibleSkin(view, kTruthSteps, [&](const Eigen::Vector3f& s) {
        bool calyx = false;
        const float phi = std::atan2(s.y(), s.x()) - float(f.stemAngleRad);
        const Eigen::Vector3f c = skinAlbedo(f, s, phi, &calyx);
        if (calyx)
            return;
        auto lin = [](float v) { return srgbToLinear(std::clamp(double(v) / 255.0, 0.0, 1.0)); };
        const Lab lab = linearRgbToLab(lin(c.z()), lin(c.y()), lin(c.x()));
        sum[0] += lab.L;
        sum[1] += lab.a;
        sum[2] += lab.b;
        ++n;
        if (const int k = classes.classOf(lab); k >= 0) {
            ++count[std::size_t(k)];
            ++coloured;
        }
    });
    if (n == 0)
        return t;
    t.known = true;
    for (int k = 0; k < 3; ++k)
        t.lab[k] = sum[k] / n;
    t.cci = citrusColourIndex({float(t.lab[0]), float(t.lab[1]), float(t.lab[2])});
    for (int k = 0; k < kColourClasses; ++k)
        t.share[std::size_t(k)] = coloured ? double(count[std::size_t(k)]) / coloured : 0.0;
    t.stage = int(tomatoStage(stageShares(t.share), classes.breakShare));
    return t;
}

void drawRipeness(SceneFruit& f, std::mt19937_64& rng, int stage) {
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    auto jitter = [&](Rgb c, int by) {
        auto j = [&](int v) {
            return static_cast<std::uint8_t>(
                std::clamp(int(std::lround(v - by + 2 * by * u01(rng))), 0, 255));
        };
        return Rgb{j(c.r), j(c.g), j(c.b)};
    };
    if (f.kind == FruitKind::Orange) {
        f.skin.kind = SkinPattern::Kind::Gradient;
        f.skin.colours = {jitter({125, 150, 45}, 6), jitter({228, 188, 45}, 6),
                          jitter({240, 140, 25}, 5), jitter({236, 108, 20}, 5)};
        f.skin.ripeness = float(3.0 * u01(rng));
        f.skinTruth = skinTruthOf(f);
        return;
    }
    f.skin.kind = SkinPattern::Kind::Patches;
    f.skin.colours = {jitter({110, 150, 60}, 8), jitter({205, 168, 78}, 8),
                      jitter({238, 150, 90}, 6), jitter({205, 35, 28}, 6)};
    if (stage < 0)
        stage = std::min(kTomatoStages - 1, int(kTomatoStages * u01(rng)));
    // The shares of changed (not green), pink-or-red and red skin, over the stage's range.
    double changed = 0, pinkRed = 0, red = 0;
    auto in = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
    switch (TomatoStage(stage)) {
    case TomatoStage::Green:
        break;
    case TomatoStage::Breakers:
        changed = in(ColourConfig{}.breakShare, 0.10); // a definite break
        pinkRed = changed * in(0.0, 0.5);
        break;
    case TomatoStage::Turning:
        changed = in(0.10, 0.30);
        pinkRed = changed * in(0.0, 0.6);
        red = pinkRed * in(0.0, 0.5);
        break;
    case TomatoStage::Pink:
        pinkRed = in(0.30, 0.60);
        changed = pinkRed + (1 - pinkRed) * in(0.0, 0.8);
        red = pinkRed * in(0.0, 0.6);
        break;
    case TomatoStage::LightRed:
        pinkRed = in(0.60, 1.0);
        red = std::min(pinkRed, 0.90) * in(0.2, 1.0);
        changed = pinkRed + (1 - pinkRed) * u01(rng);
        break;
    case TomatoStage::Red:
        red = in(0.90, 1.0);
        pinkRed = red + (1 - red) * u01(rng);
        changed = pinkRed + (1 - pinkRed) * u01(rng);
        break;
    }
    // The field's levels that leave those shares of the skin seen from above.
    std::vector<float> field;
    const std::uint32_t seed = static_cast<std::uint32_t>(f.textureSeed);
    forVisibleSkin(Eigen::Vector3f::UnitZ(), kTruthSteps, [&](const Eigen::Vector3f& s) {
        const float phi = std::atan2(s.y(), s.x()) - float(f.stemAngleRad);
        if (s.z() <= 0.935f + 0.035f * std::cos(5.0f * phi))
            field.push_back(ripeningField(s, seed));
    });
    std::sort(field.begin(), field.end());
    auto levelFor = [&](double share) {
        if (share <= 0 || field.empty())
            return 10.0f;
        if (share >= 1)
            return -10.0f;
        const std::size_t i =
            std::min(field.size() - 1, std::size_t((1.0 - share) * double(field.size())));
        return field[i];
    };
    f.skin.levels = {levelFor(changed), levelFor(pinkRed), levelFor(red)};
    f.skinTruth = skinTruthOf(f);
}

} // namespace sorter
