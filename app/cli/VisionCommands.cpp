// sorter-cli render-scene, detect and eval-vision.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "VisionOptions.h"
#include "core/vision/Detector.h"
#include "core/vision/Overlay.h"
#include "core/vision/SceneRenderer.h"
#include "io/AtomicFile.h"
#include "io/GradeTableFile.h"
#include "io/ImageFile.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTextStream>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

namespace sorter::cli {
namespace {

// The scene variety of eval-vision: lighting and noise drawn per scene, 4 to 10 fruit, every third
// scene with touching pairs, tomatoes and oranges alternating.
// With `realistic`, what the real photos show as well: the table's surface in turn (plain,
// concrete, granite with two lamp reflections), shadows every other triple, two distractors of
// kinds in turn, and tomatoes of every ripeness.
SceneSpec evalSpec(std::uint64_t seed, int index, double maxFlattening, bool vary,
                   bool realistic = false) {
    SceneSpec s;
    if (realistic) {
        s.surface = TableSurface(index % 3);
        s.lampReflections = s.surface == TableSurface::Granite ? 2 : 0;
        s.shadows = (index / 3) % 2 == 1;
        s.distractors = 2;
        s.firstDistractor = 2 * index;
        s.anyRipeness = true;
    }
    s.maxFlattening = maxFlattening;
    s.seed = seed * 1000003ull + std::uint64_t(index);
    s.fruits = 4 + index % 7;
    s.touchingPairs = index % 3 == 0 ? 1 + (index / 3) % 2 : 0;
    s.kind = index % 2 ? FruitKind::Orange : FruitKind::Tomato;
    s.varyLighting = vary;
    s.varyNoise = vary;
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
    return QJsonObject{{QStringLiteral("scene"), scene},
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
                            .arg(spec.varyLighting ? QStringLiteral(" --vary") : QString())},
                       {QStringLiteral("fruit_id"), truth.id},
                       {QStringLiteral("error_mm"), errorMm},
                       {QStringLiteral("diameter_mm"), truth.diameterMm},
                       {QStringLiteral("centroid_px"), toJson(truth.centroidPx)}};
}

} // namespace

