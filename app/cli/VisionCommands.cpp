// sorter-cli render-scene and detect.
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

void addRenderSceneOptions(Command& cmd) {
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
    cmd.addOption({QStringLiteral("vary-ripeness"),
                   QStringLiteral("Tomatoes of the six USDA colour stages with mottled skins, "
                                  "oranges green to deep orange; their colour in the truth.")});
    addLightKelvinOption(cmd);
    cmd.addOption({QStringLiteral("grey-card"),
                   QStringLiteral("A 60 x 60 mm neutral grey card in a corner of the table (its "
                                  "pixels in the truth as grey_card_px).")});
    cmd.addOption({QStringLiteral("out"), QStringLiteral("Image file to write (PNG)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("truth"), QStringLiteral("Ground truth JSON to write."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("labels"),
                   QStringLiteral("16-bit PNG of fruit indices (0 = table)."),
                   QStringLiteral("FILE")});
}

// The scene's layout options, checked: seed, fruit, touching pairs, distractors, the table; nullopt
// after a usage error has been reported.
std::optional<SceneSpec> sceneSpecFromOptions(Command& cmd) {
    const auto seed = cmd.number(cmd.value(QStringLiteral("seed")), QStringLiteral("--seed"));
    const auto fruits = seed ? cmd.optionNumber(QStringLiteral("fruits"), 6) : std::nullopt;
    const auto touching = fruits ? cmd.optionNumber(QStringLiteral("touching"), 0) : std::nullopt;
    const auto flat =
        touching ? cmd.optionNumber(QStringLiteral("flattening"), 0.06) : std::nullopt;
    if (!flat)
        return std::nullopt;
    if (*flat < 0 || *flat > 0.5) {
        cmd.usageError(QStringLiteral("--flattening must be between 0 and 0.5"));
        return std::nullopt;
    }
    if (*seed < 0 || *fruits < 0 || *fruits > 200 || *touching < 0 || 2 * *touching > *fruits) {
        cmd.usageError(QStringLiteral(
            "need --seed >= 0, 0 <= --fruits <= 200 and 2 x --touching <= --fruits"));
        return std::nullopt;
    }
    SceneSpec spec;
    spec.seed = static_cast<std::uint64_t>(*seed);
    spec.fruits = int(*fruits);
    spec.touchingPairs = int(*touching);
    spec.maxFlattening = *flat;
    spec.varyLighting = spec.varyNoise = cmd.isSet(QStringLiteral("vary"));
    const auto distractors = cmd.optionNumber(QStringLiteral("distractors"), 0);
    const auto lamps = distractors ? cmd.optionNumber(QStringLiteral("lamps"), 0) : std::nullopt;
    if (!lamps)
        return std::nullopt;
    if (*distractors < 0 || *distractors > 50 || *lamps < 0 || *lamps > 10) {
        cmd.usageError(QStringLiteral("need 0 <= --distractors <= 50 and 0 <= --lamps <= 10"));
        return std::nullopt;
    }
    spec.distractors = int(*distractors);
    spec.lampReflections = int(*lamps);
    spec.shadows = cmd.isSet(QStringLiteral("shadows"));
    spec.anyRipeness = cmd.isSet(QStringLiteral("ripeness"));
    spec.varyRipeness = cmd.isSet(QStringLiteral("vary-ripeness"));
    spec.greyCard = cmd.isSet(QStringLiteral("grey-card"));
    if (!lightKelvinFromOptions(cmd, spec.lightKelvin))
        return std::nullopt;
    if (cmd.isSet(QStringLiteral("surface"))) {
        const QString surface = cmd.value(QStringLiteral("surface"));
        if (surface == QLatin1String("plain"))
            spec.surface = TableSurface::Plain;
        else if (surface == QLatin1String("concrete"))
            spec.surface = TableSurface::Concrete;
        else if (surface == QLatin1String("granite"))
            spec.surface = TableSurface::Granite;
        else {
            cmd.usageError(QStringLiteral("--surface must be plain, concrete or granite"));
            return std::nullopt;
        }
    }
    const QString kind = cmd.isSet(QStringLiteral("fruit")) ? cmd.value(QStringLiteral("fruit"))
                                                            : QStringLiteral("tomato");
    if (kind == QLatin1String("mixed"))
        spec.mixedKinds = true;
    else if (const auto k = fruitKindFromString(kind.toStdString()))
        spec.kind = *k;
    else {
        cmd.usageError(QStringLiteral("--fruit must be tomato, orange or mixed"));
        return std::nullopt;
    }
    return spec;
}

// Light, noise and blur given explicitly, over what the scene drew (explicit settings win over
// --vary); false after a usage error has been reported.
bool applyLookOptions(Command& cmd, Scene& scene) {
    const auto light = cmd.optionNumber(QStringLiteral("light"), scene.lighting.level);
    const auto gradient =
        light ? cmd.optionNumber(QStringLiteral("gradient"), scene.lighting.gradientPerMm.x() * 100)
              : std::nullopt;
    const auto noise =
        gradient ? cmd.optionNumber(QStringLiteral("noise"), scene.noiseSigma) : std::nullopt;
    const auto blur =
        noise ? cmd.optionNumber(QStringLiteral("blur"), scene.blurSigmaPx) : std::nullopt;
    if (!blur)
        return false;
    if (*light <= 0 || *light > 4 || std::abs(*gradient) > 0.5 || *noise < 0 || *noise > 60 ||
        *blur < 0 || *blur > 20) {
        cmd.usageError(
            QStringLiteral("need 0 < --light <= 4, |--gradient| <= 0.5, 0 <= --noise <= 60 and "
                           "0 <= --blur <= 20"));
        return false;
    }
    scene.lighting.level = *light;
    if (cmd.isSet(QStringLiteral("gradient")))
        scene.lighting.gradientPerMm = Eigen::Vector2d(*gradient / 100.0, 0.0);
    scene.noiseSigma = *noise;
    scene.blurSigmaPx = *blur;
    return true;
}

// The truth of a rendered scene, as render-scene prints and writes it (the keys are a contract).
// The truth of a fruit's colour as the camera sees its skin (null for a plain skin).
QJsonValue skinTruthJson(const SkinTruth& t, FruitKind kind) {
    if (!t.known)
        return QJsonValue();
    const ColourConfig names =
        kind == FruitKind::Tomato ? ColourConfig{} : ColourConfig::forOranges();
    QJsonObject share;
    for (int k = 0; k < kColourClasses; ++k)
        share.insert(QString::fromStdString(names.classNames[std::size_t(k)]),
                     t.share[std::size_t(k)]);
    return QJsonObject{
        {QStringLiteral("lab"), QJsonArray{t.lab[0], t.lab[1], t.lab[2]}},
        {QStringLiteral("share"), share},
        {QStringLiteral("stage"), QString::fromLatin1(toString(TomatoStage(t.stage)))},
        {QStringLiteral("cci"), t.cci}};
}

QJsonObject sceneTruthJson(const Scene& scene, const std::vector<FruitTruth>& truth,
                           const SceneSpec& spec, const CameraModel& camera, const QString& out) {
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
                                                   t.boundingBox.width, t.boundingBox.height}},
            {QStringLiteral("colour"), skinTruthJson(t.skin, t.kind)}});
    }
    QJsonArray distractorsJson;
    for (const SceneDistractor& d : scene.distractors) {
        const auto px = camera.tableToPixel({d.xyMm.x(), d.xyMm.y(), 0.0});
        distractorsJson.append(QJsonObject{
            {QStringLiteral("kind"), QString::fromLatin1(toString(d.kind))},
            {QStringLiteral("centre_mm"), QJsonArray{d.xyMm.x(), d.xyMm.y()}},
            {QStringLiteral("length_mm"), d.lengthMm},
            {QStringLiteral("width_mm"), d.widthMm},
            {QStringLiteral("centroid_px"), px ? QJsonValue(toJson(*px)) : QJsonValue()}});
    }
    const auto card = greyCardPixels(scene, camera);
    return QJsonObject{{QStringLiteral("distractors"), distractorsJson},
                       {QStringLiteral("grey_card_px"),
                        card
                            ? QJsonValue(QJsonArray{(*card)[0], (*card)[1], (*card)[2], (*card)[3]})
                            : QJsonValue()},
                       {QStringLiteral("surface"), QString::fromLatin1(toString(scene.surface))},
                       {QStringLiteral("seed"), double(spec.seed)},
                       {QStringLiteral("image"), out},
                       {QStringLiteral("size"), QJsonArray{camera.imageWidth, camera.imageHeight}},
                       {QStringLiteral("camera_height_mm"), camera.heightAboveTableMm()},
                       {QStringLiteral("noise_sigma"), scene.noiseSigma},
                       {QStringLiteral("blur_sigma_px"), scene.blurSigmaPx},
                       {QStringLiteral("lighting_level"), scene.lighting.level},
                       {QStringLiteral("fruits"), fruitsJson}};
}

