// sorter-cli as scripts use it: the real executable, its JSON keys, its exit codes (0, 1, 2).
#include "core/Angles.h"
#include "core/Kinematics.h"
#include "io/CellFile.h"

#include "records/LineServer.h"
#include "tests/support/PgServer.h"
#include "tests/support/SqlitePeek.h"
#include "tests/support/TestTime.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlQuery>

#include <QTemporaryDir>
#include <QtTest>
#include <sys/stat.h>

using namespace sorter;

using sorter::testing::scaledMs;

namespace {

struct Run {
    int exitCode = -1;
    QByteArray out, err;
    QJsonObject json() const {
        QJsonParseError e{};
        const QJsonDocument d = QJsonDocument::fromJson(out, &e);
        if (e.error != QJsonParseError::NoError || !d.isObject())
            qWarning("not one JSON object: %s", out.constData());
        return d.object();
    }
};

Run cli(const QStringList& args, int timeoutMs = 30000) {
    QProcess p;
    p.start(QStringLiteral(SORTER_CLI), args);
    if (!p.waitForFinished(scaledMs(timeoutMs)))
        qFatal("sorter-cli did not finish");
    Run r;
    r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = p.readAllStandardOutput();
    r.err = p.readAllStandardError();
    return r;
}

Eigen::Vector3d vec3(const QJsonValue& v) {
    const QJsonArray a = v.toArray();
    return {a[0].toDouble(), a[1].toDouble(), a[2].toDouble()};
}

} // namespace

class TestCli : public QObject {
    Q_OBJECT
  private slots:
    void fkPrintsTheTransform();
    void fkTextIsReadable();
    void ikSolutionsReproduceTheTarget();
    void ikUnreachableExitsOneWithReason();
    void ikJointLimitListsSolutions();
    void ikPitchSearchIsReported();
    void negativeOptionValuesAreValues();
    void locateMapsPixelsToTheTable();
    void locateOutsideImageFails();
    void gradePaperMode();
    void gradePhysicalMode();
    void gradeWithGradeTableFile();
    void badUsageExitsTwo_data();
    void badUsageExitsTwo();
    void brokenArmFileIsAReportedFailure();
    void helpExitsZero();
    void renderThenDetect();
    void detectRefusesBadImages();
    void detectDescribesAnyFrameUncalibrated();
    void detectHonoursExifOrientationAndFocalLength();
    void evalRealFindsTheTomatoesOfRealPhotos();
    void evalRealRefusesAFolderWithoutTruth();
    void evalVisionReportsTheContract();
    void colourIsMeasuredUnderAnyLightAsTheContractSays();
    void runSimCountsTheFruitByColour();
    void detectBalancesFromAGreyCard();
    void calibrateSamplePhotosAndWriteTheFile();
    void calibrateRefusesBadInputAndWritesNothing();
    void boardsCalibrationTablePoseAndLocate();
    void armCalibrateInSimulationReachesHeldOutTargets();
    void armCalibrateRefusesBadUsageAndWritesAFile();
    void runSimRecordsAgreeWithItsCounts();
    void recordsSurviveASortKilledMidRun();
    void twoCellsFeedALineServerThatGoesAwayMidRun();
    void longCommandsShowProgressOnATerminalOnly();
};

