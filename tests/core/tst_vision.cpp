// Vision: the synthetic camera's ground truth, and the detector against it: every fruit found once,
// graded, located; touching fruit split; bad frames refused with a reason.
#include "core/vision/Detector.h"
#include "core/vision/EmptyTableLearner.h"
#include "core/vision/Overlay.h"
#include "core/vision/SceneRenderer.h"

#include <opencv2/imgproc.hpp>

#include <QtTest>

#include <numbers>

using namespace sorter;

namespace {

const CameraModel kCamera = CameraModel::paper().scaledTo(1000, 750);

// Index of the detection nearest to a truth centroid, or -1 beyond half the fruit's image radius.
int match(const std::vector<Detection>& detections, const FruitTruth& t) {
    int best = -1;
    double bestDist = 0.5 * std::sqrt(t.pixels / std::numbers::pi);
    for (std::size_t i = 0; i < detections.size(); ++i) {
        const double d = (detections[i].centroidPx - t.centroidPx).norm();
        if (d < bestDist) {
            bestDist = d;
            best = int(i);
        }
    }
    return best;
}

DetectorConfig physical() {
    DetectorConfig c;
    c.grading.mode = GradingMode::Physical;
    return c;
}

} // namespace

class TestVision : public QObject {
    Q_OBJECT
  private slots:
    void renderingIsDeterministicForASeed();
    void truthMatchesTheSceneGeometry();
    void generatedFruitAreInViewAndApart();
    void detectsGradesAndLocatesEveryFruit();
    void eachFruitsFlatteningIsMeasuredFromItsOutline();
    void touchingFruitGiveTwoDetections();
    void emptyTableHasNoDetections();
    void badFramesAreRefusedWithAReason();
    void otherResolutionOfTheSameSensorIsScaled();
    void regradingFollowsTheThresholds();
    void overlayDrawsInTheGradeColour();
    void distractorsAreFlaggedNotFruit();
    void bananaIsNeverCutIntoFruit();
    void fruitOfEveryRipenessOnTexturedTablesIsFound();
    void letterboxBarsAreNotTheTable();
    void anyFrameIsDescribedByAGenericCamera();
    void learnedEmptyTableMakesItsTextureTable();
    void emptyTableIsLearnedFromStillClearFramesOnly();
    void lowConfidenceIsFlaggedAtTheProfilesThreshold();
};

void TestVision::renderingIsDeterministicForASeed() {
    SceneSpec spec;
    spec.seed = 77;
    spec.fruits = 5;
    spec.varyLighting = spec.varyNoise = true;
    SceneRenderer r(kCamera);
    cv::Mat a, b;
    r.render(generateScene(spec, kCamera), a);
    r.render(generateScene(spec, kCamera), b);
    QCOMPARE(cv::norm(a, b, cv::NORM_INF), 0.0);
    spec.seed = 78;
    r.render(generateScene(spec, kCamera), b);
    QVERIFY(cv::norm(a, b, cv::NORM_INF) > 0);
}

void TestVision::truthMatchesTheSceneGeometry() {
    SceneSpec spec;
    spec.seed = 5;
    spec.fruits = 6;
    const Scene scene = generateScene(spec, kCamera);
    QCOMPARE(int(scene.fruits.size()), 6);
    SceneRenderer r(kCamera);
    cv::Mat image, labels;
    std::vector<FruitTruth> truth;
    r.render(scene, image, &labels, &truth);
    QCOMPARE(truth.size(), scene.fruits.size());
    for (std::size_t k = 0; k < truth.size(); ++k) {
        const SceneFruit& f = scene.fruits[k];
        QCOMPARE(truth[k].diameterMm, f.diameterMm());
        QCOMPARE(cv::countNonZero(labels == int(k + 1)), truth[k].pixels);
        // The fruit's image lies around the projection of its centre, and is about as big as a disc
        // of its diameter at its depth (within the off-axis stretch and the flattening).
        const auto px = kCamera.tableToPixel(f.centreTableMm());
        QVERIFY(px);
        QVERIFY((*px - truth[k].centroidPx).norm() < 2.0);
        const double depth = (kCamera.T_cam_table * f.centreTableMm()).z();
        const double disc =
            std::numbers::pi * std::pow(0.5 * f.diameterMm() * kCamera.fx / depth, 2);
        QVERIFY2(truth[k].pixels > 0.85 * disc && truth[k].pixels < 1.4 * disc,
                 qPrintable(QString::number(truth[k].pixels / disc)));
    }
}

