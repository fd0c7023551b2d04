// A record's write: one transaction (WAL, synchronous=FULL) into a file in the working folder,
// which is on this machine's disk when run from the build tree (a tmpfs /tmp would flatter it).
// Where it runs: run-sim writes in its main thread, not the sorting loop's.
#include "records/RecordStore.h"

#include <benchmark/benchmark.h>

#include <QDir>
#include <QTemporaryDir>

using namespace sorter;

namespace {

void BM_RecordAppend(benchmark::State& state) {
    QTemporaryDir dir(QDir::current().filePath(QStringLiteral("bench-records-XXXXXX")));
    RecordStore store;
    if (!dir.isValid() || !store.open(dir.filePath(QStringLiteral("r.db"))).ok()) {
        state.SkipWithError("cannot open a records file in the working folder");
        return;
    }
    FruitRecord r;
    r.cell = QStringLiteral("bench");
    r.diameterMm = 55.5;
    r.gradeName = QStringLiteral("medium");
    r.grade = 1;
    r.bin = 1;
    r.outcome = QStringLiteral("sorted");
    r.attempts = 1;
    r.cycleS = 1.9;
    for (auto _ : state) {
        const auto written = store.append(r);
        if (!written) {
            state.SkipWithError(written.error().c_str());
            return;
        }
    }
}
BENCHMARK(BM_RecordAppend)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();

} // namespace
