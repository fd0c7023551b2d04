// Ray casting through the camera model: each pixel centre's line of sight (lens distortion undone
// once per camera) meets the table or the nearest fruit, shaded with a Lambert + Blinn-Phong model.
#include "SceneRenderer.h"

#include "Colour.h"
#include "SkinModel.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sorter {
namespace {

// The nearer root t of A t^2 + B t + C = 0 (a line of sight meeting a quadric) when it lies in
// front of the camera and before `depth` (what the z-buffer holds); otherwise -1.
float nearerHit(float A, float B, float C, float depth) {
    const float disc = B * B - 4 * A * C;
    if (!(disc >= 0))
        return -1;
    const float t = (-B - std::sqrt(disc)) / (2 * A);
    return t > 0 && t < depth ? t : -1;
}

cv::Vec3b clampBgr(float b, float g, float r) {
    auto c = [](float v) { return static_cast<uchar>(std::clamp(std::lround(v), 0L, 255L)); };
    return {c(b), c(g), c(r)};
}

// The colour of a textured table at table point (x, y) mm, before lighting.
void surfaceColour(TableSurface surface, float x, float y, float c[3]) {
    if (surface == TableSurface::Concrete) {
        // Grey aggregate: coarse and fine speckle, dark pores.
        const float coarse = valueNoise(x / 3.0f, y / 3.0f, 11, 13);
        const float fine = valueNoise(x / 0.8f, y / 0.8f, 12, 13);
        const float pore = valueNoise(x / 1.2f, y / 1.2f, 13, 13) > 0.55f ? -45.0f : 0.0f;
        const float base = 128 + 22 * coarse + 18 * fine + pore;
        c[0] = base + 2;
        c[1] = base;
        c[2] = base - 1;
    } else {
        // Black granite: dark mottles, a few pale flecks.
        const float mottle = valueNoise(x / 6.0f, y / 6.0f, 21, 17);
        const float fleck = valueNoise(x / 1.0f, y / 1.0f, 22, 17) > 0.7f ? 55.0f : 0.0f;
        const float base = 34 + 8 * mottle + fleck;
        c[0] = base + 3;
        c[1] = base + 1;
        c[2] = base;
    }
}

// How much light reaches table point (x, y): fruit cast soft shadows away from the light.
float shadowFactor(const Scene& scene, const Eigen::Vector3f& L, float x, float y) {
    float f = 1.0f;
    for (const SceneFruit& fruit : scene.fruits) {
        const float h = float(fruit.centreHeightMm()) / std::max(0.2f, L.z());
        const float sx = float(fruit.xyMm.x()) - h * L.x(), sy = float(fruit.xyMm.y()) - h * L.y();
        const float r = float(fruit.radiusMm);
        const float d = std::hypot(x - sx, y - sy) / r;
        if (d < 1.4f) {
            const float t = std::clamp((1.4f - d) / 0.6f, 0.0f, 1.0f);
            f = std::min(f, 1.0f - 0.45f * t * t * (3 - 2 * t));
        }
    }
    return f;
}

} // namespace

