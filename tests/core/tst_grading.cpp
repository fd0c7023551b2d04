// Grading: the paper's area thresholds at and around G and M, and the physical diameter of a sphere
// measured from its exact image anywhere in the frame and at any camera height.
#include "core/Angles.h"
#include "core/FruitGeometry.h"
#include "core/Grader.h"
#include "core/Grading.h"
#include "core/vision/Detector.h"

#include <QtTest>

#include <random>

using namespace sorter;

namespace {

struct Blob {
    Eigen::Vector2d centroidPx;
    double areaPx = 0;
    std::vector<Eigen::Vector2d> outline;
};

// The exact outline of a sphere's image: the circle where lines of sight touch the sphere,
// projected through the full camera model, as a dense polygon; area and centroid by the shoelace
// formulas.
Blob sphereImage(const CameraModel& cam, const Eigen::Vector3d& centreTable, double radius,
                 int n = 20000) {
    const Eigen::Vector3d c = cam.T_cam_table * centreTable; // camera frame
    const double L = c.norm();
    const Eigen::Vector3d axis = c / L;
    const Eigen::Vector3d circleCentre = c * (1 - radius * radius / (L * L));
    const double circleRadius = radius * std::sqrt(L * L - radius * radius) / L;
    const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    std::vector<Eigen::Vector2d> poly(n);
    for (int i = 0; i < n; ++i) {
        const double t = 2 * std::numbers::pi * i / n;
        const Eigen::Vector3d p =
            circleCentre + circleRadius * (std::cos(t) * e1 + std::sin(t) * e2);
        poly[i] = cam.normalizedToPixel({p.x() / p.z(), p.y() / p.z()});
    }
    double a = 0, cx = 0, cy = 0;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d& p = poly[i];
        const Eigen::Vector2d& q = poly[(i + 1) % n];
        const double cross = p.x() * q.y() - q.x() * p.y();
        a += cross;
        cx += (p.x() + q.x()) * cross;
        cy += (p.y() + q.y()) * cross;
    }
    a *= 0.5;
    return {Eigen::Vector2d(cx / (6 * a), cy / (6 * a)), std::abs(a), poly};
}

} // namespace

class TestGrading : public QObject {
    Q_OBJECT
  private slots:
    void gradersMapAMeasurementToAGradeAndABin();
    void paperBoundariesAtExactlyGAndM();
    void paperAreasOfSectionIII();
    void sensorAreaIsEquation19();
    void physicalDiameterIsIndependentOfPositionAndHeight();
    void physicalCentreIsTheGraspPoint();
    void naiveFormulaDriftsOffAxis();
    void flattenedFruitHeightRatio();
    void defaultPhysicalThresholdsMatchPaperOnAxis();
    void gradeTableBoundariesAreHalfOpen();
    void gradeTableValidation();
    void colourGraderTakesStagesAndCciWithSizes();
    void binOfFollowsTheModeAndTheTable();
    void impossibleBlobsHaveNoMeasurement();
    void spheroidOutlineOfASphereIsTheSpheresImage();
    void spheroidFitRecoversPlaceSizeAndFlattening();
    void spheroidFitHoldsTheFlatteningWhereTheOutlineCannotShowIt();
    void spheroidFitWithAFixedFlatteningIsExact();
    void spheroidFitRefusesBadOutlines();
};

void TestGrading::paperBoundariesAtExactlyGAndM() {
    const PaperThresholds t; // G = 0.05, M = 0.07
    QCOMPARE(gradeBySensorArea(0.05, t), std::optional(SizeClass::Medium));
    QCOMPARE(gradeBySensorArea(std::nextafter(0.05, 0.0), t), std::optional(SizeClass::Small));
    QCOMPARE(gradeBySensorArea(std::nextafter(0.05, 1.0), t), std::optional(SizeClass::Medium));
    QCOMPARE(gradeBySensorArea(0.07, t), std::optional(SizeClass::Medium));
    QCOMPARE(gradeBySensorArea(std::nextafter(0.07, 0.0), t), std::optional(SizeClass::Medium));
    QCOMPARE(gradeBySensorArea(std::nextafter(0.07, 1.0), t), std::optional(SizeClass::Large));
    QCOMPARE(gradeBySensorArea(0.0, t), std::optional(SizeClass::Small));
    QCOMPARE(gradeBySensorArea(1.0, t), std::optional(SizeClass::Large));
    QVERIFY(!gradeBySensorArea(std::numeric_limits<double>::quiet_NaN(), t));
    QVERIFY(!gradeBySensorArea(-0.01, t));
    QCOMPARE(colorOf(SizeClass::Small), kSmallColor);
    QCOMPARE(colorOf(SizeClass::Medium), kMediumColor);
    QCOMPARE(colorOf(SizeClass::Large), kLargeColor);
    QVERIFY(!(PaperThresholds{0.08, 0.07}.validate().empty()));
}