int runRenderScene(const QStringList& args) {
    Command cmd(QStringLiteral("render-scene"),
                QStringLiteral(
                    "sorter-cli render-scene --seed N [--fruits K] [--touching K2] [--size WxH] "
                    "[--fruit tomato|orange|mixed] [--vary] [--camera-height MM] --out scene.png "
                    "[--truth truth.json] [--json]"),
                args);
    addCameraOptions(cmd);
    cmd.addOption({QStringLiteral("seed"), QStringLiteral("Scene seed."), QStringLiteral("N")});
    cmd.addOption({QStringLiteral("fruits"), QStringLiteral("Number of fruit (default 6)."),
                   QStringLiteral("K")});
    cmd.addOption({QStringLiteral("touching"), QStringLiteral("Pairs placed touching (default 0)."),
                   QStringLiteral("K2")});
    cmd.addOption({QStringLiteral("fruit"), QStringLiteral("tomato (default), orange or mixed."),
                   QStringLiteral("KIND")});
    cmd.addOption(
        {QStringLiteral("vary"), QStringLiteral("Draw lighting, noise and blur at random.")});
    cmd.addOption({QStringLiteral("flattening"),
                   QStringLiteral("Largest flattening of the fruit (default 0.06)."),
                   QStringLiteral("F")});
    cmd.addOption({QStringLiteral("light"),
                   QStringLiteral("Lighting level, 1 = nominal (default 1)."),
                   QStringLiteral("LEVEL")});
    cmd.addOption(
        {QStringLiteral("gradient"),
         QStringLiteral("Brightness change along x, as a fraction per 100 mm (default 0)."),
         QStringLiteral("G")});
    cmd.addOption({QStringLiteral("noise"),
                   QStringLiteral("Sensor noise sigma in grey levels (default 2)."),
                   QStringLiteral("SIGMA")});
    cmd.addOption({QStringLiteral("blur"),
                   QStringLiteral("Optical blur sigma in px (default 0.6)."),
                   QStringLiteral("SIGMA")});
    cmd.addOption({QStringLiteral("distractors"),
                   QStringLiteral("Things that are not fruit (banana, leaf, stem, sticker, soil "
                                  "in turn; default 0)."),
                   QStringLiteral("K")});
    cmd.addOption({QStringLiteral("surface"),
                   QStringLiteral("The table: plain (default), concrete or granite."),
                   QStringLiteral("KIND")});
    cmd.addOption({QStringLiteral("shadows"), QStringLiteral("Fruit cast shadows on the table.")});
    cmd.addOption({QStringLiteral("lamps"),
                   QStringLiteral("Reflections of the lamp on the table (default 0)."),
                   QStringLiteral("N")});
    cmd.addOption({QStringLiteral("ripeness"),
                   QStringLiteral("Tomatoes of every ripeness (green to red), not red only.")});
    cmd.addOption({QStringLiteral("out"), QStringLiteral("Image file to write (PNG)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("truth"), QStringLiteral("Ground truth JSON to write."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("labels"),
                   QStringLiteral("16-bit PNG of fruit indices (0 = table)."),
                   QStringLiteral("FILE")});
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("seed")) || !cmd.isSet(QStringLiteral("out")))
        return cmd.usageError(QStringLiteral("--seed and --out are required"));
    const auto seed = cmd.number(cmd.value(QStringLiteral("seed")), QStringLiteral("--seed"));
    const auto fruits = seed ? cmd.optionNumber(QStringLiteral("fruits"), 6) : std::nullopt;
    const auto touching = fruits ? cmd.optionNumber(QStringLiteral("touching"), 0) : std::nullopt;
    const auto flat =
        touching ? cmd.optionNumber(QStringLiteral("flattening"), 0.06) : std::nullopt;
    if (!flat)
        return kExitUsage;
    if (*flat < 0 || *flat > 0.5)
        return cmd.usageError(QStringLiteral("--flattening must be between 0 and 0.5"));
    if (*seed < 0 || *fruits < 0 || *fruits > 200 || *touching < 0 || 2 * *touching > *fruits)
        return cmd.usageError(QStringLiteral(
            "need --seed >= 0, 0 <= --fruits <= 200 and 2 x --touching <= --fruits"));
    int code = kExitOk;
    auto camera = cameraFromOptions(cmd, code);
    if (!camera)
        return code;
    if (!cmd.isSet(QStringLiteral("size")) && !cmd.isSet(QStringLiteral("calib")))
        camera = camera->scaledTo(1000, 750); // the synthetic camera's default frame

    SceneSpec spec;
    spec.seed = static_cast<std::uint64_t>(*seed);
    spec.fruits = int(*fruits);
    spec.touchingPairs = int(*touching);
    spec.maxFlattening = *flat;
    spec.varyLighting = spec.varyNoise = cmd.isSet(QStringLiteral("vary"));
    const auto distractors = cmd.optionNumber(QStringLiteral("distractors"), 0);
    const auto lamps = distractors ? cmd.optionNumber(QStringLiteral("lamps"), 0) : std::nullopt;
    if (!lamps)
        return kExitUsage;
    if (*distractors < 0 || *distractors > 50 || *lamps < 0 || *lamps > 10)
        return cmd.usageError(
            QStringLiteral("need 0 <= --distractors <= 50 and 0 <= --lamps <= 10"));
    spec.distractors = int(*distractors);
    spec.lampReflections = int(*lamps);
    spec.shadows = cmd.isSet(QStringLiteral("shadows"));
    spec.anyRipeness = cmd.isSet(QStringLiteral("ripeness"));
    if (cmd.isSet(QStringLiteral("surface"))) {
        const QString surface = cmd.value(QStringLiteral("surface"));
        if (surface == QLatin1String("plain"))
            spec.surface = TableSurface::Plain;
        else if (surface == QLatin1String("concrete"))
            spec.surface = TableSurface::Concrete;
        else if (surface == QLatin1String("granite"))
            spec.surface = TableSurface::Granite;
        else
            return cmd.usageError(QStringLiteral("--surface must be plain, concrete or granite"));
    }
    const QString kind = cmd.isSet(QStringLiteral("fruit")) ? cmd.value(QStringLiteral("fruit"))
                                                            : QStringLiteral("tomato");
    if (kind == QLatin1String("mixed"))
        spec.mixedKinds = true;
    else if (const auto k = fruitKindFromString(kind.toStdString()))
        spec.kind = *k;
    else
        return cmd.usageError(QStringLiteral("--fruit must be tomato, orange or mixed"));

    Scene scene = generateScene(spec, *camera);
    // Explicit settings win over --vary.
    const auto light = cmd.optionNumber(QStringLiteral("light"), scene.lighting.level);
    const auto gradient =
        light ? cmd.optionNumber(QStringLiteral("gradient"), scene.lighting.gradientPerMm.x() * 100)
              : std::nullopt;
    const auto noise =
        gradient ? cmd.optionNumber(QStringLiteral("noise"), scene.noiseSigma) : std::nullopt;
    const auto blur =
        noise ? cmd.optionNumber(QStringLiteral("blur"), scene.blurSigmaPx) : std::nullopt;
    if (!blur)
        return kExitUsage;
    if (*light <= 0 || *light > 4 || std::abs(*gradient) > 0.5 || *noise < 0 || *noise > 60 ||
        *blur < 0 || *blur > 20)
        return cmd.usageError(
            QStringLiteral("need 0 < --light <= 4, |--gradient| <= 0.5, 0 <= --noise <= 60 and "
                           "0 <= --blur <= 20"));
    scene.lighting.level = *light;
    if (cmd.isSet(QStringLiteral("gradient")))
        scene.lighting.gradientPerMm = Eigen::Vector2d(*gradient / 100.0, 0.0);
    scene.noiseSigma = *noise;
    scene.blurSigmaPx = *blur;
    SceneRenderer renderer(*camera);
    cv::Mat image, labels;
    std::vector<FruitTruth> truth;
    renderer.render(scene, image, &labels, &truth);

    const QString out = cmd.value(QStringLiteral("out"));
    if (const std::string err = writeImageAtomically(out.toStdString(), image); !err.empty())
        return cmd.failure(QString::fromStdString(err));
    if (cmd.isSet(QStringLiteral("labels")))
        if (const std::string err =
                writeImageAtomically(cmd.value(QStringLiteral("labels")).toStdString(), labels);
            !err.empty())
            return cmd.failure(QString::fromStdString(err));

    const GradeTable table = GradeTable::threeClass();
    QJsonArray fruitsJson;
    for (const FruitTruth& t : truth) {
        const int g = table.classify(t.diameterMm);
        fruitsJson.append(QJsonObject{
            {QStringLiteral("id"), t.id},
            {QStringLiteral("kind"), QString::fromLatin1(toString(t.kind))},
            {QStringLiteral("centre_mm"), toJson(t.centreTableMm)},
            {QStringLiteral("diameter_mm"), t.diameterMm},
            {QStringLiteral("height_mm"), t.heightMm},
            {QStringLiteral("class"), g >= 0 ? QString::fromStdString(table.grades[g].name)
                                             : QStringLiteral("out_of_grade")},
            {QStringLiteral("pixels"), t.pixels},
            {QStringLiteral("centroid_px"), toJson(t.centroidPx)},
            {QStringLiteral("bbox_px"), QJsonArray{t.boundingBox.x, t.boundingBox.y,
                                                   t.boundingBox.width, t.boundingBox.height}}});
    }
    QJsonArray distractorsJson;
    for (const SceneDistractor& d : scene.distractors) {
        const auto px = camera->tableToPixel({d.xyMm.x(), d.xyMm.y(), 0.0});
        distractorsJson.append(QJsonObject{
            {QStringLiteral("kind"), QString::fromLatin1(toString(d.kind))},
            {QStringLiteral("centre_mm"), QJsonArray{d.xyMm.x(), d.xyMm.y()}},
            {QStringLiteral("length_mm"), d.lengthMm},
            {QStringLiteral("width_mm"), d.widthMm},
            {QStringLiteral("centroid_px"), px ? QJsonValue(toJson(*px)) : QJsonValue()}});
    }
    QJsonObject truthJson{
        {QStringLiteral("distractors"), distractorsJson},
        {QStringLiteral("surface"), QString::fromLatin1(toString(scene.surface))},
        {QStringLiteral("seed"), double(spec.seed)},
        {QStringLiteral("image"), out},
        {QStringLiteral("size"), QJsonArray{camera->imageWidth, camera->imageHeight}},
        {QStringLiteral("camera_height_mm"), camera->heightAboveTableMm()},
        {QStringLiteral("noise_sigma"), scene.noiseSigma},
        {QStringLiteral("blur_sigma_px"), scene.blurSigmaPx},
        {QStringLiteral("lighting_level"), scene.lighting.level},
        {QStringLiteral("fruits"), fruitsJson}};
    if (cmd.isSet(QStringLiteral("truth"))) {
        const QByteArray bytes = QJsonDocument(truthJson).toJson(QJsonDocument::Indented);
        if (const std::string err = writeFileAtomically(
                cmd.value(QStringLiteral("truth")).toStdString(), bytes.toStdString());
            !err.empty())
            return cmd.failure(QString::fromStdString(err));
    }
    return cmd.success(truthJson, QStringLiteral("rendered %1 fruit at %2 x %3 to %4\n")
                                      .arg(truth.size())
                                      .arg(camera->imageWidth)
                                      .arg(camera->imageHeight)
                                      .arg(out));
}

