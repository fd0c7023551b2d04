// Options and JSON shared by detect, eval-vision and eval-real.
#include "VisionOptions.h"

#include "Models.h"

#include <QJsonArray>
#include <cmath>

namespace sorter::cli {

void addDetectorOptions(Command& cmd) {
    addGradingOptions(cmd);
    cmd.addOption({QStringLiteral("equalize"),
                   QStringLiteral("Histogram equalisation: none (default), global or clahe."),
                   QStringLiteral("HOW")});
    cmd.addOption({QStringLiteral("median"),
                   QStringLiteral("Median filter aperture, 0 = off (default 3)."),
                   QStringLiteral("K")});
    cmd.addOption({QStringLiteral("no-split"), QStringLiteral("Do not separate touching fruit.")});
}

std::optional<DetectorConfig> detectorFromOptions(Command& cmd, GradingMode defaultMode,
                                                  int& exitCode) {
    const auto grading = gradingFromOptions(cmd, defaultMode, exitCode);
    if (!grading)
        return std::nullopt;
    DetectorConfig c;
    c.grading = grading->grading;
    c.shape = grading->shape;
    const auto median = cmd.optionNumber(QStringLiteral("median"), c.medianAperture);
    if (!median) {
        exitCode = kExitUsage;
        return std::nullopt;
    }
    c.medianAperture = int(*median);
    c.separateTouching = !cmd.isSet(QStringLiteral("no-split"));
    if (cmd.isSet(QStringLiteral("equalize"))) {
        const QString e = cmd.value(QStringLiteral("equalize"));
        if (e == QLatin1String("none"))
            c.equalization = Equalization::None;
        else if (e == QLatin1String("global"))
            c.equalization = Equalization::Global;
        else if (e == QLatin1String("clahe"))
            c.equalization = Equalization::Clahe;
        else {
            exitCode = cmd.usageError(QStringLiteral("--equalize must be none, global or clahe"));
            return std::nullopt;
        }
    }
    if (const std::string bad = c.validate(); !bad.empty()) {
        exitCode = cmd.usageError(QString::fromStdString(bad));
        return std::nullopt;
    }
    return c;
}

void addPhotoCameraOptions(Command& cmd) {
    cmd.addOption({QStringLiteral("camera"),
                   QStringLiteral("uncalibrated (default without --calib: the photo's own generic "
                                  "model) or paper (the paper's camera)."),
                   QStringLiteral("KIND")});
    cmd.addOption({QStringLiteral("px-per-mm"),
                   QStringLiteral("Scale of an uncalibrated photo: pixels per mm on the table "
                                  "where the optical axis meets it."),
                   QStringLiteral("P")});
}

std::optional<PhotoCamera> photoCameraFromOptions(Command& cmd, const cv::Size& frame,
                                                  const ImageInfo& exif, int& exitCode) {
    const QString kind = cmd.value(QStringLiteral("camera"));
    if (cmd.isSet(QStringLiteral("camera")) && kind != QLatin1String("uncalibrated") &&
        kind != QLatin1String("paper")) {
        exitCode = cmd.usageError(QStringLiteral("--camera must be uncalibrated or paper"));
        return std::nullopt;
    }
    const bool paperOptions =
        cmd.isSet(QStringLiteral("camera-height")) || cmd.isSet(QStringLiteral("size"));
    const bool calibrated = cmd.isSet(QStringLiteral("calib"));
    const bool generic = kind == QLatin1String("uncalibrated") ||
                         (!cmd.isSet(QStringLiteral("camera")) && !calibrated && !paperOptions);
    if (generic && (calibrated || paperOptions)) {
        exitCode = cmd.usageError(QStringLiteral(
            "--camera uncalibrated takes no --calib, --camera-height or --size: give its scale "
            "with --px-per-mm"));
        return std::nullopt;
    }
    if (!generic && cmd.isSet(QStringLiteral("px-per-mm"))) {
        exitCode = cmd.usageError(QStringLiteral(
            "--px-per-mm is the scale of an uncalibrated photo; this camera has its own"));
        return std::nullopt;
    }
    if (!generic) {
        auto camera = cameraFromOptions(cmd, exitCode);
        if (!camera)
            return std::nullopt;
        return PhotoCamera{*camera,
                           calibrated ? QStringLiteral("calibrated") : QStringLiteral("paper"),
                           QString()};
    }
    const double focal = exif.focal35Mm > 0 ? exif.focal35Mm : CameraModel::kAssumedFocal35Mm;
    PhotoCamera out{CameraModel::genericFor(frame.width, frame.height, focal),
                    QStringLiteral("uncalibrated"),
                    exif.focal35Mm > 0 ? QStringLiteral("exif") : QStringLiteral("assumed")};
    if (cmd.isSet(QStringLiteral("px-per-mm"))) {
        const auto scale =
            cmd.number(cmd.value(QStringLiteral("px-per-mm")), QStringLiteral("--px-per-mm"));
        if (!scale) {
            exitCode = kExitUsage;
            return std::nullopt;
        }
        if (!(*scale > 0.01 && *scale < 1000)) {
            exitCode = cmd.usageError(QStringLiteral("--px-per-mm must be between 0.01 and 1000"));
            return std::nullopt;
        }
        out.model = out.model.withScale(*scale);
    }
    return out;
}

QJsonObject photoCameraJson(const PhotoCamera& c) {
    const CameraModel& m = c.model;
    QJsonObject o{{QStringLiteral("fx"), m.fx},
                  {QStringLiteral("fy"), m.fy},
                  {QStringLiteral("cx"), m.cx},
                  {QStringLiteral("cy"), m.cy}};
    o.insert(QStringLiteral("focal_35mm"), m.generic ? QJsonValue(m.focal35Mm) : QJsonValue());
    o.insert(QStringLiteral("focal_source"), m.generic ? QJsonValue(c.focalSource) : QJsonValue());
    o.insert(QStringLiteral("px_per_mm"), m.metric ? QJsonValue(m.pxPerMmOnAxis()) : QJsonValue());
    o.insert(QStringLiteral("camera_height_mm"),
             m.metric ? QJsonValue(m.heightAboveTableMm()) : QJsonValue());
    return o;
}

void addLightKelvinOption(Command& cmd) {
    cmd.addOption({QStringLiteral("light-kelvin"),
                   QStringLiteral("The light's colour temperature, 2000 - 10000 K (default: the "
                                  "daylight the camera is balanced for)."),
                   QStringLiteral("K")});
}

bool lightKelvinFromOptions(Command& cmd, double& kelvin) {
    if (!cmd.isSet(QStringLiteral("light-kelvin")))
        return true;
    const auto k =
        cmd.number(cmd.value(QStringLiteral("light-kelvin")), QStringLiteral("--light-kelvin"));
    if (!k)
        return false;
    if (*k < 2000 || *k > 10000) {
        cmd.usageError(QStringLiteral("--light-kelvin must be between 2000 and 10000"));
        return false;
    }
    kelvin = *k;
    return true;
}

QJsonValue colourJson(const ColourMeasurement& c, const ColourConfig& config) {
    if (!c.measured)
        return QJsonValue();
    QJsonObject share;
    for (int k = 0; k < kColourClasses; ++k)
        share.insert(QString::fromStdString(config.classNames[std::size_t(k)]),
                     c.share[std::size_t(k)]);
    return QJsonObject{
        {QStringLiteral("lab"), QJsonArray{c.lab.L, c.lab.a, c.lab.b}},
        {QStringLiteral("hue_deg"), c.hueDeg},
        {QStringLiteral("chroma"), c.chroma},
        {QStringLiteral("share"), share},
        {QStringLiteral("stage"), QString::fromLatin1(toString(c.stage))},
        {QStringLiteral("cci"), std::isfinite(c.cci) ? QJsonValue(c.cci) : QJsonValue()},
        {QStringLiteral("samples"), c.samples}};
}

QJsonObject whiteBalanceJson(const WhiteBalance& wb, bool cardSet) {
    const QJsonValue card =
        cardSet ? QJsonValue(QJsonObject{
                      {QStringLiteral("usable"), wb.card.usable},
                      {QStringLiteral("lab"),
                       wb.card.samples > 0
                           ? QJsonValue(QJsonArray{wb.card.lab.L, wb.card.lab.a, wb.card.lab.b})
                           : QJsonValue()},
                      {QStringLiteral("spread"), wb.card.spread},
                      {QStringLiteral("samples"), wb.card.samples},
                      {QStringLiteral("reason"),
                       wb.card.usable ? QJsonValue()
                                      : QJsonValue(QString::fromStdString(wb.card.reason))}})
                : QJsonValue();
    if (!wb.valid)
        return QJsonObject{{QStringLiteral("valid"), false}, {QStringLiteral("grey_card"), card}};
    return QJsonObject{
        {QStringLiteral("valid"), true},
        {QStringLiteral("source"), wb.fromCard        ? QStringLiteral("grey_card")
                                   : wb.fromReference ? QStringLiteral("table_calibration")
                                                      : QStringLiteral("table")},
        {QStringLiteral("gains"), QJsonArray{wb.gains.x(), wb.gains.y(), wb.gains.z()}},
        {QStringLiteral("table_lab"), QJsonArray{wb.table.L, wb.table.a, wb.table.b}},
        {QStringLiteral("from_reference"), wb.fromReference},
        {QStringLiteral("drift_delta_e"),
         wb.fromReference ? QJsonValue(wb.driftDeltaE) : QJsonValue()},
        {QStringLiteral("grey_card"), card}};
}

QJsonObject detectionJson(const Detection& d, const Detector& detector) {
    QJsonArray flags;
    for (const std::string& f : flagNames(d.flags))
        flags.append(QString::fromStdString(f));
    QJsonObject o{{QStringLiteral("centroid_px"), toJson(d.centroidPx)},
                  {QStringLiteral("pixels"), d.pixels},
                  {QStringLiteral("diameter_px"), d.diameterPx},
                  {QStringLiteral("aspect"), d.aspect},
                  {QStringLiteral("solidity"), d.solidity},
                  {QStringLiteral("ellipse_residual"), d.ellipseResidual},
                  {QStringLiteral("hue_deg"), d.hueDeg},
                  {QStringLiteral("chroma"), d.chroma},
                  {QStringLiteral("fruit_colour_share"), d.fruitColourShare},
                  {QStringLiteral("grade"), QString::fromStdString(detector.gradeName(d))},
                  {QStringLiteral("color"), colorName(d.color)},
                  {QStringLiteral("flags"), flags},
                  {QStringLiteral("confidence"), d.confidence}};
    // The sensor's area only where the sensor is known (not for an uncalibrated photo).
    o.insert(QStringLiteral("sensor_area_mm2"),
             detector.camera().generic ? QJsonValue() : QJsonValue(d.sensorAreaMm2));
    // The cell's bin (1 to 3) the grade goes to; null for a fruit outside every grade.
    const int bin = detector.config().grading.binOf(d.grade);
    o.insert(QStringLiteral("bin"), bin >= 0 ? QJsonValue(bin + 1) : QJsonValue());
    o.insert(QStringLiteral("table_mm"), d.located ? QJsonValue(toJson(d.tableMm)) : QJsonValue());
    o.insert(QStringLiteral("diameter_mm"), d.located ? QJsonValue(d.diameterMm) : QJsonValue());
    // Centre height over equatorial radius, and its standard deviation when measured (0: taken
    // from --height-ratio).
    o.insert(QStringLiteral("flattening"), d.located ? QJsonValue(d.flattening) : QJsonValue());
    o.insert(QStringLiteral("flattening_sigma"),
             d.located ? QJsonValue(d.flatteningSigma) : QJsonValue());
    o.insert(QStringLiteral("colour"), colourJson(d.colour, detector.config().colour));
    return o;
}

} // namespace sorter::cli