void TestGrading::paperAreasOfSectionIII() {
    const PaperThresholds t;
    QCOMPARE(gradeBySensorArea(0.0836, t), std::optional(SizeClass::Large));  // s1
    QCOMPARE(gradeBySensorArea(0.0638, t), std::optional(SizeClass::Medium)); // s2
    QCOMPARE(gradeBySensorArea(0.0450, t), std::optional(SizeClass::Small));  // s3
}

void TestGrading::sensorAreaIsEquation19() {
    const CameraModel cam = CameraModel::paper();
    // 1.12 um pixels: 1 mm^2 of sensor is 797193.88 pixels.
    QVERIFY(std::abs(sensorAreaMm2(797193.877551, cam.pixelPitchXMm, cam.pixelPitchYMm) - 1.0) <
            1e-9);
    // A binned 1000 x 750 frame has 4.48 um pixels: the same fruit gives the same S.
    const CameraModel small = cam.scaledTo(1000, 750);
    QVERIFY(std::abs(sensorAreaMm2(16000, cam.pixelPitchXMm, cam.pixelPitchYMm) -
                     sensorAreaMm2(1000, small.pixelPitchXMm, small.pixelPitchYMm)) < 1e-15);
}

void TestGrading::physicalDiameterIsIndependentOfPositionAndHeight() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> diameter(35, 100);
    double worstIdeal = 0, worstLens = 0, worstOutline = 0, worstOutlineCentre = 0;
    for (double height : {450.0, 712.0, 1000.0}) {
        for (bool lens : {false, true}) {
            CameraModel cam = CameraModel::paper(height);
            if (!lens)
                cam.distortion = {};
            for (int i = 0; i < 60; ++i) {
                const double d = diameter(rng);
                // Anywhere the whole fruit is in view.
                const double halfW = 0.5 * cam.imageWidth / cam.fx * (height - d) - d;
                const double halfH = 0.5 * cam.imageHeight / cam.fy * (height - d) - d;
                std::uniform_real_distribution<double> x(-halfW, halfW), y(-halfH, halfH);
                const Eigen::Vector3d centre(x(rng), y(rng), d / 2);
                const Blob b = sphereImage(cam, centre, d / 2);
                const auto m = measureFruitPixels(cam, b.centroidPx, b.areaPx);
                const auto o = measureFruitOutline(cam, b.outline);
                QVERIFY(m && o);
                const double err = std::abs(m->diameterMm - d);
                (lens ? worstLens : worstIdeal) = std::max(lens ? worstLens : worstIdeal, err);
                worstOutline = std::max(worstOutline, std::abs(o->diameterMm - d));
                worstOutlineCentre =
                    std::max(worstOutlineCentre, (o->centreTableMm - centre).norm());
            }
        }
    }
    qInfo("max diameter error from pixel count: %.3g mm without lens distortion, %.3g mm with it; "
          "from the outline: %.3g mm (centre %.3g mm)",
          worstIdeal, worstLens, worstOutline, worstOutlineCentre);
    // Without distortion the inversion is exact; what is left is the 20000-gon's area deficit,
    // (2 pi / n)^2 / 6 = 1.6e-8 relative, i.e. < 2e-6 mm on 100 mm.
    QVERIFY(worstIdeal < 1e-5);
    // From the outline the lens is undone vertex by vertex: exact to the same polygon deficit.
    QVERIFY(worstOutline < 1e-5);
    QVERIFY(worstOutlineCentre < 1e-5);
    // From a pixel count alone the lens is carried by its Jacobian at the centroid; the Jacobian's
    // change across a fruit's image (up to 0.1 of the normalised radius) costs a few hundredths of
    // a mm (0.026 mm seen at the image corners).
    QVERIFY(worstLens < 0.05);
}