// A photo of the empty table as the detector's background; an error naming the file, if any.
QString learnBackground(Detector& detector, const QString& emptyPath, const QString& path,
                        const cv::Size& size) {
    const Result<cv::Mat> empty = readColorImage(emptyPath.toStdString());
    if (!empty)
        return QString::fromStdString(empty.error());
    if (empty->size() != size)
        return QStringLiteral("%1 is %2 x %3 but %4 is %5 x %6: the empty table must come from "
                              "the same camera, at the same size and orientation")
            .arg(emptyPath)
            .arg(empty->cols)
            .arg(empty->rows)
            .arg(path)
            .arg(size.width)
            .arg(size.height);
    if (const std::string err = detector.setBackground(empty.value()); !err.empty())
        return emptyPath + QStringLiteral(": ") + QString::fromStdString(err);
    return {};
}

// What detect found in one photo, and how long it took.
struct DetectedImage {
    QString path;
    cv::Size size;
    ImageInfo exif;
    const PhotoCamera& camera;
    const std::vector<Detection>& detections;
    double elapsedMs; // the median over the runs
    int runs;
};

QString detectText(const DetectedImage& r, const Detector& detector) {
    QString text;
    QTextStream ts(&text);
    ts << r.detections.size() << " fruit in " << r.path << " (" << r.size.width << " x "
       << r.size.height << (r.exif.turned ? ", turned by its EXIF orientation" : "") << "), "
       << r.camera.kind << " camera";
    if (r.camera.model.generic)
        ts << " (" << formatNumber(r.camera.model.focal35Mm, 0) << " mm equivalent, "
           << r.camera.focalSource << ")";
    if (!r.camera.model.metric)
        ts << ", no scale: sizes in px (give --px-per-mm or --calib for mm)";
    ts << ":\n";
    for (const Detection& d : r.detections) {
        ts << "  " << QString::fromStdString(detector.gradeName(d)).leftJustified(8) << " at ("
           << formatNumber(d.centroidPx.x(), 1) << ", " << formatNumber(d.centroidPx.y(), 1)
           << ") px, N " << formatNumber(d.pixels, 0) << ", D " << formatNumber(d.diameterPx, 1)
           << " px";
        if (!r.camera.model.generic)
            ts << ", S " << formatNumber(d.sensorAreaMm2, 4) << " mm^2";
        if (d.located)
            ts << ", D " << formatNumber(d.diameterMm, 1) << " mm, centre ("
               << formatNumber(d.tableMm.x(), 1) << ", " << formatNumber(d.tableMm.y(), 1) << ", "
               << formatNumber(d.tableMm.z(), 1) << ") mm";
        if (d.colour.measured) {
            const ColourConfig& cc = detector.config().colour;
            ts << ", " << toString(d.colour.stage) << " (";
            for (int k = 0; k < kColourClasses; ++k)
                ts << (k ? " " : "") << QString::fromStdString(cc.classNames[std::size_t(k)]) << ' '
                   << formatNumber(d.colour.share[std::size_t(k)], 2);
            ts << "), L*a*b* " << formatNumber(d.colour.lab.L, 1) << ' '
               << formatNumber(d.colour.lab.a, 1) << ' ' << formatNumber(d.colour.lab.b, 1)
               << ", CCI " << formatNumber(d.colour.cci, 1);
        }
        for (const std::string& f : flagNames(d.flags))
            ts << " [" << QString::fromStdString(f) << "]";
        ts << '\n';
    }
    if (detector.config().colour.greyCardPx) {
        const WhiteBalance& wb = detector.whiteBalance();
        if (wb.fromCard)
            ts << "white balance: from the grey card (L* " << formatNumber(wb.card.lab.L, 1)
               << ", a* " << formatNumber(wb.card.lab.a, 1) << ", b* "
               << formatNumber(wb.card.lab.b, 1) << " as seen)\n";
        else
            ts << "warning: " << QString::fromStdString(wb.card.reason) << '\n';
    }
    if (detector.whiteBalance().fromReference &&
        detector.whiteBalance().driftDeltaE > detector.config().colour.driftWarnDeltaE)
        ts << "warning: the table's colour is "
           << formatNumber(detector.whiteBalance().driftDeltaE, 1)
           << " Delta E from its calibrated colour: the light has changed (colours are balanced "
              "from the table; calibrate the table's colour again if the new light stays)\n";
    ts << "detection: " << formatNumber(r.elapsedMs, 2) << " ms" << (r.runs > 1 ? " (median)" : "")
       << '\n';
    return text;
}

