// Vision timings per frame at 1000x750, 1920x1080 (cropped from a 4:3 render) and 4000x3000:
// Detect (the pipeline), NaiveChain (the paper's chain at full resolution: equalise, median 5,
// Otsu, findContours, moments) and GreyFloor (one BGR-to-grey conversion: the least any detector
// costs).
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
