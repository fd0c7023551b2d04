// Colour in calibrated units: CIELAB against published values, the black body's light, the USDA
// stages at their bounds, the white balance, a painted fruit's shares with its calyx and a
// highlight left out, the synthetic skins' truth, and the detector's stages under warm light.
#include "core/CameraModel.h"
#include "core/vision/Colour.h"
#include "core/vision/Detector.h"
#include "core/vision/SceneRenderer.h"
#include "core/vision/SkinModel.h"

#include <QTest>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>

using namespace sorter;

namespace {

// sRGB 8-bit to CIELAB through the library.
Lab labOf(int r, int g, int b) {
    return linearRgbToLab(srgbToLinear(r), srgbToLinear(g), srgbToLinear(b));
}

// A disc of radius `r` px about (cx, cy) in sectors: red from 0 to 180 deg, yellow to 288 deg,
// green to 360 deg (shares 0.5, 0.3, 0.2 of any ring about the centre).
void paintSectors(cv::Mat& bgr, cv::Mat& mask, double cx, double cy, double r) {
    for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x) {
            const double dx = x - cx, dy = y - cy;
            if (dx * dx + dy * dy > r * r)
                continue;
            mask.at<uchar>(y, x) = 255;
            double a = std::atan2(dy, dx) * 180 / std::numbers::pi;
            if (a < 0)
                a += 360;
            bgr.at<cv::Vec3b>(y, x) = a < 180   ? cv::Vec3b(28, 35, 205)
                                      : a < 288 ? cv::Vec3b(78, 168, 205)
                                                : cv::Vec3b(60, 150, 110);
        }
}

// The light of `kelvin` on an 8-bit frame, as the camera balanced for daylight records it.
void underLight(cv::Mat& bgr, double kelvin) {
    const Eigen::Vector3d g = blackbodyGainsLinear(kelvin);
    for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x) {
            cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
            for (int c = 0; c < 3; ++c)
                p[c] = uchar(std::lround(255 * linearToSrgb(srgbToLinear(p[c]) * g[2 - c])));
        }
}

// Tomatoes of every stage under a 3000 K lamp.
SceneSpec ripenessUnderALamp(std::uint64_t seed, int fruits) {
    SceneSpec spec;
    spec.seed = seed;
    spec.fruits = fruits;
    spec.varyRipeness = true;
    spec.lightKelvin = 3000;
    return spec;
}

// A pixel's linear sRGB (r, g, b).
Eigen::Vector3d linearAt(const cv::Mat& bgr, int y, int x) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
    return {srgbToLinear(p[2]), srgbToLinear(p[1]), srgbToLinear(p[0])};
}

// The disc of the painted sectors, no stem left out.
SkinRegion paintedDisc() {
    SkinRegion region;
    region.centrePx = {100, 100};
    region.radiusPx = 70;
    return region;
}

// The painted sectors' shares as under daylight, to the 8-bit rounding of the frame: within 0.01.
bool hasPaintedShares(const ColourMeasurement& m) {
    return std::abs(m.share[kClassRed] - 0.5) < 0.01 &&
           std::abs(m.share[kClassYellow] - 0.3) < 0.01 &&
           std::abs(m.share[kClassGreen] - 0.2) < 0.01;
}

// The fruit clear of a stage's bound by 0.03 (of the scene's truth), each found and measured:
// counted in `tests`, and in `correct` when its stage is the truth's.
void countStages(const std::vector<FruitTruth>& truth, const std::vector<Detection>& found,
                 double breakShare, int& tests, int& correct) {
    for (const FruitTruth& t : truth) {
        if (stageMargin(stageShares(t.skin.share), breakShare) < 0.03)
            continue;
        for (const Detection& d : found)
            if ((d.centroidPx - t.centroidPx).norm() < 5 && d.colour.measured) {
                ++tests;
                correct += int(d.colour.stage) == t.skin.stage;
            }
    }
}

} // namespace

