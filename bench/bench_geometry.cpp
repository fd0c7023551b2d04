// Geometry core timings: FK, IK (all solutions, limits checked, one choice), pitch search, and the
// camera's pixel <-> table mappings. Inputs cycle through a pre-made set so branch prediction and
// caches see realistic variety and nothing is allocated inside the timed loop.
#include "core/Angles.h"
#include "core/CameraModel.h"
#include "core/FruitGeometry.h"
#include "core/InverseKinematics.h"
#include "core/Kinematics.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

using namespace sorter;

namespace {

constexpr int kInputs = 4096;

std::vector<JointVector> randomJoints() {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(degToRad(-90), degToRad(90));
    std::vector<JointVector> qs(kInputs);
    for (auto& q : qs)
        q = JointVector(u(rng), u(rng), u(rng), u(rng));
    return qs;
}

std::vector<IkRequest> reachableRequests(bool searchPitch) {
    const ArmModel arm = ArmModel::paper();
    std::vector<IkRequest> reqs;
    for (const JointVector& q : randomJoints()) {
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        const Eigen::Vector3d p = T.translation();
        reqs.push_back(
            {p, toolPitch(T, std::atan2(p.y(), p.x())), searchPitch, ElbowPreference::Up});
    }
    return reqs;
}

void BM_ForwardKinematics(benchmark::State& state) {
    const ArmModel arm = ArmModel::paper();
    const auto qs = randomJoints();
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(forwardKinematics(arm, qs[i]));
        i = (i + 1) % qs.size();
    }
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematics(benchmark::State& state) {
    const ArmModel arm = ArmModel::paper();
    const auto reqs = reachableRequests(false);
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(solveIk(arm, reqs[i], JointVector::Zero()));
        i = (i + 1) % reqs.size();
    }
}
BENCHMARK(BM_InverseKinematics);

// Targets from above (pitch -90) on the table at grasp height: the sorting loop's real query, with
// the pitch search running for those that need it.
void BM_InverseKinematicsPickFromAbove(benchmark::State& state) {
    const ArmModel arm = ArmModel::paper();
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> r(60, 200), a(degToRad(-85), degToRad(85));
    std::vector<IkRequest> reqs;
    for (int k = 0; k < kInputs; ++k) {
        const double rr = r(rng), aa = a(rng);
        reqs.push_back({Eigen::Vector3d(rr * std::cos(aa), rr * std::sin(aa), 30), degToRad(-90),
                        true, ElbowPreference::Up});
    }
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(solveIk(arm, reqs[i], JointVector::Zero()));
        i = (i + 1) % reqs.size();
    }
}
BENCHMARK(BM_InverseKinematicsPickFromAbove);

std::vector<Eigen::Vector2d> randomPixels() {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 3999), v(0, 2999);
    std::vector<Eigen::Vector2d> px(kInputs);
    for (auto& p : px)
        p = {u(rng), v(rng)};
    return px;
}

void BM_PixelToTable(benchmark::State& state) {
    const CameraModel cam = CameraModel::paper();
    const auto px = randomPixels();
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(cam.pixelToTable(px[i].x(), px[i].y(), 30.0));
        i = (i + 1) % px.size();
    }
}
BENCHMARK(BM_PixelToTable);

void BM_TableToPixel(benchmark::State& state) {
    const CameraModel cam = CameraModel::paper();
    std::vector<Eigen::Vector3d> pts;
    for (const auto& p : randomPixels())
        pts.push_back(*cam.pixelToTable(p.x(), p.y(), 30.0));
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(cam.tableToPixel(pts[i]));
        i = (i + 1) % pts.size();
    }
}
BENCHMARK(BM_TableToPixel);

void BM_MeasureFruit(benchmark::State& state) {
    const CameraModel cam = CameraModel::paper();
    const auto px = randomPixels();
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(measureFruitPixels(cam, px[i], 50000.0));
        i = (i + 1) % px.size();
    }
}
BENCHMARK(BM_MeasureFruit);

// One fruit's spheroid fit as the detector runs it: 180 outline points with 0.2 px of noise, 25 deg
// off the axis of a 1000 x 750 camera, started from the sphere inversion. Arg 0: flattening held at
// the prior's mean; 1: measured.
void BM_SpheroidFit(benchmark::State& state) {
    CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    cam.distortion = {};
    const Eigen::Vector3d o = cam.cameraPositionInTable();
    const Eigen::Vector2d xy(o.x() + o.z() * std::tan(degToRad(25.0)), o.y() + 30);
    auto points = spheroidOutlineNormalized(cam, xy, 28, 0.95, 180);
    std::mt19937_64 rng(4);
    std::normal_distribution<double> noise(0, 0.2 / cam.fx);
    std::vector<Eigen::Vector2d> px;
    for (auto& p : points) {
        p += Eigen::Vector2d(noise(rng), noise(rng));
        px.push_back(cam.normalizedToPixel(p));
    }
    const FlatteningPrior prior{0.97, state.range(0) ? 0.0173 : 0.0};
    const auto start = measureFruitOutline(cam, px, prior.mean);
    for (auto _ : state)
        benchmark::DoNotOptimize(fitSpheroidOutline(cam, points, *start, prior, cam.fx, {3, 0.1}));
}
BENCHMARK(BM_SpheroidFit)->Arg(0)->Arg(1);

} // namespace