SceneRenderer::SceneRenderer(const CameraModel& camera) : camera_(camera) {
    const Eigen::Isometry3d T = camera.T_table_cam();
    R_table_cam_ = T.linear().cast<float>();
    origin_ = T.translation().cast<float>();

    normalized_.create(camera.imageHeight, camera.imageWidth, CV_32FC2);
    cv::parallel_for_(cv::Range(0, camera.imageHeight), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            auto* row = normalized_.ptr<cv::Vec2f>(v);
            for (int u = 0; u < camera.imageWidth; ++u) {
                const auto n = camera_.pixelToNormalized({double(u), double(v)});
                const float nan = std::numeric_limits<float>::quiet_NaN();
                row[u] = n ? cv::Vec2f(float(n->x()), float(n->y())) : cv::Vec2f(nan, nan);
            }
        }
    });

    // The table: a light, nearly neutral surface with soft blotches and a faint grain, so that its
    // colour never resembles a fruit's. Texels cover what the camera sees at table level.
    const Eigen::AlignedBox2d area = visibleTableArea(camera, 0.0);
    const double minX = area.min().x(), maxX = area.max().x(), minY = area.min().y(),
                 maxY = area.max().y();
    const double margin = 20.0;
    textureOriginMm_ = {minX - margin, minY - margin};
    const int tw = std::clamp(int((maxX - minX + 2 * margin) / texelMm_) + 2, 16, 8192);
    const int th = std::clamp(int((maxY - minY + 2 * margin) / texelMm_) + 2, 16, 8192);
    tableTexture_.create(th, tw, CV_8UC3);
    cv::parallel_for_(cv::Range(0, th), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            auto* row = tableTexture_.ptr<cv::Vec3b>(y);
            for (int x = 0; x < tw; ++x) {
                const float X = float(x * texelMm_), Y = float(y * texelMm_);
                const float blotch = 0.6f * valueNoise(X / 60, Y / 60, 0, 7) +
                                     0.3f * valueNoise(X / 15, Y / 15, 1, 7);
                const float grain =
                    0.5f * std::sin(Y * 0.9f + 3.0f * valueNoise(X / 40, Y / 8, 2, 7));
                const float fine = valueNoise(X / 1.5f, Y / 1.5f, 3, 7);
                const float base = 172 + 12 * blotch + 4 * grain + 5 * fine;
                row[x] = clampBgr(base - 6, base - 1, base + 4); // a warm grey: chroma ~0.02
            }
        }
    });
}

void SceneRenderer::render(const Scene& scene, cv::Mat& bgr, cv::Mat* labelsOut,
                           std::vector<FruitTruth>* truth) {
    const int W = camera_.imageWidth, H = camera_.imageHeight;
    bgr.create(H, W, CV_8UC3);
    cv::Mat& labels = labelsOut ? *labelsOut : labels_;
    labels.create(H, W, CV_16U);
    labels.setTo(0);
    depth_.create(H, W, CV_32F);
    depth_.setTo(std::numeric_limits<float>::infinity());
    coloured_ = scene.lighting.kelvin > 0;
    if (coloured_) {
        // The camera balanced for daylight: what it records of a coloured light.
        const Eigen::Vector3d g = blackbodyGainsLinear(scene.lighting.kelvin);
        for (int k = 0; k < 3; ++k)
            for (int v = 0; v < 256; ++v)
                lightLut_[std::size_t(k)][std::size_t(v)] = static_cast<uchar>(std::clamp(
                    std::lround(255.0 * linearToSrgb(srgbToLinear(v) * g[2 - k])), 0L, 255L));
    }
    renderTable(scene, bgr);
    // Fruit, nearest first along each line of sight.
    for (std::size_t k = 0; k < scene.fruits.size(); ++k)
        renderFruit(scene, k, bgr, labels);
    for (const SceneBall& ball : scene.balls)
        renderBall(scene, ball, bgr);
    for (const SceneCapsule& part : scene.arm)
        renderCapsule(scene, part, bgr, labels);
    blurAndNoise(scene, bgr);
    if (truth)
        measureTruth(scene, labels, *truth);
}

