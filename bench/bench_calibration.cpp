// Calibration timing: 20 views of a 9 x 6 board at 4000 x 3000, board detection and Zhang
// calibration together (the views are rendered once, before timing; rendering takes ~30 s).
#include "calibration/BoardDetector.h"
#include "calibration/BoardRenderer.h"
#include "calibration/Calibrator.h"

#include <benchmark/benchmark.h>

using namespace sorter;

namespace {

void BM_CalibrateDetect20Views_4000x3000(benchmark::State& state) {
    const CameraModel cam = CameraModel::paper();
    const BoardSpec board{{9, 6}, 25.0};
    static const std::vector<cv::Mat> images = [&] { // rendered once for all repetitions
        std::vector<cv::Mat> out;
        for (const BoardView& v : randomBoardViews(cam, board, 20, 7))
            out.push_back(renderBoard(cam, board, v));
        return out;
    }();
    double rms = 0;
    for (auto _ : state) {
        std::vector<CalibrationView> views;
        for (std::size_t i = 0; i < images.size(); ++i) {
            const BoardDetection d = detectBoard(images[i], board);
            if (d.found)
                views.push_back({std::to_string(i), d.corners});
        }
        const auto r = calibrateViews(views, board, images.front().size());
        rms = r ? r->rmsPx : -1;
        benchmark::DoNotOptimize(rms);
    }
    state.counters["rms_px"] = rms;
}
BENCHMARK(BM_CalibrateDetect20Views_4000x3000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->UseRealTime();

} // namespace