class TestColour : public QObject {
    Q_OBJECT
  private slots:
    void labMatchesPublishedValues();
    void theBlackBodyWarmsAsItCools();
    void stagesFollowTheStandardAtTheirBounds();
    void whiteBalanceRestoresTheCalibratedTable();
    void aPaintedFruitGivesItsShares();
    void aPaintedFruitKeepsItsSharesUnderWarmLight();
    void aGreyCardBalancesWhereTheTableIsColoured();
    void aGreyCardNotClearIsNotUsed();
    void theDetectorBalancesFromTheCardAndLeavesItOut();
    void syntheticSkinsAreOfTheirStage();
    void plainSkinsHaveATrueColourToo();
    void boundsAreFittedToLabelledFruit();
    void theDetectorTellsStagesUnderWarmLight();
};

void TestColour::labMatchesPublishedValues() {
    // Published CIELAB (D65) of sRGB primaries and white, to 0.01 (the sRGB matrix's rounding).
    const Lab white = labOf(255, 255, 255), red = labOf(255, 0, 0), green = labOf(0, 255, 0);
    QVERIFY(std::abs(white.L - 100.0) < 0.01 && std::abs(white.a) < 0.01 &&
            std::abs(white.b) < 0.01);
    QVERIFY(std::abs(red.L - 53.24) < 0.01 && std::abs(red.a - 80.09) < 0.01 &&
            std::abs(red.b - 67.20) < 0.01);
    QVERIFY(std::abs(green.L - 87.73) < 0.01 && std::abs(green.a + 86.18) < 0.01 &&
            std::abs(green.b - 83.18) < 0.01);
    // Back again to the linear colour, to float precision.
    const Eigen::Vector3d back = labToLinearRgb(labOf(205, 35, 28));
    QVERIFY((back - Eigen::Vector3d(srgbToLinear(205), srgbToLinear(35), srgbToLinear(28)))
                .cwiseAbs()
                .maxCoeff() < 1e-5);
    QVERIFY(std::abs(hueDegOf(red) - 40.0) < 0.1); // atan2(67.20, 80.09)
    QVERIFY(std::abs(chromaOf(red) - 104.55) < 0.01);
    // CCI = 1000 a / (L b): a green peel negative, an orange one positive.
    QVERIFY(citrusColourIndex(labOf(125, 150, 45)) < -5);
    QVERIFY(citrusColourIndex(labOf(236, 108, 20)) > 5);
    QVERIFY(std::isnan(citrusColourIndex(Lab{0, 10, 10})));
}