void TestVision::generatedFruitAreInViewAndApart() {
    SceneSpec spec;
    spec.fruits = 10;
    spec.touchingPairs = 2;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        spec.seed = seed;
        const Scene s = generateScene(spec, kCamera);
        QCOMPARE(int(s.fruits.size()), 10);
        int touching = 0;
        for (std::size_t a = 0; a < s.fruits.size(); ++a)
            for (std::size_t b = a + 1; b < s.fruits.size(); ++b) {
                // As spheres of their equatorial radii about their centres: touching pairs of
                // unequal size overlap seen from above, but never in space.
                const double gap =
                    (s.fruits[a].centreTableMm() - s.fruits[b].centreTableMm()).norm() -
                    s.fruits[a].radiusMm - s.fruits[b].radiusMm;
                QVERIFY(gap > -1e-9);
                touching += gap < 0.5;
            }
        QVERIFY(touching >= 2);
    }
}

void TestVision::detectsGradesAndLocatesEveryFruit() {
    // 45 scenes of varied lighting, noise and blur, a third with touching pairs. Bounds: recall and
    // precision 0.995, grades 0.99, centre RMS 0.5 mm and max 1.5 mm in 3D and on the table plane
    // (the figures). The centre's height carries each fruit's flattening (up to 6 %, 1 mm
    // on a 65 mm fruit), which the detector measures where the outline shows it.
    SceneRenderer renderer(kCamera);
    DetectorConfig config = physical();
    config.shape = flatteningOf(SceneSpec{}); // the generator's: uniform over [0.94, 1]
    Detector detector(kCamera, config);
    cv::Mat image;
    std::vector<FruitTruth> truth;
    std::vector<Detection> detections;
    int fruits = 0, found = 0, graded = 0, total = 0;
    double sq = 0, worst = 0, sqXy = 0, worstXy = 0;
    for (int i = 0; i < 45; ++i) {
        SceneSpec spec;
        spec.seed = 1000 + i;
        spec.fruits = 4 + i % 6;
        spec.touchingPairs = i % 3 == 0 ? 1 : 0;
        spec.kind = i % 2 ? FruitKind::Orange : FruitKind::Tomato;
        spec.varyLighting = spec.varyNoise = true;
        renderer.render(generateScene(spec, kCamera), image, nullptr, &truth);
        QCOMPARE(detector.detect(image, detections), std::string());
        total += int(detections.size());
        for (const FruitTruth& t : truth) {
            ++fruits;
            const int m = match(detections, t);
            if (m < 0)
                continue;
            ++found;
            const Detection& d = detections[m];
            QVERIFY(d.located);
            graded += d.grade == config.grading.table.classify(t.diameterMm);
            const double e = (d.tableMm - t.centreTableMm).norm();
            const double exy = (d.tableMm - t.centreTableMm).head<2>().norm();
            sq += e * e;
            worst = std::max(worst, e);
            sqXy += exy * exy;
            worstXy = std::max(worstXy, exy);
        }
    }
    const double rms = std::sqrt(sq / found), rmsXy = std::sqrt(sqXy / found);
    qInfo("%d fruit: %d found, %d detections, %d graded right; centre error rms %.3f mm, max %.3f "
          "mm; "
          "on the table plane rms %.3f mm, max %.3f mm",
          fruits, found, total, graded, rms, worst, rmsXy, worstXy);
    QVERIFY(double(found) / fruits >= 0.995);
    QVERIFY(double(found) / total >= 0.995);
    QVERIFY(double(graded) / found >= 0.99);
    QVERIFY(rmsXy < 0.5);
    QVERIFY(worstXy < 1.5);
    QVERIFY(rms < 0.5);
    QVERIFY(worst < 1.5);
}

