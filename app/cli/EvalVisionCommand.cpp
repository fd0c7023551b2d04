// sorter-cli eval-vision: detection, location and grading measured on rendered scenes against
// their truth.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "Progress.h"
#include "VisionOptions.h"
#include "core/vision/Detector.h"
#include "core/vision/SceneRenderer.h"

#include <QJsonArray>
#include <QJsonObject>
#include <QTextStream>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include <Eigen/Dense>

namespace sorter::cli {
namespace {

// What eval-vision was asked: how many scenes from which seed, and how they vary.
struct EvalVisionOptions {
    int scenes = 0;
    std::uint64_t seed = 0;
    double flattening = 0.06;
    bool vary = true;
    bool realistic = false;
    std::optional<double> outlierMm;
    std::optional<FruitKind> fruit; // one kind only (default: tomatoes and oranges in turn)
    bool varyRipeness = false;
    double lightKelvin = 0;       // 0: the daylight the camera is balanced for
    bool varyLightColour = false; // each scene's light of its own, 3000 - 6500 K
    bool greyCard = false;        // a grey card on the table, the skin's colour balanced from it
};

// The scene variety of eval-vision: lighting and noise drawn per scene, 4 to 10 fruit, every third
// scene with touching pairs, tomatoes and oranges alternating.
// With `realistic`, what the real photos show as well: the table's surface in turn (plain,
// concrete, granite with two lamp reflections), shadows every other triple, two distractors of
// kinds in turn, and tomatoes of every ripeness.
// With --vary-ripeness, tomatoes of every USDA stage and oranges of every colour; with
// --light-kelvin, the light of that colour.
SceneSpec evalSpec(const EvalVisionOptions& o, int index) {
    SceneSpec s;
    if (o.realistic) {
        s.surface = TableSurface(index % 3);
        s.lampReflections = s.surface == TableSurface::Granite ? 2 : 0;
        s.shadows = (index / 3) % 2 == 1;
        s.distractors = 2;
        s.firstDistractor = 2 * index;
        s.anyRipeness = true;
    }
    s.maxFlattening = o.flattening;
    s.seed = o.seed * 1000003ull + std::uint64_t(index);
    s.fruits = 4 + index % 7;
    s.touchingPairs = index % 3 == 0 ? 1 + (index / 3) % 2 : 0;
    s.kind = o.fruit ? *o.fruit : index % 2 ? FruitKind::Orange : FruitKind::Tomato;
    s.varyLighting = o.vary;
    s.varyNoise = o.vary;
    s.varyRipeness = o.varyRipeness;
    s.lightKelvin = o.lightKelvin;
    s.varyLightColour = o.varyLightColour;
    s.greyCard = o.greyCard;
    return s;
}

// Whether two of the scene's fruit touch (their footprints within half a millimetre).
bool anyTouching(const Scene& scene) {
    for (std::size_t a = 0; a < scene.fruits.size(); ++a)
        for (std::size_t b = a + 1; b < scene.fruits.size(); ++b)
            if ((scene.fruits[a].xyMm - scene.fruits[b].xyMm).norm() <
                scene.fruits[a].radiusMm + scene.fruits[b].radiusMm + 0.5)
                return true;
    return false;
}

// One-to-one matching of the truth and the detections, nearest pairs first, within half the
// fruit's image radius: for each truth its detection, for each detection its truth (-1: none).
std::pair<std::vector<int>, std::vector<int>> matchOneToOne(const std::vector<FruitTruth>& truth,
                                                            const std::vector<Detection>& found) {
    struct Pair {
        double dist;
        int t, d;
    };
    std::vector<Pair> pairs;
    for (std::size_t t = 0; t < truth.size(); ++t) {
        const double radius = std::sqrt(truth[t].pixels / std::numbers::pi);
        for (std::size_t d = 0; d < found.size(); ++d) {
            const double dist = (found[d].centroidPx - truth[t].centroidPx).norm();
            if (dist < 0.5 * radius)
                pairs.push_back({dist, int(t), int(d)});
        }
    }
    std::sort(pairs.begin(), pairs.end(),
              [](const Pair& a, const Pair& b) { return a.dist < b.dist; });
    std::vector<int> truthTo(truth.size(), -1), detTo(found.size(), -1);
    for (const Pair& p : pairs)
        if (truthTo[p.t] < 0 && detTo[p.d] < 0) {
            truthTo[p.t] = p.d;
            detTo[p.d] = p.t;
        }
    return {truthTo, detTo};
}

// A fruit located worse than --outliers: how to render its scene again, and the error.
QJsonObject outlierEntry(int scene, const SceneSpec& spec, const CameraModel& camera,
                         const FruitTruth& truth, double errorMm) {
    return QJsonObject{
        {QStringLiteral("scene"), scene},
        {QStringLiteral("render"),
         QStringLiteral("render-scene --seed %1 --fruits %2 --touching %3 --fruit "
                        "%4 --flattening %5 --size %6x%7%8")
             .arg(spec.seed)
             .arg(spec.fruits)
             .arg(spec.touchingPairs)
             .arg(QString::fromLatin1(toString(spec.kind)))
             .arg(spec.maxFlattening)
             .arg(camera.imageWidth)
             .arg(camera.imageHeight)
             .arg((spec.varyLighting ? QStringLiteral(" --vary") : QString()) +
                  (spec.varyRipeness ? QStringLiteral(" --vary-ripeness") : QString()) +
                  (spec.lightKelvin > 0 ? QStringLiteral(" --light-kelvin %1").arg(spec.lightKelvin)
                                        : QString()) +
                  (spec.greyCard ? QStringLiteral(" --grey-card") : QString()))},
        {QStringLiteral("fruit_id"), truth.id},
        {QStringLiteral("error_mm"), errorMm},
        {QStringLiteral("diameter_mm"), truth.diameterMm},
        {QStringLiteral("centroid_px"), toJson(truth.centroidPx)}};
}
// What eval-vision counts over its scenes.
struct VisionTally {
    struct ClassCount {
        int tests = 0, detected = 0, graded = 0;
    };
    struct CaseCount {
        int tests = 0, usable = 0;
    };
    std::vector<ClassCount> perClass;
    int totalTruth = 0, totalDetections = 0, matched = 0, gradedOk = 0, paperOk = 0,
        touchingScenes = 0;
    int cardScenes = 0; // scenes whose skin colours were balanced from the grey card
    double posSq = 0, posMax = 0, diaSq = 0, diaMax = 0, diaSum = 0, xySq = 0, xyMax = 0;
    Eigen::Vector3d posSum = Eigen::Vector3d::Zero();
    std::vector<double> times;
    QJsonArray outliers;
    // Case by case: fruit found usable per table surface and in shadowed scenes; distractors
    // placed and those that came out as usable fruit; other usable detections of no fruit.
    std::map<QString, CaseCount> perCase;
    std::map<QString, std::array<int, 2>> perDistractor; // placed, usable (taken for fruit)
    int usableMatched = 0, falseFruit = 0;
    // Colour: tomatoes' stages against the truth (those within kStageMargin of a bound left out),
    // per true stage; the shares' and oranges' CCI errors.
    struct StageCount {
        int tests = 0, correct = 0;
    };
    std::array<StageCount, kTomatoStages> perStage{};
    int stageNearBound = 0;
    double shareSq = 0, cciSq = 0, cciSum = 0;
    int shareN = 0, cciN = 0;
};

// Stages whose truth lies within this share of a bound are left out of the accuracy: there the
// stage is a matter of the last pixel.
constexpr double kStageMargin = 0.03;

// Renders the scenes one by one, detects in them and counts against the truth.
class VisionEvaluation {
  public:
    VisionEvaluation(const CameraModel& camera, const DetectorConfig& config,
                     const EvalVisionOptions& options)
        : camera_(camera), config_(config), options_(options), renderer_(camera),
          detector_(camera, config), paperGrader_(camera, paperConfig(config)) {
        tally_.perClass.resize(config.grading.table.grades.size());
    }

