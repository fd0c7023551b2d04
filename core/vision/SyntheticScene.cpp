// Random scenes: fruit of three size classes placed inside the view, some pairs touching.
#include "SyntheticScene.h"

#include "SkinModel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace sorter {
namespace {

struct Placer {
    const CameraModel& camera;
    const SceneSpec& spec;
    std::mt19937_64& rng;
    double minX = 0, maxX = 0, minY = 0, maxY = 0;

    std::optional<Eigen::AlignedBox2d> keepClear; // the grey card

    Placer(const CameraModel& cam, const SceneSpec& s, std::mt19937_64& r,
           std::optional<Eigen::AlignedBox2d> clear = std::nullopt)
        : camera(cam), spec(s), rng(r), keepClear(clear) {
        const Eigen::AlignedBox2d area = visibleTableArea(cam, 80.0);
        minX = area.min().x();
        maxX = area.max().x();
        minY = area.min().y();
        maxY = area.max().y();
    }

    // Conservative: the fruit's bounding box, corners and edge midpoints, all project inside.
    bool fullyVisible(const SceneFruit& f) const {
        const double r = f.radiusMm + spec.marginMm;
        const double top = 2.0 * f.centreHeightMm();
        for (double z : {0.0, top})
            for (double dx : {-r, 0.0, r})
                for (double dy : {-r, 0.0, r}) {
                    const auto px = camera.tableToPixel({f.xyMm.x() + dx, f.xyMm.y() + dy, z});
                    if (!px || px->x() < 1 || px->y() < 1 || px->x() > camera.imageWidth - 2 ||
                        px->y() > camera.imageHeight - 2)
                        return false;
                }
        return true;
    }

    static bool overlaps(const SceneFruit& a, const SceneFruit& b, double gap) {
        return (a.xyMm - b.xyMm).norm() < a.radiusMm + b.radiusMm + gap;
    }

    bool fits(const SceneFruit& f, const std::vector<SceneFruit>& others, int exceptId) const {
        // The cheap tests first: `placeable` may plan a grasp.
        if (!fullyVisible(f))
            return false;
        if (keepClear && coversGreyCard(f, *keepClear, camera, spec.marginMm))
            return false;
        for (const SceneFruit& o : others)
            if (o.id != exceptId && overlaps(f, o, spec.marginMm))
                return false;
        return !spec.placeable || spec.placeable(f);
    }

    SceneFruit draw(int id, int sizeClass) {
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        SceneFruit f;
        f.id = id;
        f.kind =
            spec.mixedKinds ? (u01(rng) < 0.5 ? FruitKind::Tomato : FruitKind::Orange) : spec.kind;
        const double lo[] = {spec.smallMinMm, spec.mediumMinMm, spec.largeMinMm};
        const double hi[] = {spec.smallMaxMm, spec.mediumMaxMm, spec.largeMaxMm};
        f.radiusMm = 0.5 * (lo[sizeClass] + (hi[sizeClass] - lo[sizeClass]) * u01(rng));
        f.flattening = 1.0 - spec.maxFlattening * u01(rng);
        auto jitter = [&](int lo8, int hi8) {
            return static_cast<std::uint8_t>(std::lround(lo8 + (hi8 - lo8) * u01(rng)));
        };
        f.color = f.kind == FruitKind::Tomato
                      ? Rgb{jitter(170, 225), jitter(18, 45), jitter(12, 32)}
                      : Rgb{jitter(232, 250), jitter(115, 160), jitter(8, 35)};
        if (spec.anyRipeness && f.kind == FruitKind::Tomato) {
            // Green, breaker, turning, orange and red tomatoes alike.
            static constexpr std::array<std::array<int, 3>, 5> kStages{
                {{95, 150, 55}, {160, 170, 60}, {215, 140, 50}, {230, 95, 30}, {200, 32, 22}}};
            const auto& c = kStages[std::size_t(std::min(4.0, 5.0 * u01(rng)))];
            f.color = Rgb{jitter(c[0] - 12, c[0] + 12), jitter(c[1] - 12, c[1] + 12),
                          jitter(c[2] - 10, c[2] + 10)};
        }
        f.stemAngleRad = 2.0 * std::numbers::pi * u01(rng);
        f.textureSeed = rng();
        if (spec.varyRipeness) {
            // From a generator of its own: the fruit lie where they would without it.
            std::mt19937_64 ripe(f.textureSeed ^ 0xC2B2AE3D27D4EB4Full);
            drawRipeness(f, ripe);
        } else {
            // A skin of one colour has a true colour too: a table grading by colour judges it.
            f.skinTruth = skinTruthOf(f);
        }
        return f;
    }