void TestVision::eachFruitsFlatteningIsMeasuredFromItsOutline() {
    // Fruit flattened by up to 6 %: with the flattening's spread given, the detector reads each
    // fruit's own from its outline, and the centre heights come out closer than with every fruit
    // taken at the mean. At 2000 x 1500 fruit are large enough in the frame for this to show.
    const CameraModel camera = CameraModel::paper().scaledTo(2000, 1500);
    SceneRenderer renderer(camera);
    DetectorConfig assumed = physical();
    assumed.shape.mean = flatteningOf(SceneSpec{}).mean;
    DetectorConfig measured = assumed;
    measured.shape.sigma = flatteningOf(SceneSpec{}).sigma;
    Detector assumedDetector(camera, assumed), measuredDetector(camera, measured);
    cv::Mat image;
    std::vector<FruitTruth> truth;
    std::vector<Detection> a, m;
    double sqAssumed = 0, sqMeasured = 0;
    int n = 0, sigmaShown = 0;
    for (int i = 0; i < 8; ++i) {
        SceneSpec spec;
        spec.seed = 2000 + i;
        spec.fruits = 7;
        spec.varyLighting = spec.varyNoise = true;
        renderer.render(generateScene(spec, camera), image, nullptr, &truth);
        QCOMPARE(assumedDetector.detect(image, a), std::string());
        QCOMPARE(measuredDetector.detect(image, m), std::string());
        for (const FruitTruth& t : truth) {
            const int ia = match(a, t), im = match(m, t);
            QVERIFY(ia >= 0 && im >= 0);
            QCOMPARE(a[ia].flattening, assumed.shape.mean);
            QCOMPARE(a[ia].flatteningSigma, 0.0);
            // A measured flattening comes with its uncertainty, never more than the prior's.
            QVERIFY(m[im].flatteningSigma > 0);
            QVERIFY(m[im].flatteningSigma <= measured.shape.sigma * (1 + 1e-9));
            sigmaShown += m[im].flatteningSigma < 0.8 * measured.shape.sigma;
            const double ea = a[ia].tableMm.z() - t.centreTableMm.z(),
                         em = m[im].tableMm.z() - t.centreTableMm.z();
            sqAssumed += ea * ea;
            sqMeasured += em * em;
            ++n;
        }
    }
    const double rmsAssumed = std::sqrt(sqAssumed / n), rmsMeasured = std::sqrt(sqMeasured / n);
    qInfo("%d fruit at 2000 x 1500: centre height error rms %.3f mm assumed, %.3f mm measured; %d "
          "flattenings measured to better than 0.8 of the prior's spread",
          n, rmsAssumed, rmsMeasured, sigmaShown);
    QVERIFY(rmsMeasured < 0.85 * rmsAssumed);
    QVERIFY(sigmaShown >= n / 5);
}

void TestVision::touchingFruitGiveTwoDetections() {
    SceneRenderer renderer(kCamera);
    Detector detector(kCamera, physical());
    cv::Mat image;
    std::vector<FruitTruth> truth;
    std::vector<Detection> detections;
    int pairs = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        SceneSpec spec;
        spec.seed = seed;
        spec.fruits = 2;
        spec.touchingPairs = 1;
        const Scene scene = generateScene(spec, kCamera);
        QCOMPARE(int(scene.fruits.size()), 2);
        renderer.render(scene, image, nullptr, &truth);
        QCOMPARE(detector.detect(image, detections), std::string());
        QCOMPARE(int(detections.size()), 2);
        for (const FruitTruth& t : truth) {
            const int m = match(detections, t);
            QVERIFY(m >= 0);
            // Each keeps its own size: within 1.5 mm of its true diameter.
            QVERIFY2(
                std::abs(detections[m].diameterMm - t.diameterMm) < 1.5,
                qPrintable(
                    QStringLiteral("%1 vs %2").arg(detections[m].diameterMm).arg(t.diameterMm)));
        }
        ++pairs;
    }
    QCOMPARE(pairs, 12);
    // With splitting off, a touching pair is one blob flagged as merged.
    DetectorConfig noSplit = physical();
    noSplit.separateTouching = false;
    Detector merged(kCamera, noSplit);
    QCOMPARE(merged.detect(image, detections), std::string());
    QCOMPARE(int(detections.size()), 1);
    QVERIFY(detections[0].flags & kFlagMerged);
}