    // The scene `index`: rendered, detected and counted; an error of the detector, if any.
    std::string run(int index) {
        const SceneSpec spec = evalSpec(options_, index);
        const Scene scene = generateScene(spec, camera_);
        if (std::string err = calibrateWhite(scene); !err.empty())
            return err;
        renderer_.render(scene, image_, &labels_, &truth_);
        if (std::string err = detector_.detect(image_, detections_); !err.empty())
            return err;
        tally_.times.push_back(detector_.timings().totalMs);
        tally_.touchingScenes += anyTouching(scene);
        tally_.cardScenes += detector_.whiteBalance().fromCard;
        const auto [truthTo, detTo] = matchOneToOne(truth_, detections_);
        tally_.totalTruth += int(truth_.size());
        tally_.totalDetections += int(detections_.size());
        countCases(scene, truthTo, detTo);
        // The scene as render-scene draws it again: with the light it drew.
        SceneSpec shown = spec;
        shown.lightKelvin = scene.lighting.kelvin;
        shown.varyLightColour = false;
        for (std::size_t t = 0; t < truth_.size(); ++t)
            countFruit(index, shown, truth_[t], truthTo[t]);
        return {};
    }

    const VisionTally& tally() const { return tally_; }

  private:
    // As an engineer does when setting up the cell: the table's colour under the light the
    // camera is balanced for (an empty table of the scene's surface, at the default level), kept
    // for the white balance of every frame on that table.
    // With a grey card, where the camera sees it in this scene, as an engineer sets it.
    std::string calibrateWhite(const Scene& scene) {
        const TableSurface surface = scene.surface;
        auto it = tableWhite_.find(int(surface));
        if (it == tableWhite_.end()) {
            Scene empty;
            empty.surface = surface;
            renderer_.render(empty, image_);
            const auto white = detector_.measureTableWhite(image_);
            if (!white)
                return "the empty table's colour could not be measured";
            it = tableWhite_.emplace(int(surface), *white).first;
        }
        DetectorConfig c = detector_.config();
        c.colour.tableWhite = it->second;
        c.colour.greyCardPx.reset();
        if (options_.greyCard) {
            const auto card = greyCardPixels(scene, camera_);
            if (!card)
                return "the grey card is out of view";
            c.colour.greyCardPx = cv::Rect((*card)[0], (*card)[1], (*card)[2], (*card)[3]);
        }
        detector_.setConfig(c);
        return {};
    }