void SceneRenderer::renderTable(const Scene& scene, cv::Mat& bgr) const {
    const int W = camera_.imageWidth, H = camera_.imageHeight;
    const SceneLighting& light = scene.lighting;
    const Eigen::Vector3f L = light.lightDirection.normalized().cast<float>();
    const float level = float(light.level);
    const Eigen::Vector2f grad = light.gradientPerMm.cast<float>();
    const float tableShade = 0.45f + 0.55f * std::max(0.0f, L.z());

    // Table.
    cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            const auto* nrow = normalized_.ptr<cv::Vec2f>(v);
            auto* out = bgr.ptr<cv::Vec3b>(v);
            for (int u = 0; u < W; ++u) {
                const Eigen::Vector3f d =
                    R_table_cam_ * Eigen::Vector3f(nrow[u][0], nrow[u][1], 1.0f);
                if (!(d.z() < 0) || !std::isfinite(d.z())) {
                    out[u] = {0, 0, 0};
                    continue;
                }
                const float t = -origin_.z() / d.z();
                const float X = origin_.x() + t * d.x(), Y = origin_.y() + t * d.y();
                const float tx = float((X - textureOriginMm_.x()) / texelMm_);
                const float ty = float((Y - textureOriginMm_.y()) / texelMm_);
                const int x0 = std::clamp(int(std::floor(tx)), 0, tableTexture_.cols - 2);
                const int y0 = std::clamp(int(std::floor(ty)), 0, tableTexture_.rows - 2);
                const float fx = std::clamp(tx - x0, 0.0f, 1.0f),
                            fy = std::clamp(ty - y0, 0.0f, 1.0f);
                const cv::Vec3b* r0 = tableTexture_.ptr<cv::Vec3b>(y0) + x0;
                const cv::Vec3b* r1 = tableTexture_.ptr<cv::Vec3b>(y0 + 1) + x0;
                float lit = level * (1.0f + grad.x() * X + grad.y() * Y) * tableShade;
                float c[3];
                if (scene.surface == TableSurface::Plain) {
                    for (int k = 0; k < 3; ++k)
                        c[k] = (r0[0][k] * (1 - fx) + r0[1][k] * fx) * (1 - fy) +
                               (r1[0][k] * (1 - fx) + r1[1][k] * fx) * fy;
                } else {
                    surfaceColour(scene.surface, X, Y, c);
                }
                if (scene.shadows)
                    lit *= shadowFactor(scene, L, X, Y);
                const Eigen::Vector2d at(X, Y);
                if (scene.greyCardMm && scene.greyCardMm->contains(at))
                    c[0] = c[1] = c[2] = float(Scene::kGreyCardLevel); // matte, neutral
                for (const SceneDistractor& dis : scene.distractors)
                    if (const auto cover = dis.coverAt(at)) {
                        const float grain =
                            1.0f + 0.06f * valueNoise(X / 2, Y / 2, 5, std::uint32_t(dis.seed));
                        const float shade = float(*cover) * grain;
                        c[0] = dis.color.b * shade;
                        c[1] = dis.color.g * shade;
                        c[2] = dis.color.r * shade;
                    }
                for (int k = 0; k < 3; ++k)
                    c[k] *= lit;
                for (const Eigen::Vector3d& lamp : scene.lampReflections) {
                    // A soft, nearly white reflection of the lamp on the glossy top.
                    const float r2 =
                        float(((X - lamp.x()) * (X - lamp.x()) + (Y - lamp.y()) * (Y - lamp.y())) /
                              (lamp.z() * lamp.z()));
                    if (r2 < 4.0f) {
                        const float glow = 200.0f * level * std::exp(-2.0f * r2);
                        c[0] += glow;
                        c[1] += glow;
                        c[2] += 0.97f * glow;
                    }
                }
                out[u] = recorded(c[0], c[1], c[2]);
            }
        }
    });
}

cv::Rect SceneRenderer::pixelBox(const SceneFruit& f) const {
    const double a = float(f.radiusMm), c = float(f.centreHeightMm()); // as the ray test has them
    return pixelBox(Eigen::Vector3d(f.xyMm.x(), f.xyMm.y(), c), a, c);
}

cv::Rect SceneRenderer::pixelBox(const Eigen::Vector3d& centre, double a, double c) const {
    const int W = camera_.imageWidth, H = camera_.imageHeight;
    // Image bounding box of the box, 2 px to spare.
    double u0 = W, v0 = H, u1 = -1, v1 = -1;
    for (double dz : {-1.0, 1.0})
        for (double dx : {-1.0, 1.0})
            for (double dy : {-1.0, 1.0}) {
                const auto p = camera_.tableToPixel(
                    {centre.x() + dx * a, centre.y() + dy * a, centre.z() + dz * c});
                if (!p)
                    continue;
                u0 = std::min(u0, p->x());
                v0 = std::min(v0, p->y());
                u1 = std::max(u1, p->x());
                v1 = std::max(v1, p->y());
            }
    const int bu0 = std::max(0, int(std::floor(u0)) - 2),
              bv0 = std::max(0, int(std::floor(v0)) - 2);
    const int bu1 = std::min(W - 1, int(std::ceil(u1)) + 2),
              bv1 = std::min(H - 1, int(std::ceil(v1)) + 2);
    if (bu1 < bu0 || bv1 < bv0)
        return {};
    return cv::Rect(bu0, bv0, bu1 - bu0 + 1, bv1 - bv0 + 1);
}