    bool placeAnywhere(SceneFruit& f, const std::vector<SceneFruit>& others) {
        std::uniform_real_distribution<double> x(minX, maxX), y(minY, maxY);
        for (int attempt = 0; attempt < 4000; ++attempt) {
            f.xyMm = {x(rng), y(rng)};
            if (fits(f, others, -1))
                return true;
        }
        return false;
    }

    // Next to `a`, in contact: spheres of radii ra, rb with centres at heights ca, cb touch at a
    // horizontal distance sqrt((ra + rb)^2 - (ca - cb)^2).
    bool placeTouching(SceneFruit& b, const SceneFruit& a, const std::vector<SceneFruit>& others) {
        std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
        const double sum = a.radiusMm + b.radiusMm;
        const double dz = a.centreHeightMm() - b.centreHeightMm();
        const double dist = std::sqrt(sum * sum - dz * dz);
        for (int attempt = 0; attempt < 200; ++attempt) {
            const double t = angle(rng);
            b.xyMm = a.xyMm + dist * Eigen::Vector2d(std::cos(t), std::sin(t));
            if (!fullyVisible(b) ||
                (keepClear && coversGreyCard(b, *keepClear, camera, spec.marginMm)) ||
                (spec.placeable && !spec.placeable(b)))
                continue;
            bool clear = true;
            for (const SceneFruit& o : others)
                if (o.id != a.id && overlaps(b, o, spec.marginMm))
                    clear = false;
            if (clear)
                return true;
        }
        return false;
    }
};

} // namespace

const char* toString(FruitKind kind) {
    return kind == FruitKind::Tomato ? "tomato" : "orange";
}

std::optional<FruitKind> fruitKindFromString(const std::string& text) {
    if (text == "tomato")
        return FruitKind::Tomato;
    if (text == "orange")
        return FruitKind::Orange;
    return std::nullopt;
}

const SceneFruit* Scene::find(int id) const {
    for (const SceneFruit& f : fruits)
        if (f.id == id)
            return &f;
    return nullptr;
}

bool Scene::remove(int id) {
    const auto it = std::find_if(fruits.begin(), fruits.end(),
                                 [id](const SceneFruit& f) { return f.id == id; });
    if (it == fruits.end())
        return false;
    fruits.erase(it);
    return true;
}

FlatteningPrior flatteningOf(const SceneSpec& spec) {
    return {1.0 - 0.5 * spec.maxFlattening, spec.maxFlattening / std::sqrt(12.0)};
}

