// sorter-cli locate and grade.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "core/FruitGeometry.h"
#include "core/Grading.h"
#include "io/GradeTableFile.h"

#include <QJsonArray>
#include <QJsonObject>

namespace sorter::cli {
namespace {

QString pointText(const Eigen::Vector3d& p) {
    return QStringLiteral("(%1, %2, %3)")
        .arg(formatNumber(p.x(), 4), formatNumber(p.y(), 4), formatNumber(p.z(), 4));
}

bool insideImage(const CameraModel& cam, double u, double v) {
    // Pixel centres are at integer coordinates: the image covers [-0.5, size - 0.5].
    return u >= -0.5 && v >= -0.5 && u <= cam.imageWidth - 0.5 && v <= cam.imageHeight - 0.5;
}

} // namespace

int runLocate(const QStringList& args) {
    Command cmd(
        QStringLiteral("locate"),
        QStringLiteral("sorter-cli locate U V [--height MM] [--camera-height MM] [--size WxH] "
                       "[--json]"),
        args);
    addCameraOptions(cmd);
    cmd.addOption({QStringLiteral("height"),
                   QStringLiteral("Height of the target plane above the table in mm (default 0)."),
                   QStringLiteral("MM")});
    if (!cmd.parse(2, 2))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    int code = kExitOk;
    const auto camera = cameraFromOptions(cmd, code);
    if (!camera)
        return code;
    const auto u = cmd.number(cmd.positional()[0], QStringLiteral("U"));
    const auto v = u ? cmd.number(cmd.positional()[1], QStringLiteral("V")) : std::nullopt;
    const auto height =
        v ? cmd.optionNumber(QStringLiteral("height"), 0.0, -1000, 5000, "mm") : std::nullopt;
    if (!height)
        return kExitUsage;
    if (!insideImage(*camera, *u, *v))
        return cmd.failure(QStringLiteral("pixel (%1, %2) is outside the %3 x %4 image")
                               .arg(*u)
                               .arg(*v)
                               .arg(camera->imageWidth)
                               .arg(camera->imageHeight));
    const auto p = camera->pixelToTable(*u, *v, *height);
    if (!p)
        return cmd.failure(
            QStringLiteral("the ray through pixel (%1, %2) does not meet the plane %3 mm "
                           "above the table (is the plane above the camera?)")
                .arg(*u)
                .arg(*v)
                .arg(*height));
    const Eigen::Vector2d sensor = camera->pixelToSensorMm(*u, *v);
    QJsonObject o{{QStringLiteral("pixel"), QJsonArray{*u, *v}},
                  {QStringLiteral("height_mm"), *height},
                  {QStringLiteral("table_mm"), toJson(*p)},
                  {QStringLiteral("sensor_mm"), toJson(sensor)},
                  {QStringLiteral("camera_height_mm"), camera->heightAboveTableMm()}};
    return cmd.success(o, QStringLiteral("pixel (%1, %2) at %3 mm above the table: %4 mm\n")
                              .arg(*u)
                              .arg(*v)
                              .arg(*height)
                              .arg(pointText(*p)));
}

namespace {

// Paper mode: the sensor area S = N x pixel area against the thresholds G and M.
int reportPaperGrade(Command& cmd, QJsonObject o, double pixels, double s,
                     const PaperThresholds& t) {
    const SizeClass c = *gradeBySensorArea(s, t); // s > 0: --pixels was checked
    const Rgb rgb = colorOf(c);
    o.insert(QStringLiteral("grade"), QString::fromLatin1(toString(c)));
    o.insert(QStringLiteral("bin"), int(c) + 1); // small, medium, large: bins 1, 2, 3
    o.insert(QStringLiteral("color"), colorName(rgb));
    o.insert(QStringLiteral("color_rgb"), QJsonArray{rgb.r, rgb.g, rgb.b});
    o.insert(QStringLiteral("thresholds_mm2"),
             QJsonObject{{QStringLiteral("G"), t.gMm2}, {QStringLiteral("M"), t.mMm2}});
    return cmd.success(
        o, QStringLiteral("%1 px -> S = %2 mm^2 -> %3 (%4)\n")
               .arg(pixels)
               .arg(formatNumber(s, 6), QString::fromLatin1(toString(c)), colorName(rgb)));
}

// --at U,V, default the principal point; nullopt after an error has been reported (`code` says
// which exit).
std::optional<Eigen::Vector2d> centroidFromOptions(Command& cmd, const CameraModel& camera,
                                                   int& code) {
    Eigen::Vector2d at(camera.cx, camera.cy);
    if (!cmd.isSet(QStringLiteral("at")))
        return at;
    const QStringList parts = cmd.value(QStringLiteral("at")).split(QLatin1Char(','));
    if (parts.size() != 2) {
        code = cmd.usageError(QStringLiteral("--at takes the centroid as U,V"));
        return std::nullopt;
    }
    for (int i = 0; i < 2; ++i) {
        const auto v = cmd.number(parts[i].trimmed(), QStringLiteral("--at"));
        if (!v) {
            code = kExitUsage;
            return std::nullopt;
        }
        at[i] = *v;
    }
    if (!insideImage(camera, at.x(), at.y())) {
        code = cmd.failure(QStringLiteral("centroid (%1, %2) is outside the %3 x %4 image")
                               .arg(at.x())
                               .arg(at.y())
                               .arg(camera.imageWidth)
                               .arg(camera.imageHeight));
        return std::nullopt;
    }
    return at;
}

// Physical mode: the fruit resting on the table that images as N px at the centroid, graded by
// its diameter in the grade table.
int reportPhysicalGrade(Command& cmd, QJsonObject o, double pixels, const CameraModel& camera,
                        const GradingOptions& grading) {
    const GradeTable& table = grading.grading.table;
    int code = kExitOk;
    const std::optional<Eigen::Vector2d> centroid = centroidFromOptions(cmd, camera, code);
    if (!centroid)
        return code;
    const Eigen::Vector2d at = *centroid;
    const auto fruit = measureFruitPixels(camera, at, pixels, grading.shape.mean);
    if (!fruit)
        return cmd.failure(
            QStringLiteral("no fruit resting on the table images as %1 px at (%2, %3): "
                           "check --pixels, --at and --camera-height")
                .arg(pixels)
                .arg(at.x())
                .arg(at.y()));
    if (table.byColour())
        return cmd.usageError(QStringLiteral(
            "grade measures a size from pixels, not a colour: the grade table asks for colour "
            "(use detect on a photo, or a table by size)"));
    const int index = table.classify(fruit->diameterMm);
    const QString name = index >= 0 ? QString::fromStdString(table.grades[index].name)
                                    : QStringLiteral("out_of_grade");
    const Rgb rgb = index >= 0 ? table.grades[index].color : kUngradedColor;
    o.insert(QStringLiteral("grade"), name);
    o.insert(QStringLiteral("bin"),
             index >= 0 ? QJsonValue(table.grades[index].bin + 1) : QJsonValue());
    o.insert(QStringLiteral("color"), colorName(rgb));
    o.insert(QStringLiteral("color_rgb"), QJsonArray{rgb.r, rgb.g, rgb.b});
    o.insert(QStringLiteral("diameter_mm"), fruit->diameterMm);
    o.insert(QStringLiteral("table_mm"), toJson(fruit->centreTableMm));
    o.insert(QStringLiteral("equator_depth_mm"), fruit->equatorDepthMm);
    o.insert(QStringLiteral("grade_table"), QString::fromStdString(table.name));
    o.insert(QStringLiteral("centroid_px"), toJson(at));
    return cmd.success(
        o, QStringLiteral("%1 px at (%2, %3) -> diameter %4 mm, centre %5 mm -> %6 (%7)\n")
               .arg(pixels)
               .arg(at.x())
               .arg(at.y())
               .arg(formatNumber(fruit->diameterMm, 3), pointText(fruit->centreTableMm), name,
                    colorName(rgb)));
}

} // namespace

int runGrade(const QStringList& args) {
    Command cmd(
        QStringLiteral("grade"),
        QStringLiteral("sorter-cli grade --pixels N [--mode paper|physical] [--g MM2] [--m MM2] "
                       "[--at U,V] [--grade-table FILE] [--height-ratio R] [--camera-height MM] "
                       "[--size WxH] [--json]"),
        args);
    addCameraOptions(cmd);
    cmd.addOption({QStringLiteral("pixels"), QStringLiteral("Pixel count N of the fruit's blob."),
                   QStringLiteral("N")});
    addGradingOptions(cmd);
    cmd.addOption(
        {QStringLiteral("at"),
         QStringLiteral("Centroid of the blob in px (physical mode; default the principal "
                        "point)."),
         QStringLiteral("U,V")});
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("pixels")))
        return cmd.usageError(QStringLiteral("--pixels N is required"));
    // At most the largest image read (InputLimits::kImagePixels).
    const auto pixels =
        cmd.number(cmd.value(QStringLiteral("pixels")), QStringLiteral("--pixels"), 0, 120e6, "px");
    if (!pixels)
        return kExitUsage;
    if (*pixels <= 0)
        return cmd.usageError(QStringLiteral("--pixels must be a positive pixel count"));
    int code = kExitOk;
    const auto camera = cameraFromOptions(cmd, code);
    if (!camera)
        return code;
    const auto grading = gradingFromOptions(cmd, GradingMode::Paper, code);
    if (!grading)
        return code;
    const QString mode = QString::fromLatin1(toString(grading->grading.mode));

    const double s = sensorAreaMm2(*pixels, camera->pixelPitchXMm, camera->pixelPitchYMm);
    QJsonObject o{{QStringLiteral("mode"), mode},
                  {QStringLiteral("pixels"), *pixels},
                  {QStringLiteral("sensor_area_mm2"), s}};

    if (grading->grading.mode == GradingMode::Paper)
        return reportPaperGrade(cmd, o, *pixels, s, grading->grading.paper);
    return reportPhysicalGrade(cmd, o, *pixels, *camera, *grading);
}

} // namespace sorter::cli