// The JSON report of detect (the keys are a contract: see the README).
QJsonObject detectJson(const DetectedImage& r, const Detector& detector,
                       const DetectorConfig& config) {
    QJsonArray list;
    for (const Detection& d : r.detections)
        list.append(detectionJson(d, detector));
    const DetectionTimings& t = detector.timings();
    return QJsonObject{
        {QStringLiteral("image"), r.path},
        {QStringLiteral("image_size"), QJsonArray{r.size.width, r.size.height}},
        {QStringLiteral("exif_orientation"), r.exif.exifOrientation},
        {QStringLiteral("camera"), r.camera.kind},
        {QStringLiteral("background"),
         detector.usedBackground() ? QStringLiteral("learned") : QStringLiteral("table_colours")},
        {QStringLiteral("camera_model"), photoCameraJson(r.camera)},
        {QStringLiteral("mode"), QString::fromLatin1(toString(config.grading.mode))},
        {QStringLiteral("white_balance"),
         whiteBalanceJson(detector.whiteBalance(), config.colour.greyCardPx.has_value())},
        {QStringLiteral("detections"), list},
        {QStringLiteral("elapsed_ms"), r.elapsedMs},
        {QStringLiteral("runs"), r.runs},
        {QStringLiteral("timings_ms"), QJsonObject{{QStringLiteral("reduce"), t.reduceMs},
                                                   {QStringLiteral("feature"), t.featureMs},
                                                   {QStringLiteral("median"), t.medianMs},
                                                   {QStringLiteral("equalize"), t.equalizeMs},
                                                   {QStringLiteral("segment"), t.segmentMs},
                                                   {QStringLiteral("contours"), t.contoursMs},
                                                   {QStringLiteral("measure"), t.measureMs}}}};
}

} // namespace