Scene generateScene(const SceneSpec& spec, const CameraModel& camera) {
    Scene scene;
    scene.seed = spec.seed;
    std::mt19937_64 rng(spec.seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    if (spec.varyLighting) {
        scene.lighting.level = 0.6 + 0.65 * u01(rng);
        const double g = 0.5 / 900.0 * u01(rng), dir = 2.0 * std::numbers::pi * u01(rng);
        scene.lighting.gradientPerMm = g * Eigen::Vector2d(std::cos(dir), std::sin(dir));
        const double elevation = (55.0 + 35.0 * u01(rng)) * std::numbers::pi / 180.0;
        const double azimuth = 2.0 * std::numbers::pi * u01(rng);
        scene.lighting.lightDirection =
            Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                            std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    }
    scene.lighting.kelvin = spec.lightKelvin;
    if (spec.varyLightColour) {
        std::mt19937_64 light(spec.seed ^ 0x94D049BB133111EBull);
        scene.lighting.kelvin = 3000.0 + 3500.0 * std::uniform_real_distribution<double>()(light);
    }
    if (spec.varyNoise) {
        scene.noiseSigma = 6.0 * u01(rng);
        scene.blurSigmaPx = 0.4 + 0.8 * u01(rng);
    }
    if (spec.greyCard) {
        // In the view's first corner, 15 mm in (further while a corner of it is out of view).
        const Eigen::AlignedBox2d view = visibleTableArea(camera, 0.0);
        for (double inset = 15; inset < 200 && !scene.greyCardMm; inset += 10) {
            const Eigen::Vector2d lo = view.min() + Eigen::Vector2d::Constant(inset);
            scene.greyCardMm = Eigen::AlignedBox2d(lo, lo + Eigen::Vector2d::Constant(60));
            if (!greyCardPixels(scene, camera))
                scene.greyCardMm.reset();
        }
    }
    addRandomFruit(scene, spec, camera, spec.fruits);
    scene.surface = spec.surface;
    scene.shadows = spec.shadows;
    // What the real photos add, from a generator of its own: scenes without it stay as they were.
    std::mt19937_64 extra(spec.seed ^ 0x5DEECE66Dull);
    std::uniform_real_distribution<double> e01(0.0, 1.0);
    const Eigen::AlignedBox2d view = visibleTableArea(camera, 0.0);
    for (int i = 0; i < spec.lampReflections; ++i) {
        Eigen::Vector3d lamp(view.min().x() + view.sizes().x() * e01(extra),
                             view.min().y() + view.sizes().y() * e01(extra),
                             15.0 + 30.0 * e01(extra));
        // Off the grey card (its glow reaches two radii): an engineer lays it out of the glare.
        for (int attempt = 0; attempt < 100 && scene.greyCardMm &&
                              scene.greyCardMm->exteriorDistance(lamp.head<2>()) < 2 * lamp.z();
             ++attempt)
            lamp.head<2>() = Eigen::Vector2d(view.min().x() + view.sizes().x() * e01(extra),
                                             view.min().y() + view.sizes().y() * e01(extra));
        scene.lampReflections.push_back(lamp);
    }
    for (int i = 0; i < spec.distractors; ++i) {
        SceneDistractor d;
        d.kind = DistractorKind((spec.firstDistractor + i) % 5);
        d.angleRad = std::numbers::pi * e01(extra);
        d.seed = extra();
        switch (d.kind) {
        case DistractorKind::Banana:
            d.lengthMm = 160 + 50 * e01(extra);
            d.widthMm = 32 + 8 * e01(extra);
            d.color = {235, 205, 45};
            break;
        case DistractorKind::Leaf:
            d.lengthMm = 70 + 50 * e01(extra);
            d.widthMm = 28 + 14 * e01(extra);
            d.color = {60, 135, 45};
            break;
        case DistractorKind::Stem:
            d.lengthMm = 50 + 40 * e01(extra);
            d.widthMm = 4 + 3 * e01(extra);
            d.color = {95, 110, 45};
            break;
        case DistractorKind::Sticker:
            d.lengthMm = 26 + 12 * e01(extra);
            d.widthMm = 18 + 6 * e01(extra);
            d.color = e01(extra) < 0.5 ? Rgb{30, 80, 200} : Rgb{250, 210, 30};
            break;
        case DistractorKind::SoilClod:
            d.lengthMm = d.widthMm = 30 + 25 * e01(extra);
            d.color = {95, 70, 50};
            break;
        }
        // Clear of the fruit, the other distractors and the image border.
        bool placed = false;
        for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
            const double r = d.boundingRadiusMm();
            d.xyMm = {view.min().x() + r + (view.sizes().x() - 2 * r) * e01(extra),
                      view.min().y() + r + (view.sizes().y() - 2 * r) * e01(extra)};
            placed = true;
            for (const SceneFruit& f : scene.fruits)
                placed = placed && (f.xyMm - d.xyMm).norm() > f.radiusMm + r + spec.marginMm;
            for (const SceneDistractor& o : scene.distractors)
                placed = placed && (o.xyMm - d.xyMm).norm() > o.boundingRadiusMm() + r;
            if (scene.greyCardMm)
                placed = placed && scene.greyCardMm->exteriorDistance(d.xyMm) > r;
            for (double sx : {-1.0, 1.0})
                for (double sy : {-1.0, 1.0}) {
                    const auto px =
                        camera.tableToPixel({d.xyMm.x() + sx * r, d.xyMm.y() + sy * r, 0});
                    placed = placed && px && px->x() > 2 && px->y() > 2 &&
                             px->x() < camera.imageWidth - 3 && px->y() < camera.imageHeight - 3;
                }
        }
        if (placed)
            scene.distractors.push_back(d);
    }
    return scene;
}