void TestColour::theBlackBodyWarmsAsItCools() {
    // Near D65's temperature the light is about neutral (D65 lies 0.005 off the Planckian
    // locus: a few per cent in blue).
    const Eigen::Vector3d d65 = blackbodyGainsLinear(6504);
    QVERIFY((d65 - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff() < 0.08);
    // Cooler, redder: blue falls steadily against red, and red is the strongest at 3000 K.
    double lastBlue = 2;
    for (double k : {6500.0, 5000.0, 4000.0, 3000.0}) {
        const Eigen::Vector3d g = blackbodyGainsLinear(k);
        QCOMPARE(g.maxCoeff(), 1.0);
        QVERIFY(g.z() / g.x() < lastBlue);
        lastBlue = g.z() / g.x();
    }
    const Eigen::Vector3d warm = blackbodyGainsLinear(3000);
    QCOMPARE(warm.x(), 1.0);
    QVERIFY(warm.z() < 0.4); // a tungsten lamp gives a third of daylight's blue
}

void TestColour::stagesFollowTheStandardAtTheirBounds() {
    const double b = ColourConfig{}.breakShare;
    auto stage = [&](double changed, double pinkRed, double red) {
        return tomatoStage({changed, pinkRed, red}, b);
    };
    QCOMPARE(stage(0, 0, 0), TomatoStage::Green);
    QCOMPARE(stage(b * 0.9, 0, 0), TomatoStage::Green); // specks are no break
    QCOMPARE(stage(b, 0, 0), TomatoStage::Breakers);
    QCOMPARE(stage(0.10, 0.05, 0), TomatoStage::Breakers); // "not more than 10 %"
    QCOMPARE(stage(0.1001, 0.05, 0), TomatoStage::Turning);
    QCOMPARE(stage(0.80, 0.30, 0.1), TomatoStage::Turning); // pink only above 30 % pink or red
    QCOMPARE(stage(0.80, 0.3001, 0.1), TomatoStage::Pink);
    QCOMPARE(stage(1, 0.60, 0.5), TomatoStage::Pink);
    QCOMPARE(stage(1, 0.6001, 0.5), TomatoStage::LightRed);
    QCOMPARE(stage(1, 0.99, 0.90), TomatoStage::LightRed); // "not more than 90 % red"
    QCOMPARE(stage(1, 0.99, 0.9001), TomatoStage::Red);
    // Shares per class, redest first, to the standard's shares.
    const StageShares s = stageShares({0.2, 0.3, 0.1, 0.4});
    QVERIFY(std::abs(s.red - 0.2) < 1e-12 && std::abs(s.pinkRed - 0.5) < 1e-12 &&
            std::abs(s.changed - 0.6) < 1e-12);
    // The margin is the distance to the nearest bound a share is held against.
    QVERIFY(std::abs(stageMargin({0.6, 0.5, 0.2}, b) - 0.1) < 1e-12);
    QVERIFY(std::abs(stageMargin({1, 1, 0.95}, b) - 0.05) < 1e-12);
    QVERIFY(std::abs(stageMargin({0, 0, 0}, b) - b) < 1e-12);
    for (int k = 0; k < kTomatoStages; ++k)
        QCOMPARE(tomatoStageFromString(toString(TomatoStage(k))), std::optional(TomatoStage(k)));
    QVERIFY(!tomatoStageFromString("ripe"));
}

void TestColour::whiteBalanceRestoresTheCalibratedTable() {
    ColourConfig config;
    const Eigen::Vector3d table(0.30, 0.25, 0.12); // a grey table under a warm lamp
    // Without a calibrated colour the table is taken for a grey of its own luminance.
    const WhiteBalance grey = whiteBalanceFor(table, config);
    QVERIFY(grey.valid && !grey.fromReference);
    const Eigen::Vector3d g = table.cwiseProduct(grey.gains);
    QVERIFY(std::abs(g.x() - g.y()) < 1e-12 && std::abs(g.y() - g.z()) < 1e-12);
    QVERIFY(std::abs(0.2126729 * g.x() + 0.7151522 * g.y() + 0.0721750 * g.z() -
                     (0.2126729 * table.x() + 0.7151522 * table.y() + 0.0721750 * table.z())) <
            1e-6); // the luminance weights sum to 1 to 7 digits
    // With one, the table is brought back to it, and its drift told in Delta E.
    config.tableWhite = Eigen::Vector3d(0.40, 0.41, 0.43);
    const WhiteBalance ref = whiteBalanceFor(table, config);
    QVERIFY(ref.fromReference);
    QVERIFY((table.cwiseProduct(ref.gains) - *config.tableWhite).norm() < 1e-12);
    QVERIFY(ref.driftDeltaE > config.driftWarnDeltaE);
    QVERIFY(whiteBalanceFor(*config.tableWhite, config).driftDeltaE < 1e-4);
    // No table seen: nothing to balance by.
    QVERIFY(!whiteBalanceFor(Eigen::Vector3d::Zero(), config).valid);
    // A calibrated colour out of range is refused with a reason.
    config.tableWhite = Eigen::Vector3d(0.4, 0, 0.4);
    QVERIFY(!config.validate().empty());
}

void TestColour::aPaintedFruitGivesItsShares() {
    cv::Mat bgr(200, 200, CV_8UC3, cv::Scalar(182, 188, 190)), mask(200, 200, CV_8U, cv::Scalar(0));
    const double cx = 100, cy = 100, r = 70;
    paintSectors(bgr, mask, cx, cy, r);
    // The calyx at its top, dark green sepals over every sector, and the lamp's highlight on
    // the red: neither is skin.
    cv::circle(bgr, cv::Point(100, 100), int(0.4 * r), cv::Scalar(40, 120, 70), cv::FILLED);
    cv::circle(bgr, cv::Point(120, 125), 9, cv::Scalar(252, 252, 252), cv::FILLED);
    SkinRegion region;
    region.centrePx = {cx, cy};
    region.radiusPx = r;
    region.stemPx = {cx, cy};
    region.stemRadiusPx = SkinRegion::kStemFraction * r;
    region.stemCoreRadiusPx = SkinRegion::kStemCoreFraction * r;
    ColourConfig config;
    ColourScratch scratch;
    const WhiteBalance wb = whiteBalanceFor(
        Eigen::Vector3d(srgbToLinear(190), srgbToLinear(188), srgbToLinear(182)), config);
    const ColourMeasurement m =
        measureSkinColour(bgr, mask, cv::Rect(0, 0, 200, 200), region, wb, config, scratch);
    QVERIFY(m.measured);
    // The sectors' edges are straight through the centre: a pixel or two of blend along 3 radii
    // of 70 px against about 12000 pixels counted, well under 0.01.
    QVERIFY2(std::abs(m.share[kClassRed] - 0.5) < 0.01, qPrintable(QString::number(m.share[0])));
    QVERIFY(std::abs(m.share[kClassYellow] - 0.3) < 0.01);
    QVERIFY(std::abs(m.share[kClassGreen] - 0.2) < 0.01);
    QCOMPARE(m.share[kClassPink], 0.0);
    QCOMPARE(m.stage, TomatoStage::Pink); // 80 % changed, 50 % pink or red
    // Without leaving out the calyx, its green would be counted.
    SkinRegion noStem = region;
    noStem.stemRadiusPx = noStem.stemCoreRadiusPx = 0;
    const ColourMeasurement withCalyx =
        measureSkinColour(bgr, mask, cv::Rect(0, 0, 200, 200), noStem, wb, config, scratch);
    QVERIFY(withCalyx.share[kClassGreen] > 0.3);
    // A grey thing (a stone, a ball) has no colour class: no stage, not "green".
    cv::Mat grey(200, 200, CV_8UC3, cv::Scalar(120, 121, 122));
    const ColourMeasurement none =
        measureSkinColour(grey, mask, cv::Rect(0, 0, 200, 200), region, wb, config, scratch);
    QVERIFY(!none.measured);
}

void TestColour::aPaintedFruitKeepsItsSharesUnderWarmLight() {
    cv::Mat bgr(200, 200, CV_8UC3, cv::Scalar(182, 188, 190)), mask(200, 200, CV_8U, cv::Scalar(0));
    paintSectors(bgr, mask, 100, 100, 70);
    const Eigen::Vector3d tableWhite(srgbToLinear(190), srgbToLinear(188), srgbToLinear(182));
    underLight(bgr, 3000);
    const Eigen::Vector3d table = linearAt(bgr, 5, 5);
    const SkinRegion region = paintedDisc();
    ColourConfig config;
    ColourScratch scratch;
    // Uncorrected, the warm light moves every hue towards red: the yellow is read as pink, the
    // green as yellow.
    const ColourMeasurement raw = measureSkinColour(bgr, mask, cv::Rect(0, 0, 200, 200), region,
                                                    WhiteBalance{}, config, scratch);
    QVERIFY(raw.share[kClassPink] > 0.25);
    QVERIFY(raw.share[kClassGreen] < 0.05);
    config.tableWhite = tableWhite;
    const WhiteBalance wb = whiteBalanceFor(table, config);
    QVERIFY(wb.driftDeltaE > 10); // the light has changed
    const ColourMeasurement m =
        measureSkinColour(bgr, mask, cv::Rect(0, 0, 200, 200), region, wb, config, scratch);
    QVERIFY(hasPaintedShares(m)); // balanced: as under daylight
}

void TestColour::aGreyCardBalancesWhereTheTableIsColoured() {
    // A green mat for a table, a grey card on it, a painted fruit, all under a 3000 K lamp and
    // no calibration: taken for grey, the mat turns every hue towards magenta; the card, which
    // is grey, gives the shares as under daylight.
    cv::Mat bgr(200, 260, CV_8UC3, cv::Scalar(70, 160, 60)), mask(200, 260, CV_8U, cv::Scalar(0));
    paintSectors(bgr, mask, 100, 100, 70);
    const cv::Rect card(195, 20, 50, 50);
    bgr(card).setTo(cv::Scalar(128, 128, 128));
    underLight(bgr, 3000);
    const Eigen::Vector3d mat = linearAt(bgr, 190, 250);
    const SkinRegion region = paintedDisc();
    ColourConfig config;
    ColourScratch scratch;
    const cv::Rect all(0, 0, 200, 200);
    const ColourMeasurement byMat =
        measureSkinColour(bgr, mask, all, region, whiteBalanceFor(mat, config), config, scratch);
    const double off = std::abs(byMat.share[kClassRed] - 0.5) + byMat.share[kClassPink] +
                       std::abs(byMat.share[kClassYellow] - 0.3) +
                       std::abs(byMat.share[kClassGreen] - 0.2);
    QVERIFY2(off > 0.2, qPrintable(QString::number(off)));
    const GreyCardReading reading = readGreyCard(bgr, card);
    QVERIFY2(reading.usable, reading.reason.c_str());
    QVERIFY(reading.spread < 0.5); // one level, unrounded but for 8 bits
    QVERIFY(reading.samples > 16);
    const WhiteBalance wb = whiteBalanceFor(mat, config, &reading);
    QVERIFY(wb.fromCard && wb.valid);
    // The card comes out neutral; the table's own gains are those of the mat, kept apart.
    const Eigen::Vector3d neutral = reading.linear.cwiseProduct(wb.gains);
    QVERIFY(std::abs(neutral.x() - neutral.y()) < 1e-12 &&
            std::abs(neutral.y() - neutral.z()) < 1e-12);
    QVERIFY((wb.tableGains - whiteBalanceFor(mat, config).gains).norm() < 1e-12);
    const ColourMeasurement m = measureSkinColour(bgr, mask, all, region, wb, config, scratch);
    QVERIFY(hasPaintedShares(m));
}

void TestColour::aGreyCardNotClearIsNotUsed() {
    cv::Mat bgr(100, 100, CV_8UC3, cv::Scalar(128, 128, 128));
    const cv::Rect card(10, 10, 60, 60);
    QVERIFY(readGreyCard(bgr, card).usable);
    // A fruit rolled onto a corner of it: not of one colour.
    cv::Mat covered = bgr.clone();
    cv::circle(covered, cv::Point(55, 55), 15, cv::Scalar(30, 40, 200), cv::FILLED);
    GreyCardReading r = readGreyCard(covered, card);
    QVERIFY(!r.usable);
    QVERIFY(r.spread > GreyCardReading::kMaxSpread);
    QVERIFY(QString::fromStdString(r.reason).contains(QLatin1String("not clear")));
    // Overexposed: clipped.
    cv::Mat white(100, 100, CV_8UC3, cv::Scalar(255, 255, 255));
    r = readGreyCard(white, card);
    QVERIFY(!r.usable);
    QVERIFY(QString::fromStdString(r.reason).contains(QLatin1String("exposure")));
    // Noisy (a sensor noise of 6 levels), yet of one colour: the cells' means tell.
    cv::Mat noisy = bgr.clone();
    cv::Mat noise(noisy.size(), CV_16SC3);
    cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(6));
    cv::Mat wide;
    noisy.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(noisy, CV_8UC3);
    r = readGreyCard(noisy, card);
    QVERIFY2(r.usable, qPrintable(QString::number(r.spread)));
    // Its rectangle showing the table's own colour: the card was moved off it.
    const WhiteBalance moved = whiteBalanceFor(r.linear, ColourConfig{}, &r);
    QVERIFY(!moved.fromCard && !moved.card.usable);
    QVERIFY(QString::fromStdString(moved.card.reason).contains(QLatin1String("shows the table")));
    // Out of the picture (a camera of another size).
    r = readGreyCard(bgr, cv::Rect(80, 80, 40, 40));
    QVERIFY(!r.usable);
    QVERIFY(QString::fromStdString(r.reason).contains(QLatin1String("leaves the picture")));
    // Not usable, the card does not balance: the table does.
    const Eigen::Vector3d table(0.3, 0.3, 0.3);
    const WhiteBalance wb = whiteBalanceFor(table, ColourConfig{}, &r);
    QVERIFY(!wb.fromCard && wb.valid);
    QVERIFY((wb.gains - wb.tableGains).norm() < 1e-12);
    // A rectangle of less than 4 x 4 px is refused in the configuration.
    ColourConfig config;
    config.greyCardPx = cv::Rect(0, 0, 3, 10);
    QVERIFY(!config.validate().empty());
}