int runRenderScene(const QStringList& args) {
    Command cmd(QStringLiteral("render-scene"),
                QStringLiteral(
                    "sorter-cli render-scene --seed N [--fruits K] [--touching K2] [--size WxH] "
                    "[--fruit tomato|orange|mixed] [--vary] [--camera-height MM] --out scene.png "
                    "[--truth truth.json] [--json]"),
                args);
    addRenderSceneOptions(cmd);
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("seed")) || !cmd.isSet(QStringLiteral("out")))
        return cmd.usageError(QStringLiteral("--seed and --out are required"));
    const auto spec = sceneSpecFromOptions(cmd);
    if (!spec)
        return kExitUsage;
    int code = kExitOk;
    const auto camera = renderCameraFromOptions(cmd, code);
    if (!camera)
        return code;

    Scene scene = generateScene(*spec, *camera);
    if (!applyLookOptions(cmd, scene))
        return kExitUsage;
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
    const QJsonObject truthJson = sceneTruthJson(scene, truth, *spec, *camera, out);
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
    cmd.addOption({QStringLiteral("white-from"),
                   QStringLiteral("A photo of the table under the light the colours are to be "
                                  "read in (at calibration): the frame is white-balanced back to "
                                  "the table's colour in it."),
                   QStringLiteral("PHOTO")});
    cmd.addOption({QStringLiteral("grey-card"),
                   QStringLiteral("A neutral grey card lies on the table, within this rectangle "
                                  "(pixels x,y,w,h): the skin's colour is balanced from it."),
                   QStringLiteral("X,Y,W,H")});
    if (!cmd.parse(1, 1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    int code = kExitOk;
    auto config = detectorFromOptions(cmd, GradingMode::Paper, code);
    if (!config)
        return code;
    if (cmd.isSet(QStringLiteral("grey-card"))) {
        const QStringList parts = cmd.value(QStringLiteral("grey-card")).split(QLatin1Char(','));
        std::array<int, 4> v{};
        bool ok = parts.size() == 4;
        for (int i = 0; ok && i < 4; ++i)
            v[std::size_t(i)] = parts[i].trimmed().toInt(&ok);
        if (!ok || v[0] < 0 || v[1] < 0 || v[2] < 4 || v[3] < 4)
            return cmd.usageError(QStringLiteral("--grey-card must be x,y,w,h in pixels, x and y "
                                                 "at least 0, w and h at least 4"));
        config->colour.greyCardPx = cv::Rect(v[0], v[1], v[2], v[3]);
    }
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
    if (const auto& card = config->colour.greyCardPx;
        card && (*card & cv::Rect(0, 0, image->cols, image->rows)) != *card)
        return cmd.failure(QStringLiteral("the grey card's rectangle %1,%2,%3,%4 leaves the %5 x "
                                          "%6 picture: give one inside it")
                               .arg(card->x)
                               .arg(card->y)
                               .arg(card->width)
                               .arg(card->height)
                               .arg(image->cols)
                               .arg(image->rows));

    Detector detector(camera->model, *config);
    if (cmd.isSet(QStringLiteral("background")))
        if (const QString err = learnBackground(detector, cmd.value(QStringLiteral("background")),
                                                path, image->size());
            !err.isEmpty())
            return cmd.failure(err);
    if (cmd.isSet(QStringLiteral("white-from"))) {
        const QString whitePath = cmd.value(QStringLiteral("white-from"));
        const Result<cv::Mat> table = readColorImage(whitePath.toStdString());
        if (!table)
            return cmd.failure(QString::fromStdString(table.error()));
        const auto white = detector.measureTableWhite(table.value());
        if (!white)
            return cmd.failure(whitePath + QStringLiteral(": the table's colour cannot be read "
                                                          "from it (give a photo of the table)"));
        DetectorConfig balanced = detector.config();
        balanced.colour.tableWhite = *white;
        detector.setConfig(balanced);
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
    const double elapsed = medianOf(times);
    const DetectedImage result{path,       image->size(), exif,        *camera,
                               detections, elapsed,       int(*repeat)};
    return cmd.success(detectJson(result, detector, *config), detectText(result, detector));
}

} // namespace sorter::cli