const char* toString(DistractorKind kind) {
    switch (kind) {
    case DistractorKind::Banana:
        return "banana";
    case DistractorKind::Leaf:
        return "leaf";
    case DistractorKind::Stem:
        return "stem";
    case DistractorKind::Sticker:
        return "sticker";
    case DistractorKind::SoilClod:
        return "soil";
    }
    return "?";
}

const char* toString(TableSurface surface) {
    switch (surface) {
    case TableSurface::Plain:
        return "plain";
    case TableSurface::Concrete:
        return "concrete";
    case TableSurface::Granite:
        return "granite";
    }
    return "?";
}

std::optional<double> SceneDistractor::coverAt(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = p - xyMm;
    const double c = std::cos(angleRad), s = std::sin(angleRad);
    const double u = c * q.x() + s * q.y(), v = -s * q.x() + c * q.y();
    const double half = 0.5 * lengthMm, halfW = 0.5 * widthMm;
    if (std::abs(u) > half + halfW)
        return std::nullopt;
    const double t = std::clamp(u / half, -1.0, 1.0);
    switch (kind) {
    case DistractorKind::Banana: {
        // Curved along a parabola, thick in the middle, tapering to its ends.
        if (std::abs(u) > half)
            return std::nullopt;
        const double centre = 0.22 * lengthMm * (1 - t * t) - 0.11 * lengthMm;
        const double w = halfW * std::pow(1 - t * t, 0.35);
        const double across = (v - centre) / std::max(w, 1e-6);
        if (std::abs(across) > 1)
            return std::nullopt;
        return 1.0 - 0.45 * across * across;
    }
    case DistractorKind::Leaf:
    case DistractorKind::Stem: {
        if (std::abs(u) > half)
            return std::nullopt;
        const double w = kind == DistractorKind::Leaf ? halfW * (1 - t * t) : halfW;
        if (std::abs(v) > w)
            return std::nullopt;
        return kind == DistractorKind::Leaf && std::abs(v) < 0.06 * halfW ? 1.25 : 1.0;
    }
    case DistractorKind::Sticker: {
        // A rounded rectangle.
        const double rr = 2.0;
        const double du = std::max(0.0, std::abs(u) - (half - rr)),
                     dv = std::max(0.0, std::abs(v) - (halfW - rr));
        if (du * du + dv * dv > rr * rr)
            return std::nullopt;
        return 1.0;
    }
    case DistractorKind::SoilClod: {
        // Irregular: the radius varies with the angle.
        const double phi = std::atan2(v, u);
        const double r = halfW * (0.8 + 0.12 * std::sin(3 * phi + double(seed % 7)) +
                                  0.08 * std::cos(5 * phi + double(seed % 11)));
        if (std::hypot(u, v) > r)
            return std::nullopt;
        return 0.9 + 0.1 * std::cos(7 * phi);
    }
    }
    return std::nullopt;
}

int addRandomFruit(Scene& scene, const SceneSpec& spec, const CameraModel& camera, int count) {
    // A stream of its own per call, so adding fruit to a scene is as deterministic as the scene.
    std::mt19937_64 rng(spec.seed ^
                        (0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(scene.nextId)));
    Placer placer(camera, spec, rng, scene.greyCardMm);
    std::vector<int> classes(count);
    for (int i = 0; i < count; ++i)
        classes[i] = i % 3;
    std::shuffle(classes.begin(), classes.end(), rng);
    int placed = 0, pairsLeft = std::min(spec.touchingPairs, count / 2);
    for (int i = 0; i < count; ++i) {
        SceneFruit a = placer.draw(scene.nextId, classes[i]);
        if (!placer.placeAnywhere(a, scene.fruits))
            break;
        ++scene.nextId;
        scene.fruits.push_back(a);
        ++placed;
        if (pairsLeft > 0 && i + 1 < count) {
            SceneFruit b = placer.draw(scene.nextId, classes[i + 1]);
            if (placer.placeTouching(b, a, scene.fruits)) {
                ++scene.nextId;
                scene.fruits.push_back(b);
                ++placed;
                ++i;
                --pairsLeft;
            }
        }
    }
    return placed;
}

