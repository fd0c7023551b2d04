// Calibration timing: 20 views of a 9 x 6 board at 4000 x 3000, board detection and Zhang
// calibration together (the views are rendered once, before timing; rendering takes ~30 s). Three
// ways: the views searched on all cores (as sorter-cli calibrate and the wizard's batch do), one
// after the other (the ratio), and from PNG files in memory (decoding included, as from disk).
// Counters: detect_s and calibrate_s, the two stages; per_view_ms, detection per view.
#include "calibration/BoardDetector.h"
#include "calibration/BoardRenderer.h"
#include "calibration/Calibrator.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include <chrono>

using namespace sorter;

namespace {

const BoardSpec kBoard{{9, 6}, 25.0};

const std::vector<cv::Mat>& views4000x3000() {
    static const std::vector<cv::Mat> images = [] { // rendered once for all benchmarks
        const CameraModel cam = CameraModel::paper();
        std::vector<cv::Mat> out;
        for (const BoardView& v : randomBoardViews(cam, kBoard, 20, 7))
            out.push_back(renderBoard(cam, kBoard, v));
        return out;
    }();
    return images;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

enum class Way { Parallel, Sequential, FromPng };

void calibrate20(benchmark::State& state, Way way) {
    const std::vector<cv::Mat>& images = views4000x3000();
    std::vector<std::vector<uchar>> png;
    if (way == Way::FromPng)
        for (const cv::Mat& m : images)
            cv::imencode(".png", m, png.emplace_back());
    double rms = 0, detectS = 0, calibrateS = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<BoardDetection> found;
        if (way == Way::Sequential) {
            for (const cv::Mat& m : images)
                found.push_back(detectBoard(m, kBoard));
        } else {
            found = detectBoards(
                int(images.size()),
                [&](int i) {
                    return way == Way::FromPng
                               ? cv::imdecode(png[std::size_t(i)], cv::IMREAD_UNCHANGED)
                               : images[std::size_t(i)];
                },
                kBoard);
        }
        std::vector<CalibrationView> views;
        for (std::size_t i = 0; i < found.size(); ++i)
            if (found[i].found)
                views.push_back({std::to_string(i), found[i].corners});
        detectS = secondsSince(t0);
        const auto t1 = std::chrono::steady_clock::now();
        const auto r = calibrateViews(views, kBoard, images.front().size());
        calibrateS = secondsSince(t1);
        rms = r && views.size() == images.size() ? r->rmsPx : -1;
        benchmark::DoNotOptimize(rms);
    }
    state.counters["rms_px"] = rms; // -1 if a view was missed or the calibration failed
    state.counters["detect_s"] = detectS;
    state.counters["calibrate_s"] = calibrateS;
    state.counters["per_view_ms"] = 1000 * detectS / double(images.size());
}

void BM_Calibrate20Views_4000x3000(benchmark::State& state) {
    calibrate20(state, Way::Parallel);
}
void BM_Calibrate20Views_4000x3000_OneCore(benchmark::State& state) {
    calibrate20(state, Way::Sequential);
}
void BM_Calibrate20Views_4000x3000_FromPng(benchmark::State& state) {
    calibrate20(state, Way::FromPng);
}
BENCHMARK(BM_Calibrate20Views_4000x3000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->UseRealTime();
BENCHMARK(BM_Calibrate20Views_4000x3000_OneCore)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->UseRealTime();
BENCHMARK(BM_Calibrate20Views_4000x3000_FromPng)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->UseRealTime();

} // namespace