void TestVision::emptyTableHasNoDetections() {
    SceneRenderer renderer(kCamera);
    Detector detector(kCamera, physical());
    cv::Mat image;
    std::vector<Detection> detections;
    for (double level : {0.5, 1.0, 1.3}) {
        Scene empty;
        empty.lighting.level = level;
        empty.noiseSigma = 6;
        renderer.render(empty, image);
        QCOMPARE(detector.detect(image, detections), std::string());
        QCOMPARE(int(detections.size()), 0);
    }
}

void TestVision::badFramesAreRefusedWithAReason() {
    Detector detector(kCamera, physical());
    std::vector<Detection> detections;
    QVERIFY(QString::fromStdString(detector.detect(cv::Mat(), detections))
                .contains(QLatin1String("empty")));
    QVERIFY(QString::fromStdString(
                detector.detect(cv::Mat(750, 1000, CV_8U, cv::Scalar(0)), detections))
                .contains(QLatin1String("one channel")));
    QVERIFY(QString::fromStdString(
                detector.detect(cv::Mat(750, 1000, CV_16UC3, cv::Scalar(0)), detections))
                .contains(QLatin1String("8-bit")));
    const std::string aspect =
        detector.detect(cv::Mat(1080, 1920, CV_8UC3, cv::Scalar(0)), detections);
    QVERIFY2(QString::fromStdString(aspect).contains(QLatin1String("aspect ratio")),
             aspect.c_str());
    QVERIFY(detections.empty());
}

void TestVision::otherResolutionOfTheSameSensorIsScaled() {
    // A frame of 1600 x 1200 from the same sensor: the detector scales the model and locates fruit
    // where a 1000 x 750 model would.
    const CameraModel big = CameraModel::paper().scaledTo(1600, 1200);
    SceneSpec spec;
    spec.seed = 9;
    spec.fruits = 5;
    const Scene scene = generateScene(spec, big);
    SceneRenderer renderer(big);
    cv::Mat image;
    std::vector<FruitTruth> truth;
    renderer.render(scene, image, nullptr, &truth);
    DetectorConfig config = physical();
    config.shape.mean = flatteningOf(SceneSpec{}).mean;
    Detector detector(kCamera, config); // built for 1000 x 750
    std::vector<Detection> detections;
    QCOMPARE(detector.detect(image, detections), std::string());
    QCOMPARE(detections.size(), truth.size());
    QCOMPARE(detector.camera().imageWidth, 1600);
    for (const FruitTruth& t : truth) {
        const int m = match(detections, t);
        QVERIFY(m >= 0);
        const double e = (detections[m].tableMm - t.centreTableMm).head<2>().norm();
        QVERIFY2(e < 1.0, qPrintable(QString::number(e)));
    }
}

void TestVision::regradingFollowsTheThresholds() {
    SceneSpec spec;
    spec.seed = 4;
    spec.fruits = 6;
    SceneRenderer renderer(kCamera);
    cv::Mat image;
    renderer.render(generateScene(spec, kCamera), image);
    DetectorConfig config; // paper mode
    Detector detector(kCamera, config);
    std::vector<Detection> detections;
    QCOMPARE(detector.detect(image, detections), std::string());
    QVERIFY(!detections.empty());
    // Thresholds below every fruit: all large; above every fruit: all small.
    config.grading.paper = {0.001, 0.002};
    detector.setConfig(config);
    for (Detection& d : detections) {
        detector.grade(d);
        QCOMPARE(detector.gradeName(d), std::string("large"));
        QCOMPARE(d.color, kLargeColor);
    }
    config.grading.paper = {5.0, 6.0};
    detector.setConfig(config);
    for (Detection& d : detections) {
        detector.grade(d);
        QCOMPARE(detector.gradeName(d), std::string("small"));
    }
}