void TestGrading::physicalCentreIsTheGraspPoint() {
    const CameraModel cam = CameraModel::paper();
    for (const Eigen::Vector3d& c : {Eigen::Vector3d(0, 0, 30), Eigen::Vector3d(300, -200, 30),
                                     Eigen::Vector3d(-380, 250, 27.5)}) {
        const Blob b = sphereImage(cam, c, c.z());
        const auto m = measureFruitOutline(cam, b.outline);
        QVERIFY(m);
        // The ellipse's centre is not the image of the sphere's centre (1-2 mm apart at the
        // corners); the inversion recovers the true centre.
        QVERIFY2((m->centreTableMm - c).norm() < 1e-5,
                 qPrintable(QString::number((m->centreTableMm - c).norm())));
        // From the pixel count and centroid only, the lens Jacobian approximation leaves < 0.2 mm
        // (0.14 mm seen at the far corner, where the distortion curves most across the blob): the
        // detector should measure outlines.
        const auto approx = measureFruitPixels(cam, b.centroidPx, b.areaPx);
        QVERIFY(approx);
        QVERIFY2((approx->centreTableMm - c).norm() < 0.2,
                 qPrintable(QString::number((approx->centreTableMm - c).norm())));
    }
}

void TestGrading::naiveFormulaDriftsOffAxis() {
    CameraModel cam = CameraModel::paper();
    cam.distortion = {};
    const Eigen::Vector3d corner(380, 280, 30);
    const Blob b = sphereImage(cam, corner, 30);
    const auto m = measureFruitPixels(cam, b.centroidPx, b.areaPx);
    QVERIFY(m);
    const double depth = (cam.T_cam_table * corner).z();
    const double naive = equivalentDiameterMm(b.areaPx, depth, cam.fx, cam.fy);
    // The textbook D = 2 sqrt(A / pi) Z / f over-reads an off-axis sphere by its ellipse's stretch.
    QVERIFY(std::abs(naive - 60) > 1.0);
    QVERIFY(std::abs(m->diameterMm - 60) < 1e-5);
}

void TestGrading::flattenedFruitHeightRatio() {
    CameraModel cam = CameraModel::paper();
    cam.distortion = {};
    // A sphere whose centre sits at 0.8 radii (it rests in a dip): with the ratio the answer is
    // exact.
    const Eigen::Vector3d centre(150, 100, 0.8 * 35);
    const Blob b = sphereImage(cam, centre, 35);
    const auto exact = measureFruitPixels(cam, b.centroidPx, b.areaPx, 0.8);
    const auto sphere = measureFruitPixels(cam, b.centroidPx, b.areaPx, 1.0);
    QVERIFY(exact && sphere);
    QVERIFY(std::abs(exact->diameterMm - 70) < 1e-5);
    QVERIFY(std::abs(sphere->diameterMm - 70) > 0.3);
}

void TestGrading::defaultPhysicalThresholdsMatchPaperOnAxis() {
    const CameraModel cam = CameraModel::paper();
    const double pixelArea = cam.pixelPitchXMm * cam.pixelPitchYMm;
    const auto atG = measureFruitPixels(cam, {cam.cx, cam.cy}, 0.05 / pixelArea);
    const auto atM = measureFruitPixels(cam, {cam.cx, cam.cy}, 0.07 / pixelArea);
    QVERIFY(atG && atM);
    qInfo("on the axis at %.0f mm: G = %.3f mm, M = %.3f mm", cam.heightAboveTableMm(),
          atG->diameterMm, atM->diameterMm);
    const GradeTable t = GradeTable::threeClass();
    // The documented defaults (50, 59 mm) are the paper's G and M rounded to the millimetre.
    QVERIFY(std::abs(atG->diameterMm - t.grades[0].maxMm) < 0.5);
    QVERIFY(std::abs(atM->diameterMm - t.grades[1].maxMm) < 0.5);
    // The histogram's closed form (a sphere's silhouette on the axis) says the same in mm.
    const double f = cam.fx * cam.pixelPitchXMm;
    const double dG = sphereDiameterForSensorAreaMm(0.05, f, cam.heightAboveTableMm());
    const double dM = sphereDiameterForSensorAreaMm(0.07, f, cam.heightAboveTableMm());
    qInfo("closed form: G = %.3f mm, M = %.3f mm", dG, dM);
    QVERIFY2(std::abs(dG - atG->diameterMm) < 0.05, qPrintable(QString::number(dG)));
    QVERIFY2(std::abs(dM - atM->diameterMm) < 0.05, qPrintable(QString::number(dM)));
    // Higher, the same area is a larger fruit; no area, no fruit.
    QVERIFY(sphereDiameterForSensorAreaMm(0.05, f, 900) > dG);
    QVERIFY(std::isnan(sphereDiameterForSensorAreaMm(0, f, 712)));
    QVERIFY(std::isnan(sphereDiameterForSensorAreaMm(0.05, -1, 712)));
}