void SceneRenderer::renderFruit(const Scene& scene, std::size_t k, cv::Mat& bgr, cv::Mat& labels) {
    const SceneLighting& light = scene.lighting;
    const Eigen::Vector3f L = light.lightDirection.normalized().cast<float>();
    const float level = float(light.level);
    const Eigen::Vector2f grad = light.gradientPerMm.cast<float>();
    {
        const SceneFruit& f = scene.fruits[k];
        const float a = float(f.radiusMm), c = float(f.centreHeightMm());
        const Eigen::Vector3f C(float(f.xyMm.x()), float(f.xyMm.y()), c);
        const cv::Rect box = pixelBox(f);
        if (box.empty())
            return;
        const int bu0 = box.x, bv0 = box.y, bu1 = box.x + box.width - 1,
                  bv1 = box.y + box.height - 1;

        const bool tomato = f.kind == FruitKind::Tomato;
        const float ks = tomato ? 0.55f : 0.22f, shininess = tomato ? 90.0f : 22.0f;
        const float stemAngle = float(f.stemAngleRad);
        const Eigen::Vector3f o = origin_ - C;
        const Eigen::Vector3f os(o.x() / a, o.y() / a, o.z() / c);
        const std::uint16_t label = static_cast<std::uint16_t>(k + 1);

        cv::parallel_for_(cv::Range(bv0, bv1 + 1), [&](const cv::Range& rows) {
            for (int v = rows.start; v < rows.end; ++v) {
                const auto* nrow = normalized_.ptr<cv::Vec2f>(v);
                auto* out = bgr.ptr<cv::Vec3b>(v);
                auto* lab = labels.ptr<std::uint16_t>(v);
                auto* dep = depth_.ptr<float>(v);
                for (int u = bu0; u <= bu1; ++u) {
                    const Eigen::Vector3f d =
                        R_table_cam_ * Eigen::Vector3f(nrow[u][0], nrow[u][1], 1.0f);
                    const Eigen::Vector3f ds(d.x() / a, d.y() / a, d.z() / c);
                    const float t =
                        nearerHit(ds.squaredNorm(), 2 * os.dot(ds), os.squaredNorm() - 1, dep[u]);
                    if (!(t > 0))
                        continue;
                    dep[u] = t;
                    lab[u] = label;

                    const Eigen::Vector3f s = os + t * ds; // on the unit sphere
                    const Eigen::Vector3f N =
                        Eigen::Vector3f(s.x() / a, s.y() / a, s.z() / c).normalized();
                    const Eigen::Vector3f V = (-d).normalized();
                    const Eigen::Vector3f Hh = (L + V).normalized();
                    const float diffuse = std::max(0.0f, N.dot(L));
                    const float spec = ks * std::pow(std::max(0.0f, N.dot(Hh)), shininess);
                    const Eigen::Vector3f P = origin_ + t * d;
                    const float lit = level * (1.0f + grad.x() * P.x() + grad.y() * P.y());

                    const Eigen::Vector3f albedo =
                        skinAlbedo(f, s, std::atan2(s.y(), s.x()) - stemAngle);
                    const float shade = (0.28f + 0.72f * diffuse) * lit;
                    const float highlight = spec * 255.0f * lit;
                    out[u] =
                        recorded(albedo.x() * shade + highlight, albedo.y() * shade + highlight,
                                 albedo.z() * shade + highlight);
                }
            }
        });
    }
}