void TestVision::overlayDrawsInTheGradeColour() {
    SceneSpec spec;
    spec.seed = 12;
    spec.fruits = 3;
    SceneRenderer renderer(kCamera);
    cv::Mat image;
    renderer.render(generateScene(spec, kCamera), image);
    Detector detector(kCamera, physical());
    std::vector<Detection> detections;
    QCOMPARE(detector.detect(image, detections), std::string());
    cv::Mat drawn = image.clone();
    drawDetections(drawn, detections, detector);
    for (const Detection& d : detections) {
        // Along the outline the frame has moved towards the grade's colour.
        const cv::Vec3d ink(d.color.b, d.color.g, d.color.r);
        int closer = 0;
        for (const cv::Point& p : d.outline)
            closer += cv::norm(cv::Vec3d(drawn.at<cv::Vec3b>(p)) - ink) <
                      cv::norm(cv::Vec3d(image.at<cv::Vec3b>(p)) - ink);
        QVERIFY2(closer > int(d.outline.size()) * 3 / 4,
                 qPrintable(QStringLiteral("%1 of %2").arg(closer).arg(d.outline.size())));
    }
    QVERIFY(cv::norm(drawn, image, cv::NORM_INF) > 0);
}

QTEST_GUILESS_MAIN(TestVision)
#include "tst_vision.moc"

namespace {

// Usable detections that match no fruit of the truth.
int usableNonFruit(const std::vector<Detection>& detections, const std::vector<FruitTruth>& truth,
                   bool report = true) {
    int n = 0;
    for (const Detection& d : detections) {
        if (!d.usable())
            continue;
        bool fruit = false;
        for (const FruitTruth& t : truth)
            fruit = fruit || (d.centroidPx - t.centroidPx).norm() <
                                 0.5 * std::sqrt(t.pixels / std::numbers::pi);
        if (!fruit && report)
            qInfo("usable but no fruit: at (%.0f, %.0f) px, %.0f px across, aspect %.2f, "
                  "solidity %.3f, residual %.3f, hue %.0f, chroma %.0f",
                  d.centroidPx.x(), d.centroidPx.y(), d.diameterPx, d.aspect, d.solidity,
                  d.ellipseResidual, d.hueDeg, d.chroma);
        n += !fruit;
    }
    return n;
}

} // namespace

void TestVision::distractorsAreFlaggedNotFruit() {
    // Each kind of distractor (banana, leaf, stem, sticker, soil) beside fruit: every distractor
    // flagged, every fruit usable.
    SceneRenderer renderer(kCamera);
    Detector detector(kCamera, physical());
    cv::Mat image;
    std::vector<FruitTruth> truth;
    std::vector<Detection> detections;
    int placed = 0;
    for (int kind = 0; kind < 5; ++kind)
        for (std::uint64_t seed : {3u, 4u}) {
            SceneSpec spec;
            spec.seed = seed;
            spec.fruits = 4;
            spec.distractors = 2;
            spec.firstDistractor = kind;
            const Scene scene = generateScene(spec, kCamera);
            placed += int(scene.distractors.size());
            renderer.render(scene, image, nullptr, &truth);
            QCOMPARE(detector.detect(image, detections), std::string());
            QCOMPARE(usableNonFruit(detections, truth), 0);
            for (const FruitTruth& t : truth) {
                const int m = match(detections, t);
                QVERIFY(m >= 0);
                QVERIFY2(detections[std::size_t(m)].usable(),
                         flagNames(detections[std::size_t(m)].flags).empty()
                             ? "not located"
                             : flagNames(detections[std::size_t(m)].flags)[0].c_str());
            }
        }
    QCOMPARE(placed, 20);
}

