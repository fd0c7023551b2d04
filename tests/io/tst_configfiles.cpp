// Configuration files: the shipped arm model and grade tables load to the built-in defaults; saves
// round-trip and are atomic; malformed files are refused with a reason that names the problem.
#include "core/Angles.h"
#include "io/ArmModelFile.h"
#include "io/CalibrationFile.h"
#include "io/CellFile.h"
#include "io/GradeTableFile.h"
#include "io/InputFile.h"
#include "io/ProfileFile.h"

#include <sys/stat.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

using namespace sorter;

namespace {

const std::string kResources = SORTER_RESOURCES;

std::string writeTemp(const QTemporaryDir& dir, const char* name, const QByteArray& contents) {
    const QString path = dir.filePath(QString::fromLatin1(name));
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly))
        qFatal("cannot write %s", qPrintable(path));
    f.write(contents);
    return path.toStdString();
}

void compareArms(const ArmModel& a, const ArmModel& b) {
    QCOMPARE(a.name, b.name);
    QCOMPARE(a.servoCount, b.servoCount);
    for (int i = 0; i < kArmJoints; ++i) {
        QVERIFY(std::abs(a.dh[i].aMm - b.dh[i].aMm) < 1e-12);
        QVERIFY(std::abs(a.dh[i].dMm - b.dh[i].dMm) < 1e-12);
        QVERIFY(std::abs(a.dh[i].alphaRad - b.dh[i].alphaRad) < 1e-12);
        QVERIFY(std::abs(a.dh[i].thetaOffsetRad - b.dh[i].thetaOffsetRad) < 1e-12);
        QVERIFY(std::abs(a.limits[i].minRad - b.limits[i].minRad) < 1e-12);
        QVERIFY(std::abs(a.limits[i].maxRad - b.limits[i].maxRad) < 1e-12);
    }
    QVERIFY(std::abs(a.pitchSearchMinRad - b.pitchSearchMinRad) < 1e-12);
    QVERIFY(std::abs(a.pitchSearchMaxRad - b.pitchSearchMaxRad) < 1e-12);
    QVERIFY(std::abs(a.pitchSearchStepRad - b.pitchSearchStepRad) < 1e-12);
}

const QByteArray kGoodArm = R"(%YAML:1.0
---
name: test
servo_count: 5
dh:
   - { a_mm: 0., d_mm: 95., alpha_deg: 90., theta_offset_deg: 0. }
   - { a_mm: 80., d_mm: 0., alpha_deg: 0., theta_offset_deg: 0. }
   - { a_mm: 91.92, d_mm: 0., alpha_deg: 0., theta_offset_deg: 0. }
   - { a_mm: 112.36, d_mm: 0., alpha_deg: 90., theta_offset_deg: 0. }
joint_limits_deg:
   - [ -90., 90. ]
   - [ -90., 90. ]
   - [ -90., 90. ]
   - [ -90., 90. ]
pitch_search_deg: { min: -90., max: -45., step: 1. }
)";

} // namespace

class TestConfigFiles : public QObject {
    Q_OBJECT
  private slots:
    void shippedCellFileIsTheBuiltInCell();
    void cellFileRoundTripAndRefusals();
    void shippedProfilesLoadAndRoundTrip();
    void malformedProfilesAreRefused();
    void shippedArmIsThePaperArm();
    void armSaveLoadRoundTrip();
    void malformedArmFilesAreRefused_data();
    void malformedArmFilesAreRefused();
    void yamlWithoutDirectiveLoads();
    void missingFileIsRefused();
    void shippedGradeTablesLoad();
    void gradeTableSaveLoadRoundTrip();
    void gradeTableBins();
    void gradeTablesByColourRoundTripAndRefuseNonsense();
    void malformedGradeTablesAreRefused();
    void failedSaveLeavesNothingBehind();
    void everyReaderRefusesWhatIsNotARegularFile();
    void everyReaderRefusesOversizeNulAndDuplicateKeys();
    void aProfileWhoseGradeTableIsAFolderIsLeftOutWithItsReason();
    void valuesOutsideTheirPhysicalRangeAreRefusedWithTheRange();
    void whatOpenCvsParserChokesOnIsRefused_data();
    void whatOpenCvsParserChokesOnIsRefused();
};

void TestConfigFiles::shippedArmIsThePaperArm() {
    const Result<ArmModel> arm = loadArmModel(kResources + "/arm/paper.yaml");
    QVERIFY2(arm.ok(), arm.error().c_str());
    compareArms(arm.value(), ArmModel::paper());
}

void TestConfigFiles::armSaveLoadRoundTrip() {
    QTemporaryDir dir;
    ArmModel arm = ArmModel::paper();
    arm.name = "custom";
    arm.dh[2].aMm = 93.125;
    arm.dh[1].thetaOffsetRad = degToRad(12.5);
    arm.limits[3] = {degToRad(-120), degToRad(45)};
    const std::string path = dir.filePath(QStringLiteral("arm.yaml")).toStdString();
    QCOMPARE(saveArmModel(arm, path), std::string());
    const Result<ArmModel> back = loadArmModel(path);
    QVERIFY2(back.ok(), back.error().c_str());
    compareArms(back.value(), arm);
}