void SceneRenderer::renderBall(const Scene& scene, const SceneBall& ball, cv::Mat& bgr) {
    const cv::Rect box = pixelBox(ball.centreTableMm, ball.radiusMm, ball.radiusMm);
    if (box.empty())
        return;
    const Eigen::Vector3f L = scene.lighting.lightDirection.normalized().cast<float>();
    const float level = float(scene.lighting.level);
    const Eigen::Vector2f grad = scene.lighting.gradientPerMm.cast<float>();
    const float r = float(ball.radiusMm);
    const Eigen::Vector3f o = origin_ - ball.centreTableMm.cast<float>();
    const Eigen::Vector3f albedo(ball.color.b, ball.color.g, ball.color.r);
    cv::parallel_for_(cv::Range(box.y, box.y + box.height), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            const auto* nrow = normalized_.ptr<cv::Vec2f>(v);
            auto* out = bgr.ptr<cv::Vec3b>(v);
            auto* dep = depth_.ptr<float>(v);
            for (int u = box.x; u < box.x + box.width; ++u) {
                const Eigen::Vector3f d =
                    R_table_cam_ * Eigen::Vector3f(nrow[u][0], nrow[u][1], 1.0f);
                const float t =
                    nearerHit(d.squaredNorm(), 2 * o.dot(d), o.squaredNorm() - r * r, dep[u]);
                if (!(t > 0))
                    continue;
                dep[u] = t;
                const Eigen::Vector3f N = (o + t * d) / r;
                const Eigen::Vector3f P = origin_ + t * d;
                const float lit = level * (1.0f + grad.x() * P.x() + grad.y() * P.y());
                const float shade = (0.35f + 0.65f * std::max(0.0f, N.dot(L))) * lit;
                out[u] = recorded(albedo.x() * shade, albedo.y() * shade, albedo.z() * shade);
            }
        }
    });
}

void SceneRenderer::renderCapsule(const Scene& scene, const SceneCapsule& part, cv::Mat& bgr,
                                  cv::Mat& labels) {
    const Eigen::Vector3d lo = part.a.cwiseMin(part.b), hi = part.a.cwiseMax(part.b);
    const Eigen::Vector3d half = (hi - lo) / 2 + Eigen::Vector3d::Constant(part.radiusMm);
    const cv::Rect box = pixelBox((lo + hi) / 2, std::max(half.x(), half.y()), half.z());
    if (box.empty())
        return;
    const Eigen::Vector3f L = scene.lighting.lightDirection.normalized().cast<float>();
    const float level = float(scene.lighting.level);
    const Eigen::Vector2f grad = scene.lighting.gradientPerMm.cast<float>();
    const float r = float(part.radiusMm);
    const Eigen::Vector3f A = part.a.cast<float>(), B = part.b.cast<float>();
    const Eigen::Vector3f ab = B - A;
    const float abab = ab.squaredNorm();
    const Eigen::Vector3f albedo(part.color.b, part.color.g, part.color.r);
    // Where the ray o + s e (e a unit vector) first meets the sphere of radius r about c.
    auto sphere = [r](const Eigen::Vector3f& o, const Eigen::Vector3f& e,
                      const Eigen::Vector3f& c) {
        const Eigen::Vector3f oc = o - c;
        const float b = oc.dot(e), disc = b * b - (oc.squaredNorm() - r * r);
        return disc >= 0 ? -b - std::sqrt(disc) : -1.0f;
    };
    cv::parallel_for_(cv::Range(box.y, box.y + box.height), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            const auto* nrow = normalized_.ptr<cv::Vec2f>(v);
            auto* out = bgr.ptr<cv::Vec3b>(v);
            auto* dep = depth_.ptr<float>(v);
            auto* lab = labels.ptr<std::uint16_t>(v);
            for (int u = box.x; u < box.x + box.width; ++u) {
                const Eigen::Vector3f d =
                    R_table_cam_ * Eigen::Vector3f(nrow[u][0], nrow[u][1], 1.0f);
                const float dn = d.norm();
                const Eigen::Vector3f e = d / dn;
                // The cylinder between the ends: |(P - A) x ab| = r |ab| with P = o + s e.
                float s = -1;
                const Eigen::Vector3f oa = origin_ - A;
                const float eab = e.dot(ab), oaab = oa.dot(ab);
                const float qa = abab - eab * eab;
                const float qb = abab * e.dot(oa) - oaab * eab;
                const float qc = abab * oa.squaredNorm() - oaab * oaab - r * r * abab;
                const float disc = qb * qb - qa * qc;
                if (qa > 1e-6f && disc >= 0) {
                    const float t = (-qb - std::sqrt(disc)) / qa;
                    const float along = oaab + t * eab; // (P - A) . ab
                    if (along >= 0 && along <= abab)
                        s = t;
                }
                if (!(s > 0)) { // the rounded ends
                    const float sa = sphere(origin_, e, A), sb = sphere(origin_, e, B);
                    s = sa > 0 && (!(sb > 0) || sa < sb) ? sa : sb;
                }
                if (!(s > 0))
                    continue;
                const float t = s / dn; // in the z-buffer's units (multiples of d)
                if (!(t < dep[u]))
                    continue;
                dep[u] = t;
                lab[u] = 0; // no fruit is seen here
                const Eigen::Vector3f P = origin_ + s * e;
                const float k = abab > 0 ? std::clamp((P - A).dot(ab) / abab, 0.0f, 1.0f) : 0.0f;
                const Eigen::Vector3f N = (P - (A + k * ab)).normalized();
                const float lit = level * (1.0f + grad.x() * P.x() + grad.y() * P.y());
                const float shade = (0.3f + 0.7f * std::max(0.0f, N.dot(L))) * lit;
                out[u] = recorded(albedo.x() * shade, albedo.y() * shade, albedo.z() * shade);
            }
        }
    });
}