void TestVision::bananaIsNeverCutIntoFruit() {
    // A banana's distance transform has several peaks; cut along them its pieces look like small
    // fruit. The split holds only where each part is about its inscribed disc.
    SceneRenderer renderer(kCamera);
    Detector detector(kCamera, physical());
    DetectorConfig permissive = physical(); // the checks off: what the old detector did
    permissive.maxPartDiscRatio = 100;
    permissive.maxAspect = 100;
    permissive.minRoundSolidity = 0.01;
    permissive.maxEllipseResidual = 100;
    Detector old(kCamera, permissive);
    cv::Mat image;
    std::vector<FruitTruth> truth;
    std::vector<Detection> detections;
    int oldPieces = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        SceneSpec spec;
        spec.seed = seed;
        spec.fruits = 2;
        spec.distractors = 3;
        spec.firstDistractor = 0; // banana, leaf, stem
        const Scene scene = generateScene(spec, kCamera);
        renderer.render(scene, image, nullptr, &truth);
        QCOMPARE(detector.detect(image, detections), std::string());
        QCOMPARE(usableNonFruit(detections, truth), 0);
        QCOMPARE(old.detect(image, detections), std::string());
        oldPieces += usableNonFruit(detections, truth, false);
    }
    // Without the checks the same scenes give fruit that are not: the test can tell.
    QVERIFY(oldPieces > 0);
}

void TestVision::fruitOfEveryRipenessOnTexturedTablesIsFound() {
    SceneRenderer renderer(kCamera);
    Detector detector(kCamera, physical());
    cv::Mat image;
    std::vector<FruitTruth> truth;
    std::vector<Detection> detections;
    int fruit = 0, usable = 0;
    for (TableSurface surface : {TableSurface::Concrete, TableSurface::Granite})
        for (std::uint64_t seed = 10; seed < 16; ++seed) {
            SceneSpec spec;
            spec.seed = seed;
            spec.fruits = 6;
            spec.surface = surface;
            spec.shadows = true;
            spec.lampReflections = surface == TableSurface::Granite ? 2 : 0;
            spec.anyRipeness = true;
            renderer.render(generateScene(spec, kCamera), image, nullptr, &truth);
            QCOMPARE(detector.detect(image, detections), std::string());
            QCOMPARE(usableNonFruit(detections, truth), 0);
            for (const FruitTruth& t : truth) {
                ++fruit;
                const int m = match(detections, t);
                usable += m >= 0 && detections[std::size_t(m)].usable();
            }
        }
    // 72 fruit, green to red, in shadow, on concrete and granite with the lamp's reflections:
    // at most one lost (eval-vision --realistic finds 99 % usable over 60 scenes).
    QCOMPARE(fruit, 72);
    QVERIFY2(usable >= fruit - 1, qPrintable(QString::number(usable)));
}

void TestVision::letterboxBarsAreNotTheTable() {
    // A scene inside black bars (a phone's letterboxed frame): the bars are cut off, the table is
    // read inside them, and a fruit by a bar is cut by the picture's edge.
    SceneRenderer renderer(kCamera);
    SceneSpec spec;
    spec.seed = 21;
    spec.fruits = 5;
    cv::Mat image;
    std::vector<FruitTruth> truth;
    renderer.render(generateScene(spec, kCamera), image, nullptr, &truth);
    cv::Mat framed(image.rows + 300, image.cols, CV_8UC3, cv::Scalar(0, 0, 0));
    image.copyTo(framed.rowRange(150, 150 + image.rows));
    Detector detector(CameraModel::genericFor(framed.cols, framed.rows), physical());
    std::vector<Detection> detections;
    QCOMPARE(detector.detect(framed, detections), std::string());
    int found = 0;
    for (const FruitTruth& t : truth) {
        FruitTruth shifted = t;
        shifted.centroidPx.y() += 150;
        const int m = match(detections, shifted);
        found += m >= 0 && detections[std::size_t(m)].flags == kFlagNone;
    }
    QCOMPARE(found, 5);
    // The table's colour is the scene's grey, not the bars' black.
    QVERIFY(detector.tableColours().colours()[0].L > 50);
}