void TestColour::theDetectorBalancesFromTheCardAndLeavesItOut() {
    // A simulated table with a grey card in its corner, tomatoes of every stage under a 3000 K
    // lamp and no calibration of the table's colour: the card balances, is found in no
    // detection, and the stages (clear of a bound) are as the truth's.
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    SceneRenderer renderer(camera);
    cv::Mat frame, labels;
    std::vector<FruitTruth> truth;
    std::vector<Detection> found;
    int tests = 0, correct = 0;
    for (int i = 0; i < 6; ++i) {
        SceneSpec spec = ripenessUnderALamp(300 + std::uint64_t(i), 8);
        spec.greyCard = true;
        spec.touchingPairs = 2; // placed beside another, clear of the card too
        spec.distractors = 2;
        const Scene scene = generateScene(spec, camera);
        QVERIFY(scene.greyCardMm);
        const auto px = greyCardPixels(scene, camera);
        QVERIFY(px);
        DetectorConfig config;
        config.colour.greyCardPx = cv::Rect((*px)[0], (*px)[1], (*px)[2], (*px)[3]);
        Detector detector(camera, config);
        renderer.render(scene, frame, &labels, &truth);
        QCOMPARE(detector.detect(frame, found), std::string());
        QVERIFY(detector.whiteBalance().fromCard);
        for (const Detection& d : found)
            QVERIFY(!config.colour.greyCardPx->contains(
                cv::Point(int(d.centroidPx.x()), int(d.centroidPx.y()))));
        for (const FruitTruth& t : truth)
            QVERIFY((t.boundingBox & *config.colour.greyCardPx).empty()); // not even its top
        countStages(truth, found, ColourConfig{}.breakShare, tests, correct);
    }
    // About 30 fruit clear of a bound; eval-vision over 300 scenes gives 0.977 this way.
    QVERIFY(tests >= 25);
    QVERIFY2(correct >= 0.85 * tests,
             qPrintable(QStringLiteral("%1 of %2").arg(correct).arg(tests)));
}