void TestConfigFiles::malformedArmFilesAreRefused_data() {
    QTest::addColumn<QByteArray>("contents");
    QTest::addColumn<QString>("expected"); // a fragment the message must contain
    QByteArray s = kGoodArm;
    QTest::newRow("not yaml") << QByteArray("\x01\x02 garbage: [ unclosed {") << "malformed";
    QTest::newRow("missing a_mm") << QByteArray(s).replace("a_mm: 80., ", "") << "a_mm";
    QTest::newRow("text for a number")
        << QByteArray(s).replace("d_mm: 95.", "d_mm: high") << "d_mm";
    QTest::newRow("three rows")
        << QByteArray(s).replace(
               "   - { a_mm: 112.36, d_mm: 0., alpha_deg: 90., theta_offset_deg: 0. }\n", "")
        << "'dh'";
    QTest::newRow("inverted limits")
        << QByteArray(s).replace(
               "[ -90., 90. ]\n   - [ -90., 90. ]\n   - [ -90., 90. ]\n   - [ -90., 90. ]",
               "[ 90., -90. ]\n   - [ -90., 90. ]\n   - [ -90., 90. ]\n   - [ -90., 90. ]")
        << "joint 1 limits";
    QTest::newRow("limit pair of three")
        << QByteArray(s).replace("[ -90., 90. ]\npitch", "[ -90., 90., 3. ]\npitch")
        << "joint_limits_deg 4";
    QTest::newRow("no pitch search")
        << QByteArray(s).replace("pitch_search_deg: { min: -90., max: -45., step: 1. }\n", "")
        << "pitch_search_deg";
    QTest::newRow("zero step") << QByteArray(s).replace("step: 1.", "step: 0.") << "step";
    QTest::newRow("unsupported arm") << QByteArray(s).replace("a_mm: 80., d_mm: 0., alpha_deg: 0.",
                                                              "a_mm: 80., d_mm: 0., alpha_deg: 45.")
                                     << "supported class";
    QTest::newRow("servo count text")
        << QByteArray(s).replace("servo_count: 5", "servo_count: five") << "servo_count";
    QTest::newRow("empty file") << QByteArray() << "empty";
}

void TestConfigFiles::malformedArmFilesAreRefused() {
    QFETCH(QByteArray, contents);
    QFETCH(QString, expected);
    QVERIFY(contents != kGoodArm);
    QTemporaryDir dir;
    const std::string path = writeTemp(dir, "arm.yaml", contents);
    const Result<ArmModel> arm = loadArmModel(path);
    QVERIFY(!arm.ok());
    const QString msg = QString::fromStdString(arm.error());
    QVERIFY2(msg.startsWith(QString::fromStdString(path)), qPrintable(msg)); // names the file
    QVERIFY2(msg.contains(expected), qPrintable(msg));
}

void TestConfigFiles::yamlWithoutDirectiveLoads() {
    // Engineers write YAML by hand without OpenCV's "%YAML:1.0" line.
    QTemporaryDir dir;
    const std::string path =
        writeTemp(dir, "arm.yaml", QByteArray(kGoodArm).replace("%YAML:1.0\n---\n", ""));
    const Result<ArmModel> arm = loadArmModel(path);
    QVERIFY2(arm.ok(), arm.error().c_str());
    QCOMPARE(arm->name, std::string("test"));
}

void TestConfigFiles::missingFileIsRefused() {
    const Result<ArmModel> arm = loadArmModel("/nonexistent/arm.yaml");
    QVERIFY(!arm.ok());
    QVERIFY(QString::fromStdString(arm.error()).contains(QLatin1String("cannot open")));
}

void TestConfigFiles::shippedGradeTablesLoad() {
    const Result<GradeTable> three = loadGradeTable(kResources + "/grades/three-class.yaml");
    QVERIFY2(three.ok(), three.error().c_str());
    const GradeTable def = GradeTable::threeClass();
    QCOMPARE(three->grades.size(), def.grades.size());
    for (size_t i = 0; i < def.grades.size(); ++i) {
        QCOMPARE(three->grades[i].name, def.grades[i].name);
        QCOMPARE(three->grades[i].minMm, def.grades[i].minMm);
        QCOMPARE(three->grades[i].maxMm, def.grades[i].maxMm);
        QCOMPARE(three->grades[i].color, def.grades[i].color);
        QCOMPARE(three->grades[i].bin, def.grades[i].bin);
    }
    const Result<GradeTable> codes = loadGradeTable(kResources + "/grades/tomato-size-codes.yaml");
    QVERIFY2(codes.ok(), codes.error().c_str());
    QCOMPARE(codes->grades.size(), size_t(7));
    QCOMPARE(codes->grades[codes->classify(60)].name, std::string("code 4"));
    // Seven codes into three bins, as the file says (bin 1 in the file is bin 0 here).
    std::vector<int> bins;
    for (const Grade& g : codes->grades)
        bins.push_back(g.bin);
    QCOMPARE(bins, (std::vector<int>{0, 0, 1, 1, 2, 2, 2}));
    // By colour: the six USDA stages into three bins, ripe fruit by size, oranges by CCI.
    const Result<GradeTable> stages = loadGradeTable(kResources + "/grades/tomato-stages.yaml");
    QVERIFY2(stages.ok(), stages.error().c_str());
    QCOMPARE(stages->grades.size(), size_t(6));
    for (int s = 0; s < 6; ++s)
        QCOMPARE(stages->classify(45, true, s, 0), s);
    QCOMPARE(stages->binOf(stages->classify(45, true, 4, 0)), 2);
    const Result<GradeTable> ripe = loadGradeTable(kResources + "/grades/tomato-ripe-by-size.yaml");
    QVERIFY2(ripe.ok(), ripe.error().c_str());
    QCOMPARE(ripe->grades[ripe->classify(50, true, 5, 0)].name, std::string("ripe small"));
    QCOMPARE(ripe->grades[ripe->classify(62, true, 4, 0)].name, std::string("ripe large"));
    QCOMPARE(ripe->grades[ripe->classify(62, true, 3, 0)].name, std::string("not ripe"));
    const Result<GradeTable> oranges = loadGradeTable(kResources + "/grades/orange-cci.yaml");
    QVERIFY2(oranges.ok(), oranges.error().c_str());
    QCOMPARE(oranges->grades[oranges->classify(70, true, 0, -9)].name, std::string("green"));
    QCOMPARE(oranges->grades[oranges->classify(70, true, 0, 7)].name, std::string("orange"));
}