void TestGrading::gradeTableBoundariesAreHalfOpen() {
    const GradeTable t = GradeTable::threeClass(50, 59);
    QVERIFY(t.validate().empty());
    QCOMPARE(t.classify(std::nextafter(50.0, 0.0)), 0);
    QCOMPARE(t.classify(50.0), 1);
    QCOMPARE(t.classify(std::nextafter(59.0, 0.0)), 1);
    QCOMPARE(t.classify(59.0), 2);
    QCOMPARE(t.classify(500.0), 2);
    QCOMPARE(t.classify(std::numeric_limits<double>::quiet_NaN()), -1);
    GradeTable codes;
    codes.name = "codes";
    codes.grades = {{"6", 40, 47, kSmallColor}, {"5", 47, 57, kMediumColor}};
    QCOMPARE(codes.classify(39.9), -1); // undersize: outside every grade
    QCOMPARE(codes.classify(57.0), -1); // oversize
}

void TestGrading::gradeTableValidation() {
    GradeTable t;
    QVERIFY(!t.validate().empty()); // empty
    t.grades = {{"a", 40, 50, kSmallColor}, {"b", 45, 60, kMediumColor}};
    QVERIFY(QString::fromStdString(t.validate()).contains(QLatin1String("overlap")));
    t.grades = {{"a", 50, 40, kSmallColor}};
    QVERIFY(!t.validate().empty());
    t.grades = {{"", 40, 50, kSmallColor}};
    QVERIFY(!t.validate().empty());
    // Every grade goes to one of the cell's bins (0-based here, 1 to 3 for people).
    t.grades = {{"a", 40, 50, kSmallColor, kBinCount - 1}};
    QCOMPARE(t.validate(), std::string());
    for (const int bin : {-1, kBinCount}) {
        t.grades[0].bin = bin;
        QVERIFY2(QString::fromStdString(t.validate()).contains(QLatin1String("bin must be 1 to 3")),
                 t.validate().c_str());
    }
}

void TestGrading::binOfFollowsTheModeAndTheTable() {
    DetectorConfig c;
    c.grading.mode = GradingMode::Paper; // the class is the bin
    QCOMPARE(c.grading.binOf(0), 0);
    QCOMPARE(c.grading.binOf(2), 2);
    QCOMPARE(c.grading.binOf(-1), -1);
    QCOMPARE(c.grading.binOf(3), -1);
    c.grading.mode = GradingMode::Physical;
    c.grading.table.grades = {{"x", 0, 40, kSmallColor, 2},
                              {"y", 40, 50, kMediumColor, 2},
                              {"z", 50, 60, kLargeColor, 0},
                              {"w", 60, 70, kLargeColor, 1}};
    QCOMPARE(c.grading.binOf(0), 2);
    QCOMPARE(c.grading.binOf(1), 2);
    QCOMPARE(c.grading.binOf(2), 0);
    QCOMPARE(c.grading.binOf(3), 1);
    QCOMPARE(c.grading.binOf(4), -1);
    QCOMPARE(c.grading.binOf(-1), -1);
}

void TestGrading::impossibleBlobsHaveNoMeasurement() {
    const CameraModel cam = CameraModel::paper();
    QVERIFY(!measureFruitPixels(cam, {cam.cx, cam.cy}, 0));
    QVERIFY(!measureFruitPixels(cam, {cam.cx, cam.cy}, -5));
    QVERIFY(!measureFruitPixels(cam, {std::numeric_limits<double>::quiet_NaN(), 0}, 100));
    QVERIFY(
        !measureFruitPixels(cam, {cam.cx, cam.cy}, 100, 0.0)); // centre height ratio must be > 0
}