void TestVision::anyFrameIsDescribedByAGenericCamera() {
    // No scale: found and measured in pixels, not located, not graded; every size and aspect.
    for (const cv::Size size : {cv::Size(320, 240), cv::Size(1280, 720), cv::Size(600, 900)}) {
        const CameraModel cam = kCamera.scaledTo(size.width, size.width * 3 / 4);
        SceneSpec spec;
        spec.seed = 8;
        spec.fruits = 3;
        SceneRenderer renderer(cam);
        cv::Mat image;
        std::vector<FruitTruth> truth;
        renderer.render(generateScene(spec, cam), image, nullptr, &truth);
        cv::Mat frame(size, CV_8UC3);
        cv::resize(image, frame, size, 0, 0, cv::INTER_AREA);
        Detector detector(CameraModel::genericFor(size.width, size.height), physical());
        std::vector<Detection> detections;
        QCOMPARE(detector.detect(frame, detections), std::string());
        QCOMPARE(int(detections.size()), 3);
        for (const Detection& d : detections) {
            QVERIFY(!d.located);
            QCOMPARE(d.grade, -1);
            QVERIFY(d.diameterPx > 0);
        }
        QCOMPARE(detector.camera().imageWidth, size.width);
        QCOMPARE(detector.camera().cx, 0.5 * (size.width - 1));
    }
}

void TestVision::learnedEmptyTableMakesItsTextureTable() {
    // Concrete with clods of soil and the lamp's reflections, seen empty first: measured against
    // that frame, soil and reflections are table (no detection at all), the fruit are found.
    SceneRenderer renderer(kCamera);
    SceneSpec spec;
    spec.seed = 31;
    spec.fruits = 5;
    spec.surface = TableSurface::Concrete;
    spec.lampReflections = 2;
    spec.distractors = 3;
    spec.firstDistractor = 4; // soil, banana, leaf
    const Scene scene = generateScene(spec, kCamera);
    QCOMPARE(int(scene.distractors.size()), 3);
    Scene emptyScene = scene;
    emptyScene.fruits.clear();
    emptyScene.seed = scene.seed + 1; // another frame: its own sensor noise
    cv::Mat image, empty;
    std::vector<FruitTruth> truth;
    renderer.render(scene, image, nullptr, &truth);
    renderer.render(emptyScene, empty);
    Detector detector(kCamera, physical());
    std::vector<Detection> detections;
    QCOMPARE(detector.detect(image, detections), std::string());
    QVERIFY(!detector.usedBackground());
    const std::size_t withoutBackground = detections.size();
    QVERIFY(withoutBackground > truth.size()); // the distractors, flagged
    QCOMPARE(detector.setBackground(empty), std::string());
    QCOMPARE(detector.detect(image, detections), std::string());
    QVERIFY(detector.usedBackground());
    QCOMPARE(detections.size(), truth.size());
    for (const FruitTruth& t : truth) {
        const int m = match(detections, t);
        QVERIFY(m >= 0);
        QVERIFY(detections[std::size_t(m)].usable());
        QVERIFY(std::abs(detections[std::size_t(m)].diameterMm - t.diameterMm) < 1.5);
    }
    // A frame of another size falls back to the table's colours; a grey image is refused.
    cv::Mat half;
    cv::resize(image, half, cv::Size(500, 375), 0, 0, cv::INTER_AREA);
    QCOMPARE(detector.detect(half, detections), std::string());
    QVERIFY(!detector.usedBackground());
    cv::Mat grey(10, 10, CV_8UC1, cv::Scalar(0));
    QVERIFY(!detector.setBackground(grey).empty());
    QVERIFY(detector.hasBackground());
    QCOMPARE(detector.setBackground(cv::Mat()), std::string());
    QVERIFY(!detector.hasBackground());
}

