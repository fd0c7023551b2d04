// The detector allocates nothing per frame once it has seen the frames' kind: every buffer it
// needs is kept from frame to frame. Counted with the process-wide allocation counter over frames
// that differ (fruit, sizes, touching pairs, lighting), at the working resolution and with the
// reduction of a 12 MP frame.
#include "core/vision/Detector.h"
#include "core/vision/SceneRenderer.h"
#include "tests/support/AllocationCounter.h"

#include <QtTest>

using namespace sorter;
using sorter::testing::AllocationScope;

class TestDetectorAllocations : public QObject {
    Q_OBJECT
  private slots:
    void nothingAllocatedPerFrame_data();
    void nothingAllocatedPerFrame();
};

void TestDetectorAllocations::nothingAllocatedPerFrame_data() {
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("warmUpFrames");
    QTest::addColumn<int>("frames");
    QTest::newRow("1000x750") << 1000 << 24 << 12;
    QTest::newRow("4000x3000") << 4000 << 8 << 4;
}

void TestDetectorAllocations::nothingAllocatedPerFrame() {
    QFETCH(int, width);
    QFETCH(int, warmUpFrames);
    QFETCH(int, frames);
    const CameraModel camera = CameraModel::paper().scaledTo(width, width * 3 / 4);
    SceneRenderer renderer(camera);
    // Warm-up frames and measured frames are different scenes of the same kind.
    auto render = [&](int first, int count) {
        std::vector<cv::Mat> images(count);
        for (int i = 0; i < count; ++i) {
            SceneSpec spec;
            spec.seed = std::uint64_t(first + i);
            spec.fruits = 4 + (i * 3) % 7;
            spec.touchingPairs = i % 2;
            spec.kind = i % 3 ? FruitKind::Tomato : FruitKind::Orange;
            spec.varyLighting = spec.varyNoise = true;
            renderer.render(generateScene(spec, camera), images[i]);
        }
        return images;
    };
    const std::vector<cv::Mat> warmUp = render(300, warmUpFrames), measured = render(400, frames);
    DetectorConfig config;
    config.shape = flatteningOf(SceneSpec{}); // the drawn fruit's, as a profile gives it
    Detector detector(camera, config);
    std::vector<Detection> detections;
    std::size_t found = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (const cv::Mat& image : warmUp) {
            QCOMPARE(detector.detect(image, detections), std::string());
            found += detections.size();
        }
    QVERIFY(found >= std::size_t(8 * warmUpFrames));
    std::uint64_t allocations = 0;
    std::size_t measuredFound = 0;
    for (const cv::Mat& image : measured) {
        const AllocationScope scope;
        const std::string err = detector.detect(image, detections);
        allocations += scope.count();
        QCOMPARE(err, std::string());
        measuredFound += detections.size();
    }
    QVERIFY(measuredFound >= std::size_t(4 * frames));
    qInfo("%d x %d: %llu allocations in %d new frames (%zu fruit) after warm-up on %d others",
          camera.imageWidth, camera.imageHeight, static_cast<unsigned long long>(allocations),
          frames, measuredFound, warmUpFrames);
    QCOMPARE(allocations, std::uint64_t(0));
}

QTEST_GUILESS_MAIN(TestDetectorAllocations)
#include "tst_detectoralloc.moc"