namespace {

// A camera tilted 6 deg about x and 4 deg about y, 700 mm up: the fit must not rely on a camera
// looking straight down.
CameraModel tiltedCamera() {
    CameraModel cam = CameraModel::paper(700);
    cam.distortion = {};
    const Eigen::Isometry3d tilt(Eigen::AngleAxisd(degToRad(6.0), Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(degToRad(4.0), Eigen::Vector3d::UnitY()));
    cam.T_cam_table = tilt * cam.T_cam_table;
    return cam;
}

// The table point the camera sees at `offAxisDeg` from straight below it, towards +x.
Eigen::Vector2d offAxis(const CameraModel& cam, double offAxisDeg) {
    const Eigen::Vector3d o = cam.cameraPositionInTable();
    return {o.x() + o.z() * std::tan(degToRad(offAxisDeg)), o.y()};
}

} // namespace

void TestGrading::spheroidOutlineOfASphereIsTheSpheresImage() {
    // The outline generator (tangent circle in the spheroid's own frame) against the sphere's
    // tangent circle in the camera frame: two derivations, one curve.
    const CameraModel cam = tiltedCamera();
    const Eigen::Vector2d xy(180, -90);
    const Blob sphere = sphereImage(cam, {xy.x(), xy.y(), 30}, 30);
    const auto normalized = spheroidOutlineNormalized(cam, xy, 30, 1.0, 20000);
    QCOMPARE(int(normalized.size()), 20000);
    std::vector<Eigen::Vector2d> px;
    for (const auto& n : normalized)
        px.push_back(cam.normalizedToPixel(n));
    double a = 0, cx = 0, cy = 0;
    for (std::size_t i = 0; i < px.size(); ++i) {
        const Eigen::Vector2d& p = px[i];
        const Eigen::Vector2d& q = px[(i + 1) % px.size()];
        const double cross = p.x() * q.y() - q.x() * p.y();
        a += cross;
        cx += (p.x() + q.x()) * cross;
        cy += (p.y() + q.y()) * cross;
    }
    a *= 0.5;
    // Same polygon density, so the same inscribed-polygon shortfall: equal to rounding.
    QVERIFY(std::abs(std::abs(a) - sphere.areaPx) < 1e-9 * sphere.areaPx);
    QVERIFY((Eigen::Vector2d(cx / (6 * a), cy / (6 * a)) - sphere.centroidPx).norm() < 1e-8);
}

void TestGrading::spheroidFitRecoversPlaceSizeAndFlattening() {
    const CameraModel cam = tiltedCamera();
    for (double angle : {12.0, 25.0, 35.0})
        for (double f : {0.88, 0.97, 1.0}) {
            const Eigen::Vector2d xy = offAxis(cam, angle) + Eigen::Vector2d(0, 40);
            const auto points = spheroidOutlineNormalized(cam, xy, 31, f, 360);
            // A poor start: 4 mm off, 8 % too large, a flattening 0.05 off.
            FruitMeasurement start;
            start.centreTableMm = Eigen::Vector3d(xy.x() + 3, xy.y() - 2.6, 0);
            start.diameterMm = 62 * 1.08;
            // Exact points carry all the information: a loose prior must not pull them.
            const auto m = fitSpheroidOutline(cam, points, start, {f - 0.05, 0.2}, cam.fx);
            QVERIFY2(m, qPrintable(QString("off axis %1 deg, f %2").arg(angle).arg(f)));
            const Eigen::Vector3d truth(xy.x(), xy.y(), 31 * f);
            // The points' scatter is floored at 0.02 px, so the prior keeps a weight that moves f
            // by less than 1e-6 here; position and size follow f by at most a radius times that.
            QVERIFY2(std::abs(m->flattening - f) < 1e-6,
                     qPrintable(QString("f %1 read %2 at %3 deg")
                                    .arg(f)
                                    .arg(m->flattening, 0, 'g', 10)
                                    .arg(angle)));
            QVERIFY((m->centreTableMm - truth).norm() < 1e-4);
            QVERIFY(std::abs(m->diameterMm - 62) < 1e-4);
            QVERIFY(m->flatteningSigma > 0 && m->flatteningSigma < 0.2);
        }
}

void TestGrading::spheroidFitHoldsTheFlatteningWhereTheOutlineCannotShowIt() {
    CameraModel cam = CameraModel::paper(700);
    cam.distortion = {};
    // Straight below the camera a spheroid's outline is its equator, whatever its height: f is
    // unobservable and must stay at the prior's mean, its uncertainty the prior's.
    const FlatteningPrior prior{0.97, 0.02};
    FruitMeasurement start;
    start.centreTableMm = Eigen::Vector3d(0, 0, 0);
    start.diameterMm = 60;
    const auto below = fitSpheroidOutline(cam, spheroidOutlineNormalized(cam, {0, 0}, 30, 0.9, 360),
                                          start, prior, cam.fx);
    QVERIFY(below);
    QVERIFY(std::abs(below->flattening - 0.97) < 1e-6);
    QVERIFY(std::abs(below->flatteningSigma - 0.02) < 1e-4);
    // The equator seen from above is the same circle for either height of the centre, so the
    // diameter read with the prior's f is the one that images to that circle from the slightly
    // different depth: the fixed-f fit's answer.
    const auto fixedF = fitSpheroidOutline(
        cam, spheroidOutlineNormalized(cam, {0, 0}, 30, 0.9, 360), start, {0.97, 0}, cam.fx);
    QVERIFY(fixedF);
    qInfo("below the camera, f 0.9 read as 0.97: diameter %.4f mm (true 60)", below->diameterMm);
    QVERIFY(std::abs(below->diameterMm - fixedF->diameterMm) < 1e-4);
    QVERIFY(std::abs(below->diameterMm - 60) < 0.5);
    QVERIFY(below->centreTableMm.head<2>().norm() < 1e-4);
    // Off the axis, with noisy points (0.15 px), the outline overrules the prior.
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0, 0.15 / cam.fx);
    const Eigen::Vector2d xy = offAxis(cam, 33);
    auto points = spheroidOutlineNormalized(cam, xy, 30, 0.9, 360);
    for (auto& p : points)
        p += Eigen::Vector2d(noise(rng), noise(rng));
    start.centreTableMm = Eigen::Vector3d(xy.x(), xy.y(), 0);
    const auto aside = fitSpheroidOutline(cam, points, start, prior, cam.fx);
    QVERIFY(aside);
    qInfo("33 deg off axis, 0.15 px noise: f = %.4f +- %.4f (true 0.9)", aside->flattening,
          aside->flatteningSigma);
    QVERIFY(aside->flatteningSigma < 0.5 * prior.sigma);
    // Within 4 of its own sigmas of the truth, and clearly away from the prior.
    QVERIFY(std::abs(aside->flattening - 0.9) < 4 * aside->flatteningSigma);
    QVERIFY(std::abs(aside->flattening - 0.9) < std::abs(aside->flattening - 0.97));
}