int addFruitOfClasses(Scene& scene, const SceneSpec& spec, const CameraModel& camera,
                      std::vector<int>& classes) {
    std::mt19937_64 rng(spec.seed ^
                        (0xD1B54A32D192ED03ull * static_cast<std::uint64_t>(scene.nextId)));
    Placer placer(camera, spec, rng, scene.greyCardMm);
    std::vector<int> left;
    int placed = 0;
    for (const int c : classes) {
        SceneFruit f = placer.draw(scene.nextId, std::clamp(c, 0, 2));
        if (!placer.placeAnywhere(f, scene.fruits)) {
            left.push_back(c);
            continue;
        }
        ++scene.nextId;
        scene.fruits.push_back(f);
        ++placed;
    }
    classes = left;
    return placed;
}

Eigen::AlignedBox2d visibleTableArea(const CameraModel& camera, double upToHeightMm) {
    Eigen::AlignedBox2d box; // empty until extended
    for (double u : {0.0, double(camera.imageWidth - 1)})
        for (double v : {0.0, double(camera.imageHeight - 1)})
            for (double h : {0.0, upToHeightMm})
                if (const auto p = camera.pixelToTable(u, v, h))
                    box.extend(p->head<2>());
    return box;
}

bool coversGreyCard(const SceneFruit& f, const Eigen::AlignedBox2d& card, const CameraModel& camera,
                    double marginMm) {
    const double r = f.radiusMm + marginMm;
    if (card.exteriorDistance(f.xyMm) < r)
        return true;
    const auto top = camera.tableToPixel({f.xyMm.x(), f.xyMm.y(), 2.0 * f.centreHeightMm()});
    const auto seen = top ? camera.pixelToTable(top->x(), top->y(), 0.0) : std::nullopt;
    return seen && card.exteriorDistance(seen->head<2>()) < r;
}

std::optional<std::array<int, 4>> greyCardPixels(const Scene& scene, const CameraModel& camera) {
    if (!scene.greyCardMm)
        return std::nullopt;
    const Eigen::AlignedBox2d& c = *scene.greyCardMm;
    // The rectangle inside the four corners' images: left of the right corners, right of the
    // left ones, and so on.
    const auto mid = camera.tableToPixel({c.center().x(), c.center().y(), 0.0});
    if (!mid)
        return std::nullopt;
    double u0 = -1e9, u1 = 1e9, v0 = -1e9, v1 = 1e9;
    for (const auto corner : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::BottomRight,
                              Eigen::AlignedBox2d::TopLeft, Eigen::AlignedBox2d::TopRight}) {
        const Eigen::Vector2d xy = c.corner(corner);
        const auto p = camera.tableToPixel({xy.x(), xy.y(), 0.0});
        if (!p)
            return std::nullopt;
        // Which side of the card the corner is on, as the image has it: by the centre's image.
        if (p->x() < mid->x())
            u0 = std::max(u0, p->x());
        else
            u1 = std::min(u1, p->x());
        if (p->y() < mid->y())
            v0 = std::max(v0, p->y());
        else
            v1 = std::min(v1, p->y());
    }
    const Eigen::Vector2i lo(int(std::ceil(u0)), int(std::ceil(v0)));
    const Eigen::Vector2i hi(int(std::floor(u1)), int(std::floor(v1)));
    if (lo.x() < 0 || lo.y() < 0 || hi.x() >= camera.imageWidth || hi.y() >= camera.imageHeight ||
        hi.x() - lo.x() < 4 || hi.y() - lo.y() < 4)
        return std::nullopt;
    return std::array<int, 4>{lo.x(), lo.y(), hi.x() - lo.x() + 1, hi.y() - lo.y() + 1};
}

int trueGrade(const SceneFruit& fruit, const GradeTable& table) {
    return table.classify(fruit.diameterMm(), fruit.skinTruth.known, fruit.skinTruth.stage,
                          fruit.skinTruth.cci);
}

} // namespace sorter
