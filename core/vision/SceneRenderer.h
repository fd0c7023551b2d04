// The synthetic camera's optics: renders a Scene through a CameraModel (lens distortion included)
// to a BGR frame, with the true pixel region of every fruit.
#pragma once

#include "SyntheticScene.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include <vector>

namespace sorter {

struct FruitTruth {
    int id = 0;
    FruitKind kind = FruitKind::Tomato;
    Eigen::Vector3d centreTableMm = Eigen::Vector3d::Zero();
    double diameterMm = 0;
    double heightMm = 0;
    int pixels = 0; // pixel centres whose line of sight meets this fruit first
    Eigen::Vector2d centroidPx = Eigen::Vector2d::Zero();
    cv::Rect boundingBox;
    SkinTruth skin; // the colour of the skin the camera sees
};

class SceneRenderer {
  public:
    explicit SceneRenderer(const CameraModel& camera);

    const CameraModel& camera() const { return camera_; }

    // Renders into `bgr` (CV_8UC3, reallocated only when the size changes). `labels` (CV_16U,
    // 0 = table, else the fruit's index in scene.fruits + 1) and `truth` are filled when given.
    void render(const Scene& scene, cv::Mat& bgr, cv::Mat* labels = nullptr,
                std::vector<FruitTruth>* truth = nullptr);

  private:
    // The steps of render(): the table (texture or surface, light, shadows, distractors, the
    // lamp's reflections), each fruit into the z-buffer and the labels, the camera's blur and
    // noise, and the truth from the labels.
    void renderTable(const Scene& scene, cv::Mat& bgr) const;
    void renderFruit(const Scene& scene, std::size_t k, cv::Mat& bgr, cv::Mat& labels);
    void renderBall(const Scene& scene, const SceneBall& ball, cv::Mat& bgr);
    // A part of the arm: nearer than what it covers, it takes those pixels from any fruit.
    void renderCapsule(const Scene& scene, const SceneCapsule& part, cv::Mat& bgr, cv::Mat& labels);
    // The pixels a fruit or a box around `centre` (half-sides `a`, `a`, `c`) can cover (empty
    // when it is out of view).
    cv::Rect pixelBox(const SceneFruit& f) const;
    cv::Rect pixelBox(const Eigen::Vector3d& centre, double a, double c) const;
    void blurAndNoise(const Scene& scene, cv::Mat& bgr) const;
    // A surface's light as the camera records it, clamped to 8 bits: under a coloured light, each
    // channel's level through the light's gain in linear light.
    cv::Vec3b recorded(float b, float g, float r) const {
        auto c = [](float v) { return static_cast<uchar>(std::clamp(std::lround(v), 0L, 255L)); };
        if (!coloured_)
            return {c(b), c(g), c(r)};
        return {lightLut_[0][c(b)], lightLut_[1][c(g)], lightLut_[2][c(r)]};
    }
    void measureTruth(const Scene& scene, const cv::Mat& labels,
                      std::vector<FruitTruth>& truth) const;

    CameraModel camera_;
    Eigen::Matrix3f R_table_cam_;
    Eigen::Vector3f origin_; // optical centre in the table frame
    cv::Mat normalized_;     // CV_32FC2: ideal normalised coordinates of every pixel centre
    cv::Mat tableTexture_;   // CV_8UC3 texels covering the visible table
    double texelMm_ = 0.5;
    Eigen::Vector2d textureOriginMm_;
    bool coloured_ = false;                            // the light is not the camera's daylight
    std::array<std::array<uchar, 256>, 3> lightLut_{}; // b, g, r: a level under the light
    cv::Mat depth_;                                    // scratch z-buffer (CV_32F)
    cv::Mat labels_;                                   // scratch labels when the caller wants none
};

} // namespace sorter
