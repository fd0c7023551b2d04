// Vision timings per frame at 1000x750, 1920x1080 (cropped from a 4:3 render) and 4000x3000:
// Detect (the pipeline), NaiveChain (the paper's chain at full resolution: equalise, median 5,
// Otsu, findContours, moments) and GreyFloor (one BGR-to-grey conversion: the least any detector
// costs).
#include "core/Angles.h"
#include "core/motion/PickPlace.h"
#include "core/vision/ArmOutline.h"
#include "core/vision/Detector.h"
#include "core/vision/SceneRenderer.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <map>

using namespace sorter;

namespace {

struct Frame {
    cv::Mat image;
    CameraModel camera;
};

// A seeded scene of eight fruit (one touching pair) rendered once per size.
const Frame& frame(int width, int height) {
    static std::map<std::pair<int, int>, Frame> cache;
    const auto key = std::make_pair(width, height);
    if (auto it = cache.find(key); it != cache.end())
        return it->second;
    // 1920 x 1080 is not 4:3: render 1920 x 1440 of the same sensor and keep the middle rows.
    const int renderHeight = width * 3 / 4;
    const CameraModel camera = CameraModel::paper().scaledTo(width, renderHeight);
    SceneSpec spec;
    spec.seed = 2020;
    spec.fruits = 8;
    spec.touchingPairs = 1;
    const Scene scene = generateScene(spec, camera);
    SceneRenderer renderer(camera);
    cv::Mat image;
    renderer.render(scene, image);
    Frame f;
    if (renderHeight != height) {
        const int top = (renderHeight - height) / 2;
        f.image = image.rowRange(top, top + height).clone();
        // A centred crop: the principal point moves up by `top`; the aspect check is not for crops.
        f.camera = camera;
        f.camera.cy -= top;
        f.camera.imageHeight = height;
    } else {
        f.image = image;
        f.camera = camera;
    }
    return cache.emplace(key, std::move(f)).first->second;
}

void BM_Detect(benchmark::State& state) {
    const Frame& f = frame(int(state.range(0)), int(state.range(1)));
    Detector detector(f.camera, DetectorConfig{});
    std::vector<Detection> detections;
    for (auto _ : state) {
        detector.detect(f.image, detections);
        benchmark::DoNotOptimize(detections.data());
    }
    state.counters["fruit"] = double(detections.size());
}

void BM_NaiveChain(benchmark::State& state) {
    const Frame& f = frame(int(state.range(0)), int(state.range(1)));
    cv::Mat grey, eq, med, mask;
    std::vector<std::vector<cv::Point>> contours;
    for (auto _ : state) {
        cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
        cv::equalizeHist(grey, eq);
        cv::medianBlur(eq, med, 5);
        cv::threshold(med, mask, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
        contours.clear();
        cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        double sum = 0;
        for (const auto& c : contours)
            sum += cv::moments(c).m00;
        benchmark::DoNotOptimize(sum);
    }
}

void BM_GreyFloor(benchmark::State& state) {
    const Frame& f = frame(int(state.range(0)), int(state.range(1)));
    cv::Mat grey;
    for (auto _ : state) {
        cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
        benchmark::DoNotOptimize(grey.data);
    }
}

// The loop's look for the frame's mark on a pick's way to the bin: the arm's outline swept over
// every candidate window (0.15 s of motion from each segment end after the lift) against eight
// fruit discs, as placeFrameMark does before a cycle starts.
void BM_ArmOutlineOfThePick(benchmark::State& state) {
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    const PickPlaceConfig pick;
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    T.translation() = Eigen::Vector3d(0, -250, 0);
    const auto plan = planPickAndPlace(arm, map, pick, Eigen::Vector3d(180, 60, 28), 0,
                                       ServoAngles{pick.waitPose, pick.gripperOpenDeg});
    std::vector<ServoAngles> way; // the waypoints from the end of the lift to the drop point
    for (std::size_t k = std::size_t(StepKind::Lift); k < plan->steps.size(); ++k)
        for (const ServoAngles& w : plan->steps[k].waypoints)
            way.push_back(w);
    std::vector<Eigen::Vector3d> fruit;
    for (int k = 0; k < 8; ++k)
        fruit.push_back(Eigen::Vector3d(150 + 90 * k, 200 + 40 * k, 25));
    const ArmBody body;
    std::size_t strokes = 0;
    for (auto _ : state) {
        int clearAt = -1; // every window looked at: the worst case, none clear before the end
        for (std::size_t j = 0; j + 2 < way.size(); ++j) {
            ArmOutline outline(camera, 25);
            for (const ServoAngles& a : sweptPoses(way[j], way[j + 2]))
                outline.add(armCapsules(arm, body, a, 20, T, 60));
            strokes = outline.strokes().size();
            bool clear = true;
            for (const Eigen::Vector3d& f : fruit)
                clear = clear && !outline.covers(f.head<2>(), f.z());
            if (clear && clearAt < 0)
                clearAt = int(j);
        }
        benchmark::DoNotOptimize(clearAt);
    }
    state.counters["waypoints"] = double(way.size());
    state.counters["strokes_per_window"] = double(strokes);
}

// The synthetic camera's frame with the arm over the table, against the same without it.
void BM_RenderWithArm(benchmark::State& state) {
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    SceneRenderer renderer(camera);
    Scene scene;
    SceneSpec spec;
    spec.fruits = 8;
    addRandomFruit(scene, spec, camera, 8);
    if (state.range(0)) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
        T.translation() = Eigen::Vector3d(0, -250, 0);
        const ServoAngles at{JointVector(0.3, degToRad(50), degToRad(-70), degToRad(-70)), 70};
        for (const Capsule& c : armCapsules(ArmModel::paper(), ArmBody{}, at, 20, T, 60))
            scene.arm.push_back(SceneCapsule{c.a, c.b, c.radiusMm, Rgb{96, 98, 104}});
    }
    cv::Mat bgr;
    for (auto _ : state) {
        renderer.render(scene, bgr);
        benchmark::DoNotOptimize(bgr.data);
    }
}

} // namespace

// Names carry the frame size as WIDTHxHEIGHT.
BENCHMARK(BM_Detect)
    ->Name("BM_Detect_1000x750")
    ->Args({1000, 750})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Detect)
    ->Name("BM_Detect_1920x1080")
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Detect)
    ->Name("BM_Detect_4000x3000")
    ->Args({4000, 3000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NaiveChain)
    ->Name("BM_NaiveChain_1000x750")
    ->Args({1000, 750})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NaiveChain)
    ->Name("BM_NaiveChain_1920x1080")
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NaiveChain)
    ->Name("BM_NaiveChain_4000x3000")
    ->Args({4000, 3000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_GreyFloor)
    ->Name("BM_GreyFloor_1000x750")
    ->Args({1000, 750})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_GreyFloor)
    ->Name("BM_GreyFloor_1920x1080")
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_GreyFloor)
    ->Name("BM_GreyFloor_4000x3000")
    ->Args({4000, 3000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ArmOutlineOfThePick)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderWithArm)
    ->Name("BM_Render_1000x750_noArm")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderWithArm)
    ->Name("BM_Render_1000x750_withArm")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