void TestConfigFiles::gradeTablesByColourRoundTripAndRefuseNonsense() {
    QTemporaryDir dir;
    GradeTable t;
    t.name = "by colour";
    const double inf = std::numeric_limits<double>::infinity();
    t.grades = {{"ripe", 0, 60, {1, 2, 3}, 0},
                {"green", 0, 60, {4, 5, 6}, 1},
                {"deep", 60, inf, {7, 8, 9}, 2}};
    t.grades[0].colour = {ColourRange::Kind::Stages, 4, 5};
    t.grades[1].colour = {ColourRange::Kind::Stages, 0, 0};
    t.grades[2].colour = {ColourRange::Kind::Cci, 0, 5, 2.5, inf};
    QVERIFY2(t.validate().empty(), t.validate().c_str());
    const std::string path = dir.filePath(QStringLiteral("c.yaml")).toStdString();
    QCOMPARE(saveGradeTable(t, path), std::string());
    const Result<GradeTable> back = loadGradeTable(path);
    QVERIFY2(back.ok(), back.error().c_str());
    for (std::size_t i = 0; i < t.grades.size(); ++i)
        QVERIFY(back->grades[i].colour == t.grades[i].colour);
    QCOMPARE(back->grades[2].maxMm, inf);
    const QByteArray head = "%YAML:1.0\n---\nname: t\ngrades:\n";
    for (const char* bad : {"   - { name: a, stage: ripe, color: [ 1, 2, 3 ] }\n",
                            "   - { name: a, stage: [ red, green ], color: [ 1, 2, 3 ] }\n",
                            "   - { name: a, stage: red, cci_min: 1, color: [ 1, 2, 3 ] }\n",
                            "   - { name: a, cci_min: 5, cci_max: 1, color: [ 1, 2, 3 ] }\n",
                            "   - { name: a, stage: [ red ], color: [ 1, 2, 3 ] }\n",
                            "   - { name: a, color: [ 1, 2, 3 ] }\n"}) {
        const Result<GradeTable> r = loadGradeTable(writeTemp(dir, "bad.yaml", head + bad));
        QVERIFY2(!r.ok(), bad);
        const QString e = QString::fromStdString(r.error());
        QVERIFY2(e.contains(QLatin1String("grade 1")) || e.contains(QLatin1String("grade 'a'")),
                 r.error().c_str());
    }
}

void TestConfigFiles::gradeTableBins() {
    QTemporaryDir dir;
    auto grade = [](const char* name, int min, int max, const char* bin) {
        return QByteArray("   - { name: ") + name + ", min_mm: " + QByteArray::number(min) +
               ", max_mm: " + QByteArray::number(max) + ", color: [ 1, 2, 3 ]" + bin + " }\n";
    };
    const QByteArray head = "%YAML:1.0\n---\nname: t\ngrades:\n";
    // Up to three grades may leave the bin out: grade i goes to bin i.
    const Result<GradeTable> two = loadGradeTable(
        writeTemp(dir, "two.yaml", head + grade("a", 40, 50, "") + grade("b", 50, 60, "")));
    QVERIFY2(two.ok(), two.error().c_str());
    QCOMPARE(two->grades[0].bin, 0);
    QCOMPARE(two->grades[1].bin, 1);
    // Given, it counts from 1.
    const Result<GradeTable> given = loadGradeTable(writeTemp(
        dir, "given.yaml", head + grade("a", 40, 50, ", bin: 3") + grade("b", 50, 60, ", bin: 1")));
    QVERIFY2(given.ok(), given.error().c_str());
    QCOMPARE(given->grades[0].bin, 2);
    QCOMPARE(given->grades[1].bin, 0);
    // Four grades without bins: which grades share a bin is not guessed.
    QByteArray four = head;
    for (int i = 0; i < 4; ++i)
        four += grade(QByteArray(1, char('a' + i)).constData(), 40 + 5 * i, 45 + 5 * i, "");
    const Result<GradeTable> noBins = loadGradeTable(writeTemp(dir, "four.yaml", four));
    QVERIFY(!noBins.ok());
    QVERIFY2(QString::fromStdString(noBins.error()).contains(QLatin1String("missing key 'bin'")),
             noBins.error().c_str());
    for (const char* bad : {", bin: 0", ", bin: 4", ", bin: 1.5", ", bin: two"}) {
        const Result<GradeTable> t =
            loadGradeTable(writeTemp(dir, "bad.yaml", head + grade("a", 40, 50, bad)));
        QVERIFY2(!t.ok(), bad);
        QVERIFY2(QString::fromStdString(t.error()).contains(QLatin1String("bin")),
                 t.error().c_str());
    }
    // The same reader takes a table from text (the settings keep one), and names it in messages.
    GradeTable t = given.value();
    const Result<GradeTable> back = gradeTableFromYaml(gradeTableToYaml(t), "the setting");
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->grades[0].bin, 2);
    QCOMPARE(back->grades[1].name, std::string("b"));
    const Result<GradeTable> damaged = gradeTableFromYaml("name: t\ngrades: [ {", "the setting");
    QVERIFY(!damaged.ok());
    QVERIFY2(QString::fromStdString(damaged.error()).startsWith(QLatin1String("the setting")),
             damaged.error().c_str());
}