    static DetectorConfig paperConfig(DetectorConfig config) {
        config.grading.mode = GradingMode::Paper;
        return config;
    }

    // Usable fruit per surface and shadows, distractors placed and taken for fruit.
    void countCases(const Scene& scene, const std::vector<int>& truthTo,
                    const std::vector<int>& detTo) {
        const QString surface = QString::fromLatin1(toString(scene.surface));
        int usable = 0;
        for (std::size_t t = 0; t < truth_.size(); ++t)
            usable += truthTo[t] >= 0 && detections_[std::size_t(truthTo[t])].usable();
        tally_.usableMatched += usable;
        for (const QString& c : {surface, scene.shadows ? QStringLiteral("shadows") : QString()}) {
            if (c.isEmpty())
                continue;
            tally_.perCase[c].tests += int(truth_.size());
            tally_.perCase[c].usable += usable;
        }
        for (const SceneDistractor& dis : scene.distractors)
            ++tally_.perDistractor[QString::fromLatin1(toString(dis.kind))][0];
        for (std::size_t k = 0; k < detections_.size(); ++k) {
            if (detTo[k] >= 0 || !detections_[k].usable())
                continue;
            ++tally_.falseFruit;
            const auto onTable = camera_.pixelToTable(detections_[k].centroidPx.x(),
                                                      detections_[k].centroidPx.y(), 0.0);
            for (const SceneDistractor& dis : scene.distractors)
                if (onTable && (onTable->head<2>() - dis.xyMm).norm() < dis.boundingRadiusMm()) {
                    ++tally_.perDistractor[QString::fromLatin1(toString(dis.kind))][1];
                    break;
                }
        }
    }