void SceneRenderer::blurAndNoise(const Scene& scene, cv::Mat& bgr) const {
    const int W = camera_.imageWidth, H = camera_.imageHeight;
    if (scene.blurSigmaPx > 0)
        cv::GaussianBlur(bgr, bgr, cv::Size(), scene.blurSigmaPx);
    if (scene.noiseSigma > 0) {
        cv::RNG rng(scene.seed * 0x9E3779B97F4A7C15ull + 1);
        cv::Mat noise(H, W, CV_16SC3);
        rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(scene.noiseSigma));
        cv::add(bgr, noise, bgr, cv::noArray(), CV_8U);
    }
}

void SceneRenderer::measureTruth(const Scene& scene, const cv::Mat& labels,
                                 std::vector<FruitTruth>& out) const {
    const int W = camera_.imageWidth, H = camera_.imageHeight;
    std::vector<FruitTruth>* truth = &out;
    {
        truth->assign(scene.fruits.size(), FruitTruth{});
        std::vector<double> su(scene.fruits.size()), sv(scene.fruits.size());
        std::vector<int> minU(scene.fruits.size(), W), minV(scene.fruits.size(), H),
            maxU(scene.fruits.size(), -1), maxV(scene.fruits.size(), -1);
        for (int v = 0; v < H; ++v) {
            const auto* lab = labels.ptr<std::uint16_t>(v);
            for (int u = 0; u < W; ++u) {
                if (!lab[u])
                    continue;
                const int k = lab[u] - 1;
                FruitTruth& t = (*truth)[k];
                ++t.pixels;
                su[k] += u;
                sv[k] += v;
                minU[k] = std::min(minU[k], u);
                maxU[k] = std::max(maxU[k], u);
                minV[k] = std::min(minV[k], v);
                maxV[k] = std::max(maxV[k], v);
            }
        }
        for (std::size_t k = 0; k < scene.fruits.size(); ++k) {
            const SceneFruit& f = scene.fruits[k];
            FruitTruth& t = (*truth)[k];
            t.id = f.id;
            t.kind = f.kind;
            t.centreTableMm = f.centreTableMm();
            t.diameterMm = f.diameterMm();
            t.heightMm = 2 * f.centreHeightMm();
            if (f.skin.kind != SkinPattern::Kind::Plain)
                t.skin = skinTruthOf(f, (origin_ - f.centreTableMm().cast<float>()).normalized());
            if (t.pixels > 0) {
                t.centroidPx = {su[k] / t.pixels, sv[k] / t.pixels};
                t.boundingBox =
                    cv::Rect(minU[k], minV[k], maxU[k] - minU[k] + 1, maxV[k] - minV[k] + 1);
            }
        }
    }
}

} // namespace sorter