void TestConfigFiles::gradeTableSaveLoadRoundTrip() {
    QTemporaryDir dir;
    const std::string path = dir.filePath(QStringLiteral("g.yaml")).toStdString();
    GradeTable t;
    t.name = "mine";
    t.grades = {{"S", 30, 45.5, {1, 2, 3}, 0},
                {"L", 45.5, std::numeric_limits<double>::infinity(), {250, 0, 9}, 2}};
    QCOMPARE(saveGradeTable(t, path), std::string());
    const Result<GradeTable> back = loadGradeTable(path);
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->grades[1].maxMm, std::numeric_limits<double>::infinity());
    QCOMPARE(back->grades[0].color, (Rgb{1, 2, 3}));
    QCOMPARE(back->grades[0].maxMm, 45.5);
    QCOMPARE(back->grades[0].bin, 0);
    QCOMPARE(back->grades[1].bin, 2);
}

void TestConfigFiles::malformedGradeTablesAreRefused() {
    QTemporaryDir dir;
    const QByteArray good = "%YAML:1.0\n---\nname: t\ngrades:\n   - { name: a, min_mm: 40., "
                            "max_mm: 50., color: [ 1, 2, 3 ] }\n";
    QVERIFY(loadGradeTable(writeTemp(dir, "ok.yaml", good)).ok());
    const std::pair<QByteArray, const char*> bad[] = {
        {QByteArray(good).replace("min_mm: 40.", "min_mm: 60."), "min_mm < max_mm"},
        {QByteArray(good).replace("color: [ 1, 2, 3 ]", "color: [ 1, 2 ]"), "color"},
        {QByteArray(good).replace("color: [ 1, 2, 3 ]", "color: [ 1, 2, 300 ]"), "0-255"},
        {QByteArray(good).replace("name: a, ", ""), "name"},
        {QByteArray(good) + "   - { name: b, min_mm: 45., max_mm: 55., color: [ 1, 2, 3 ] }\n",
         "overlaps"},
        {"%YAML:1.0\n---\nname: t\ngrades: []\n", "non-empty"},
    };
    for (const auto& [contents, fragment] : bad) {
        const Result<GradeTable> t = loadGradeTable(writeTemp(dir, "bad.yaml", contents));
        QVERIFY(!t.ok());
        QVERIFY2(QString::fromStdString(t.error()).contains(QLatin1String(fragment)),
                 t.error().c_str());
    }
}

void TestConfigFiles::failedSaveLeavesNothingBehind() {
    QTemporaryDir dir;
    // Into a folder that does not exist: refused with a reason, nothing created.
    const std::string missing = dir.filePath(QStringLiteral("no/such/arm.yaml")).toStdString();
    QVERIFY(!saveArmModel(ArmModel::paper(), missing).empty());
    QVERIFY(!QFile::exists(QString::fromStdString(missing)));
    // An invalid model is not written over a good file.
    const std::string path = dir.filePath(QStringLiteral("arm.yaml")).toStdString();
    QCOMPARE(saveArmModel(ArmModel::paper(), path), std::string());
    ArmModel broken = ArmModel::paper();
    broken.limits[2] = {1.0, -1.0};
    QVERIFY(!saveArmModel(broken, path).empty());
    QVERIFY(loadArmModel(path).ok());
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files).size(), 1); // no temporary left over
}