    // A found fruit's colour against its skin's truth.
    void countColour(const FruitTruth& truth, const Detection& d) {
        if (!truth.skin.known || !d.colour.measured)
            return;
        if (truth.kind == FruitKind::Orange) {
            const double e = d.colour.cci - truth.skin.cci;
            tally_.cciSq += e * e;
            tally_.cciSum += e;
            ++tally_.cciN;
            return;
        }
        const StageShares t = stageShares(truth.skin.share), m = stageShares(d.colour.share);
        for (const double e : {m.changed - t.changed, m.pinkRed - t.pinkRed, m.red - t.red})
            tally_.shareSq += e * e;
        tally_.shareN += 3;
        if (stageMargin(t, config_.colour.breakShare) < kStageMargin) {
            ++tally_.stageNearBound;
            return;
        }
        VisionTally::StageCount& c = tally_.perStage[std::size_t(truth.skin.stage)];
        ++c.tests;
        c.correct += int(d.colour.stage) == truth.skin.stage;
    }

    // One fruit of the truth: its class, whether found and graded right (in the configured mode
    // and in the paper's), and how far off its centre and diameter are.
    void countFruit(int index, const SceneSpec& spec, const FruitTruth& truth, int found) {
        const int cls = config_.grading.table.classify(truth.diameterMm, truth.skin.known,
                                                       truth.skin.stage, truth.skin.cci);
        if (cls >= 0)
            ++tally_.perClass[cls].tests;
        if (found < 0)
            return;
        ++tally_.matched;
        const Detection& d = detections_[std::size_t(found)];
        countColour(truth, d);
        if (cls >= 0)
            ++tally_.perClass[cls].detected;
        if (d.grade == cls) {
            ++tally_.gradedOk;
            if (cls >= 0)
                ++tally_.perClass[cls].graded;
        }
        Detection asPaper = d;
        paperGrader_.grade(asPaper);
        const double pixelArea = camera_.pixelPitchXMm * camera_.pixelPitchYMm;
        const auto truePaper = gradeBySensorArea(truth.pixels * pixelArea, config_.grading.paper);
        if (truePaper && asPaper.grade == int(*truePaper))
            ++tally_.paperOk;
        if (!d.located)
            return;
        const double e = (d.tableMm - truth.centreTableMm).norm();
        if (options_.outlierMm && e > *options_.outlierMm && tally_.outliers.size() < 100)
            tally_.outliers.append(outlierEntry(index, spec, camera_, truth, e));
        tally_.posSq += e * e;
        tally_.posMax = std::max(tally_.posMax, e);
        const double de = std::abs(d.diameterMm - truth.diameterMm);
        tally_.diaSum += d.diameterMm - truth.diameterMm;
        const double exy = (d.tableMm - truth.centreTableMm).head<2>().norm();
        tally_.xySq += exy * exy;
        tally_.xyMax = std::max(tally_.xyMax, exy);
        tally_.posSum += d.tableMm - truth.centreTableMm;
        tally_.diaSq += de * de;
        tally_.diaMax = std::max(tally_.diaMax, de);
    }

