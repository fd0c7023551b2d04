// The GUI thread never waits on the worker: the main window runs over the real cell in simulation
// while the loop's thread renders and detects 4000 x 3000 frames, and a 60 Hz timer in the GUI
// thread measures how regularly the GUI's event loop turns (and how many frames the live view
// paints). The same with the cell at 1000 x 750 is the comparison.
#include "app/CellRuntime.h"
#include "ui/LabelLayout.h"
#include "ui/LiveView.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

using namespace sorter;

namespace {

void ensureApp() {
    static int argc = 1;
    static char name[] = "sorter-bench";
    static char* argv[] = {name, nullptr};
    if (!QCoreApplication::instance()) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
        new QApplication(argc, argv);
    }
}

void BM_GuiTicksWhileDetecting(benchmark::State& state) {
    ensureApp();
    app::RuntimeOptions o;
    o.width = int(state.range(0));
    o.height = int(state.range(1));
    o.initialFruit = 8;
    o.liveFps = 10;
    o.autoStart = true;
    app::CellRuntime runtime(o);
    ui::MainWindow window(runtime.handles());
    window.resize(1366, 768);
    window.show();
    runtime.start();
    // Let the worker get going (first frames of this size).
    QEventLoop warm;
    QTimer::singleShot(1500, &warm, &QEventLoop::quit);
    warm.exec();

    std::vector<double> gaps;
    int paintedBefore = window.liveView()->framesShown();
    double seconds = 0;
    for (auto _ : state) {
        QElapsedTimer clock;
        QTimer tick;
        tick.setTimerType(Qt::PreciseTimer);
        qint64 last = -1;
        QObject::connect(&tick, &QTimer::timeout, [&] {
            const qint64 now = clock.nsecsElapsed();
            if (last >= 0)
                gaps.push_back(double(now - last) / 1e6);
            last = now;
        });
        QEventLoop loop;
        clock.start();
        tick.start(16);
        QTimer::singleShot(1000, &loop, &QEventLoop::quit);
        loop.exec();
        seconds += double(clock.nsecsElapsed()) / 1e9;
    }
    const int painted = window.liveView()->framesShown() - paintedBefore;
    std::sort(gaps.begin(), gaps.end());
    state.counters["tick_gap_median_ms"] = gaps.empty() ? 0 : gaps[gaps.size() / 2];
    state.counters["tick_gap_p99_ms"] = gaps.empty() ? 0 : gaps[gaps.size() * 99 / 100];
    state.counters["tick_gap_max_ms"] = gaps.empty() ? 0 : gaps.back();
    state.counters["frames_painted_per_s"] = seconds > 0 ? painted / seconds : 0;
}

// The live view's label placement, once per paint: a crowded table of N fruit in clusters.
void BM_PlaceLabels(benchmark::State& state) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> x(0, 900), y(40, 540);
    std::vector<QRectF> fruit;
    std::vector<QSizeF> sizes;
    for (int i = 0; i < int(state.range(0)); ++i) {
        fruit.emplace_back(x(rng), y(rng), 48, 48);
        sizes.emplace_back(170, 16);
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(sorter::ui::placeLabels(fruit, sizes, QRectF(0, 0, 930, 560)));
}

} // namespace

BENCHMARK(BM_PlaceLabels)->Arg(8)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GuiTicksWhileDetecting)
    ->Args({1000, 750})
    ->Args({4000, 3000})
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);