void TestConfigFiles::shippedProfilesLoadAndRoundTrip() {
    const auto found = findProfiles({SORTER_RESOURCES "/profiles"});
    QCOMPARE(int(found.size()), 2);
    QCOMPARE(found[0].first, std::string("orange"));
    QCOMPARE(found[1].first, std::string("tomato"));
    const auto tomato = loadProfile(found[1].second);
    QVERIFY2(tomato.ok(), tomato.error().c_str());
    QCOMPARE(tomato->fruit, FruitKind::Tomato);
    QCOMPARE(tomato->grading.mode, GradingMode::Paper);
    QCOMPARE(tomato->grading.paper.gMm2, 0.05);
    QCOMPARE(int(tomato->grading.table.grades.size()), 3);
    // The shipped profiles describe the simulated fruit's shape.
    SceneSpec simulated;
    QCOMPARE(tomato->shape.mean, flatteningOf(simulated).mean);
    QVERIFY(std::abs(tomato->shape.sigma - flatteningOf(simulated).sigma) < 1e-4);
    const auto orange = loadProfile(found[0].second);
    QVERIFY2(orange.ok(), orange.error().c_str());
    QCOMPARE(orange->fruit, FruitKind::Orange);
    QCOMPARE(orange->grading.mode, GradingMode::Physical);
    // Saved with its own grade table beside it, and read back the same.
    QTemporaryDir dir;
    Profile p = orange.value();
    p.name = "big oranges";
    p.grading.table = GradeTable::threeClass(62, 71);
    p.grading.paper = {0.06, 0.08};
    p.shape = {0.9, 0.03};
    QCOMPARE(orange->colourBoundsDeg, ColourConfig{}.hueBoundsDeg); // none taught: the defaults
    p.colourBoundsDeg = {41.5, 66.25, 99.0};                        // as taught by example
    const std::string path = dir.filePath(QStringLiteral("big_oranges.yaml")).toStdString();
    QCOMPARE(saveProfile(p, path), std::string());
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("big_oranges-grades.yaml"))));
    const auto back = loadProfile(path);
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->name, p.name);
    QCOMPARE(back->grading.paper.mMm2, 0.08);
    QCOMPARE(back->grading.table.grades[2].minMm, 71.0);
    QCOMPARE(back->shape.mean, 0.9);
    QCOMPARE(back->shape.sigma, 0.03);
    QCOMPARE(back->colourBoundsDeg, p.colourBoundsDeg);
    // Bounds that do not rise from red to green are refused with the key named.
    const std::string falling =
        writeTemp(dir, "falling.yaml",
                  "name: f\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\n"
                  "grade_table: big_oranges-grades.yaml\ncolour_bounds_deg: [ 70, 50, 100 ]\n");
    const auto refused = loadProfile(falling);
    QVERIFY(!refused.ok());
    QVERIFY2(QString::fromStdString(refused.error()).contains(QLatin1String("colour_bounds_deg")),
             refused.error().c_str());
    // What an orange can look like travels with it.
    QCOMPARE(orange->maxAspect, 1.5);
    QCOMPARE(int(back->colours.size()), int(orange->colours.size()));
    QCOMPARE(back->colours[0].name, orange->colours[0].name);
    QCOMPARE(back->colours[0].hueFromDeg, orange->colours[0].hueFromDeg);
    QCOMPARE(back->colours[0].minChroma, orange->colours[0].minChroma);
    QCOMPARE(back->maxAspect, 1.5);
    QCOMPARE(back->minConfidence, orange->minConfidence);
    QCOMPARE(tomato->colours[0].hueFromDeg, 345.0); // a range through red wraps past 0
    QVERIFY(tomato->colours[0].contains(10, 40));
    QVERIFY(!tomato->colours[0].contains(200, 40));
    QCOMPARE(int(findProfiles({dir.path().toStdString()}).size()), 1); // the table is not one
    // A profile without the shape keys is of spheres.
    const std::string old = writeTemp(dir, "old.yaml",
                                      "name: old\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: "
                                      "0.07\ngrade_table: big_oranges-grades.yaml\n");
    const auto spheres = loadProfile(old);
    QVERIFY2(spheres.ok(), spheres.error().c_str());
    QCOMPARE(spheres->shape.mean, 1.0);
    QCOMPARE(spheres->shape.sigma, 0.0);
    // A shape out of range is not saved.
    p.shape.sigma = 0.8;
    QVERIFY(!saveProfile(p, path).empty());
}

void TestConfigFiles::malformedProfilesAreRefused() {
    QTemporaryDir dir;
    const std::string table =
        writeTemp(dir, "t.yaml",
                  "name: t\ngrades:\n  - { name: a, min_mm: 0, max_mm: -1, color: [1, 2, 3] }\n");
    Q_UNUSED(table);
    const struct {
        const char* text;
        const char* expected;
    } cases[] = {
        {"name: x\nfruit: banana\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: t.yaml\n",
         "banana"},
        {"name: x\nfruit: tomato\nmode: fancy\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: t.yaml\n",
         "fancy"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.08\nm_mm2: 0.07\ngrade_table: t.yaml\n",
         "G"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: none.yaml\n",
         "grade table"},
        {"name: x\nfruit: tomato\nmode: paper\nm_mm2: 0.07\ngrade_table: t.yaml\n", "g_mm2"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\ncentre_height_ratio: -1\n",
         "centre_height_ratio"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\ncentre_height_sigma: 0.9\n",
         "centre_height_sigma"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\ncentre_height_ratio: round\n",
         "centre_height_ratio"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\ncolours:\n  - { name: red, hue_from_deg: 400, hue_to_deg: 10, min_chroma: 5 }\n",
         "hues in [0, 360]"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\ncolours: red\n",
         "colours must be a list"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\nmin_confidence: 1.5\n",
         "min_confidence"},
        {"name: x\nfruit: tomato\nmode: paper\ng_mm2: 0.05\nm_mm2: 0.07\ngrade_table: "
         "t.yaml\nmax_aspect: 0.5\n",
         "max_aspect"},
    };
    for (const auto& c : cases) {
        const std::string path = writeTemp(dir, "p.yaml", c.text);
        const auto r = loadProfile(path);
        QVERIFY(!r.ok());
        QVERIFY2(QString::fromStdString(r.error()).contains(QLatin1String(c.expected)),
                 r.error().c_str());
    }
}

void TestConfigFiles::shippedCellFileIsTheBuiltInCell() {
    const ArmModel arm = ArmModel::paper();
    const auto c = loadCellFile(SORTER_RESOURCES "/cell/default.yaml", arm);
    QVERIFY2(c.ok(), c.error().c_str());
    const CellFile d = CellFile::defaults(arm);
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel &a = c->map.servos[std::size_t(i)], &b = d.map.servos[std::size_t(i)];
        QCOMPARE(a.name, b.name);
        QCOMPARE(a.channel, b.channel);
        QVERIFY(std::abs(a.usPerDeg - b.usPerDeg) < 1e-12);
        QCOMPARE(a.minAngleDeg, b.minAngleDeg);
        QCOMPARE(a.maxAngleDeg, b.maxAngleDeg);
        QCOMPARE(a.maxSpeedDegPerS, b.maxSpeedDegPerS);
    }
    for (int b = 0; b < 3; ++b)
        QVERIFY((c->pick.binsMm[std::size_t(b)] - d.pick.binsMm[std::size_t(b)]).norm() < 1e-12);
    QVERIFY((c->pick.waitPose - d.pick.waitPose).norm() < 1e-12);
    QCOMPARE(c->baseXyMm, d.baseXyMm);
    QCOMPARE(c->baseYawDeg, d.baseYawDeg);
    QCOMPARE(c->binRadiusMm, d.binRadiusMm);
}