void TestGrading::spheroidFitWithAFixedFlatteningIsExact() {
    const CameraModel cam = tiltedCamera();
    const Eigen::Vector2d xy = offAxis(cam, 28) + Eigen::Vector2d(-20, 60);
    const auto points = spheroidOutlineNormalized(cam, xy, 24, 0.93, 360);
    // The sphere inversion as a start, as the detector does.
    std::vector<Eigen::Vector2d> px;
    for (const auto& n : points)
        px.push_back(cam.normalizedToPixel(n));
    const auto sphere = measureFruitOutline(cam, px, 0.93);
    QVERIFY(sphere);
    const Eigen::Vector3d truth(xy.x(), xy.y(), 24 * 0.93);
    // The sphere model is not exact for a spheroid off the axis ...
    QVERIFY((sphere->centreTableMm - truth).norm() > 0.05);
    // ... the spheroid fit is (to the convergence tolerance, 1e-8 of the radius per step).
    const auto m = fitSpheroidOutline(cam, points, *sphere, {0.93, 0}, cam.fx);
    QVERIFY(m);
    QVERIFY((m->centreTableMm - truth).norm() < 1e-5);
    QVERIFY(std::abs(m->diameterMm - 48) < 1e-5);
    QCOMPARE(m->flattening, 0.93);
    QCOMPARE(m->flatteningSigma, 0.0);
}