void TestVision::emptyTableIsLearnedFromStillClearFramesOnly() {
    // Frames of one empty concrete table, each with its own sensor noise.
    SceneRenderer renderer(kCamera);
    SceneSpec spec;
    spec.seed = 41;
    spec.fruits = 0;
    spec.surface = TableSurface::Concrete;
    const Scene table = generateScene(spec, kCamera);
    auto frame = [&](int k) {
        Scene s = table;
        s.seed = table.seed + std::uint64_t(k) + 1;
        cv::Mat m;
        renderer.render(s, m);
        return m;
    };
    EmptyTableConfig config;
    config.frames = 4;
    config.refreshS = 10;
    EmptyTableLearner learner(config);
    // The first frame has nothing to be still against; then three clear, still frames are not
    // yet enough.
    double t = 0;
    for (int k = 0; k < 4; ++k, t += 0.1)
        QVERIFY(!learner.offer(frame(k), true, t));
    QVERIFY(!learner.learned());
    // A frame with fruit breaks the run; so does motion (a hand over a quarter of the table).
    QVERIFY(!learner.offer(frame(4), false, t += 0.1));
    cv::Mat hand = frame(5);
    cv::rectangle(hand, cv::Rect(0, 0, hand.cols / 2, hand.rows / 2), cv::Scalar(90, 120, 170),
                  cv::FILLED);
    for (int k = 6; k < 9; ++k)
        QVERIFY(!learner.offer(frame(k), true, t += 0.1));
    QVERIFY(!learner.offer(hand, true, t += 0.1));     // moved in
    QVERIFY(!learner.offer(frame(9), true, t += 0.1)); // moved out: not still either
    for (int k = 10; k < 13; ++k)
        QVERIFY(!learner.offer(frame(k), true, t += 0.1));
    QVERIFY(learner.offer(frame(13), true, t += 0.1)); // four in a row
    QCOMPARE(learner.learnings(), 1);
    // The mean of four frames: closer to the noise-free table than any one frame is.
    Scene clean = table;
    clean.noiseSigma = 0;
    cv::Mat truth;
    renderer.render(clean, truth);
    auto meanAbs = [&](const cv::Mat& m) {
        cv::Mat d;
        cv::absdiff(m, truth, d);
        const cv::Scalar e = cv::mean(d);
        return (e[0] + e[1] + e[2]) / 3;
    };
    const double one = meanAbs(frame(20)), mean = meanAbs(learner.emptyTable());
    QVERIFY2(mean < 0.75 * one, qPrintable(QStringLiteral("%1 vs %2").arg(mean).arg(one)));
    // No new learning before the refresh time, one after it.
    for (int k = 0; k < 8; ++k)
        QVERIFY(!learner.offer(frame(30 + k), true, t += 0.1));
    t += config.refreshS;
    bool refreshed = false;
    for (int k = 0; k < 5 && !refreshed; ++k)
        refreshed = learner.offer(frame(40 + k), true, t += 0.1);
    QVERIFY(refreshed);
    QCOMPARE(learner.learnings(), 2);
    // Another frame size: the learned table is forgotten.
    cv::Mat half;
    cv::resize(frame(50), half, cv::Size(500, 375), 0, 0, cv::INTER_AREA);
    QVERIFY(!learner.offer(half, true, t += 0.1));
    QVERIFY(!learner.learned());
    QVERIFY(!learner.offer(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), true, t));
}

void TestVision::lowConfidenceIsFlaggedAtTheProfilesThreshold() {
    SceneRenderer renderer(kCamera);
    SceneSpec spec;
    spec.seed = 5;
    spec.fruits = 6;
    cv::Mat image;
    renderer.render(generateScene(spec, kCamera), image);
    Detector detector(kCamera, physical());
    std::vector<Detection> detections;
    QCOMPARE(detector.detect(image, detections), std::string());
    QCOMPARE(int(detections.size()), 6);
    for (const Detection& d : detections) {
        // A clean fruit: confident, and usable at the default threshold.
        QVERIFY2(d.confidence > 0.9, qPrintable(QString::number(d.confidence)));
        QVERIFY(d.usable());
        QCOMPARE(d.confidence, detector.config().confidence(d));
    }
    DetectorConfig strict = physical();
    strict.minConfidence = 0.99;
    detector.setConfig(strict);
    QCOMPARE(detector.detect(image, detections), std::string());
    for (const Detection& d : detections) {
        QCOMPARE(d.flags, std::uint32_t(kFlagLowConfidence));
        QVERIFY(!d.usable());
    }
    QCOMPARE(flagNames(kFlagLowConfidence), std::vector<std::string>{"low_confidence"});
}