void TestConfigFiles::cellFileRoundTripAndRefusals() {
    const ArmModel arm = ArmModel::paper();
    QTemporaryDir dir;
    CellFile c = CellFile::defaults(arm);
    c.map.servos[2].usPerDeg = -10.5; // a mirrored elbow
    c.map.servos[2].channel = 7;
    c.pick.binsMm[1] = Eigen::Vector3d(90, -120, 80);
    c.baseXyMm = {10, -240};
    c.baseHeightMm = 2.5;
    c.baseTiltDeg = {0.4, -0.3};
    c.markerInToolMm = {-25, 28, 3};
    c.armCalibration = CellFile::ArmCalibrationRecord{
        "2026-12-18T05:00:00Z", "camera", 20, 0.042, "px", 0.06, 0.09, "good: ..."};
    const std::string path = dir.filePath(QStringLiteral("cell.yaml")).toStdString();
    QCOMPARE(saveCellFile(c, path), std::string());
    const auto back = loadCellFile(path, arm);
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->map.servos[2].usPerDeg, -10.5);
    QCOMPARE(back->map.servos[2].channel, 7);
    QCOMPARE(back->pick.binsMm[1], Eigen::Vector3d(90, -120, 80));
    QCOMPARE(back->baseXyMm, Eigen::Vector2d(10, -240));
    QCOMPARE(back->baseHeightMm, 2.5);
    QCOMPARE(back->baseTiltDeg, Eigen::Vector2d(0.4, -0.3));
    QCOMPARE(back->markerInToolMm, Eigen::Vector3d(-25, 28, 3));
    QVERIFY(back->armCalibration);
    QCOMPARE(back->armCalibration->used, 20);
    QCOMPARE(QString::fromStdString(back->armCalibration->rmsUnit), QStringLiteral("px"));
    QVERIFY((back->T_table_base().matrix() - c.T_table_base().matrix()).norm() < 1e-12);
    // Broken files say what is wrong; nothing half-applies.
    QFile f(QString::fromStdString(path));
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray good = f.readAll();
    f.close();
    const struct {
        QByteArray from, to;
        const char* expected;
    } cases[] = {
        {"max_speed_deg_per_s: 180.", "max_speed_deg_per_s: -1.", "speed"},
        {"bin_radius_mm: 60.", "bin_radius_mm: 0.", "bin_radius_mm"},
        {"gripper_closed_deg: 70.", "gripper_closed_deg: 170.", "waiting pose"},
        {"approach_above_mm", "approach_above_xx", "approach_above_mm"},
        {"base_tilt_deg:\n   - 4.0000000000000002e-01", "base_tilt_deg:\n   - 40.",
         "base_tilt_deg"},
        {"rms_unit: px", "rms_unit: [1]", "arm_calibration"},
    };
    for (const auto& k : cases) {
        QByteArray text = good;
        QVERIFY2(text.contains(k.from), k.from.constData());
        text.replace(k.from, k.to);
        const std::string bad = writeTemp(dir, "bad.yaml", text);
        const auto r = loadCellFile(bad, arm);
        QVERIFY(!r.ok());
        QVERIFY2(QString::fromStdString(r.error()).contains(QLatin1String(k.expected)),
                 r.error().c_str());
    }
}

namespace {

// Every YAML reader, by name, on one path.
std::vector<std::pair<std::string, std::string>> readAll(const std::string& path) {
    const ArmModel arm = ArmModel::paper();
    std::vector<std::pair<std::string, std::string>> out;
    auto add = [&](const char* name, const auto& r) {
        out.emplace_back(name, r.ok() ? std::string() : r.error());
    };
    add("arm", loadArmModel(path));
    add("calibration", loadCalibration(path));
    add("cell", loadCellFile(path, arm));
    add("grade table", loadGradeTable(path));
    add("profile", loadProfile(path));
    return out;
}

std::string readFile(const std::string& path) {
    QFile f(QString::fromStdString(path));
    if (!f.open(QIODevice::ReadOnly))
        qFatal("cannot read %s", path.c_str());
    return f.readAll().toStdString();
}

void writeFile(const QString& path, const std::string& text) {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly) ||
        f.write(text.data(), qint64(text.size())) != qint64(text.size()))
        qFatal("cannot write %s", qPrintable(path));
}

} // namespace

void TestConfigFiles::everyReaderRefusesWhatIsNotARegularFile() {
    // Before: a directory threw std::ios_base::failure out of every reader (the GUI aborted at
    // start), /dev/zero grew past 1 GB, a FIFO blocked for ever.
    QTemporaryDir dir;
    const std::string fifo = dir.filePath(QStringLiteral("pipe.yaml")).toStdString();
    QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
    const struct {
        std::string path, says;
    } cases[] = {
        {dir.path().toStdString(), "is a directory"},
        {"/dev/zero", "is a character device"},
        {fifo, "is a FIFO"},
        {dir.filePath(QStringLiteral("missing.yaml")).toStdString(), "No such file or directory"}};
    for (const auto& c : cases)
        for (const auto& [reader, error] : readAll(c.path))
            QVERIFY2(error.find(c.path) != std::string::npos &&
                         error.find(c.says) != std::string::npos,
                     (reader + " on " + c.path + ": " + error).c_str());
}