void TestGrading::spheroidFitRefusesBadOutlines() {
    const CameraModel cam = tiltedCamera();
    FruitMeasurement start;
    start.centreTableMm = Eigen::Vector3d(100, 0, 0);
    start.diameterMm = 60;
    const FlatteningPrior prior{0.97, 0.02};
    auto points = spheroidOutlineNormalized(cam, {100, 0}, 30, 0.97, 64);
    QVERIFY(fitSpheroidOutline(cam, points, start, prior, cam.fx));
    // Too few points for four unknowns and a check.
    QVERIFY(!fitSpheroidOutline(cam, std::span(points).first(7), start, prior, cam.fx));
    // A point that is not a number.
    auto bad = points;
    bad[10].x() = std::numeric_limits<double>::quiet_NaN();
    QVERIFY(!fitSpheroidOutline(cam, bad, start, prior, cam.fx));
    // Invalid weights and priors.
    QVERIFY(!fitSpheroidOutline(cam, points, start, {0.97, -1}, cam.fx));
    QVERIFY(!fitSpheroidOutline(cam, points, start, {0.0, 0.02}, cam.fx));
    QVERIFY(!fitSpheroidOutline(cam, points, start, prior, 0));
    QVERIFY(!fitSpheroidOutline(cam, points, start, prior, cam.fx, {0.5, 0}));
    // A start the camera is inside of.
    start.diameterMm = 3000;
    QVERIFY(!fitSpheroidOutline(cam, points, start, prior, cam.fx));
    // A straight line of points: no spheroid; no crash, and nothing absurd.
    std::vector<Eigen::Vector2d> line;
    for (int i = 0; i < 50; ++i)
        line.emplace_back(0.001 * i, 0.002 * i);
    start.diameterMm = 60;
    const auto m = fitSpheroidOutline(cam, line, start, prior, cam.fx);
    QVERIFY(!m || (m->centreTableMm.allFinite() && m->diameterMm > 0));
}

void TestGrading::colourGraderTakesStagesAndCciWithSizes() {
    // Light red or red by size, the rest (green to pink) apart.
    const double inf = std::numeric_limits<double>::infinity();
    GradeTable t;
    t.grades = {{"ripe small", 0, 59, kSmallColor, 0},
                {"ripe large", 59, inf, kLargeColor, 1},
                {"not ripe", 0, inf, kMediumColor, 2}};
    t.grades[0].colour = {ColourRange::Kind::Stages, 4, 5};
    t.grades[1].colour = {ColourRange::Kind::Stages, 4, 5};
    t.grades[2].colour = {ColourRange::Kind::Stages, 0, 3};
    QVERIFY2(t.validate().empty(), t.validate().c_str());
    QVERIFY(t.byColour());
    GradingConfig c;
    c.mode = GradingMode::Physical;
    c.table = t;
    const auto g = c.grader();
    QVERIFY(dynamic_cast<ColourGrader*>(g.get()));
    Measurement m;
    m.located = true;
    m.colourMeasured = true;
    m.diameterMm = 58.9;
    m.stage = 5;
    QCOMPARE(g->grade(m).grade, 0);
    m.diameterMm = 59; // half-open, as by size alone
    QCOMPARE(g->grade(m).grade, 1);
    m.stage = 4;
    QCOMPARE(g->grade(m).grade, 1);
    m.stage = 3; // pink: not ripe, whatever its size
    QCOMPARE(g->grade(m).grade, 2);
    QCOMPARE(c.binOf(2), 2);
    m.colourMeasured = false; // a colour asked for and none measured: no grade
    QCOMPARE(g->grade(m).grade, -1);
    QCOMPARE(g->gradeName(-1, true), std::string("out_of_grade"));
    // Two grades that would both hold a fruit are refused, naming them.
    GradeTable overlap = t;
    overlap.grades[2].colour.stageTo = 4;
    QVERIFY(QString::fromStdString(overlap.validate()).contains(QLatin1String("not ripe")));
    // (Grades 0 and 1 are of the same colour, apart by size.) A stage run rises from green to red.
    GradeTable apart = t;
    apart.grades[2].colour = {ColourRange::Kind::Stages, 3, 2};
    QVERIFY(!apart.validate().empty());
    // Oranges by CCI, min <= CCI < max; no CCI measured, no grade.
    GradeTable cci;
    cci.grades = {{"green", 0, inf, kMediumColor, 0},
                  {"yellow", 0, inf, kSmallColor, 1},
                  {"orange", 0, inf, kLargeColor, 2}};
    cci.grades[0].colour = {ColourRange::Kind::Cci, 0, 5, -inf, -5};
    cci.grades[1].colour = {ColourRange::Kind::Cci, 0, 5, -5, 5};
    cci.grades[2].colour = {ColourRange::Kind::Cci, 0, 5, 5, inf};
    QVERIFY2(cci.validate().empty(), cci.validate().c_str());
    QCOMPARE(cci.classify(70, true, 0, -5.0), 1);
    QCOMPARE(cci.classify(70, true, 0, std::nextafter(-5.0, -10.0)), 0);
    QCOMPARE(cci.classify(70, true, 0, 5.0), 2);
    QCOMPARE(cci.classify(70, true, 0, std::nan("")), -1);
    QCOMPARE(cci.classify(70, false, 0, 1.0), -1);
    cci.grades[1].colour.cciMax = 6; // now overlapping the orange grade
    QVERIFY(!cci.validate().empty());
    // A CCI range open at both ends is no range (a file could not even say it): refused.
    GradeTable open = cci;
    open.grades.resize(1);
    open.grades[0].colour = {ColourRange::Kind::Cci, 0, 5, -inf, inf};
    QVERIFY(!open.validate().empty());
    // A table by size alone keeps its old rule and its grader.
    QVERIFY(!GradeTable::threeClass().byColour());
    QCOMPARE(GradeTable::threeClass().classify(55, false, 0, 0), 1);
}

