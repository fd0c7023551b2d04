// sorter-cli calibrate.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "Progress.h"
#include "calibration/BoardDetector.h"
#include "calibration/BoardRenderer.h"
#include "calibration/Calibrator.h"
#include "calibration/TablePose.h"
#include "calibration/Uncertainty.h"
#include "core/Angles.h"
#include "io/CalibrationFile.h"
#include "io/ImageFile.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTextStream>

#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>

namespace sorter::cli {

namespace {

void addBoardOptions(Command& cmd) {
    cmd.addOption({QStringLiteral("board"),
                   QStringLiteral("Inner corners, columns x rows (e.g. 9x6)."),
                   QStringLiteral("COLSxROWS")});
    cmd.addOption(
        {QStringLiteral("square"), QStringLiteral("Square size in mm."), QStringLiteral("MM")});
}

// Empty optional: the usage error was reported (exit 2).
std::optional<BoardSpec> boardFromOptions(Command& cmd) {
    if (!cmd.isSet(QStringLiteral("board")) || !cmd.isSet(QStringLiteral("square"))) {
        cmd.usageError(QStringLiteral("--board COLSxROWS and --square MM are required"));
        return std::nullopt;
    }
    static const QRegularExpression re(QStringLiteral(R"(^(\d{1,3})[xX](\d{1,3})$)"));
    const auto m = re.match(cmd.value(QStringLiteral("board")));
    if (!m.hasMatch()) {
        cmd.usageError(QStringLiteral("--board must be COLSxROWS of inner corners, e.g. 9x6"));
        return std::nullopt;
    }
    const auto square = cmd.number(cmd.value(QStringLiteral("square")), QStringLiteral("--square"));
    if (!square)
        return std::nullopt;
    const BoardSpec board{{m.captured(1).toInt(), m.captured(2).toInt()}, *square};
    if (const std::string bad = board.validate(); !bad.empty()) {
        cmd.usageError(QString::fromStdString(bad));
        return std::nullopt;
    }
    return board;
}

// The views of the board found in the images: each image read and searched; those that fail
// listed with the reason. An error when the images differ in size (one camera mode at a time).
struct BoardViews {
    std::vector<CalibrationView> views;
    QJsonArray rejected;
    cv::Size size;
};

QString findBoardViews(const QStringList& files, const BoardSpec& board, BoardViews& out,
                       bool quiet) {
    // Read and searched on all cores; the results then taken in the files' order.
    struct Read {
        std::string error;
        cv::Size size;
    };
    std::vector<Read> reads(std::size_t(files.size()));
    Progress progress(QStringLiteral("calibrate"), QStringLiteral("images read"), int(files.size()),
                      quiet);
    std::atomic<int> started{0};
    const std::vector<BoardDetection> found = detectBoards(
        int(files.size()),
        [&files, &reads, &progress, &started](int i) {
            progress.update(started.fetch_add(1) + 1);
            Result<cv::Mat> image = readImage8Bit(files[i].toStdString());
            if (!image) {
                reads[std::size_t(i)].error = image.error();
                return cv::Mat();
            }
            reads[std::size_t(i)].size = image->size();
            return image.value();
        },
        board, BoardSearch::batch());
    QString sizeFrom;
    for (qsizetype i = 0; i < files.size(); ++i) {
        const QString& file = files[i];
        const Read& read = reads[std::size_t(i)];
        if (!read.error.empty()) {
            out.rejected.append(
                QJsonObject{{QStringLiteral("file"), file},
                            {QStringLiteral("reason"), QString::fromStdString(read.error)}});
            continue;
        }
        if (out.size.empty()) {
            out.size = read.size;
            sizeFrom = file;
        } else if (read.size != out.size) {
            return QStringLiteral(
                       "%1 is %2 x %3 but %4 is %5 x %6: calibrate one camera mode at a time")
                .arg(file)
                .arg(read.size.width)
                .arg(read.size.height)
                .arg(sizeFrom)
                .arg(out.size.width)
                .arg(out.size.height);
        }
        const BoardDetection& d = found[std::size_t(i)];
        if (!d.found) {
            out.rejected.append(
                QJsonObject{{QStringLiteral("file"), file},
                            {QStringLiteral("reason"), QString::fromStdString(d.reason)}});
            continue;
        }
        out.views.push_back({file.toStdString(), d.corners});
    }
    return {};
}

// calibrate's JSON report (the keys are a contract: see the README).
QJsonObject calibrationJson(const CalibrationResult& r, const cv::Size& size, int viewsFound,
                            const QJsonArray& rejected, double elapsedMs) {
    QJsonArray perView, dist;
    for (double e : r.perViewRmsPx)
        perView.append(e);
    for (double k : r.dist)
        dist.append(k);
    static const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
    QJsonObject stdDev;
    for (int i = 0; i < 9; ++i)
        stdDev.insert(QLatin1String(names[i]), r.stdDev[i]);
    // Bouguet's form, as the paper prints it: fc, cc, alpha, kc with three-sigma uncertainties.
    QJsonObject bouguet{
        {QStringLiteral("fc"), QJsonArray{r.fx, r.fy}},
        {QStringLiteral("cc"), QJsonArray{r.cx, r.cy}},
        {QStringLiteral("alpha"), 0.0},
        {QStringLiteral("kc"), dist},
        {QStringLiteral("fc_3sigma"), QJsonArray{3 * r.stdDev[0], 3 * r.stdDev[1]}},
        {QStringLiteral("cc_3sigma"), QJsonArray{3 * r.stdDev[2], 3 * r.stdDev[3]}},
        {QStringLiteral("kc_3sigma"), QJsonArray{3 * r.stdDev[4], 3 * r.stdDev[5], 3 * r.stdDev[6],
                                                 3 * r.stdDev[7], 3 * r.stdDev[8]}}};
    return QJsonObject{{QStringLiteral("image_size"), QJsonArray{size.width, size.height}},
                       {QStringLiteral("views_found"), viewsFound},
                       {QStringLiteral("views_used"), int(r.usedViews.size())},
                       {QStringLiteral("model"), QString::fromLatin1(toString(r.model))},
                       {QStringLiteral("fx"), r.fx},
                       {QStringLiteral("fy"), r.fy},
                       {QStringLiteral("cx"), r.cx},
                       {QStringLiteral("cy"), r.cy},
                       {QStringLiteral("dist"), dist},
                       {QStringLiteral("rms_px"), r.rmsPx},
                       {QStringLiteral("per_view_rms_px"), perView},
                       {QStringLiteral("std"), stdDev},
                       {QStringLiteral("bouguet"), bouguet},
                       {QStringLiteral("rejected"), rejected},
                       {QStringLiteral("elapsed_ms"), elapsedMs}};
}

QString calibrationText(const CalibrationResult& r, const cv::Size& size, int viewsFound,
                        const QJsonArray& rejected, double elapsedMs) {
    QString text;
    QTextStream ts(&text);
    ts << "calibrated " << size.width << " x " << size.height << " from " << r.usedViews.size()
       << " of " << viewsFound << " views (" << toString(r.model) << " model), RMS "
       << formatNumber(r.rmsPx, 4) << " px\n";
    ts << "  fc = [" << formatNumber(r.fx, 3) << "; " << formatNumber(r.fy, 3) << "] +- ["
       << formatNumber(3 * r.stdDev[0], 3) << "; " << formatNumber(3 * r.stdDev[1], 3) << "]\n";
    ts << "  cc = [" << formatNumber(r.cx, 3) << "; " << formatNumber(r.cy, 3) << "] +- ["
       << formatNumber(3 * r.stdDev[2], 3) << "; " << formatNumber(3 * r.stdDev[3], 3) << "]\n";
    ts << "  kc = [";
    for (int i = 0; i < 5; ++i)
        ts << (i ? "; " : "") << formatNumber(r.dist[i], 5);
    ts << "]\n";
    for (const QJsonValue& v : rejected)
        ts << "  rejected " << v[QStringLiteral("file")].toString() << ": "
           << v[QStringLiteral("reason")].toString() << '\n';
    ts << "  " << formatNumber(elapsedMs, 0) << " ms\n";
    return text;
}

// render-board's views: one pose given, N varied views, or the board lying on the table; nullopt
// after a usage error has been reported.
std::optional<std::vector<BoardView>> boardViewsFromOptions(Command& cmd, const CameraModel& camera,
                                                            const BoardSpec& board) {
    const int modes = int(cmd.isSet(QStringLiteral("pose"))) +
                      int(cmd.isSet(QStringLiteral("views"))) +
                      int(cmd.isSet(QStringLiteral("on-table")));
    if (modes != 1) {
        cmd.usageError(QStringLiteral("give exactly one of --pose, --views or --on-table"));
        return std::nullopt;
    }
    if (cmd.isSet(QStringLiteral("pose"))) {
        if (cmd.positional().size() != 6) {
            cmd.usageError(QStringLiteral("--pose takes six numbers: RX RY RZ TX TY TZ"));
            return std::nullopt;
        }
        double p[6];
        for (int i = 0; i < 6; ++i) {
            const auto v = cmd.number(cmd.positional()[i], QStringLiteral("pose"));
            if (!v)
                return std::nullopt;
            p[i] = *v;
        }
        BoardView v;
        v.T_cam_board.linear() = (Eigen::AngleAxisd(degToRad(p[2]), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(degToRad(p[1]), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(degToRad(p[0]), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
        v.T_cam_board.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
        return std::vector<BoardView>{v};
    }
    if (cmd.isSet(QStringLiteral("views"))) {
        const auto n = cmd.number(cmd.value(QStringLiteral("views")), QStringLiteral("--views"));
        const auto seed = n ? cmd.optionNumber(QStringLiteral("seed"), 1) : std::nullopt;
        if (!seed)
            return std::nullopt;
        if (*n < 1 || *n > 200 || *n != std::floor(*n) || *seed < 0 || *seed != std::floor(*seed)) {
            cmd.usageError(
                QStringLiteral("--views must be a whole number from 1 to 200 and --seed a whole "
                               "number >= 0"));
            return std::nullopt;
        }
        return randomBoardViews(camera, board, int(*n), std::uint64_t(*seed));
    }
    const QStringList parts = cmd.value(QStringLiteral("on-table")).split(QLatin1Char(','));
    const auto x = parts.size() == 2 ? cmd.number(parts[0].trimmed(), QStringLiteral("--on-table"))
                                     : std::nullopt;
    const auto y = x ? cmd.number(parts[1].trimmed(), QStringLiteral("--on-table")) : std::nullopt;
    if (!y) {
        if (parts.size() != 2)
            cmd.usageError(QStringLiteral("--on-table takes X,Y in mm"));
        return std::nullopt;
    }
    return std::vector<BoardView>{boardLyingOnTable(camera, Eigen::Vector2d(*x, *y))};
}

// --origin X,Y[,Z]: where the board's first corner lies on the table (0,0,0 when not given);
// nullopt after a usage error has been reported.
std::optional<Eigen::Vector3d> originFromOptions(Command& cmd) {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    if (!cmd.isSet(QStringLiteral("origin")))
        return origin;
    const QStringList parts = cmd.value(QStringLiteral("origin")).split(QLatin1Char(','));
    if (parts.size() != 2 && parts.size() != 3) {
        cmd.usageError(
            QStringLiteral("--origin takes X,Y or X,Y,Z in mm (Z: the board's thickness)"));
        return std::nullopt;
    }
    for (int i = 0; i < int(parts.size()); ++i) {
        const auto v = cmd.number(parts[i].trimmed(), QStringLiteral("--origin"));
        if (!v)
            return std::nullopt;
        origin[i] = *v;
    }
    return origin;
}

void addOriginOption(Command& cmd) {
    cmd.addOption(
        {QStringLiteral("origin"),
         QStringLiteral("Where the board's first corner (top left in the image) lies in the "
                        "table frame, mm; Z is the board's thickness (default 0,0,0)."),
         QStringLiteral("X,Y[,Z]")});
}

// The table's pose from the board lying on the table in `file`, taken into `calib`; its keys in
// `o` and a line in `text`. An error message, or empty.
QString findTablePose(const QString& file, const BoardSpec& board, const Eigen::Vector3d& origin,
                      CalibrationRecord& calib, QJsonObject& o, QString& text) {
    const Result<cv::Mat> image = readImage8Bit(file.toStdString());
    if (!image)
        return QString::fromStdString(image.error());
    if (image->cols != calib.imageWidth || image->rows != calib.imageHeight)
        return QStringLiteral("%1 is %2 x %3 but the calibration is for %4 x %5")
            .arg(file)
            .arg(image->cols)
            .arg(image->rows)
            .arg(calib.imageWidth)
            .arg(calib.imageHeight);
    const BoardDetection d = detectBoard(image.value(), board, BoardSearch::batch());
    if (!d.found)
        return file + QStringLiteral(": ") + QString::fromStdString(d.reason);
    const CameraModel camera = calib.applyTo(CameraModel::paper());
    const Result<TablePose> pose = estimateTablePose(camera, board, d.corners, origin);
    if (!pose)
        return file + QStringLiteral(": ") + QString::fromStdString(pose.error());
    QJsonArray R;
    for (int r = 0; r < 3; ++r)
        R.append(QJsonArray{pose->T_cam_table.linear()(r, 0), pose->T_cam_table.linear()(r, 1),
                            pose->T_cam_table.linear()(r, 2)});
    o.insert(QStringLiteral("R_cam_table"), R);
    o.insert(QStringLiteral("t_cam_table_mm"),
             toJson(Eigen::Vector3d(pose->T_cam_table.translation())));
    o.insert(QStringLiteral("camera_height_mm"), pose->cameraHeightMm);
    o.insert(QStringLiteral("tilt_deg"), pose->tiltDeg);
    o.insert(QStringLiteral("detector"), QString::fromStdString(d.detector));
    calib.hasTablePose = true;
    calib.T_cam_table = pose->T_cam_table;
    text +=
        QStringLiteral("camera %1 mm above the table, tilted %2 deg; corners fit to %3 px RMS\n")
            .arg(formatNumber(pose->cameraHeightMm, 2), formatNumber(pose->tiltDeg, 3),
                 formatNumber(pose->rmsPx, 3));
    o.insert(QStringLiteral("table_rms_px"), pose->rmsPx);
    return {};
}

// The projection uncertainty of a calibration with a covariance: `uncertainty_px` {max, rms,
// worst_pixel}, and `uncertainty_mm` {max, rms} with a table pose; a line each in `text`.
void addUncertainty(const CalibrationRecord& calib, QJsonObject& o, QString& text) {
    const UncertaintyMap map = projectionUncertainty(calib);
    if (map.px.empty())
        return;
    o.insert(QStringLiteral("uncertainty_px"),
             QJsonObject{
                 {QStringLiteral("max"), map.maxPx},
                 {QStringLiteral("rms"), map.rmsPx},
                 {QStringLiteral("worst_pixel"), QJsonArray{map.worstPixel.x, map.worstPixel.y}}});
    text += QStringLiteral("projection uncertainty (1 sigma, worst direction): max %1 px at "
                           "(%2, %3), RMS %4 px over the image\n")
                .arg(formatNumber(map.maxPx, 3))
                .arg(map.worstPixel.x, 0, 'f', 0)
                .arg(map.worstPixel.y, 0, 'f', 0)
                .arg(formatNumber(map.rmsPx, 3));
    if (map.hasMm) {
        o.insert(QStringLiteral("uncertainty_mm"), QJsonObject{{QStringLiteral("max"), map.maxMm},
                                                               {QStringLiteral("rms"), map.rmsMm}});
        text += QStringLiteral("  on the table plane: max %1 mm, RMS %2 mm\n")
                    .arg(formatNumber(map.maxMm, 3), formatNumber(map.rmsMm, 3));
    }
}

// The map drawn into `file` (in mm with a table pose), `uncertainty_map` in `o`: an error
// message, or empty.
QString writeUncertaintyMap(const CalibrationRecord& calib, const QString& file, QJsonObject& o) {
    const UncertaintyMap map = projectionUncertainty(calib);
    if (map.px.empty())
        return QStringLiteral("no uncertainty map: the calibration has no covariance");
    const double aspect = double(calib.imageHeight) / calib.imageWidth;
    const cv::Mat drawn = drawUncertainty(map, cv::Size(800, int(800 * aspect) + 28), map.hasMm);
    if (const std::string err = writeImageAtomically(file.toStdString(), drawn); !err.empty())
        return QString::fromStdString(err);
    o.insert(QStringLiteral("uncertainty_map"), file);
    return {};
}

} // namespace

int runCalibrate(const QStringList& args) {
    Command cmd(
        QStringLiteral("calibrate"),
        QStringLiteral(
            "sorter-cli calibrate --board COLSxROWS --square MM [--model k1|k1k2|k1k2p|full] "
            "[--table-image IMAGE [--origin X,Y[,Z]]] [--uncertainty-map PNG] [--out calib.yaml] "
            "[--json] IMAGES..."),
        args);
    addBoardOptions(cmd);
    cmd.addOption(
        {QStringLiteral("model"),
         QStringLiteral("Distortion model: k1 (the paper's), k1k2, k1k2p or full (default)."),
         QStringLiteral("MODEL")});
    cmd.addOption({QStringLiteral("out"), QStringLiteral("Calibration file to write (YAML)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("table-image"),
                   QStringLiteral("A photo of the board lying on the table: the table's pose, "
                                  "recorded in --out, and the uncertainty in mm on the table."),
                   QStringLiteral("IMAGE")});
    addOriginOption(cmd);
    cmd.addOption({QStringLiteral("uncertainty-map"),
                   QStringLiteral("Draw the projection uncertainty across the image here (PNG)."),
                   QStringLiteral("PNG")});
    cmd.addQuiet();
    if (!cmd.parse(1, -1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    const auto boardSpec = boardFromOptions(cmd);
    if (!boardSpec)
        return kExitUsage;
    const BoardSpec board = *boardSpec;
    const auto origin = originFromOptions(cmd);
    if (!origin)
        return kExitUsage;
    if (cmd.isSet(QStringLiteral("origin")) && !cmd.isSet(QStringLiteral("table-image")))
        return cmd.usageError(QStringLiteral("--origin goes with --table-image"));
    CalibrationOptions options;
    if (cmd.isSet(QStringLiteral("model")) &&
        !distortionModelFromString(cmd.value(QStringLiteral("model")).toStdString(), options.model))
        return cmd.usageError(QStringLiteral("--model must be k1, k1k2, k1k2p or full"));

    const auto start = std::chrono::steady_clock::now();
    BoardViews found;
    if (const QString err = findBoardViews(cmd.positional(), board, found, cmd.quiet());
        !err.isEmpty())
        return cmd.failure(err, QJsonObject{{QStringLiteral("rejected"), found.rejected}});
    const std::vector<CalibrationView>& views = found.views;
    QJsonArray& rejected = found.rejected;
    const cv::Size size = found.size;
    const int viewsFound = int(views.size());
    if (viewsFound == 0)
        return cmd.failure(QStringLiteral("no %1 x %2 board found in any image")
                               .arg(board.innerCorners.width)
                               .arg(board.innerCorners.height),
                           QJsonObject{{QStringLiteral("rejected"), rejected},
                                       {QStringLiteral("views_found"), 0}});
    const Result<CalibrationResult> r = calibrateViews(views, board, size, options);
    const double elapsed =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!r)
        return cmd.failure(QString::fromStdString(r.error()),
                           QJsonObject{{QStringLiteral("rejected"), rejected},
                                       {QStringLiteral("views_found"), viewsFound}});
    for (const RejectedView& v : r->rejected)
        rejected.append(QJsonObject{{QStringLiteral("file"), QString::fromStdString(v.name)},
                                    {QStringLiteral("reason"), QString::fromStdString(v.reason)}});

    QJsonObject o = calibrationJson(r.value(), size, viewsFound, rejected, elapsed);
    QString text = calibrationText(r.value(), size, viewsFound, rejected, elapsed);
    CalibrationRecord rec = toRecord(
        r.value(), board, QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString());
    if (cmd.isSet(QStringLiteral("table-image"))) {
        QJsonObject table;
        if (const QString err = findTablePose(cmd.value(QStringLiteral("table-image")), board,
                                              *origin, rec, table, text);
            !err.isEmpty())
            return cmd.failure(QStringLiteral("the table pose: ") + err);
        o.insert(QStringLiteral("table_pose"), table);
    }
    addUncertainty(rec, o, text);
    if (cmd.isSet(QStringLiteral("out"))) {
        const QString out = cmd.value(QStringLiteral("out"));
        if (const std::string err = saveCalibration(rec, out.toStdString()); !err.empty())
            return cmd.failure(QString::fromStdString(err));
        o.insert(QStringLiteral("out"), out);
    }
    // The map last: a failure to write it leaves the calibration written and says so.
    if (cmd.isSet(QStringLiteral("uncertainty-map")))
        if (const QString err =
                writeUncertaintyMap(rec, cmd.value(QStringLiteral("uncertainty-map")), o);
            !err.isEmpty())
            return cmd.failure(err + (o.contains(QStringLiteral("out"))
                                          ? QStringLiteral(" (the calibration was written)")
                                          : QString()));

    return cmd.success(o, text);
}

int runTablePose(const QStringList& args) {
    Command cmd(QStringLiteral("table-pose"),
                QStringLiteral(
                    "sorter-cli table-pose --calib calib.yaml --board COLSxROWS --square MM IMAGE "
                    "[--origin X,Y] [--out calib-with-pose.yaml] [--json]"),
                args);
    cmd.addOption({QStringLiteral("calib"), QStringLiteral("Calibration file of this camera."),
                   QStringLiteral("FILE")});
    addBoardOptions(cmd);
    addOriginOption(cmd);
    cmd.addOption({QStringLiteral("out"),
                   QStringLiteral("Write the calibration with this table pose here."),
                   QStringLiteral("FILE")});
    if (!cmd.parse(1, 1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("calib")))
        return cmd.usageError(QStringLiteral("--calib is required"));
    const auto boardSpec = boardFromOptions(cmd);
    if (!boardSpec)
        return kExitUsage;
    const BoardSpec board = *boardSpec;
    const auto origin = originFromOptions(cmd);
    if (!origin)
        return kExitUsage;
    Result<CalibrationRecord> calib =
        loadCalibration(cmd.value(QStringLiteral("calib")).toStdString());
    if (!calib)
        return cmd.failure(QString::fromStdString(calib.error()));
    QJsonObject o;
    QString text;
    if (const QString err =
            findTablePose(cmd.positional()[0], board, *origin, calib.value(), o, text);
        !err.isEmpty())
        return cmd.failure(err);
    o.insert(QStringLiteral("rms_px"), o.take(QStringLiteral("table_rms_px")));
    addUncertainty(calib.value(), o, text);
    if (cmd.isSet(QStringLiteral("out"))) {
        const QString out = cmd.value(QStringLiteral("out"));
        if (const std::string err = saveCalibration(calib.value(), out.toStdString()); !err.empty())
            return cmd.failure(QString::fromStdString(err));
        o.insert(QStringLiteral("out"), out);
    }
    return cmd.success(o, text);
}

int runRenderBoard(const QStringList& args) {
    Command cmd(
        QStringLiteral("render-board"),
        QStringLiteral(
            "sorter-cli render-board [--calib calib.yaml] --board COLSxROWS --square MM "
            "(--pose RX RY RZ TX TY TZ | --views N --seed S | --on-table X,Y) --out board.png "
            "[--blur SIGMA] [--noise SIGMA] [--json]"),
        args);
    addCameraOptions(cmd);
    addBoardOptions(cmd);
    cmd.addOption(
        {QStringLiteral("pose"),
         QStringLiteral("The six arguments are the board's pose in the camera frame: rotations "
                        "about x, y, z (deg, applied x first) and translation (mm).")});
    cmd.addOption({QStringLiteral("views"),
                   QStringLiteral("Render N varied views (board_000.png, ...)."),
                   QStringLiteral("N")});
    cmd.addOption(
        {QStringLiteral("seed"), QStringLiteral("Seed of the varied views."), QStringLiteral("S")});
    cmd.addOption(
        {QStringLiteral("on-table"),
         QStringLiteral(
             "Lay the board flat on the table, its first corner at X,Y mm (for table-pose)."),
         QStringLiteral("X,Y")});
    cmd.addOption({QStringLiteral("out"),
                   QStringLiteral("Image to write; with --views, the name of the first."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("blur"), QStringLiteral("Blur sigma in px (default 0.7)."),
                   QStringLiteral("SIGMA")});
    cmd.addOption({QStringLiteral("noise"),
                   QStringLiteral("Noise sigma in grey levels (default 2)."),
                   QStringLiteral("SIGMA")});
    if (!cmd.parse(0, 6))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    const auto boardSpec = boardFromOptions(cmd);
    if (!boardSpec)
        return kExitUsage;
    const BoardSpec board = *boardSpec;
    if (!cmd.isSet(QStringLiteral("out")))
        return cmd.usageError(QStringLiteral("--out is required"));
    int code = kExitOk;
    const auto camera = renderCameraFromOptions(cmd, code);
    if (!camera)
        return code;
    const auto blur = cmd.optionNumber(QStringLiteral("blur"), 0.7);
    const auto noise = blur ? cmd.optionNumber(QStringLiteral("noise"), 2.0) : std::nullopt;
    if (!noise)
        return kExitUsage;

    const auto boardViews = boardViewsFromOptions(cmd, *camera, board);
    if (!boardViews)
        return kExitUsage;
    const std::vector<BoardView>& views = *boardViews;
    QJsonArray files;
    const QString out = cmd.value(QStringLiteral("out"));
    for (std::size_t i = 0; i < views.size(); ++i) {
        BoardView v = views[i];
        v.blurSigmaPx = *blur;
        v.noiseSigma = *noise;
        v.seed = i + 1;
        std::vector<cv::Point2f> corners;
        const cv::Mat image = renderBoard(*camera, board, v, &corners);
        QString name = out;
        if (views.size() > 1) {
            const QFileInfo fi(out);
            name = fi.dir().filePath(QStringLiteral("%1_%2.%3")
                                         .arg(fi.completeBaseName())
                                         .arg(i, 3, 10, QLatin1Char('0'))
                                         .arg(fi.suffix()));
        }
        if (const std::string err = writeImageAtomically(name.toStdString(), image); !err.empty())
            return cmd.failure(QString::fromStdString(err));
        QJsonArray c;
        for (const cv::Point2f& p : corners)
            c.append(QJsonArray{p.x, p.y});
        files.append(
            QJsonObject{{QStringLiteral("file"), name}, {QStringLiteral("corners_px"), c}});
    }
    return cmd.success(
        QJsonObject{{QStringLiteral("images"), files},
                    {QStringLiteral("size"), QJsonArray{camera->imageWidth, camera->imageHeight}}},
        QStringLiteral("rendered %1 board image(s) at %2 x %3\n")
            .arg(files.size())
            .arg(camera->imageWidth)
            .arg(camera->imageHeight));
}

} // namespace sorter::cli