int runDetect(const QStringList& args) {
    Command cmd(
        QStringLiteral("detect"),
        QStringLiteral(
            "sorter-cli detect IMAGE [--mode paper|physical] [--camera-height MM] [--repeat N] "
            "[--overlay out.png] [--json]"),
        args);
    addCameraOptions(cmd);
    addPhotoCameraOptions(cmd);
    addDetectorOptions(cmd);
    cmd.addOption({QStringLiteral("repeat"),
                   QStringLiteral("Run N times and report the median time."), QStringLiteral("N")});
    cmd.addOption({QStringLiteral("overlay"), QStringLiteral("Write the annotated frame here."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("background"),
                   QStringLiteral("A photo of the empty table from the same camera: each pixel is "
                                  "compared with it instead of with the table's colours."),
                   QStringLiteral("EMPTY")});
    if (!cmd.parse(1, 1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    int code = kExitOk;
    const auto config = detectorFromOptions(cmd, GradingMode::Paper, code);
    if (!config)
        return code;
    const auto repeat = cmd.optionNumber(QStringLiteral("repeat"), 1);
    if (!repeat)
        return kExitUsage;
    if (*repeat < 1 || *repeat > 10000)
        return cmd.usageError(QStringLiteral("--repeat must be between 1 and 10000"));

    const QString path = cmd.positional()[0];
    ImageInfo exif;
    const Result<cv::Mat> image = readColorImage(path.toStdString(), &exif);
    if (!image)
        return cmd.failure(QString::fromStdString(image.error()));
    const auto camera = photoCameraFromOptions(cmd, image->size(), exif, code);
    if (!camera)
        return code;

    Detector detector(camera->model, *config);
    if (cmd.isSet(QStringLiteral("background"))) {
        const QString emptyPath = cmd.value(QStringLiteral("background"));
        const Result<cv::Mat> empty = readColorImage(emptyPath.toStdString());
        if (!empty)
            return cmd.failure(QString::fromStdString(empty.error()));
        if (empty->size() != image->size())
            return cmd.failure(
                QStringLiteral("%1 is %2 x %3 but %4 is %5 x %6: the empty table must come from "
                               "the same camera, at the same size and orientation")
                    .arg(emptyPath)
                    .arg(empty->cols)
                    .arg(empty->rows)
                    .arg(path)
                    .arg(image->cols)
                    .arg(image->rows));
        if (const std::string err = detector.setBackground(empty.value()); !err.empty())
            return cmd.failure(emptyPath + QStringLiteral(": ") + QString::fromStdString(err));
    }
    std::vector<Detection> detections;
    std::vector<double> times;
    for (int i = 0; i < int(*repeat); ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string err = detector.detect(image.value(), detections);
        times.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        if (!err.empty())
            return cmd.failure(path + QStringLiteral(": ") + QString::fromStdString(err));
    }
    if (cmd.isSet(QStringLiteral("overlay"))) {
        cv::Mat annotated = image.value().clone();
        drawDetections(annotated, detections, detector);
        if (const std::string err =
                writeImageAtomically(cmd.value(QStringLiteral("overlay")).toStdString(), annotated);
            !err.empty())
            return cmd.failure(QString::fromStdString(err));
    }
    QJsonArray list;
    QString text;
    QTextStream ts(&text);
    ts << detections.size() << " fruit in " << path << " (" << image->cols << " x " << image->rows
       << (exif.turned ? ", turned by its EXIF orientation" : "") << "), " << camera->kind
       << " camera";
    if (camera->model.generic)
        ts << " (" << formatNumber(camera->model.focal35Mm, 0) << " mm equivalent, "
           << camera->focalSource << ")";
    if (!camera->model.metric)
        ts << ", no scale: sizes in px (give --px-per-mm or --calib for mm)";
    ts << ":\n";
    for (const Detection& d : detections) {
        list.append(detectionJson(d, detector));
        ts << "  " << QString::fromStdString(detector.gradeName(d)).leftJustified(8) << " at ("
           << formatNumber(d.centroidPx.x(), 1) << ", " << formatNumber(d.centroidPx.y(), 1)
           << ") px, N " << formatNumber(d.pixels, 0) << ", D " << formatNumber(d.diameterPx, 1)
           << " px";
        if (!camera->model.generic)
            ts << ", S " << formatNumber(d.sensorAreaMm2, 4) << " mm^2";
        if (d.located)
            ts << ", D " << formatNumber(d.diameterMm, 1) << " mm, centre ("
               << formatNumber(d.tableMm.x(), 1) << ", " << formatNumber(d.tableMm.y(), 1) << ", "
               << formatNumber(d.tableMm.z(), 1) << ") mm";
        for (const std::string& f : flagNames(d.flags))
            ts << " [" << QString::fromStdString(f) << "]";
        ts << '\n';
    }
    const double elapsed = medianOf(times);
    ts << "detection: " << formatNumber(elapsed, 2) << " ms" << (*repeat > 1 ? " (median)" : "")
       << '\n';
    const DetectionTimings& t = detector.timings();
    QJsonObject o{
        {QStringLiteral("image"), path},
        {QStringLiteral("image_size"), QJsonArray{image->cols, image->rows}},
        {QStringLiteral("exif_orientation"), exif.exifOrientation},
        {QStringLiteral("camera"), camera->kind},
        {QStringLiteral("background"),
         detector.usedBackground() ? QStringLiteral("learned") : QStringLiteral("table_colours")},
        {QStringLiteral("camera_model"), photoCameraJson(*camera)},
        {QStringLiteral("mode"), QString::fromLatin1(toString(config->grading.mode))},
        {QStringLiteral("detections"), list},
        {QStringLiteral("elapsed_ms"), elapsed},
        {QStringLiteral("runs"), int(*repeat)},
        {QStringLiteral("timings_ms"), QJsonObject{{QStringLiteral("reduce"), t.reduceMs},
                                                   {QStringLiteral("feature"), t.featureMs},
                                                   {QStringLiteral("median"), t.medianMs},
                                                   {QStringLiteral("equalize"), t.equalizeMs},
                                                   {QStringLiteral("segment"), t.segmentMs},
                                                   {QStringLiteral("contours"), t.contoursMs},
                                                   {QStringLiteral("measure"), t.measureMs}}}};
    return cmd.success(o, text);
}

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
    cmd.addOption({QStringLiteral("outliers"),
                   QStringLiteral("List fruit whose centre is off by more than MM, with the "
                                  "render-scene line of their scene."),
                   QStringLiteral("MM")});
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("scenes")) || !cmd.isSet(QStringLiteral("seed")))
        return cmd.usageError(QStringLiteral("--scenes and --seed are required"));
    const auto scenes = cmd.number(cmd.value(QStringLiteral("scenes")), QStringLiteral("--scenes"));
    const auto seed = scenes
                          ? cmd.number(cmd.value(QStringLiteral("seed")), QStringLiteral("--seed"))
                          : std::nullopt;
    const auto flattening =
        seed ? cmd.optionNumber(QStringLiteral("flattening"), 0.06) : std::nullopt;
    if (!flattening)
        return kExitUsage;
    if (*flattening < 0 || *flattening > 0.5)
        return cmd.usageError(QStringLiteral("--flattening must be between 0 and 0.5"));
    if (*scenes < 1 || *scenes > 100000 || *seed < 0)
        return cmd.usageError(QStringLiteral("need 1 <= --scenes <= 100000 and --seed >= 0"));
    int code = kExitOk;
    auto camera = cameraFromOptions(cmd, code);
    if (!camera)
        return code;
    if (!cmd.isSet(QStringLiteral("size")) && !cmd.isSet(QStringLiteral("calib")))
        camera = camera->scaledTo(1000, 750);
    auto config = detectorFromOptions(cmd, GradingMode::Physical, code);
    if (!config)
        return code;
    // As a fruit profile would: the centre height of the fruit drawn, on average.
    // and how much it varies.
    SceneSpec drawn;
    drawn.maxFlattening = *flattening;
    if (!cmd.isSet(QStringLiteral("height-ratio")))
        config->shape.mean = flatteningOf(drawn).mean;
    if (!cmd.isSet(QStringLiteral("height-sigma")))
        config->shape.sigma = flatteningOf(drawn).sigma;

    SceneRenderer renderer(*camera);
    Detector detector(*camera, *config);
    DetectorConfig paperConfig = *config;
    paperConfig.grading.mode = GradingMode::Paper;
    Detector paperGrader(*camera, paperConfig);
    const GradeTable& table = config->grading.table;
    const double pixelArea = camera->pixelPitchXMm * camera->pixelPitchYMm;

    cv::Mat image, labels;
    std::vector<FruitTruth> truth;
    std::vector<Detection> detections;
    struct ClassCount {
        int tests = 0, detected = 0, graded = 0;
    };
    std::vector<ClassCount> perClass(table.grades.size());
    int totalTruth = 0, totalDetections = 0, matched = 0, gradedOk = 0, paperOk = 0,
        touchingScenes = 0;
    double posSq = 0, posMax = 0, diaSq = 0, diaMax = 0, diaSum = 0, xySq = 0, xyMax = 0;
    Eigen::Vector3d posSum = Eigen::Vector3d::Zero();
    std::vector<double> times;
    QJsonArray outliers;
    std::optional<double> outlierMm;
    if (cmd.isSet(QStringLiteral("outliers"))) {
        outlierMm = cmd.number(cmd.value(QStringLiteral("outliers")), QStringLiteral("--outliers"));
        if (!outlierMm)
            return kExitUsage;
    }
    const bool realistic = cmd.isSet(QStringLiteral("realistic"));
    // Case by case: fruit found usable per table surface and in shadowed scenes; distractors
    // placed and those that came out as usable fruit; other usable detections of no fruit.
    struct CaseCount {
        int tests = 0, usable = 0;
    };
    std::map<QString, CaseCount> perCase;
    std::map<QString, std::array<int, 2>> perDistractor; // placed, usable (taken for fruit)
    int usableMatched = 0, falseFruit = 0;
    for (int i = 0; i < int(*scenes); ++i) {
        const SceneSpec spec = evalSpec(static_cast<std::uint64_t>(*seed), i, *flattening,
                                        !cmd.isSet(QStringLiteral("steady")), realistic);
        const Scene scene = generateScene(spec, *camera);
        renderer.render(scene, image, &labels, &truth);
        if (const std::string err = detector.detect(image, detections); !err.empty())
            return cmd.failure(QString::fromStdString(err));
        times.push_back(detector.timings().totalMs);
        touchingScenes += anyTouching(scene);
        const auto [truthTo, detTo] = matchOneToOne(truth, detections);
        totalTruth += int(truth.size());
        totalDetections += int(detections.size());
        {
            const QString surface = QString::fromLatin1(toString(scene.surface));
            int usable = 0;
            for (std::size_t t = 0; t < truth.size(); ++t)
                usable += truthTo[t] >= 0 && detections[std::size_t(truthTo[t])].usable();
            usableMatched += usable;
            for (const QString& c :
                 {surface, scene.shadows ? QStringLiteral("shadows") : QString()}) {
                if (c.isEmpty())
                    continue;
                perCase[c].tests += int(truth.size());
                perCase[c].usable += usable;
            }
            for (const SceneDistractor& dis : scene.distractors)
                ++perDistractor[QString::fromLatin1(toString(dis.kind))][0];
            for (std::size_t k = 0; k < detections.size(); ++k) {
                if (detTo[k] >= 0 || !detections[k].usable())
                    continue;
                ++falseFruit;
                const auto onTable = camera->pixelToTable(detections[k].centroidPx.x(),
                                                          detections[k].centroidPx.y(), 0.0);
                for (const SceneDistractor& dis : scene.distractors)
                    if (onTable &&
                        (onTable->head<2>() - dis.xyMm).norm() < dis.boundingRadiusMm()) {
                        ++perDistractor[QString::fromLatin1(toString(dis.kind))][1];
                        break;
                    }
            }
        }
        for (std::size_t t = 0; t < truth.size(); ++t) {
            const int cls = table.classify(truth[t].diameterMm);
            if (cls >= 0)
                ++perClass[cls].tests;
            if (truthTo[t] < 0)
                continue;
            ++matched;
            const Detection& d = detections[truthTo[t]];
            if (cls >= 0)
                ++perClass[cls].detected;
            if (d.grade == cls) {
                ++gradedOk;
                if (cls >= 0)
                    ++perClass[cls].graded;
            }
            Detection asPaper = d;
            paperGrader.grade(asPaper);
            const auto truePaper =
                gradeBySensorArea(truth[t].pixels * pixelArea, config->grading.paper);
            if (truePaper && asPaper.grade == int(*truePaper))
                ++paperOk;
            if (d.located) {
                const double e = (d.tableMm - truth[t].centreTableMm).norm();
                if (outlierMm && e > *outlierMm && outliers.size() < 100)
                    outliers.append(outlierEntry(i, spec, *camera, truth[t], e));
                posSq += e * e;
                posMax = std::max(posMax, e);
                const double de = std::abs(d.diameterMm - truth[t].diameterMm);
                diaSum += d.diameterMm - truth[t].diameterMm;
                const double exy = (d.tableMm - truth[t].centreTableMm).head<2>().norm();
                xySq += exy * exy;
                xyMax = std::max(xyMax, exy);
                posSum += d.tableMm - truth[t].centreTableMm;
                diaSq += de * de;
                diaMax = std::max(diaMax, de);
            }
        }
    }
    const double recall = totalTruth ? double(matched) / totalTruth : 1.0;
    const double precision = totalDetections ? double(matched) / totalDetections : 1.0;
    const double gradeAcc = matched ? double(gradedOk) / matched : 0.0;
    const double paperAcc = matched ? double(paperOk) / matched : 0.0;
    const double posRms = matched ? std::sqrt(posSq / matched) : 0.0;
    const double diaRms = matched ? std::sqrt(diaSq / matched) : 0.0;
    const double diaMean = matched ? diaSum / matched : 0.0;
    const double xyRms = matched ? std::sqrt(xySq / matched) : 0.0;
    const Eigen::Vector3d posMean =
        matched ? Eigen::Vector3d(posSum / matched) : Eigen::Vector3d::Zero();
    const double timeMedian = medianOf(times);
    const double timeMax = times.empty() ? 0 : *std::max_element(times.begin(), times.end());

    QJsonObject classes;
    QString text;
    QTextStream ts(&text);
    ts << "eval-vision: " << int(*scenes) << " scenes at " << camera->imageWidth << " x "
       << camera->imageHeight << " (" << touchingScenes << " with touching fruit), " << totalTruth
       << " fruit, " << totalDetections << " detections\n";
    ts << "  class     tests  detected  graded\n";
    for (std::size_t c = 0; c < perClass.size(); ++c) {
        const ClassCount& k = perClass[c];
        classes.insert(QString::fromStdString(table.grades[c].name),
                       QJsonObject{{QStringLiteral("tests"), k.tests},
                                   {QStringLiteral("detected"), k.detected},
                                   {QStringLiteral("graded"), k.graded}});
        ts << "  " << QString::fromStdString(table.grades[c].name).leftJustified(8)
           << QString::number(k.tests).rightJustified(6)
           << QString::number(k.detected).rightJustified(10)
           << QString::number(k.graded).rightJustified(8) << '\n';
    }
    ts << "  recall " << formatNumber(recall, 4) << ", precision " << formatNumber(precision, 4)
       << ", grade accuracy " << formatNumber(gradeAcc, 4) << " (" << toString(config->grading.mode)
       << "), paper-mode grade accuracy " << formatNumber(paperAcc, 4) << '\n';
    ts << "  centre error rms " << formatNumber(posRms, 3) << " mm, max " << formatNumber(posMax, 3)
       << " mm (mean " << formatNumber(posMean.x(), 3) << ", " << formatNumber(posMean.y(), 3)
       << ", " << formatNumber(posMean.z(), 3) << "); diameter error rms "
       << formatNumber(diaRms, 3) << " mm, max " << formatNumber(diaMax, 3) << " mm, mean "
       << formatNumber(diaMean, 3) << " mm\n";
    ts << "  on the table plane (x, y) rms " << formatNumber(xyRms, 3) << " mm, max "
       << formatNumber(xyMax, 3) << " mm\n";
    for (const QJsonValue& o : outliers)
        ts << "  outlier: " << formatNumber(o[QStringLiteral("error_mm")].toDouble(), 2)
           << " mm, fruit " << o[QStringLiteral("fruit_id")].toInt() << " of sorter-cli "
           << o[QStringLiteral("render")].toString() << '\n';
    QJsonObject cases, distractorsJson;
    ts << "  usable (unflagged) recall "
       << formatNumber(totalTruth ? double(usableMatched) / totalTruth : 1.0, 4)
       << ", usable detections of no fruit " << falseFruit << '\n';
    for (const auto& [name, c] : perCase) {
        cases.insert(name, QJsonObject{{QStringLiteral("tests"), c.tests},
                                       {QStringLiteral("usable"), c.usable},
                                       {QStringLiteral("recall"),
                                        c.tests ? double(c.usable) / c.tests : 1.0}});
        if (realistic)
            ts << "  case " << name.leftJustified(9) << ": " << c.usable << " of " << c.tests
               << " fruit found usable\n";
    }
    for (const auto& [name, c] : perDistractor) {
        distractorsJson.insert(name, QJsonObject{{QStringLiteral("placed"), c[0]},
                                                 {QStringLiteral("taken_for_fruit"), c[1]}});
        ts << "  distractor " << name.leftJustified(8) << ": " << c[0] << " placed, " << c[1]
           << " taken for fruit\n";
    }
    ts << "  detection time median " << formatNumber(timeMedian, 2) << " ms, max "
       << formatNumber(timeMax, 2) << " ms\n";

    QJsonObject o{
        {QStringLiteral("usable_recall"), totalTruth ? double(usableMatched) / totalTruth : 1.0},
        {QStringLiteral("false_fruit"), falseFruit},
        {QStringLiteral("cases"), cases},
        {QStringLiteral("distractors"), distractorsJson},
        {QStringLiteral("scenes"), int(*scenes)},
        {QStringLiteral("size"), QJsonArray{camera->imageWidth, camera->imageHeight}},
        {QStringLiteral("touching_scenes"), touchingScenes},
        {QStringLiteral("fruits"), totalTruth},
        {QStringLiteral("detections"), totalDetections},
        {QStringLiteral("matched"), matched},
        {QStringLiteral("detection_recall"), recall},
        {QStringLiteral("detection_precision"), precision},
        {QStringLiteral("grade_accuracy"), gradeAcc},
        {QStringLiteral("mode"), QString::fromLatin1(toString(config->grading.mode))},
        {QStringLiteral("paper_grade_accuracy"), paperAcc},
        {QStringLiteral("position_error_mm"),
         QJsonObject{{QStringLiteral("rms"), posRms},
                     {QStringLiteral("max"), posMax},
                     {QStringLiteral("mean"), toJson(posMean)}}},
        {QStringLiteral("position_error_xy_mm"),
         QJsonObject{{QStringLiteral("rms"), xyRms}, {QStringLiteral("max"), xyMax}}},
        {QStringLiteral("diameter_error_mm"), QJsonObject{{QStringLiteral("rms"), diaRms},
                                                          {QStringLiteral("max"), diaMax},
                                                          {QStringLiteral("mean"), diaMean}}},
        {QStringLiteral("per_class"), classes},
        {QStringLiteral("outliers"), outliers},
        {QStringLiteral("detect_ms"),
         QJsonObject{{QStringLiteral("median"), timeMedian}, {QStringLiteral("max"), timeMax}}}};
    return cmd.success(o, text);
}

} // namespace sorter::cli