void TestGrading::gradersMapAMeasurementToAGradeAndABin() {
    // The paper's areas: by S alone, each class its own bin; nothing without the sensor's scale.
    Measurement m;
    m.located = true;
    m.diameterMm = 80; // not looked at in paper mode
    m.sensorAreaMm2 = 0.06;
    const PaperAreaGrader paper(PaperThresholds{0.05, 0.07});
    QCOMPARE(paper.grade(m).grade, 1);
    QVERIFY(paper.grade(m).colour == kMediumColor);
    QCOMPARE(paper.binOf(1), 1);
    QCOMPARE(paper.gradeName(2, true), std::string("large"));
    m.scaled = false;
    QCOMPARE(paper.grade(m).grade, -1);
    QVERIFY(paper.grade(m).colour == kUngradedColor);
    // By diameter through a table whose grades share bins; nothing without a size in mm.
    GradeTable t;
    t.grades = {{"B", 40, 50, kSmallColor, 2}, {"A", 50, 60, kLargeColor, 2}};
    const DiameterTableGrader table(t);
    m.scaled = true;
    m.diameterMm = 55;
    QCOMPARE(table.grade(m).grade, 1);
    QVERIFY(table.grade(m).colour == kLargeColor);
    QCOMPARE(table.binOf(1), 2);
    QCOMPARE(table.binOf(0), 2);
    QCOMPARE(table.binOf(2), -1);
    QCOMPARE(table.gradeName(0, true), std::string("B"));
    QCOMPARE(table.gradeName(-1, true), std::string("out_of_grade"));
    QCOMPARE(table.gradeName(-1, false), std::string("ungraded"));
    m.diameterMm = 61; // outside every grade
    QCOMPARE(table.grade(m).grade, -1);
    m.diameterMm = 55;
    m.located = false;
    QCOMPARE(table.grade(m).grade, -1);
    // The configuration chooses the grader, validates as a whole and gives the bin alike.
    GradingConfig c;
    c.mode = GradingMode::Physical;
    c.table = t;
    QVERIFY(c.validate().empty());
    QCOMPARE(c.binOf(0), 2);
    QVERIFY(dynamic_cast<DiameterTableGrader*>(c.grader().get()));
    c.mode = GradingMode::Paper;
    QCOMPARE(c.binOf(0), 0);
    QVERIFY(dynamic_cast<PaperAreaGrader*>(c.grader().get()));
    c.paper = {0.08, 0.07}; // G above M
    QVERIFY(!c.validate().empty());
}

QTEST_GUILESS_MAIN(TestGrading)
#include "tst_grading.moc"