    const CameraModel& camera_;
    const DetectorConfig& config_;
    const EvalVisionOptions& options_;
    SceneRenderer renderer_;
    Detector detector_;
    Detector paperGrader_;
    VisionTally tally_;
    std::map<int, Eigen::Vector3d> tableWhite_; // per table surface
    cv::Mat image_, labels_;
    std::vector<FruitTruth> truth_;
    std::vector<Detection> detections_;
};

// The rates and errors of a tally, as reported.
struct VisionSummary {
    double recall, precision, gradeAcc, paperAcc, usableRecall;
    double posRms, diaRms, diaMean, xyRms;
    Eigen::Vector3d posMean;
    double timeMedian, timeMax;
    int stageTests = 0, stageCorrect = 0;
    std::optional<double> stageAcc, shareRms, cciRms, cciMean;
};

VisionSummary summarize(const VisionTally& t) {
    const int n = t.matched;
    VisionSummary s;
    s.recall = t.totalTruth ? double(n) / t.totalTruth : 1.0;
    s.precision = t.totalDetections ? double(n) / t.totalDetections : 1.0;
    s.gradeAcc = n ? double(t.gradedOk) / n : 0.0;
    s.paperAcc = n ? double(t.paperOk) / n : 0.0;
    s.usableRecall = t.totalTruth ? double(t.usableMatched) / t.totalTruth : 1.0;
    s.posRms = n ? std::sqrt(t.posSq / n) : 0.0;
    s.diaRms = n ? std::sqrt(t.diaSq / n) : 0.0;
    s.diaMean = n ? t.diaSum / n : 0.0;
    s.xyRms = n ? std::sqrt(t.xySq / n) : 0.0;
    s.posMean = n ? Eigen::Vector3d(t.posSum / n) : Eigen::Vector3d::Zero();
    s.timeMedian = medianOf(t.times);
    s.timeMax = t.times.empty() ? 0 : *std::max_element(t.times.begin(), t.times.end());
    for (const VisionTally::StageCount& c : t.perStage) {
        s.stageTests += c.tests;
        s.stageCorrect += c.correct;
    }
    if (s.stageTests)
        s.stageAcc = double(s.stageCorrect) / s.stageTests;
    if (t.shareN)
        s.shareRms = std::sqrt(t.shareSq / t.shareN);
    if (t.cciN) {
        s.cciRms = std::sqrt(t.cciSq / t.cciN);
        s.cciMean = t.cciSum / t.cciN;
    }
    return s;
}

// The human-readable report.
QString visionText(const VisionTally& t, const VisionSummary& s, const EvalVisionOptions& options,
                   const CameraModel& camera, const DetectorConfig& config) {
    QString text;
    QTextStream ts(&text);
    ts << "eval-vision: " << options.scenes << " scenes at " << camera.imageWidth << " x "
       << camera.imageHeight << " (" << t.touchingScenes << " with touching fruit), "
       << t.totalTruth << " fruit, " << t.totalDetections << " detections\n";
    ts << "  class     tests  detected  graded\n";
    for (std::size_t c = 0; c < t.perClass.size(); ++c) {
        const VisionTally::ClassCount& k = t.perClass[c];
        ts << "  " << QString::fromStdString(config.grading.table.grades[c].name).leftJustified(8)
           << QString::number(k.tests).rightJustified(6)
           << QString::number(k.detected).rightJustified(10)
           << QString::number(k.graded).rightJustified(8) << '\n';
    }
    ts << "  recall " << formatNumber(s.recall, 4) << ", precision " << formatNumber(s.precision, 4)
       << ", grade accuracy " << formatNumber(s.gradeAcc, 4) << " ("
       << toString(config.grading.mode) << "), paper-mode grade accuracy "
       << formatNumber(s.paperAcc, 4) << '\n';
    ts << "  centre error rms " << formatNumber(s.posRms, 3) << " mm, max "
       << formatNumber(t.posMax, 3) << " mm (mean " << formatNumber(s.posMean.x(), 3) << ", "
       << formatNumber(s.posMean.y(), 3) << ", " << formatNumber(s.posMean.z(), 3)
       << "); diameter error rms " << formatNumber(s.diaRms, 3) << " mm, max "
       << formatNumber(t.diaMax, 3) << " mm, mean " << formatNumber(s.diaMean, 3) << " mm\n";
    ts << "  on the table plane (x, y) rms " << formatNumber(s.xyRms, 3) << " mm, max "
       << formatNumber(t.xyMax, 3) << " mm\n";
    for (const QJsonValue& o : t.outliers)
        ts << "  outlier: " << formatNumber(o[QStringLiteral("error_mm")].toDouble(), 2)
           << " mm, fruit " << o[QStringLiteral("fruit_id")].toInt() << " of sorter-cli "
           << o[QStringLiteral("render")].toString() << '\n';
    ts << "  usable (unflagged) recall " << formatNumber(s.usableRecall, 4)
       << ", usable detections of no fruit " << t.falseFruit << '\n';
    if (options.realistic)
        for (const auto& [name, c] : t.perCase)
            ts << "  case " << name.leftJustified(9) << ": " << c.usable << " of " << c.tests
               << " fruit found usable\n";
    for (const auto& [name, c] : t.perDistractor)
        ts << "  distractor " << name.leftJustified(8) << ": " << c[0] << " placed, " << c[1]
           << " taken for fruit\n";
    if (s.stageAcc || t.stageNearBound) {
        ts << "  colour stage accuracy "
           << (s.stageAcc ? formatNumber(*s.stageAcc, 4) : QStringLiteral("-")) << " ("
           << s.stageCorrect << " of " << s.stageTests << " tomatoes; " << t.stageNearBound
           << " within " << formatNumber(kStageMargin, 2) << " of a stage bound left out)";
        if (s.shareRms)
            ts << ", share error rms " << formatNumber(*s.shareRms, 4);
        ts << '\n';
        for (int k = 0; k < kTomatoStages; ++k)
            ts << "    " << QString::fromLatin1(toString(TomatoStage(k))).leftJustified(10)
               << t.perStage[std::size_t(k)].correct << " of " << t.perStage[std::size_t(k)].tests
               << '\n';
    }
    if (s.cciRms)
        ts << "  orange CCI error rms " << formatNumber(*s.cciRms, 3) << ", mean "
           << formatNumber(*s.cciMean, 3) << " (" << t.cciN << " oranges)\n";
    ts << "  detection time median " << formatNumber(s.timeMedian, 2) << " ms, max "
       << formatNumber(s.timeMax, 2) << " ms\n";
    return text;
}

// The JSON report (the keys are a contract: see the README).
QJsonObject visionJson(const VisionTally& t, const VisionSummary& s,
                       const EvalVisionOptions& options, const CameraModel& camera,
                       const DetectorConfig& config) {
    QJsonObject classes, cases, distractors;
    for (std::size_t c = 0; c < t.perClass.size(); ++c)
        classes.insert(QString::fromStdString(config.grading.table.grades[c].name),
                       QJsonObject{{QStringLiteral("tests"), t.perClass[c].tests},
                                   {QStringLiteral("detected"), t.perClass[c].detected},
                                   {QStringLiteral("graded"), t.perClass[c].graded}});
    for (const auto& [name, c] : t.perCase)
        cases.insert(name, QJsonObject{{QStringLiteral("tests"), c.tests},
                                       {QStringLiteral("usable"), c.usable},
                                       {QStringLiteral("recall"),
                                        c.tests ? double(c.usable) / c.tests : 1.0}});
    for (const auto& [name, c] : t.perDistractor)
        distractors.insert(name, QJsonObject{{QStringLiteral("placed"), c[0]},
                                             {QStringLiteral("taken_for_fruit"), c[1]}});
    QJsonObject stages;
    for (int k = 0; k < kTomatoStages; ++k)
        stages.insert(QString::fromLatin1(toString(TomatoStage(k))),
                      QJsonObject{{QStringLiteral("tests"), t.perStage[std::size_t(k)].tests},
                                  {QStringLiteral("correct"), t.perStage[std::size_t(k)].correct}});
    auto orNull = [](const std::optional<double>& v) { return v ? QJsonValue(*v) : QJsonValue(); };
    const QJsonObject colour{
        {QStringLiteral("light_kelvin"),
         options.lightKelvin > 0 ? QJsonValue(options.lightKelvin) : QJsonValue()},
        {QStringLiteral("light_kelvin_range"),
         options.varyLightColour ? QJsonValue(QJsonArray{3000, 6500}) : QJsonValue()},
        {QStringLiteral("white_from"),
         options.greyCard ? QStringLiteral("grey_card") : QStringLiteral("table")},
        {QStringLiteral("grey_card_scenes"), t.cardScenes},
        {QStringLiteral("stage_tests"), s.stageTests},
        {QStringLiteral("stage_correct"), s.stageCorrect},
        {QStringLiteral("near_bound"), t.stageNearBound},
        {QStringLiteral("bound_margin"), kStageMargin},
        {QStringLiteral("per_stage"), stages},
        {QStringLiteral("share_error_rms"), orNull(s.shareRms)},
        {QStringLiteral("cci_error"), QJsonObject{{QStringLiteral("rms"), orNull(s.cciRms)},
                                                  {QStringLiteral("mean"), orNull(s.cciMean)},
                                                  {QStringLiteral("oranges"), t.cciN}}}};
    return QJsonObject{
        {QStringLiteral("colour_stage_accuracy"), orNull(s.stageAcc)},
        {QStringLiteral("colour"), colour},
        {QStringLiteral("usable_recall"), s.usableRecall},
        {QStringLiteral("false_fruit"), t.falseFruit},
        {QStringLiteral("cases"), cases},
        {QStringLiteral("distractors"), distractors},
        {QStringLiteral("scenes"), options.scenes},
        {QStringLiteral("size"), QJsonArray{camera.imageWidth, camera.imageHeight}},
        {QStringLiteral("touching_scenes"), t.touchingScenes},
        {QStringLiteral("fruits"), t.totalTruth},
        {QStringLiteral("detections"), t.totalDetections},
        {QStringLiteral("matched"), t.matched},
        {QStringLiteral("detection_recall"), s.recall},
        {QStringLiteral("detection_precision"), s.precision},
        {QStringLiteral("grade_accuracy"), s.gradeAcc},
        {QStringLiteral("mode"), QString::fromLatin1(toString(config.grading.mode))},
        {QStringLiteral("paper_grade_accuracy"), s.paperAcc},
        {QStringLiteral("position_error_mm"),
         QJsonObject{{QStringLiteral("rms"), s.posRms},
                     {QStringLiteral("max"), t.posMax},
                     {QStringLiteral("mean"), toJson(s.posMean)}}},
        {QStringLiteral("position_error_xy_mm"),
         QJsonObject{{QStringLiteral("rms"), s.xyRms}, {QStringLiteral("max"), t.xyMax}}},
        {QStringLiteral("diameter_error_mm"), QJsonObject{{QStringLiteral("rms"), s.diaRms},
                                                          {QStringLiteral("max"), t.diaMax},
                                                          {QStringLiteral("mean"), s.diaMean}}},
        {QStringLiteral("per_class"), classes},
        {QStringLiteral("outliers"), t.outliers},
        {QStringLiteral("detect_ms"), QJsonObject{{QStringLiteral("median"), s.timeMedian},
                                                  {QStringLiteral("max"), s.timeMax}}}};
}

// The scene options, checked; nullopt after a usage error has been reported.
std::optional<EvalVisionOptions> evalVisionOptions(Command& cmd) {
    if (!cmd.isSet(QStringLiteral("scenes")) || !cmd.isSet(QStringLiteral("seed"))) {
        cmd.usageError(QStringLiteral("--scenes and --seed are required"));
        return std::nullopt;
    }
    const auto scenes = cmd.number(cmd.value(QStringLiteral("scenes")), QStringLiteral("--scenes"));
    const auto seed = scenes
                          ? cmd.number(cmd.value(QStringLiteral("seed")), QStringLiteral("--seed"))
                          : std::nullopt;
    const auto flattening =
        seed ? cmd.optionNumber(QStringLiteral("flattening"), 0.06) : std::nullopt;
    if (!flattening)
        return std::nullopt;
    if (*flattening < 0 || *flattening > 0.5) {
        cmd.usageError(QStringLiteral("--flattening must be between 0 and 0.5"));
        return std::nullopt;
    }
    if (*scenes < 1 || *scenes > 100000 || *seed < 0) {
        cmd.usageError(QStringLiteral("need 1 <= --scenes <= 100000 and --seed >= 0"));
        return std::nullopt;
    }
    EvalVisionOptions o;
    o.scenes = int(*scenes);
    o.seed = static_cast<std::uint64_t>(*seed);
    o.flattening = *flattening;
    o.vary = !cmd.isSet(QStringLiteral("steady"));
    o.realistic = cmd.isSet(QStringLiteral("realistic"));
    o.varyRipeness = cmd.isSet(QStringLiteral("vary-ripeness"));
    o.greyCard = cmd.isSet(QStringLiteral("grey-card"));
    if (cmd.isSet(QStringLiteral("fruit"))) {
        o.fruit = fruitKindFromString(cmd.value(QStringLiteral("fruit")).toStdString());
        if (!o.fruit) {
            cmd.usageError(QStringLiteral("--fruit must be tomato or orange"));
            return std::nullopt;
        }
    }
    if (!lightKelvinFromOptions(cmd, o.lightKelvin))
        return std::nullopt;
    o.varyLightColour = cmd.isSet(QStringLiteral("vary-light-colour"));
    if (o.varyLightColour && o.lightKelvin > 0) {
        cmd.usageError(QStringLiteral("give --light-kelvin or --vary-light-colour, not both"));
        return std::nullopt;
    }
    if (cmd.isSet(QStringLiteral("outliers"))) {
        o.outlierMm =
            cmd.number(cmd.value(QStringLiteral("outliers")), QStringLiteral("--outliers"));
        if (!o.outlierMm)
            return std::nullopt;
    }
    return o;
}

} // namespace

int runEvalVision(const QStringList& args) {
    Command cmd(QStringLiteral("eval-vision"),
                QStringLiteral("sorter-cli eval-vision --scenes N --seed S [--size WxH] [--mode "
                               "paper|physical] [--json]"),
                args);
    addCameraOptions(cmd);
    addDetectorOptions(cmd);
    cmd.addOption(
        {QStringLiteral("scenes"), QStringLiteral("Number of scenes."), QStringLiteral("N")});
    cmd.addOption(
        {QStringLiteral("seed"), QStringLiteral("Seed of the first scene."), QStringLiteral("S")});
    cmd.addOption({QStringLiteral("flattening"),
                   QStringLiteral("Largest flattening of the fruit, 0 = spheres (default 0.06)."),
                   QStringLiteral("F")});
    cmd.addOption({QStringLiteral("steady"),
                   QStringLiteral("Keep lighting, noise and blur at their defaults.")});
    cmd.addOption({QStringLiteral("realistic"),
                   QStringLiteral("What real photos show too: concrete and granite tables, lamp "
                                  "reflections, shadows, distractors, tomatoes of every "
                                  "ripeness; reported case by case.")});
    cmd.addOption({QStringLiteral("fruit"),
                   QStringLiteral("Only this fruit: tomato or orange (default: both in turn)."),
                   QStringLiteral("KIND")});
    cmd.addOption({QStringLiteral("vary-ripeness"),
                   QStringLiteral("Tomatoes of every USDA colour stage, mottled as they ripen, and "
                                  "oranges green to deep orange; colour stage accuracy and CCI "
                                  "error reported.")});
    addLightKelvinOption(cmd);
    cmd.addOption({QStringLiteral("vary-light-colour"),
                   QStringLiteral("Each scene lit by a black body of its own temperature, drawn "
                                  "from 3000 - 6500 K.")});
    cmd.addOption({QStringLiteral("grey-card"),
                   QStringLiteral("A grey card on each scene's table: the skin's colour is "
                                  "balanced from it.")});
    cmd.addOption({QStringLiteral("outliers"),
                   QStringLiteral("List fruit whose centre is off by more than MM, with the "
                                  "render-scene line of their scene."),
                   QStringLiteral("MM")});
    cmd.addQuiet();
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    const auto options = evalVisionOptions(cmd);
    if (!options)
        return kExitUsage;
    int code = kExitOk;
    const auto camera = renderCameraFromOptions(cmd, code);
    if (!camera)
        return code;
    auto config = detectorFromOptions(cmd, GradingMode::Physical, code);
    if (!config)
        return code;
    // As a fruit profile would: the centre height of the fruit drawn, on average, and how much it
    // varies.
    SceneSpec drawn;
    drawn.maxFlattening = options->flattening;
    if (!cmd.isSet(QStringLiteral("height-ratio")))
        config->shape.mean = flatteningOf(drawn).mean;
    if (!cmd.isSet(QStringLiteral("height-sigma")))
        config->shape.sigma = flatteningOf(drawn).sigma;

    VisionEvaluation evaluation(*camera, *config, *options);
    {
        Progress progress(QStringLiteral("eval-vision"), QStringLiteral("scenes"), options->scenes,
                          cmd.quiet());
        for (int i = 0; i < options->scenes; ++i) {
            if (const std::string err = evaluation.run(i); !err.empty())
                return cmd.failure(QString::fromStdString(err));
            progress.update(i + 1);
        }
    }
    const VisionSummary summary = summarize(evaluation.tally());
    return cmd.success(visionJson(evaluation.tally(), summary, *options, *camera, *config),
                       visionText(evaluation.tally(), summary, *options, *camera, *config));
}

} // namespace sorter::cli