void TestColour::syntheticSkinsAreOfTheirStage() {
    // Each stage's skin, drawn over its range of shares: its truth is of that stage, but for
    // fruit drawn within a pixel's blend of a bound (their share is drawn evenly over the stage,
    // the blends between patches move it by about 0.01: a few in a hundred).
    std::mt19937_64 rng(7);
    for (int stage = 0; stage < kTomatoStages; ++stage) {
        int same = 0;
        for (int i = 0; i < 40; ++i) {
            SceneFruit f;
            f.textureSeed = rng();
            f.stemAngleRad = 0.1 * i;
            drawRipeness(f, rng, stage);
            QVERIFY(f.skinTruth.known);
            same += f.skinTruth.stage == stage;
            const double sum = f.skinTruth.share[0] + f.skinTruth.share[1] + f.skinTruth.share[2] +
                               f.skinTruth.share[3];
            QVERIFY(std::abs(sum - 1.0) < 1e-9);
            if (stage == int(TomatoStage::Green))
                QCOMPARE(f.skinTruth.share[kClassGreen], 1.0);
        }
        QVERIFY2(same >= 36, qPrintable(QStringLiteral("stage %1: %2 of 40").arg(stage).arg(same)));
    }
    // Oranges from green to deep orange: CCI rises with ripeness.
    double lastCci = -100;
    for (float ripeness : {0.0f, 1.0f, 2.0f, 3.0f}) {
        SceneFruit f;
        f.kind = FruitKind::Orange;
        drawRipeness(f, rng);
        f.skin.ripeness = ripeness;
        const SkinTruth t = skinTruthOf(f);
        QVERIFY(t.cci > lastCci);
        lastCci = t.cci;
    }
    QVERIFY(lastCci > 5);
}