void TestCli::fkPrintsTheTransform() {
    const Run r = cli({"fk", "-33", "42", "-47", "29", "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    const QJsonArray T = o.value("T_base_tool").toArray();
    QCOMPARE(T.size(), 4);
    for (const QJsonValue& row : T)
        QCOMPARE(row.toArray().size(), 4);
    QVERIFY((vec3(o.value("position_mm")) - Eigen::Vector3d(212.7437, -138.1574, 186.2200))
                .cwiseAbs()
                .maxCoeff() < 1e-4);
    QVERIFY(std::abs(T[1].toArray()[2].toDouble() + 0.2215) < 1e-4); // a_y, the paper's typo
    QCOMPARE(T[3].toArray()[3].toDouble(), 1.0);
}

void TestCli::fkTextIsReadable() {
    const Run r = cli({"fk", "13", "42", "26", "47"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("T_base_tool"));
    QVERIFY(r.out.contains("position:"));
}

void TestCli::ikSolutionsReproduceTheTarget() {
    const Run r = cli({"ik", "150", "-40", "30", "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    const QJsonArray sols = o.value("solutions").toArray();
    QVERIFY(sols.size() >= 2);
    QVERIFY(o.value("chosen").isDouble());
    const QJsonObject chosen = sols[o.value("chosen").toInt()].toObject();
    QCOMPARE(chosen.value("elbow").toString(), QStringLiteral("up"));
    QCOMPARE(chosen.value("within_limits").toBool(), true);
    for (const QJsonValue& v : sols) {
        const QJsonObject s = v.toObject();
        QVERIFY(s.contains("pitch_deg") && s.contains("elbow") && s.contains("within_limits"));
        const QJsonArray q = s.value("joints_deg").toArray();
        QCOMPARE(q.size(), 4);
        const JointVector jv(degToRad(q[0].toDouble()), degToRad(q[1].toDouble()),
                             degToRad(q[2].toDouble()), degToRad(q[3].toDouble()));
        // JSON carries the shortest round-trip decimal of each double: exact.
        QVERIFY(
            (forwardKinematics(ArmModel::paper(), jv).translation() - Eigen::Vector3d(150, -40, 30))
                .norm() < 1e-9);
        QCOMPARE(s.value("pitch_deg").toDouble(), -90.0);
    }
}

void TestCli::ikUnreachableExitsOneWithReason() {
    const Run r = cli({"ik", "400", "0", "0", "--json"});
    QCOMPARE(r.exitCode, 1);
    const QJsonObject o = r.json();
    QVERIFY(o.value("error").toString().contains(QLatin1String("out of reach")));
    QCOMPARE(o.value("reason").toString(), QStringLiteral("out_of_reach"));
    QVERIFY(o.value("chosen").isNull());
    QVERIFY(!r.out.contains("nan") && !r.out.contains("NaN"));
    const Run text = cli({"ik", "400", "0", "0"});
    QCOMPARE(text.exitCode, 1);
    QVERIFY(text.err.contains("out of reach"));
}

void TestCli::ikJointLimitListsSolutions() {
    // Behind the base: joint 1 would have to turn past its +-90 deg.
    const Run r = cli({"ik", "-120", "0", "120", "--pitch", "0", "--exact-pitch", "--json"});
    QCOMPARE(r.exitCode, 1);
    const QJsonObject o = r.json();
    QCOMPARE(o.value("reason").toString(), QStringLiteral("joint_limit"));
    QVERIFY(o.value("error").toString().contains(QLatin1String("joint")));
    QVERIFY(!o.value("solutions").toArray().isEmpty());
    for (const QJsonValue& s : o.value("solutions").toArray())
        QCOMPARE(s.toObject().value("within_limits").toBool(), false);
}

void TestCli::ikPitchSearchIsReported() {
    const Run r = cli({"ik", "190", "0", "30", "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    QCOMPARE(o.value("pitch_adjusted").toBool(), true);
    QVERIFY(o.value("pitch_deg").toDouble() > -90 && o.value("pitch_deg").toDouble() <= -45);
    QCOMPARE(cli({"ik", "190", "0", "30", "--exact-pitch", "--json"}).exitCode, 1);
}

void TestCli::negativeOptionValuesAreValues() {
    const Run r =
        cli({"ik", "150", "-40", "30", "--pitch", "-80", "--current", "-10,5,-5,0", "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    QCOMPARE(o.value("requested_pitch_deg").toDouble(), -80.0);
    QCOMPARE(o.value("pitch_adjusted").toBool(), false);
    QCOMPARE(vec3(o.value("target_mm")), Eigen::Vector3d(150, -40, 30));
    const Run eq = cli({"ik", "150", "-40", "30", "--pitch=-60", "--json"});
    QCOMPARE(eq.exitCode, 0);
    QCOMPARE(eq.json().value("requested_pitch_deg").toDouble(), -60.0);
    // An option whose value is missing at the end of the line is a usage error, not a stray "--".
    const Run missing = cli({"ik", "150", "-40", "30", "--pitch"});
    QCOMPARE(missing.exitCode, 2);
    QVERIFY(missing.err.contains("missing value"));
}

void TestCli::locateMapsPixelsToTheTable() {
    const Run centre = cli({"locate", "1980.104", "1485.479", "--json"});
    QCOMPARE(centre.exitCode, 0);
    QVERIFY(vec3(centre.json().value("table_mm")).norm() < 1e-9);
    const Run raised = cli({"locate", "0", "0", "--height", "30", "--json"});
    QCOMPARE(raised.exitCode, 0);
    const Eigen::Vector3d p = vec3(raised.json().value("table_mm"));
    QVERIFY(p.x() < -400 && p.y() > 300); // top-left pixel: -x, +y
    QCOMPARE(p.z(), 30.0);
    const Run lower = cli({"locate", "0", "0", "--camera-height", "500", "--json"});
    QVERIFY(std::abs(vec3(lower.json().value("table_mm")).x()) < std::abs(p.x()));
    const Run scaled = cli({"locate", "494.651", "370.99475", "--size", "1000x750", "--json"});
    QCOMPARE(scaled.exitCode, 0);
    QVERIFY(scaled.json().contains("table_mm"));
    QVERIFY(vec3(scaled.json().value("table_mm")).head<2>().norm() < 1e-3);
}

void TestCli::locateOutsideImageFails() {
    const Run r = cli({"locate", "5000", "10", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("outside")));
}

void TestCli::gradePaperMode() {
    // The paper's s3, s2, s1 as pixel counts of 1.12 um pixels.
    const double px = 1.12e-3 * 1.12e-3;
    const std::pair<double, QString> cases[] = {
        {0.0450, "small"}, {0.0638, "medium"}, {0.0836, "large"}};
    const QString colors[] = {"red", "green", "blue"};
    int i = 0;
    for (const auto& [s, grade] : cases) {
        const Run r = cli({"grade", "--pixels", QString::number(s / px, 'f', 3), "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = r.json();
        QCOMPARE(o.value("grade").toString(), grade);
        QCOMPARE(o.value("bin").toInt(), i + 1);
        QCOMPARE(o.value("color").toString(), colors[i++]);
        QVERIFY(std::abs(o.value("sensor_area_mm2").toDouble() - s) < 1e-9);
    }
    // Thresholds can be moved.
    const Run moved = cli({"grade", "--pixels", "40000", "--g", "0.06", "--m", "0.08", "--json"});
    QCOMPARE(moved.json().value("grade").toString(), QStringLiteral("small"));
}

void TestCli::gradePhysicalMode() {
    const Run r = cli({"grade", "--pixels", "39860", "--mode", "physical", "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    QVERIFY(o.contains("diameter_mm") && o.contains("sensor_area_mm2") && o.contains("grade"));
    QVERIFY(std::abs(o.value("diameter_mm").toDouble() - 50) < 0.5);
    // The same blob seen from lower down is a smaller fruit.
    const Run low = cli(
        {"grade", "--pixels", "39860", "--mode", "physical", "--camera-height", "500", "--json"});
    QVERIFY(low.json().value("diameter_mm").toDouble() < o.value("diameter_mm").toDouble() - 10);
    QCOMPARE(low.json().value("grade").toString(), QStringLiteral("small"));
    const Run corner =
        cli({"grade", "--pixels", "39860", "--mode", "physical", "--at", "200,200", "--json"});
    QCOMPARE(corner.exitCode, 0);
    QVERIFY(corner.json().value("diameter_mm").toDouble() < o.value("diameter_mm").toDouble());
}

void TestCli::gradeWithGradeTableFile() {
    const Run r = cli({"grade", "--pixels", "60000", "--mode", "physical", "--grade-table",
                       SORTER_RESOURCES "/grades/tomato-size-codes.yaml", "--json"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.json().value("grade").toString().startsWith(QLatin1String("code")));
    QCOMPARE(r.json().value("grade_table").toString(), QStringLiteral("tomato-size-codes"));
    // The bin its grade goes to, as the file says (codes 7 and 6: bin 1, 5 and 4: 2, 3 to 1: 3).
    const int code = r.json().value("grade").toString().mid(5).toInt();
    QVERIFY(code >= 1 && code <= 7);
    QCOMPARE(r.json().value("bin").toInt(), code >= 6 ? 1 : code >= 4 ? 2 : 3);
    const Run missing = cli({"grade", "--pixels", "60000", "--mode", "physical", "--grade-table",
                             "/nope.yaml", "--json"});
    QCOMPARE(missing.exitCode, 1);
    QVERIFY(missing.json().value("error").toString().contains(QLatin1String("/nope.yaml")));
}

void TestCli::badUsageExitsTwo_data() {
    QTest::addColumn<QStringList>("args");
    QTest::newRow("no command") << QStringList{};
    QTest::newRow("unknown command") << QStringList{"fly"};
    QTest::newRow("fk three joints") << QStringList{"fk", "1", "2", "3"};
    QTest::newRow("fk text joint") << QStringList{"fk", "1", "two", "3", "4"};
    QTest::newRow("ik bad pitch") << QStringList{"ik", "100", "0", "0", "--pitch", "steep"};
    QTest::newRow("ik bad elbow") << QStringList{"ik", "100", "0", "0", "--elbow", "sideways"};
    QTest::newRow("unknown option") << QStringList{"locate", "1", "2", "--frobnicate"};
    QTest::newRow("grade without pixels") << QStringList{"grade"};
    QTest::newRow("grade negative pixels") << QStringList{"grade", "--pixels", "-5"};
    QTest::newRow("grade bad mode") << QStringList{"grade", "--pixels", "5", "--mode", "weight"};
    QTest::newRow("grade G above M") << QStringList{"grade", "--pixels", "5", "--g", "0.09"};
    QTest::newRow("bad size") << QStringList{"locate", "1", "2", "--size", "big"};
    QTest::newRow("size of another aspect")
        << QStringList{"locate", "1", "2", "--size", "1920x1080"};
    // Out of their physical ranges (before: accepted, fk printed 9.25e307 mm, "large").
    QTest::newRow("fk joint 1e308") << QStringList{"fk", "1e308", "0", "0", "0"};
    QTest::newRow("ik target 1e9 mm") << QStringList{"ik", "1e9", "0", "0"};
    QTest::newRow("locate height -1e9") << QStringList{"locate", "500", "300", "--height", "-1e9"};
    QTest::newRow("grade 1e20 pixels") << QStringList{"grade", "--pixels", "99999999999999999999"};
    QTest::newRow("camera 1e9 mm high")
        << QStringList{"locate", "500", "300", "--camera-height", "1e9"};
}

void TestCli::badUsageExitsTwo() {
    QFETCH(QStringList, args);
    const Run r = cli(args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY(!r.err.isEmpty());
    if (args.size() > 1) {
        const Run j = cli(args + QStringList{"--json"});
        QCOMPARE(j.exitCode, 2);
        QVERIFY(j.json().contains("error"));
    }
}

void TestCli::brokenArmFileIsAReportedFailure() {
    QTemporaryDir dir;
    const QString path = dir.filePath("arm.yaml");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("%YAML:1.0\n---\nname: x\n");
    f.close();
    const Run r = cli({"ik", "100", "0", "50", "--arm", path, "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(path));
    const Run good =
        cli({"fk", "0", "0", "0", "0", "--arm", SORTER_RESOURCES "/arm/paper.yaml", "--json"});
    QCOMPARE(good.exitCode, 0);
}

void TestCli::helpExitsZero() {
    QCOMPARE(cli({"--help"}).exitCode, 0);
    const Run r = cli({"ik", "--help"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("--pitch"));
}

void TestCli::renderThenDetect() {
    QTemporaryDir dir;
    const QString png = dir.filePath("scene.png"), truth = dir.filePath("truth.json"),
                  overlay = dir.filePath("o.png");
    const Run r = cli({"render-scene", "--seed", "11", "--fruits", "5", "--touching", "1", "--out",
                       png, "--truth", truth, "--json"});
    QCOMPARE(r.exitCode, 0);
    QFile tf(truth);
    QVERIFY(tf.open(QIODevice::ReadOnly));
    const QJsonObject t = QJsonDocument::fromJson(tf.readAll()).object();
    const QJsonArray fruits = t.value("fruits").toArray();
    QCOMPARE(fruits.size(), 5);
    for (const QJsonValue& f : fruits)
        for (const char* key : {"centre_mm", "diameter_mm", "class", "pixels", "centroid_px"})
            QVERIFY2(f.toObject().contains(key), key);

    const Run d = cli({"detect", png, "--camera", "paper", "--mode", "physical", "--overlay",
                       overlay, "--repeat", "3", "--json"});
    QCOMPARE(d.exitCode, 0);
    const QJsonObject o = d.json();
    QVERIFY(o.value("elapsed_ms").toDouble() > 0);
    const QJsonArray dets = o.value("detections").toArray();
    QCOMPARE(dets.size(), 5);
    for (const QJsonValue& v : dets) {
        const QJsonObject det = v.toObject();
        for (const char* key : {"centroid_px", "pixels", "sensor_area_mm2", "table_mm",
                                "diameter_mm", "grade", "color", "flags", "bin"})
            QVERIFY2(det.contains(key), key);
        // Three classes: small, medium and large go to bins 1, 2 and 3.
        const QString grade = det.value("grade").toString();
        QCOMPARE(det.value("bin").toInt(), grade == "small"    ? 1
                                           : grade == "medium" ? 2
                                           : grade == "large"  ? 3
                                                               : -1);
        // Each detection is one of the true fruit, within a millimetre and a half.
        double best = INFINITY;
        for (const QJsonValue& f : fruits)
            best = std::min(
                best, (vec3(det.value("table_mm")) - vec3(f.toObject().value("centre_mm"))).norm());
        QVERIFY2(best < 1.5, qPrintable(QString::number(best)));
    }
    QVERIFY(QFile::exists(overlay));
    QCOMPARE(o.value("camera").toString(), QStringLiteral("paper"));

    // Without a camera the same image is the generic model's: found in pixels, no mm, no grade.
    const Run g = cli({"detect", png, "--mode", "physical", "--json"});
    QCOMPARE(g.exitCode, 0);
    const QJsonObject go = g.json();
    QCOMPARE(go.value("camera").toString(), QStringLiteral("uncalibrated"));
    QCOMPARE(go.value("camera_model").toObject().value("focal_source").toString(),
             QStringLiteral("assumed"));
    QVERIFY(go.value("camera_model").toObject().value("px_per_mm").isNull());
    const QJsonArray gd = go.value("detections").toArray();
    QCOMPARE(gd.size(), 5);
    for (const QJsonValue& v : gd) {
        const QJsonObject det = v.toObject();
        QVERIFY(det.value("diameter_mm").isNull());
        QVERIFY(det.value("table_mm").isNull());
        QVERIFY(det.value("bin").isNull());
        QCOMPARE(det.value("grade").toString(), QStringLiteral("ungraded"));
        // The equivalent diameter of the blob, within 3 % of the true blob's (pixel count).
        double best = INFINITY;
        for (const QJsonValue& f : fruits) {
            const double truePx = 2 * std::sqrt(f.toObject().value("pixels").toDouble() / M_PI);
            best = std::min(best, std::abs(det.value("diameter_px").toDouble() / truePx - 1));
        }
        QVERIFY2(best < 0.03, qPrintable(QString::number(best)));
    }
    // A scale makes it metric again.
    const Run s = cli({"detect", png, "--mode", "physical", "--px-per-mm", "2", "--json"});
    QCOMPARE(s.exitCode, 0);
    QCOMPARE(s.json().value("camera_model").toObject().value("px_per_mm").toDouble(), 2.0);
    QVERIFY(s.json().value("detections").toArray()[0].toObject().value("diameter_mm").isDouble());
    // Conflicting descriptions of the camera are bad usage.
    QCOMPARE(cli({"detect", png, "--camera", "uncalibrated", "--camera-height", "700"}).exitCode,
             2);
    QCOMPARE(cli({"detect", png, "--camera", "paper", "--px-per-mm", "2"}).exitCode, 2);
    QCOMPARE(cli({"detect", png, "--camera", "fisheye"}).exitCode, 2);
    // The empty table as a background: the same size, or a reported failure.
    QCOMPARE(
        cli({"render-scene", "--seed", "11", "--fruits", "0", "--out", dir.filePath("empty.png")})
            .exitCode,
        0);
    const Run b = cli({"detect", png, "--background", dir.filePath("empty.png"), "--json"});
    QCOMPARE(b.exitCode, 0);
    QCOMPARE(b.json().value("background").toString(), QStringLiteral("learned"));
    QCOMPARE(b.json().value("detections").toArray().size(), 5);
    QCOMPARE(go.value("background").toString(), QStringLiteral("table_colours"));
    const cv::Mat e = cv::imread(dir.filePath("empty.png").toStdString());
    QVERIFY(cv::imwrite(dir.filePath("small.png").toStdString(), e.rowRange(0, 300)));
    const Run bad = cli({"detect", png, "--background", dir.filePath("small.png"), "--json"});
    QCOMPARE(bad.exitCode, 1);
    QVERIFY(bad.json().value("error").toString().contains(QLatin1String("same camera")));
}

void TestCli::detectRefusesBadImages() {
    QTemporaryDir dir;
    const QString corrupt = dir.filePath("corrupt.png");
    QFile c(corrupt);
    QVERIFY(c.open(QIODevice::WriteOnly));
    c.write("\x89PNG\r\n\x1a\n truncated");
    c.close();
    Run r = cli({"detect", corrupt, "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(corrupt));
    // A directory, a device and a FIFO are refused by what they are, at once: before, they gave
    // "internal error", grew past 1 GB, or blocked for ever.
    QCOMPARE(::mkfifo(dir.filePath("pipe.png").toLocal8Bit().constData(), 0600), 0);
    for (const auto& [path, says] :
         {std::pair{dir.path(), QStringLiteral("is a directory, not an image")},
          std::pair{QStringLiteral("/dev/zero"), QStringLiteral("is a character device")},
          std::pair{dir.filePath("pipe.png"), QStringLiteral("is a FIFO")}}) {
        r = cli({"detect", path, "--json"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.json().value("error").toString().contains(says), r.out.constData());
        r = cli({"fk", "0", "0", "0", "0", "--arm", path, "--json"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.json().value("error").toString().contains(path), r.out.constData());
        QVERIFY(!r.err.contains("internal error"));
    }
    r = cli({"detect", dir.filePath("missing.png"), "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("cannot open")));
    // A grey image: refused, colour is needed.
    QCOMPARE(cli({"render-scene", "--seed", "1", "--out", dir.filePath("rgb.png")}).exitCode, 0);
    const cv::Mat rgb = cv::imread(dir.filePath("rgb.png").toStdString());
    QVERIFY(!rgb.empty());
    cv::Mat grey;
    cv::cvtColor(rgb, grey, cv::COLOR_BGR2GRAY);
    QVERIFY(cv::imwrite(dir.filePath("grey.png").toStdString(), grey));
    r = cli({"detect", dir.filePath("grey.png"), "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("one channel")));
    // A frame of another aspect ratio than the paper's camera model: refused with that model,
    // described by its own without one.
    QVERIFY(cv::imwrite(dir.filePath("wide.png").toStdString(), rgb.rowRange(0, 500)));
    r = cli({"detect", dir.filePath("wide.png"), "--camera", "paper", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("aspect ratio")));
    r = cli({"detect", dir.filePath("wide.png"), "--json"});
    QCOMPARE(r.exitCode, 0);
}

namespace {

// A JPEG's bytes with an EXIF segment holding an orientation and a 35 mm-equivalent focal length
// (IFD0 with the orientation and a pointer to the Exif IFD, which holds the focal length).
QByteArray withExif(const QByteArray& jpeg, quint16 orientation, quint16 focal35) {
    QByteArray tiff("II*\0", 4);
    auto u16 = [&](quint16 v) {
        tiff.append(char(v & 0xFF));
        tiff.append(char(v >> 8));
    };
    auto u32 = [&](quint32 v) {
        for (int k = 0; k < 4; ++k)
            tiff.append(char((v >> (8 * k)) & 0xFF));
    };
    u32(8);      // IFD0 right after the header
    u16(2);      // two entries
    u16(0x0112); // Orientation, SHORT, 1
    u16(3);
    u32(1);
    u16(orientation);
    u16(0);
    u16(0x8769); // Exif IFD pointer, LONG, 1
    u16(4);
    u32(1);
    u32(8 + 2 + 2 * 12 + 4);
    u32(0);      // no next IFD
    u16(1);      // Exif IFD: one entry
    u16(0xA405); // FocalLengthIn35mmFilm, SHORT, 1
    u16(3);
    u32(1);
    u16(focal35);
    u16(0);
    u32(0);
    const QByteArray payload = QByteArray("Exif\0\0", 6) + tiff;
    const int length = payload.size() + 2;
    QByteArray app1;
    app1.append(char(0xFF));
    app1.append(char(0xE1));
    app1.append(char(length >> 8));
    app1.append(char(length & 0xFF));
    app1 += payload;
    return jpeg.left(2) + app1 + jpeg.mid(2);
}

QString realPhotos(const char* sub) {
    return QStringLiteral(SORTER_REAL_PHOTOS "/") + QLatin1String(sub);
}

} // namespace

void TestCli::detectDescribesAnyFrameUncalibrated() {
    QTemporaryDir dir;
    // A portrait phone photo (1500 x 2000), a 1280 x 720 frame and a 320 x 240 one: each is
    // described by its own generic model and its fruit found.
    const QString portrait = realPhotos("tomatoes/0005.jpg");
    QVERIFY2(QFile::exists(portrait), "the real photos belong beside the checkout: ../shared/real");
    Run r = cli({"detect", portrait, "--json"});
    QCOMPARE(r.exitCode, 0);
    QJsonObject o = r.json();
    QCOMPARE(o.value("image_size").toArray()[0].toInt(), 1500);
    QCOMPARE(o.value("camera").toString(), QStringLiteral("uncalibrated"));
    int unflagged = 0;
    for (const QJsonValue& v : o.value("detections").toArray())
        unflagged += v.toObject().value("flags").toArray().isEmpty();
    QCOMPARE(unflagged, 1);

    const QString wide = dir.filePath("wide.png"), small = dir.filePath("small.png");
    QCOMPARE(
        cli({"render-scene", "--seed", "4", "--fruits", "4", "--size", "1280x960", "--out", wide})
            .exitCode,
        0);
    const cv::Mat full = cv::imread(wide.toStdString());
    QVERIFY(cv::imwrite(wide.toStdString(), full.rowRange(120, 840)));
    QCOMPARE(
        cli({"render-scene", "--seed", "4", "--fruits", "3", "--size", "320x240", "--out", small})
            .exitCode,
        0);
    for (const QString& f : {wide, small}) {
        r = cli({"detect", f, "--json"});
        QCOMPARE(r.exitCode, 0);
        o = r.json();
        QVERIFY2(!o.value("detections").toArray().isEmpty(), qPrintable(f));
        QCOMPARE(o.value("camera_model").toObject().value("cx").toDouble(),
                 0.5 * (o.value("image_size").toArray()[0].toInt() - 1));
    }
}

void TestCli::detectHonoursExifOrientationAndFocalLength() {
    QTemporaryDir dir;
    const QString png = dir.filePath("scene.png"), truth = dir.filePath("truth.json");
    QCOMPARE(cli({"render-scene", "--seed", "5", "--fruits", "3", "--size", "640x480", "--out", png,
                  "--truth", truth})
                 .exitCode,
             0);
    std::vector<uchar> jpeg;
    QVERIFY(
        cv::imencode(".jpg", cv::imread(png.toStdString()), jpeg, {cv::IMWRITE_JPEG_QUALITY, 97}));
    // Orientation 6: the stored frame is seen turned a quarter clockwise.
    const QString photo = dir.filePath("turned.jpg");
    QFile f(photo);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        withExif(QByteArray(reinterpret_cast<const char*>(jpeg.data()), int(jpeg.size())), 6, 26));
    f.close();
    const Run r = cli({"detect", photo, "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    QCOMPARE(o.value("exif_orientation").toInt(), 6);
    QCOMPARE(o.value("image_size").toArray()[0].toInt(), 480);
    QCOMPARE(o.value("image_size").toArray()[1].toInt(), 640);
    QCOMPARE(o.value("camera_model").toObject().value("focal_35mm").toDouble(), 26.0);
    QCOMPARE(o.value("camera_model").toObject().value("focal_source").toString(),
             QStringLiteral("exif"));
    QFile tf(truth);
    QVERIFY(tf.open(QIODevice::ReadOnly));
    const QJsonArray fruits =
        QJsonDocument::fromJson(tf.readAll()).object().value("fruits").toArray();
    const QJsonArray dets = o.value("detections").toArray();
    QCOMPARE(dets.size(), fruits.size());
    // Stored pixel (x, y) of a 640 x 480 frame is seen at (479 - y, x).
    for (const QJsonValue& t : fruits) {
        const QJsonArray c = t.toObject().value("centroid_px").toArray();
        const double u = 479 - c[1].toDouble(), v = c[0].toDouble();
        double best = INFINITY;
        for (const QJsonValue& d : dets) {
            const QJsonArray p = d.toObject().value("centroid_px").toArray();
            best = std::min(best, std::hypot(p[0].toDouble() - u, p[1].toDouble() - v));
        }
        QVERIFY2(best < 1.5, qPrintable(QString::number(best)));
    }
}

void TestCli::evalRealFindsTheTomatoesOfRealPhotos() {
    // The acceptance on the real tomato photos: at least 97 % found unflagged (centroid in
    // the labelled box, equivalent radius within 15 %), at most one false unflagged detection per
    // 50 photos, median outline IoU >= 0.90 against the drawn outlines.
    const QString folder = realPhotos("tomatoes");
    QVERIFY2(QFile::exists(folder + "/truth.json"),
             "the real photos belong beside the checkout: ../shared/real");
    const Run r = cli({"eval-real", folder, "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    for (const char* key : {"recall", "precision", "per_class", "false_detections", "outline_iou",
                            "diameter_error_px", "missed", "skipped"})
        QVERIFY2(o.contains(key), key);
    QCOMPARE(o.value("images").toInt(), 198);
    QVERIFY(o.value("skipped").toArray().isEmpty());
    QVERIFY2(o.value("recall").toDouble() >= 0.97,
             qPrintable(QString::number(o.value("recall").toDouble())));
    QVERIFY2(o.value("false_per_50_images").toDouble() <= 1.0,
             qPrintable(QString::number(o.value("false_per_50_images").toDouble())));
    QVERIFY(o.value("outline_iou").toObject().value("count").toInt() >= 40);
    QVERIFY2(
        o.value("outline_iou").toObject().value("median").toDouble() >= 0.90,
        qPrintable(QString::number(o.value("outline_iou").toObject().value("median").toDouble())));
    // The confidence means what it says: binned, each bin's fruit share is near its mean
    // confidence (expected calibration error within 0.05), and the top bin is nearly all fruit.
    const QJsonObject cal = o.value("confidence_calibration").toObject();
    QVERIFY2(cal.value("expected_error").toDouble() <= 0.05,
             qPrintable(QString::number(cal.value("expected_error").toDouble())));
    const QJsonArray bins = cal.value("bins").toArray();
    QVERIFY(!bins.isEmpty());
    const QJsonObject top = bins.last().toObject();
    QCOMPARE(top.value("from").toDouble(), 0.9);
    QVERIFY(top.value("fruit_share").toDouble() >= 0.9);
    // Every labelled class is counted.
    int tests = 0;
    for (const QJsonValue& c : o.value("per_class").toObject())
        tests += c.toObject().value("tests").toInt();
    QCOMPARE(tests, o.value("fruits").toInt());
}

void TestCli::evalRealRefusesAFolderWithoutTruth() {
    QTemporaryDir dir;
    Run r = cli({"eval-real", dir.path(), "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("truth.json")));
    QFile t(dir.filePath("truth.json"));
    QVERIFY(t.open(QIODevice::WriteOnly));
    t.write("{\"gone.jpg\": {\"size\": [10, 10], \"objects\": []}}");
    t.close();
    r = cli({"eval-real", dir.path(), "--json"});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(r.json().value("skipped").toArray().size(), 1);
}

void TestCli::evalVisionReportsTheContract() {
    const Run r = cli({"eval-vision", "--scenes", "6", "--seed", "3", "--outliers", "0", "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    for (const char* key : {"detection_recall", "detection_precision", "grade_accuracy",
                            "position_error_mm", "diameter_error_mm", "per_class"})
        QVERIFY2(o.contains(key), key);
    QVERIFY(o.value("position_error_mm").toObject().contains("rms"));
    QVERIFY(o.value("position_error_mm").toObject().contains("max"));
    QVERIFY(o.value("detection_recall").toDouble() > 0.9);
    // With a bound of 0 every located fruit is listed, each with the line that renders its scene.
    const QJsonArray outliers = o.value("outliers").toArray();
    QVERIFY(!outliers.isEmpty());
    QVERIFY(outliers[0].toObject().value("render").toString().startsWith(
        QLatin1String("render-scene --seed")));
    QCOMPARE(o.value("per_class").toObject().value("small").toObject().value("tests").toInt() +
                 o.value("per_class").toObject().value("medium").toObject().value("tests").toInt() +
                 o.value("per_class").toObject().value("large").toObject().value("tests").toInt(),
             o.value("fruits").toInt());
}

void TestCli::colourIsMeasuredUnderAnyLightAsTheContractSays() {
    // eval-vision over tomatoes of every stage: the accuracy and its parts, 8 scenes (about 40
    // fruit clear of a bound; 300 scenes give 0.98, so 0.85 leaves room for so few).
    Run r = cli({"eval-vision", "--scenes", "8", "--seed", "2", "--fruit", "tomato",
                 "--vary-ripeness", "--json"});
    QCOMPARE(r.exitCode, 0);
    QJsonObject o = r.json();
    QVERIFY2(o.value("colour_stage_accuracy").toDouble() >= 0.85, r.out.constData());
    const QJsonObject colour = o.value("colour").toObject();
    QVERIFY(colour.value("stage_tests").toInt() >= 25);
    QCOMPARE(colour.value("per_stage").toObject().keys(),
             (QStringList{"breakers", "green", "light_red", "pink", "red", "turning"}));
    QVERIFY(colour.value("share_error_rms").toDouble() < 0.06);
    // Without patterned skins there is no stage to be right about.
    r = cli({"eval-vision", "--scenes", "2", "--seed", "2", "--json"});
    QVERIFY(r.json().value("colour_stage_accuracy").isNull());
    QCOMPARE(cli({"eval-vision", "--scenes", "2", "--seed", "2", "--fruit", "plum"}).exitCode, 2);
    QCOMPARE(cli({"eval-vision", "--scenes", "2", "--seed", "2", "--light-kelvin", "900"}).exitCode,
             2);
    QCOMPARE(cli({"eval-vision", "--scenes", "2", "--seed", "2", "--light-kelvin", "3000",
                  "--vary-light-colour"})
                 .exitCode,
             2);
    // Each scene's own light: said as a range, and each outlier's line renders it again.
    r = cli({"eval-vision", "--scenes", "2", "--seed", "2", "--fruit", "tomato", "--vary-ripeness",
             "--vary-light-colour", "--outliers", "0", "--json"});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.json().value("colour").toObject().value("light_kelvin_range").toArray(),
             (QJsonArray{3000, 6500}));
    QCOMPARE(r.json().value("colour").toObject().value("grey_card_scenes").toInt(), 0);
    r = cli({"eval-vision", "--scenes", "3", "--seed", "2", "--fruit", "tomato", "--vary-ripeness",
             "--grey-card", "--realistic", "--json"});
    QCOMPARE(r.exitCode, 0);
    // Distractors, lamps and fruit are kept off the card: every scene balances from it.
    QCOMPARE(r.json().value("colour").toObject().value("grey_card_scenes").toInt(), 3);
    for (const QJsonValue& v : r.json().value("outliers").toArray()) {
        const QString line = v.toObject().value("render").toString();
        const qsizetype at = line.indexOf(QLatin1String("--light-kelvin "));
        QVERIFY2(at > 0, qPrintable(line));
        const double k = line.mid(at + 15).section(QLatin1Char(' '), 0, 0).toDouble();
        QVERIFY2(k >= 3000 && k <= 6500, qPrintable(line));
    }

    // A table photographed in daylight, then fruit under a 3000 K lamp: detect balances the frame
    // back to the table's colour, warns of the change, and tells each fruit's stage as the truth.
    QTemporaryDir dir;
    const QString table = dir.filePath("table.png"), lamp = dir.filePath("lamp.png");
    QCOMPARE(cli({"render-scene", "--seed", "5", "--fruits", "0", "--out", table}).exitCode, 0);
    r = cli({"render-scene", "--seed", "5", "--fruits", "6", "--vary-ripeness", "--light-kelvin",
             "3000", "--out", lamp, "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonArray truth = r.json().value("fruits").toArray();
    QCOMPARE(truth.size(), 6);
    r = cli({"detect", lamp, "--camera", "paper", "--white-from", table, "--json"});
    QCOMPARE(r.exitCode, 0);
    o = r.json();
    const QJsonObject wb = o.value("white_balance").toObject();
    QVERIFY(wb.value("from_reference").toBool());
    QVERIFY(wb.value("drift_delta_e").toDouble() > 5);
    int same = 0;
    for (const QJsonValue& t : truth) {
        const QJsonArray tc = t.toObject().value("centroid_px").toArray();
        for (const QJsonValue& d : o.value("detections").toArray()) {
            const QJsonArray dc = d.toObject().value("centroid_px").toArray();
            if (std::hypot(dc[0].toDouble() - tc[0].toDouble(),
                           dc[1].toDouble() - tc[1].toDouble()) > 5)
                continue;
            const QJsonObject c = d.toObject().value("colour").toObject();
            for (const char* key : {"lab", "hue_deg", "chroma", "share", "stage", "cci", "samples"})
                QVERIFY2(c.contains(key), key);
            same += c.value("stage") == t.toObject().value("colour").toObject().value("stage");
        }
    }
    QVERIFY2(same >= 5, qPrintable(QString::number(same))); // all 6 when measured
    r = cli({"detect", lamp, "--camera", "paper", "--white-from", table});
    QVERIFY2(r.out.contains("the light has changed"), r.out.constData());
    QCOMPARE(cli({"detect", lamp, "--white-from", dir.filePath("none.png")}).exitCode, 1);
}

void TestCli::detectBalancesFromAGreyCard() {
    // A grey card in the scene's corner under a 3000 K lamp, the table's colour calibrated in
    // daylight (for the detection): render-scene tells where the card shows, detect balances the
    // skin's colour from it, leaves it out of the fruit and tells each fruit's stage.
    QTemporaryDir dir;
    const QString lamp = dir.filePath("lamp.png"), table = dir.filePath("table.png");
    QCOMPARE(cli({"render-scene", "--seed", "7", "--fruits", "0", "--out", table}).exitCode, 0);
    Run r = cli({"render-scene", "--seed", "7", "--fruits", "6", "--vary-ripeness",
                 "--light-kelvin", "3000", "--grey-card", "--out", lamp, "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonArray px = r.json().value("grey_card_px").toArray();
    QCOMPARE(px.size(), 4);
    const QJsonArray truth = r.json().value("fruits").toArray();
    const QString rect = QStringLiteral("%1,%2,%3,%4")
                             .arg(px[0].toInt())
                             .arg(px[1].toInt())
                             .arg(px[2].toInt())
                             .arg(px[3].toInt());
    r = cli({"detect", lamp, "--camera", "paper", "--white-from", table, "--grey-card", rect,
             "--json"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    const QJsonObject wb = o.value("white_balance").toObject();
    QCOMPARE(wb.value("source").toString(), QStringLiteral("grey_card"));
    const QJsonObject card = wb.value("grey_card").toObject();
    QVERIFY(card.value("usable").toBool());
    // Seen under the lamp the card is orange (b* well above 0); balanced it is grey.
    QVERIFY(card.value("lab").toArray()[2].toDouble() > 15);
    int same = 0;
    for (const QJsonValue& d : o.value("detections").toArray()) {
        const QJsonArray c = d.toObject().value("centroid_px").toArray();
        QVERIFY(!(c[0].toDouble() >= px[0].toInt() &&
                  c[0].toDouble() < px[0].toInt() + px[2].toInt() &&
                  c[1].toDouble() >= px[1].toInt() &&
                  c[1].toDouble() < px[1].toInt() + px[3].toInt())); // not the card
        for (const QJsonValue& t : truth) {
            const QJsonArray tc = t.toObject().value("centroid_px").toArray();
            if (std::hypot(c[0].toDouble() - tc[0].toDouble(), c[1].toDouble() - tc[1].toDouble()) <
                5)
                same += d.toObject().value("colour").toObject().value("stage") ==
                        t.toObject().value("colour").toObject().value("stage");
        }
    }
    QVERIFY2(same >= 5, qPrintable(QString::number(same))); // of 6; one may lie near a bound
    r = cli({"detect", lamp, "--camera", "paper", "--grey-card", rect});
    QVERIFY2(r.out.contains("white balance: from the grey card"), r.out.constData());
    // Not x,y,w,h: bad usage. Outside the picture: a failure that says so.
    QCOMPARE(cli({"detect", lamp, "--grey-card", "10,10,50"}).exitCode, 2);
    QCOMPARE(cli({"detect", lamp, "--grey-card", "10,10,2,50"}).exitCode, 2);
    r = cli({"detect", lamp, "--grey-card", "980,700,60,60", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("leaves the 1000 x 750")));
    // A card covered (here: the rectangle set over a fruit) is not used: the table balances.
    const QJsonArray firstFruit = truth[0].toObject().value("bbox_px").toArray();
    r = cli({"detect", lamp, "--camera", "paper", "--grey-card",
             QStringLiteral("%1,%2,%3,%4")
                 .arg(firstFruit[0].toInt() - 10)
                 .arg(firstFruit[1].toInt() - 10)
                 .arg(firstFruit[2].toInt() + 20)
                 .arg(firstFruit[3].toInt() + 20),
             "--json"});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.json().value("white_balance").toObject().value("source").toString(),
             QStringLiteral("table")); // the table taken for grey: no calibration given
    QVERIFY(r.json()
                .value("white_balance")
                .toObject()
                .value("grey_card")
                .toObject()
                .value("reason")
                .toString()
                .contains(QLatin1String("not clear")));
}

void TestCli::runSimCountsTheFruitByColour() {
    // Tomatoes of every stage sorted by stage: each measured fruit under the stage it was
    // measured at, sorted or not, with how many of those were at that stage in truth.
    const QString resources = QStringLiteral(SORTER_RESOURCES);
    Run r = cli({"run-sim", "--fruits", "30", "--seed", "2", "--grade-table",
                 resources + "/grades/tomato-stages.yaml", "--json"});
    QCOMPARE(r.exitCode, 0);
    QJsonObject o = r.json();
    const QJsonObject stages = o.value("per_stage").toObject();
    QCOMPARE(stages.keys(),
             (QStringList{"breakers", "green", "light_red", "pink", "red", "turning"}));
    int fruit = 0, sorted = 0, used = 0, right = 0;
    for (const QJsonValue& v : stages) {
        const QJsonObject s = v.toObject();
        fruit += s.value("fruit").toInt();
        sorted += s.value("sorted").toInt();
        QVERIFY(s.value("sorted").toInt() <= s.value("fruit").toInt());
        used += s.value("fruit").toInt() > 0;
        if (s.value("fruit").toInt() > 0)
            right += s.value("stage_right").toDouble() >= 0.5;
        else
            QVERIFY(s.value("stage_right").isNull()); // none at it: no rate
    }
    QCOMPARE(fruit, o.value("colour_measured").toInt());
    QCOMPARE(fruit, 30); // every fruit measured: all are clear, lit tomatoes
    QVERIFY(sorted <= o.value("fruits").toInt());
    QVERIFY2(used >= 4, r.out.constData()); // the simulation drew the stages evenly
    QVERIFY2(right >= used - 1, r.out.constData());
    QVERIFY(o.value("rates").toObject().value("sorting").toDouble() >= 0.8);
    // Oranges have no USDA stage: their colour index instead.
    r = cli({"run-sim", "--fruits", "20", "--seed", "3", "--fruit", "orange", "--grade-table",
             resources + "/grades/orange-cci.yaml", "--json"});
    QCOMPARE(r.exitCode, 0);
    o = r.json();
    QVERIFY(o.value("per_stage").toObject().isEmpty());
    const QJsonObject cci = o.value("cci").toObject();
    QCOMPARE(cci.value("fruit").toInt(), 20);
    // The simulation's oranges run from green (CCI about -10) to deep orange (about +10).
    QVERIFY2(std::abs(cci.value("mean").toDouble()) < 10 && cci.value("sd").toDouble() > 1,
             r.out.constData());
    r = cli({"run-sim", "--fruits", "20", "--seed", "3", "--fruit", "orange", "--grade-table",
             resources + "/grades/orange-cci.yaml"});
    QVERIFY2(r.out.contains("colour index as measured: mean"), r.out.constData());
}

// The fields of one CSV line as RFC 4180 writes them (quotes doubled inside quoted fields).
static QStringList csvFields(const QString& line) {
    QStringList out;
    QString field;
    bool quoted = false;
    for (qsizetype i = 0; i < line.size(); ++i) {
        const QChar c = line[i];
        if (quoted) {
            if (c == QLatin1Char('"') && i + 1 < line.size() && line[i + 1] == QLatin1Char('"')) {
                field += c;
                ++i;
            } else if (c == QLatin1Char('"')) {
                quoted = false;
            } else {
                field += c;
            }
        } else if (c == QLatin1Char('"')) {
            quoted = true;
        } else if (c == QLatin1Char(',')) {
            out << field;
            field.clear();
        } else {
            field += c;
        }
    }
    out << field;
    return out;
}

void TestCli::runSimRecordsAgreeWithItsCounts() {
    // A run with records on (60 fruit: the 180 of the run take 25 s of CI for the same
    // checks): the report of its lot agrees with run-sim's own counts, the report page says the
    // same, and the CSV export has a row per fruit that adds up to the same.
    QTemporaryDir dir;
    const QString db = dir.filePath("r.db"), csv = dir.filePath("lot.csv");
    const Run sim =
        cli({"run-sim", "--fruits", "60", "--seed", "20200203", "--records", db, "--json"}, 120000);
    QVERIFY2(sim.exitCode == 0, sim.err.constData());
    const QJsonObject o = sim.json();
    int tests = 0, grasped = 0, rightBin = 0;
    const QJsonObject perClass = o.value("per_class").toObject();
    for (auto it = perClass.begin(); it != perClass.end(); ++it) {
        tests += it.value()[QStringLiteral("tests")].toInt();
        grasped += it.value()[QStringLiteral("grasped")].toInt();
        rightBin += it.value()[QStringLiteral("sorted")].toInt();
    }
    QCOMPARE(o.value("records").toObject().value("written").toInt(), tests);
    const QString lot = QString::number(o.value("records").toObject().value("lot").toInteger());
    const Run rep = cli({"records", "report", lot, "--db", db, "--json"});
    QVERIFY2(rep.exitCode == 0, rep.out.constData());
    const QJsonObject r = rep.json();
    QCOMPARE(r.value("fruit").toInt(), tests);
    QCOMPARE(r.value("per_outcome").toObject().value("sorted").toInt(), grasped);
    int inBins = 0;
    const QJsonObject perBin = r.value("per_bin").toObject();
    for (auto it = perBin.begin(); it != perBin.end(); ++it)
        inBins += it.value().toInt();
    QCOMPARE(inBins, grasped);
    const QString page = dir.filePath("lot.html");
    const Run html = cli({"records", "report", lot, "--db", db, "--html", page, "--json"});
    QVERIFY2(html.exitCode == 0, html.out.constData());
    QCOMPARE(html.json().value("html").toString(), page);
    QFile pf(page);
    QVERIFY(pf.open(QIODevice::ReadOnly));
    const QString shown = QString::fromUtf8(pf.readAll());
    QVERIFY2(shown.contains(QStringLiteral("<tr><td>Fruit</td><td>%1 (%2 sorted)</td></tr>")
                                .arg(tests)
                                .arg(grasped)),
             qPrintable(shown.left(2000)));
    QCOMPARE(
        cli({"records", "report", lot, "--db", db, "--html", dir.filePath("lot.txt")}).exitCode, 2);
    // Fruit a minute over the simulated cycle times. A record keeps its last attempt's cycle
    // time and run-sim counts every attempt, so with R retries among N tests the records' figure
    // is higher by up to R / N (one retry's worth each), and never lower (0.1 % for run-sim's
    // rounding to two decimals).
    const double fpm = o.value("fruit_per_minute").toDouble();
    const double retries = o.value("attempts").toDouble() - tests;
    const double recorded = r.value("fruit_per_minute").toDouble();
    QVERIFY2(recorded >= fpm * (1 - 1e-3) && recorded <= fpm * (1 + retries / tests + 1e-3),
             qPrintable(
                 QStringLiteral("%1 against %2, %3 retries").arg(recorded).arg(fpm).arg(retries)));
    // The CSV: a header and a row per fruit; sorted into the bin it belonged in as run-sim counts.
    const Run exp = cli({"records", "export", lot, "--csv", csv, "--db", db, "--json"});
    QVERIFY2(exp.exitCode == 0, exp.out.constData());
    QCOMPARE(exp.json().value("rows").toInt(), tests);
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QStringList lines =
        QString::fromUtf8(f.readAll()).split(QStringLiteral("\r\n"), Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), tests + 1);
    const QStringList header = csvFields(lines[0]);
    const int outcome = int(header.indexOf(QStringLiteral("outcome")));
    const int bin = int(header.indexOf(QStringLiteral("bin")));
    const int trueBin = int(header.indexOf(QStringLiteral("true_bin")));
    QVERIFY(outcome >= 0 && bin >= 0 && trueBin >= 0);
    int csvSorted = 0, csvRight = 0;
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QStringList fields = csvFields(lines[i]);
        QCOMPARE(fields.size(), header.size());
        if (fields[outcome] == QLatin1String("sorted")) {
            ++csvSorted;
            csvRight += fields[bin] == fields[trueBin];
        }
    }
    QCOMPARE(csvSorted, grasped);
    QCOMPARE(csvRight, rightBin);
    qInfo("%d fruit: %d sorted, %d into the bin they belonged in; report and CSV agree", tests,
          grasped, rightBin);
    // The lots listed; bad usage and a missing file.
    QVERIFY(cli({"records", "lots", "--db", db, "--json"}).json().value("lots").toArray().size() >=
            1);
    QCOMPARE(cli({"records", "report", "--db", db}).exitCode, 2);
    QCOMPARE(cli({"records", "export", lot, "--db", db}).exitCode, 2);
    QCOMPARE(cli({"records", "report", "999", "--db", db}).exitCode, 1);
    QCOMPARE(cli({"records", "lots", "--db", dir.filePath("none.db")}).exitCode, 1);
}

// A count and a check of a records file, through a connection of the test's own (the writer may
// still be running: WAL lets a reader in).
// The records in a file, and what SQLite's integrity check says of it.
static std::pair<int, QString> countAndCheck(const QString& path) {
    const QVariant n =
        sorter::testing::sqliteScalar(path, QStringLiteral("SELECT COUNT(*) FROM records"));
    return {
        n.isValid() ? n.toInt() : -1,
        sorter::testing::sqliteScalar(path, QStringLiteral("PRAGMA integrity_check")).toString()};
}

void TestCli::recordsSurviveASortKilledMidRun() {
    // A sort killed with SIGKILL (as a power cut would stop it) after some fruit: the file is
    // whole, and holds every record that a reader had seen committed before the kill (more may
    // have been committed between the look and the kill; none is lost).
    QTemporaryDir dir;
    const QString db = dir.filePath("killed.db");
    QProcess p;
    p.start(QStringLiteral(SORTER_CLI),
            {"run-sim", "--fruits", "400", "--seed", "5", "--records", db, "--json"});
    QVERIFY(p.waitForStarted());
    int seen = 0;
    QElapsedTimer t;
    t.start();
    while (seen < 15 && t.elapsed() < scaledMs(120000) && p.state() == QProcess::Running) {
        QTest::qWait(20);
        if (QFileInfo::exists(db))
            seen = std::max(seen, countAndCheck(db).first);
    }
    QVERIFY2(p.state() == QProcess::Running, "run-sim ended before it could be killed");
    QVERIFY2(seen >= 15, qPrintable(QString::number(seen)));
    const int before = countAndCheck(db).first;
    p.kill(); // SIGKILL: no handler, no flush
    QVERIFY(p.waitForFinished(scaledMs(10000)));
    QCOMPARE(p.exitStatus(), QProcess::CrashExit);
    const auto [after, check] = countAndCheck(db);
    qInfo("killed after %d records seen; %d in the file, integrity: %s", before, after,
          qPrintable(check));
    QCOMPARE(check, QStringLiteral("ok"));
    QVERIFY(after >= before);
    // And the file still opens for the report, its lot unclosed.
    const Run rep = cli({"records", "report", "run-sim seed 5", "--db", db, "--json"});
    QVERIFY2(rep.exitCode == 0, rep.out.constData());
    QCOMPARE(rep.json().value("fruit").toInt(), after);
}

// A count in a records file, read while another process writes it (WAL: readers do not block).
static int countIn(const QString& path, const QString& table) {
    const QVariant n =
        sorter::testing::sqliteScalar(path, QStringLiteral("SELECT COUNT(*) FROM %1").arg(table));
    return n.isValid() ? n.toInt() : -1;
}

void TestCli::twoCellsFeedALineServerThatGoesAwayMidRun() {
    // A line of two cells on a real PostgreSQL server of the test's own. Cell A sorts; the server
    // stops while it does and comes back: the records made meanwhile wait in A's outbox and are
    // sent when it is back. Cell B sorts after. On the server each cell's records are there
    // once each, in order, and the line report adds them up.
    sorter::testing::PgServer pg;
    QVERIFY2(pg.ok(), qPrintable(pg.why()));
    QTemporaryDir dir;
    const QString a = dir.filePath("a.db"), b = dir.filePath("b.db");
    QProcess cellA;
    cellA.start(QStringLiteral(SORTER_CLI),
                {"run-sim", "--fruits", "60", "--seed", "3", "--records", a, "--server", pg.url(),
                 "--cell-name", "cell A", "--json"});
    QVERIFY(cellA.waitForStarted());
    auto waitRecords = [&](int n) {
        QElapsedTimer t;
        t.start();
        while (t.elapsed() < scaledMs(60000) && cellA.state() == QProcess::Running) {
            if (QFileInfo::exists(a) && countIn(a, QStringLiteral("records")) >= n)
                return true;
            QTest::qWait(20);
        }
        return false;
    };
    QVERIFY2(waitRecords(6), "cell A ended before 6 records");
    QVERIFY(pg.stop());
    const int atStop = countIn(a, QStringLiteral("records"));
    QVERIFY2(waitRecords(atStop + 6), "cell A ended before 6 records more");
    const int waiting = countIn(a, QStringLiteral("outbox"));
    QVERIFY2(waiting >= 5, qPrintable(QStringLiteral("%1 in the outbox").arg(waiting)));
    QVERIFY(pg.start());
    QVERIFY(cellA.waitForFinished(scaledMs(120000)));
    QCOMPARE(cellA.exitCode(), 0);
    const QJsonObject ja = QJsonDocument::fromJson(cellA.readAllStandardOutput()).object();
    const int nA = ja.value("records").toObject().value("written").toInt();
    QVERIFY(nA >= 55);
    // Whatever had not gone at the end (the server back after A's last record) goes now.
    const Run sync = cli({"records", "sync", "--db", a, "--server", pg.url(), "--json"});
    QVERIFY2(sync.exitCode == 0, sync.out.constData());
    QCOMPARE(sync.json().value("waiting").toInt(), 0);
    QCOMPARE(countIn(a, QStringLiteral("outbox")), 0);
    const Run cellB = cli({"run-sim", "--fruits", "15", "--seed", "4", "--records", b, "--server",
                           pg.url(), "--cell-name", "cell B", "--json"},
                          120000);
    QVERIFY2(cellB.exitCode == 0, cellB.err.constData());
    const QJsonObject rb = cellB.json().value("records").toObject();
    const int nB = rb.value("written").toInt();
    QCOMPARE(rb.value("server").toObject().value("waiting").toInt(), 0);
    QCOMPARE(rb.value("server").toObject().value("sent").toInt(), nB);

    // On the server: each cell's sequences 1..n, each once, in the order stored.
    LineServer server(LineServerSpec::parse(pg.url()).value());
    QVERIFY(server.connect().ok());
    for (const auto& [cell, n] :
         {std::pair{QStringLiteral("cell A"), nA}, std::pair{QStringLiteral("cell B"), nB}}) {
        const auto seqs = server.sequences(cell);
        QVERIFY(seqs.ok());
        QCOMPARE(int(seqs->size()), n);
        for (int i = 0; i < n; ++i)
            QCOMPARE(seqs.value()[std::size_t(i)], qint64(i + 1));
    }
    const Run line = cli({"records", "line-report", "--server", pg.url(), "--json"});
    QVERIFY2(line.exitCode == 0, line.out.constData());
    const QJsonObject lr = line.json();
    const QJsonArray cells = lr.value("cells").toArray();
    QCOMPARE(cells.size(), 2);
    QCOMPARE(cells[0].toObject().value("cell").toString(), QStringLiteral("cell A"));
    QCOMPARE(cells[0].toObject().value("fruit").toInt(), nA);
    QCOMPARE(cells[1].toObject().value("fruit").toInt(), nB);
    QCOMPARE(lr.value("total").toObject().value("fruit").toInt(), nA + nB);
    // One lot by name across the line: B's run.
    const Run lot =
        cli({"records", "line-report", "--server", pg.url(), "--lot", "run-sim seed 4", "--json"});
    QCOMPARE(lot.json().value("total").toObject().value("fruit").toInt(), nB);
    // A wrong password: exit 1, saying the server refused the cell and what to check.
    const Run wrong = cli({"records", "line-report", "--server", pg.url("not-it"), "--json"});
    QCOMPARE(wrong.exitCode, 1);
    const QString refusal = wrong.json().value("error").toString();
    QVERIFY2(refusal.contains(QLatin1String("refused this cell")) &&
                 refusal.contains(QLatin1String("password")) && !refusal.contains("not-it"),
             qPrintable(refusal));
    // A server that is not there: exit 1, naming it.
    QVERIFY(pg.stop());
    const Run away = cli({"records", "line-report", "--server", pg.url(), "--json"});
    QCOMPARE(away.exitCode, 1);
    QVERIFY(away.json().value("error").toString().contains(QLatin1String("cannot be reached")));
    QVERIFY(pg.start()); // for the destructor's stop
}

void TestCli::calibrateSamplePhotosAndWriteTheFile() {
    QTemporaryDir dir;
    const QString out = dir.filePath("calib.yaml");
    QStringList args{"calibrate", "--board", "9x6", "--square", "25", "--out", out, "--json"};
    const QString data = QStringLiteral("/usr/share/doc/opencv-doc/examples/data/");
    for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14})
        args << data + QStringLiteral("left%1.jpg").arg(i, 2, 10, QLatin1Char('0'));
    const Run r = cli(args);
    QCOMPARE(r.exitCode, 0);
    const QJsonObject o = r.json();
    for (const char* key : {"image_size", "views_found", "views_used", "fx", "fy", "cx", "cy",
                            "dist", "rms_px", "per_view_rms_px", "std", "rejected", "elapsed_ms"})
        QVERIFY2(o.contains(key), key);
    QCOMPARE(o.value("dist").toArray().size(), 5);
    QVERIFY(o.value("rms_px").toDouble() < 0.3);
    QCOMPARE(o.value("per_view_rms_px").toArray().size(), o.value("views_used").toInt());
    QVERIFY(o.value("std").toObject().contains("fx"));
    QVERIFY(QFile::exists(out));
    // The projection uncertainty: finite, the worst above the RMS, the worst at the image's edge
    // (these thirteen views leave the corners to extrapolation); no mm without a table pose.
    const QJsonObject u = o.value("uncertainty_px").toObject();
    QVERIFY(u.value("rms").toDouble() > 0);
    QVERIFY(u.value("max").toDouble() > u.value("rms").toDouble());
    const QJsonArray worst = u.value("worst_pixel").toArray();
    QCOMPARE(worst.size(), 2);
    QVERIFY(worst[0].toDouble() == 0 || worst[0].toDouble() == 639 || worst[1].toDouble() == 0 ||
            worst[1].toDouble() == 479);
    QVERIFY(!o.contains("uncertainty_mm"));
    // With the board lying in left01.jpg as the table: the pose in the file, the map drawn, the
    // uncertainty in mm; table-pose on the written file reports the same figures.
    const QString withTable = dir.filePath("calib-table.yaml"), map = dir.filePath("u.png");
    args[6] = withTable;
    args << "--table-image" << data + "left01.jpg"
         << "--uncertainty-map" << map;
    const Run t = cli(args);
    QCOMPARE(t.exitCode, 0);
    const QJsonObject mm = t.json().value("uncertainty_mm").toObject();
    QVERIFY(mm.value("rms").toDouble() > 0 &&
            mm.value("max").toDouble() > mm.value("rms").toDouble());
    QVERIFY(t.json().value("table_pose").toObject().contains("camera_height_mm"));
    QFile png(map);
    QVERIFY(png.open(QIODevice::ReadOnly));
    QVERIFY(png.read(8) == QByteArray("\x89PNG\r\n\x1a\n", 8));
    const Run p = cli({"table-pose", "--calib", withTable, "--board", "9x6", "--square", "25",
                       data + "left01.jpg", "--json"});
    QCOMPARE(p.exitCode, 0);
    QCOMPARE(p.json().value("uncertainty_mm").toObject().value("rms").toDouble(),
             mm.value("rms").toDouble());
    QFile file(withTable);
    QVERIFY(file.open(QIODevice::ReadOnly));
    QVERIFY(file.readAll().contains("intrinsics_covariance"));
    // --origin without --table-image is a usage error.
    QCOMPARE(cli({"calibrate", "--board", "9x6", "--square", "25", "--origin", "1,2",
                  data + "left01.jpg"})
                 .exitCode,
             2);
}

void TestCli::calibrateRefusesBadInputAndWritesNothing() {
    QTemporaryDir dir;
    const QString out = dir.filePath("calib.yaml");
    const QString scene = dir.filePath("scene.png");
    QCOMPARE(cli({"render-scene", "--seed", "2", "--out", scene}).exitCode, 0);
    QFile txt(dir.filePath("notes.png"));
    QVERIFY(txt.open(QIODevice::WriteOnly));
    txt.write("not an image");
    txt.close();
    // No board anywhere: exit 1, each file named with its reason, nothing written.
    Run r = cli({"calibrate", "--board", "9x6", "--square", "25", "--out", out, "--json", scene,
                 txt.fileName()});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("no 9 x 6 board")));
    QCOMPARE(r.json().value("rejected").toArray().size(), 2);
    QVERIFY(!QFile::exists(out));
    // Fewer than three usable views.
    const QString data = QStringLiteral("/usr/share/doc/opencv-doc/examples/data/");
    r = cli({"calibrate", "--board", "9x6", "--square", "25", "--out", out, "--json",
             data + "left01.jpg", data + "left02.jpg"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.json().value("error").toString().contains(QLatin1String("at least 3")));
    QVERIFY(!QFile::exists(out));
    // Images of mixed sizes.
    r = cli({"calibrate", "--board", "9x6", "--square", "25", "--out", out, "--json",
             data + "left01.jpg", scene});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(
        r.json().value("error").toString().contains(QLatin1String("one camera mode at a time")));
    QVERIFY(!QFile::exists(out));
    // A wrong board size finds nothing; bad usage exits 2.
    r = cli({"calibrate", "--board", "7x5", "--square", "25", "--json", data + "left01.jpg",
             data + "left02.jpg", data + "left03.jpg"});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(cli({"calibrate", "--board", "6x6", "--square", "25", data + "left01.jpg"}).exitCode,
             2);
    QCOMPARE(cli({"calibrate", "--board", "9x6", data + "left01.jpg"}).exitCode, 2);
    QCOMPARE(
        cli({"calibrate", "--board", "9x6", "--square", "25", "--model", "k9", data + "left01.jpg"})
            .exitCode,
        2);
}

void TestCli::boardsCalibrationTablePoseAndLocate() {
    // The whole chain an engineer runs: render views, calibrate, lay a board on the table, take
    // its pose, locate with the result.
    QTemporaryDir dir;
    QCOMPARE(cli({"render-board", "--board", "9x6", "--square", "25", "--views", "15", "--seed",
                  "4", "--out", dir.filePath("b.png")})
                 .exitCode,
             0);
    QStringList images = QDir(dir.path()).entryList({"b_*.png"}, QDir::Files, QDir::Name);
    QCOMPARE(images.size(), 15);
    QStringList args{
        "calibrate", "--board", "9x6", "--square", "25", "--out", dir.filePath("c.yaml"), "--json"};
    for (const QString& f : images)
        args << dir.filePath(f);
    const Run cal = cli(args);
    QCOMPARE(cal.exitCode, 0);
    QVERIFY(cal.json().value("rms_px").toDouble() < 0.15);
    QCOMPARE(cli({"render-board", "--calib", dir.filePath("c.yaml"), "--board", "9x6", "--square",
                  "25", "--on-table", "-100,-60", "--out", dir.filePath("table.png")})
                 .exitCode,
             0);
    const Run pose = cli({"table-pose", "--calib", dir.filePath("c.yaml"), "--board", "9x6",
                          "--square", "25", "--origin", "-100,-60", "--out",
                          dir.filePath("posed.yaml"), dir.filePath("table.png"), "--json"});
    QCOMPARE(pose.exitCode, 0);
    const QJsonObject p = pose.json();
    for (const char* key :
         {"R_cam_table", "t_cam_table_mm", "camera_height_mm", "tilt_deg", "rms_px"})
        QVERIFY2(p.contains(key), key);
    QVERIFY(std::abs(p.value("camera_height_mm").toDouble() - 712) < 1.5);
    QVERIFY(p.value("tilt_deg").toDouble() < 0.5);
    // The principal point now locates through the measured pose: near the table origin.
    const Run loc =
        cli({"locate", "494.651", "370.995", "--calib", dir.filePath("posed.yaml"), "--json"});
    QCOMPARE(loc.exitCode, 0);
    QVERIFY2(vec3(loc.json().value("table_mm")).head<2>().norm() < 3.0, loc.out.constData());
    // A calibration with a pose and --camera-height contradict each other.
    QCOMPARE(
        cli({"locate", "1", "2", "--calib", dir.filePath("posed.yaml"), "--camera-height", "500"})
            .exitCode,
        2);
    // A broken calibration file is a reported failure.
    QFile bad(dir.filePath("bad.yaml"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("%YAML:1.0\nimage_width: 10\n");
    bad.close();
    QCOMPARE(cli({"locate", "1", "2", "--calib", bad.fileName()}).exitCode, 1);
}

void TestCli::armCalibrateInSimulationReachesHeldOutTargets() {
    // The simulated cell: servos off by up to 3 deg, the base misplaced by up to 10 mm and 3 deg
    // (the defaults); the claw's error at 50 held-out table targets by the simulation's truth.
    double worstCamera = 0, worstCameraMax = 0, worstTouch = 0, leastBefore = 1e9;
    for (int seed = 1; seed <= 10; ++seed) {
        const Run cam =
            cli({QStringLiteral("arm-calibrate"), QStringLiteral("--port"), QStringLiteral("sim"),
                 QStringLiteral("--seed"), QString::number(seed), QStringLiteral("--json")});
        QVERIFY2(cam.exitCode == 0, cam.out.constData());
        const QJsonObject j = cam.json();
        for (const char* key : {"base_on_table", "joint_offsets_deg", "std", "rms_px",
                                "holdout_error_mm", "poses_used", "verdict", "out"})
            QVERIFY2(j.contains(QLatin1String(key)), key);
        QCOMPARE(j[QStringLiteral("joint_offsets_deg")].toArray().size(), 4);
        QVERIFY(j[QStringLiteral("poses_used")].toInt() <= 20);
        QVERIFY(j[QStringLiteral("holdout_error_mm")].toObject().contains(QStringLiteral("max")));
        const QJsonObject sim = j[QStringLiteral("simulation")].toObject();
        const QJsonObject before = sim[QStringLiteral("claw_error_before_mm")].toObject();
        const QJsonObject after = sim[QStringLiteral("claw_error_after_mm")].toObject();
        QCOMPARE(after[QStringLiteral("targets")].toInt(), 50);
        const double rms = after[QStringLiteral("rms")].toDouble();
        const double max = after[QStringLiteral("max")].toDouble();
        QVERIFY2(rms <= 1.0 && max <= 2.5, cam.out.constData());
        worstCamera = std::max(worstCamera, rms);
        worstCameraMax = std::max(worstCameraMax, max);
        leastBefore = std::min(leastBefore, before[QStringLiteral("rms")].toDouble());

        const Run touch =
            cli({QStringLiteral("arm-calibrate"), QStringLiteral("--port"), QStringLiteral("sim"),
                 QStringLiteral("--method"), QStringLiteral("touch"), QStringLiteral("--seed"),
                 QString::number(seed), QStringLiteral("--json")});
        QVERIFY2(touch.exitCode == 0, touch.out.constData());
        const QJsonObject t = touch.json();
        QVERIFY(t.contains(QStringLiteral("rms_mm")));
        QCOMPARE(t[QStringLiteral("poses_used")].toInt(), 8);
        const double trms = t[QStringLiteral("simulation")]
                                .toObject()[QStringLiteral("claw_error_after_mm")]
                                .toObject()[QStringLiteral("rms")]
                                .toDouble();
        QVERIFY2(trms <= 2.0, touch.out.constData());
        worstTouch = std::max(worstTouch, trms);
    }
    qInfo("10 seeds: before >= %.2f mm RMS; camera after <= %.3f mm RMS, %.3f mm max; touch-off "
          "after <= %.3f mm RMS",
          leastBefore, worstCamera, worstCameraMax, worstTouch);
    QVERIFY(leastBefore > 5); // the seeded errors do matter before
}

void TestCli::armCalibrateRefusesBadUsageAndWritesAFile() {
    QCOMPARE(cli({QStringLiteral("arm-calibrate"), QStringLiteral("--json")}).exitCode, 2);
    QCOMPARE(cli({QStringLiteral("arm-calibrate"), QStringLiteral("--port"), QStringLiteral("sim"),
                  QStringLiteral("--poses"), QStringLiteral("4")})
                 .exitCode,
             2);
    QCOMPARE(
        cli({QStringLiteral("arm-calibrate"), QStringLiteral("--port"),
             QStringLiteral("/dev/ttyUSB9"), QStringLiteral("--method"), QStringLiteral("touch")})
            .exitCode,
        2);
    QTemporaryDir dir;
    // Nine points bunched within 8 mm of one mark: refused with the reason, nothing written.
    const QString line = dir.filePath(QStringLiteral("line.yaml"));
    {
        QFile f(line);
        QVERIFY(f.open(QIODevice::WriteOnly));
        QByteArray text = "%YAML:1.0\npoints:\n";
        for (int k = 0; k < 9; ++k)
            text += QByteArray("  - { table_mm: [") + QByteArray::number(-4 + k) + ", " +
                    QByteArray::number(-90 - (k % 3) * 2) + ", 0] }\n";
        f.write(text);
    }
    const QString out = dir.filePath(QStringLiteral("cell.yaml"));
    const Run refused =
        cli({QStringLiteral("arm-calibrate"), QStringLiteral("--port"), QStringLiteral("sim"),
             QStringLiteral("--method"), QStringLiteral("touch"), QStringLiteral("--points"), line,
             QStringLiteral("--out"), out, QStringLiteral("--json")});
    QCOMPARE(refused.exitCode, 1);
    QVERIFY2(refused.json()[QStringLiteral("error")].toString().contains(
                 QLatin1String("do not determine")),
             refused.out.constData());
    QVERIFY(!QFile::exists(out));
    // The camera-based result written: the file loads, with its record and the moved zeros.
    const Run ok = cli({QStringLiteral("arm-calibrate"), QStringLiteral("--port"),
                        QStringLiteral("sim"), QStringLiteral("--seed"), QStringLiteral("4"),
                        QStringLiteral("--out"), out, QStringLiteral("--json")});
    QCOMPARE(ok.exitCode, 0);
    QCOMPARE(ok.json()[QStringLiteral("out")].toString(), out);
    const Result<CellFile> cell = loadCellFile(out.toStdString(), ArmModel::paper());
    QVERIFY2(cell, cell.error().c_str());
    QVERIFY(cell->armCalibration);
    QCOMPARE(QString::fromStdString(cell->armCalibration->method), QStringLiteral("camera"));
    const QJsonArray zeros = ok.json()[QStringLiteral("pulse_at_zero_us")].toArray();
    for (int i = 0; i < kServoCount; ++i)
        QVERIFY(std::abs(cell->map.servos[std::size_t(i)].pulseAtZeroUs - zeros[i].toDouble()) <
                1e-3);
    const QJsonObject base = ok.json()[QStringLiteral("base_on_table")].toObject();
    QVERIFY(std::abs(cell->baseYawDeg - base[QStringLiteral("yaw_deg")].toDouble()) < 1e-3);
}

void TestCli::longCommandsShowProgressOnATerminalOnly() {
    // On a terminal (util-linux `script` gives the command a pseudo-terminal) the long commands
    // draw "what: done/total unit (p %)" on stderr; in a pipe, or with --quiet, nothing.
    auto onTerminal = [](const QString& command) {
        QProcess p;
        p.start(QStringLiteral("script"),
                {QStringLiteral("-qec"), command, QStringLiteral("/dev/null")});
        if (!p.waitForFinished(scaledMs(120000)))
            qFatal("script did not finish");
        return std::pair{p.exitCode(), p.readAllStandardOutput()};
    };
    const QString cliPath = QStringLiteral(SORTER_CLI);
    const auto [code, shown] =
        onTerminal(cliPath + QStringLiteral(" eval-vision --scenes 3 --seed 1 --size 640x480"));
    QCOMPARE(code, 0);
    QVERIFY2(shown.contains("eval-vision: 3/3 scenes (100 %)"), shown.constData());
    QVERIFY2(shown.contains("eval-vision: 3 scenes at 640 x 480"), shown.constData()); // the report
    const auto [quietCode, quiet] = onTerminal(
        cliPath + QStringLiteral(" eval-vision --scenes 3 --seed 1 --size 640x480 --quiet"));
    QCOMPARE(quietCode, 0);
    QVERIFY2(!quiet.contains("scenes ("), quiet.constData());
    const auto [simCode, sim] =
        onTerminal(cliPath + QStringLiteral(" run-sim --fruits 6 --seed 2 --json"));
    QCOMPARE(simCode, 0);
    QVERIFY2(sim.contains("run-sim: 6/6 fruit (100 %)"), sim.constData());
    // calibrate counts its images as its worker pool reads them.
    QString calibrate = cliPath + QStringLiteral(" calibrate --board 9x6 --square 25");
    for (int i : {1, 2, 3, 4, 5, 6})
        calibrate += QStringLiteral(" /usr/share/doc/opencv-doc/examples/data/left%1.jpg")
                         .arg(i, 2, 10, QLatin1Char('0'));
    const auto [calCode, cal] = onTerminal(calibrate);
    QCOMPARE(calCode, 0);
    QVERIFY2(cal.contains("calibrate: 6/6 images read (100 %)"), cal.constData());
    // In a pipe: stderr stays clean, the JSON is one object.
    const Run piped = cli({"run-sim", "--fruits", "6", "--seed", "2", "--json"});
    QCOMPARE(piped.exitCode, 0);
    QVERIFY2(!piped.err.contains("fruit ("), piped.err.constData());
    QCOMPARE(piped.json().value("fruits").toInt(), 6);
}

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