void TestConfigFiles::everyReaderRefusesOversizeNulAndDuplicateKeys() {
    QTemporaryDir dir;
    const std::string arm = readFile(kResources + "/arm/paper.yaml");
    // Too large: the shipped file padded with a comment past the limit.
    const QString big = dir.filePath(QStringLiteral("big.yaml"));
    writeFile(big, arm + "\n#" + std::string(InputLimits::kYamlBytes, 'x') + "\n");
    for (const auto& [reader, error] : readAll(big.toStdString()))
        QVERIFY2(error.find("is read only up to 2.0 MB") != std::string::npos,
                 (reader + ": " + error).c_str());
    // A NUL byte, which ended the file silently for the parser.
    const QString nul = dir.filePath(QStringLiteral("nul.yaml"));
    std::string withNul = arm;
    withNul.insert(withNul.find("servo_count"), 1, '\0');
    writeFile(nul, withNul);
    for (const auto& [reader, error] : readAll(nul.toStdString()))
        QVERIFY2(error.find("a NUL byte at line") != std::string::npos,
                 (reader + ": " + error).c_str());
    // A key given twice, at the top and nested in a sequence's mapping.
    const QString dup = dir.filePath(QStringLiteral("dup.yaml"));
    writeFile(dup, "%YAML:1.0\nname: a\nname: b\n");
    for (const auto& [reader, error] : readAll(dup.toStdString()))
        QVERIFY2(error.find("the key 'name' is given twice") != std::string::npos,
                 (reader + ": " + error).c_str());
    std::string nested = readFile(kResources + "/grades/three-class.yaml");
    const auto at = nested.find("min_mm: 0.,");
    QVERIFY(at != std::string::npos);
    nested.insert(at, "min_mm: 1., "); // in the first grade's mapping
    const QString dupNested = dir.filePath(QStringLiteral("dup-nested.yaml"));
    writeFile(dupNested, nested);
    const Result<GradeTable> t = loadGradeTable(dupNested.toStdString());
    QVERIFY(!t);
    QVERIFY2(t.error().find("the key 'grades.0.min_mm' is given twice") != std::string::npos,
             t.error().c_str());
    // The shipped files themselves pass.
    QVERIFY(loadGradeTable(kResources + "/grades/three-class.yaml").ok());
    QVERIFY(loadArmModel(kResources + "/arm/paper.yaml").ok());
}

void TestConfigFiles::aProfileWhoseGradeTableIsAFolderIsLeftOutWithItsReason() {
    // The profile that aborted every start of sorter: grade_table: .
    QTemporaryDir dir;
    std::string profile = readFile(kResources + "/profiles/tomato.yaml");
    const auto key = profile.find("grade_table:");
    QVERIFY(key != std::string::npos);
    profile.replace(key, profile.find('\n', key) - key, "grade_table: .");
    writeFile(dir.filePath(QStringLiteral("mine.yaml")), profile);
    std::vector<std::string> skipped;
    const auto found = findProfiles({kResources + "/profiles", dir.path().toStdString()}, &skipped);
    QCOMPARE(found.size(), std::size_t(2)); // the shipped tomato and orange
    QCOMPARE(skipped.size(), std::size_t(1));
    QVERIFY2(skipped[0].find("is a directory") != std::string::npos, skipped[0].c_str());
}

void TestConfigFiles::valuesOutsideTheirPhysicalRangeAreRefusedWithTheRange() {
    QTemporaryDir dir;
    const std::string arm = readFile(kResources + "/arm/paper.yaml");
    auto armWith = [&](const std::string& from, const std::string& to) {
        std::string text = arm;
        const auto at = text.find(from);
        if (at == std::string::npos)
            qFatal("no '%s' in the arm file", from.c_str());
        text.replace(at, from.size(), to);
        const QString path = dir.filePath(QStringLiteral("arm.yaml"));
        writeFile(path, text);
        const Result<ArmModel> r = loadArmModel(path.toStdString());
        return r.ok() ? std::string("accepted") : r.error();
    };
    // Before: fk printed 9.25e307 mm for a_mm 1e308.
    QVERIFY(armWith("a_mm: 80.", "a_mm: 1e308")
                .find("'a_mm' is 1e+308; it must be within -2000 "
                      "to 2000 mm") != std::string::npos);
    QVERIFY(armWith("alpha_deg: 0.", "alpha_deg: 400.").find("-360 to 360 deg") !=
            std::string::npos);
    QVERIFY(armWith("step: 1.", "step: 0.").find("'step' is 0") != std::string::npos);
    // A whole number past 32 bits, which OpenCV wraps silently (99999999999 -> 1215752191;
    // 4294967306 -> 10 would have passed every range).
    QVERIFY(armWith("theta_offset_deg: 0.", "theta_offset_deg: 4294967306")
                .find("line 8: the whole number 4294967306 is too large") != std::string::npos);
    QCOMPARE(armWith("a_mm: 80.", "a_mm: 80."), std::string("accepted"));
    // The cell file: pulses the SSC-32 cannot generate, speeds no servo has, places beyond 5 m.
    const std::string cell = readFile(kResources + "/cell/default.yaml");
    auto cellWith = [&](const std::string& from, const std::string& to) {
        std::string text = cell;
        const auto at = text.find(from);
        if (at == std::string::npos)
            qFatal("no '%s' in the cell file", from.c_str());
        text.replace(at, from.size(), to);
        const QString path = dir.filePath(QStringLiteral("cell.yaml"));
        writeFile(path, text);
        const Result<CellFile> r = loadCellFile(path.toStdString(), ArmModel::paper());
        return r.ok() ? std::string("accepted") : r.error();
    };
    QVERIFY(cellWith("pulse_at_zero_us: 1500.", "pulse_at_zero_us: 1e9")
                .find("servo 1: 'pulse_at_zero_us' is 1e+09; it must be within 500 to 2500 us") !=
            std::string::npos);
    QVERIFY(cellWith("pulse_limits_us: [ 500., 2500. ]", "pulse_limits_us: [ 500., 25000. ]")
                .find("pulse_limits_us: entry 2 is 25000; it must be within 500 to 2500 us") !=
            std::string::npos);
    QVERIFY(cellWith("max_speed_deg_per_s: 180.", "max_speed_deg_per_s: 1e12")
                .find("within 0.1 to 5000 deg/s") != std::string::npos);
    QVERIFY(cellWith("us_per_deg: 11.111111111111111", "us_per_deg: 1e6")
                .find("within -50 to 50 us/deg") != std::string::npos);
    QVERIFY(cellWith("[ 30., -150., 90. ]", "[ 30., -1e9, 90. ]")
                .find("bins_mm 1: entry 2 is -1e+09; it must be within -5000 to 5000 mm") !=
            std::string::npos);
    QVERIFY(cellWith("base_on_table: [ 0., -250., 90. ]", "base_on_table: [ 0., -250., 9e9 ]")
                .find("the yaw must be within -360 to 360 deg") != std::string::npos);
    QCOMPARE(cellWith("max_speed_deg_per_s: 180.", "max_speed_deg_per_s: 540."),
             std::string("accepted"));
    // A calibration whose matrix declares 99999999999 rows asked OpenCV for 29 GB; one that
    // declares 300000 rows with 9 numbers is refused by its declared shape.
    CalibrationRecord rec;
    rec.imageWidth = 1000;
    rec.imageHeight = 750;
    rec.fx = rec.fy = 900;
    rec.cx = 499.5;
    rec.cy = 374.5;
    const std::string calib = dir.filePath(QStringLiteral("c.yaml")).toStdString();
    QCOMPARE(saveCalibration(rec, calib), std::string());
    QVERIFY(loadCalibration(calib).ok());
    const std::string text = readFile(calib);
    const auto rows = text.find("rows: 3");
    QVERIFY(rows != std::string::npos);
    for (const auto& [declared, says] :
         {std::pair{std::string("rows: 99999999999"), std::string("too large to be read exactly")},
          std::pair{std::string("rows: 300000"),
                    std::string("'camera_matrix' must be 3 x 3 (the file declares 300000 x 3")}}) {
        std::string bad = text;
        bad.replace(rows, 7, declared);
        const QString path = dir.filePath(QStringLiteral("bad.yaml"));
        writeFile(path, bad);
        const Result<CalibrationRecord> r = loadCalibration(path.toStdString());
        QVERIFY(!r);
        QVERIFY2(r.error().find(says) != std::string::npos, r.error().c_str());
    }
}