void TestColour::plainSkinsHaveATrueColourToo() {
    // Without varied ripeness the scene's tomatoes are of one plain red and its oranges of one
    // orange: a table grading by colour still has a truth to judge them by (without one every
    // fruit of the window's first batch belonged in no bin).
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    SceneSpec tomatoes, oranges;
    tomatoes.seed = oranges.seed = 4;
    tomatoes.fruits = oranges.fruits = 8;
    oranges.kind = FruitKind::Orange;
    for (const Scene& scene : {generateScene(tomatoes, camera), generateScene(oranges, camera)}) {
        QVERIFY(!scene.fruits.empty());
        for (const SceneFruit& f : scene.fruits) {
            QCOMPARE(f.skin.kind, SkinPattern::Kind::Plain);
            QVERIFY(f.skinTruth.known);
            if (f.kind == FruitKind::Tomato) {
                QCOMPARE(f.skinTruth.stage, int(TomatoStage::Red));
                QVERIFY(f.skinTruth.share[kClassRed] > 0.99);
            } else {
                QVERIFY2(f.skinTruth.cci > 2, qPrintable(QString::number(f.skinTruth.cci)));
            }
        }
    }
}

void TestColour::boundsAreFittedToLabelledFruit() {
    const std::array<double, 3> current = ColourConfig{}.hueBoundsDeg;
    // Red fruit at 38 - 44 deg (one at 355: red seen through a cool light), pink at 52 - 60:
    // apart, the bound is midway between 44 and 52; the others keep theirs.
    std::vector<ColourSample> s = {
        {38, kClassRed}, {44, kClassRed}, {355, kClassRed}, {52, kClassPink}, {60, kClassPink}};
    std::array<double, 3> b = fitHueBounds(s, current);
    QCOMPARE(b[0], 48.0);
    QCOMPARE(b[1], current[1]);
    QCOMPARE(b[2], current[2]);
    // Overlapping: midway between the classes' means (yellow 80, 90 -> 85; green 88, 120 -> 104).
    s = {{80, kClassYellow}, {90, kClassYellow}, {88, kClassGreen}, {120, kClassGreen}};
    b = fitHueBounds(s, current);
    QCOMPARE(b[2], 94.5);
    // Bounds that would not rise from red to green change nothing.
    s = {{80, kClassRed}, {76, kClassPink}}; // red above 70: the pink bound would fall below it
    QCOMPARE(fitHueBounds(s, current), current);
    QCOMPARE(fitHueBounds({}, current), current);
}