// Found by the fuzz targets (fuzz/): OpenCV 4.6's YAML reader never returned on the first two
// (the readers hung for ever) and let std::length_error out of cv::FileStorage on the others
// (the process aborted). Each reader must now refuse them with a message, in bounded time.
void TestConfigFiles::whatOpenCvsParserChokesOnIsRefused_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<bool>("hangs");
    QTest::newRow("indented '-' value, two plain lines") << QByteArray(" L:-n\nn\nn") << true;
    QTest::newRow("stray ']' at a line's start")
        << QByteArray("%YAML:1.0\n---\n# Rou0, 0 ], bin: 1 }\n   - { name: \"code 5\", n: 2 }\n ]  "
                      "- { nact ch\n# grade says wh: 3 }\n")
        << true;
    // Hangs in one build, throws std::length_error in another (OpenCV reads a size it never set).
    QTest::newRow("'{ :'") << QByteArray("{ :") << false;
    QTest::newRow("indented key, then ' :'") << QByteArray(" n:g\n :") << false;
    QTest::newRow("the same, as a file") << QByteArray(" n:g\n :\n") << false;
}

void TestConfigFiles::whatOpenCvsParserChokesOnIsRefused() {
    QFETCH(QByteArray, text);
    QFETCH(bool, hangs);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("broken.yaml"));
    writeFile(path, text.toStdString());
    const std::string p = path.toStdString();
    std::vector<std::pair<const char*, std::string>> refusals;
    QElapsedTimer clock;
    clock.start();
    const auto arm = loadArmModel(p);
    refusals.push_back({"arm", arm ? std::string() : arm.error()});
    if (!hangs) { // each hanging text costs the 2 s deadline per reader: two readers suffice
        const auto cell = loadCellFile(p, ArmModel::paper());
        refusals.push_back({"cell", cell ? std::string() : cell.error()});
        const auto profile = loadProfile(p);
        refusals.push_back({"profile", profile ? std::string() : profile.error()});
        const auto calibration = loadCalibration(p);
        refusals.push_back({"calibration", calibration ? std::string() : calibration.error()});
        const auto table = loadGradeTable(p);
        refusals.push_back({"grade table", table ? std::string() : table.error()});
    }
    const auto fromText = gradeTableFromYaml(text.toStdString(), "the editor");
    refusals.push_back({"grade table text", fromText ? std::string() : fromText.error()});
    for (const auto& [reader, error] : refusals) {
        QVERIFY2(!error.empty(), reader);
        QVERIFY2(error.find("malformed") != std::string::npos, error.c_str());
    }
    if (hangs)
        QVERIFY2(refusals.front().second.find("did not finish it within 2 s") != std::string::npos,
                 refusals.front().second.c_str());
    // At most six readers at a 2 s deadline each, with slack; a hang never returns.
    QVERIFY2(clock.elapsed() < 20000, qPrintable(QString::number(clock.elapsed())));
}

QTEST_GUILESS_MAIN(TestConfigFiles)
#include "tst_configfiles.moc"