void TestColour::theDetectorTellsStagesUnderWarmLight() {
    // Tomatoes of every stage under a 3000 K lamp, the table's colour kept from daylight: after
    // the white balance, their stages (those clear of a bound by 0.03) are as the truth's. Over
    // 300 scenes the command line's eval-vision gives 0.97; 20 scenes hold about 100 such fruit,
    // so 0.9 leaves room for their sampling.
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    SceneRenderer renderer(camera);
    DetectorConfig config;
    Detector detector(camera, config);
    cv::Mat frame, labels;
    renderer.render(Scene{}, frame);
    const auto white = detector.measureTableWhite(frame);
    QVERIFY(white);
    config.colour.tableWhite = *white;
    detector.setConfig(config);
    int tests = 0, correct = 0;
    std::vector<FruitTruth> truth;
    std::vector<Detection> found;
    for (int i = 0; i < 20; ++i) {
        const SceneSpec spec = ripenessUnderALamp(100 + std::uint64_t(i), 6);
        const Scene scene = generateScene(spec, camera);
        renderer.render(scene, frame, &labels, &truth);
        QCOMPARE(detector.detect(frame, found), std::string());
        QVERIFY(detector.whiteBalance().driftDeltaE > config.colour.driftWarnDeltaE);
        countStages(truth, found, config.colour.breakShare, tests, correct);
    }
    QVERIFY(tests >= 80);
    QVERIFY2(correct >= 0.9 * tests,
             qPrintable(QStringLiteral("%1 of %2").arg(correct).arg(tests)));
}

QTEST_GUILESS_MAIN(TestColour)
#include "tst_colour.moc"
