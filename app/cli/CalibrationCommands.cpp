// sorter-cli calibrate.
#include "Commands.h"

#include "CliSupport.h"
#include "calibration/BoardDetector.h"
#include "calibration/Calibrator.h"
#include "core/io/CalibrationFile.h"
#include "core/io/ImageFile.h"

#include <QDateTime>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTextStream>

#include <chrono>
#include <cmath>

namespace sorter::cli {

int runCalibrate(const QStringList& args) {
    Command cmd(
        QStringLiteral("calibrate"),
        QStringLiteral(
            "sorter-cli calibrate --board COLSxROWS --square MM [--model k1|k1k2|k1k2p|full] "
            "[--out calib.yaml] [--json] IMAGES..."),
        args);
    cmd.addOption({QStringLiteral("board"),
                   QStringLiteral("Inner corners, columns x rows (e.g. 9x6)."),
                   QStringLiteral("COLSxROWS")});
    cmd.addOption(
        {QStringLiteral("square"), QStringLiteral("Square size in mm."), QStringLiteral("MM")});
    cmd.addOption(
        {QStringLiteral("model"),
         QStringLiteral("Distortion model: k1 (the paper's), k1k2, k1k2p or full (default)."),
         QStringLiteral("MODEL")});
    cmd.addOption({QStringLiteral("out"), QStringLiteral("Calibration file to write (YAML)."),
                   QStringLiteral("FILE")});
    if (!cmd.parse(1, -1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    if (!cmd.isSet(QStringLiteral("board")) || !cmd.isSet(QStringLiteral("square")))
        return cmd.usageError(QStringLiteral("--board and --square are required"));
    static const QRegularExpression re(QStringLiteral(R"(^(\d{1,3})[xX](\d{1,3})$)"));
    const auto m = re.match(cmd.value(QStringLiteral("board")));
    if (!m.hasMatch())
        return cmd.usageError(
            QStringLiteral("--board must be COLSxROWS of inner corners, e.g. 9x6"));
    const auto square = cmd.number(cmd.value(QStringLiteral("square")), QStringLiteral("--square"));
    if (!square)
        return kExitUsage;
    BoardSpec board{{m.captured(1).toInt(), m.captured(2).toInt()}, *square};
    if (const std::string bad = board.validate(); !bad.empty())
        return cmd.usageError(QString::fromStdString(bad));
    CalibrationOptions options;
    if (cmd.isSet(QStringLiteral("model")) &&
        !distortionModelFromString(cmd.value(QStringLiteral("model")).toStdString(), options.model))
        return cmd.usageError(QStringLiteral("--model must be k1, k1k2, k1k2p or full"));

    const auto start = std::chrono::steady_clock::now();
    std::vector<CalibrationView> views;
    QJsonArray rejected;
    cv::Size size;
    QString sizeFrom;
    for (const QString& file : cmd.positional()) {
        const Result<cv::Mat> image = readImage8Bit(file.toStdString());
        if (!image) {
            rejected.append(
                QJsonObject{{QStringLiteral("file"), file},
                            {QStringLiteral("reason"), QString::fromStdString(image.error())}});
            continue;
        }
        if (size.empty()) {
            size = image->size();
            sizeFrom = file;
        } else if (image->size() != size) {
            return cmd.failure(
                QStringLiteral(
                    "%1 is %2 x %3 but %4 is %5 x %6: calibrate one camera mode at a time")
                    .arg(file)
                    .arg(image->cols)
                    .arg(image->rows)
                    .arg(sizeFrom)
                    .arg(size.width)
                    .arg(size.height),
                QJsonObject{{QStringLiteral("rejected"), rejected}});
        }
        const BoardDetection d = detectBoard(image.value(), board);
        if (!d.found) {
            rejected.append(
                QJsonObject{{QStringLiteral("file"), file},
                            {QStringLiteral("reason"), QString::fromStdString(d.reason)}});
            continue;
        }
        views.push_back({file.toStdString(), d.corners});
    }
    const int found = int(views.size());
    if (found == 0)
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
                                       {QStringLiteral("views_found"), found}});
    for (const RejectedView& v : r->rejected)
        rejected.append(QJsonObject{{QStringLiteral("file"), QString::fromStdString(v.name)},
                                    {QStringLiteral("reason"), QString::fromStdString(v.reason)}});

    QJsonArray perView, dist;
    for (double e : r->perViewRmsPx)
        perView.append(e);
    for (double k : r->dist)
        dist.append(k);
    static const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
    QJsonObject stdDev;
    for (int i = 0; i < 9; ++i)
        stdDev.insert(QLatin1String(names[i]), r->stdDev[i]);
    // Bouguet's form, as the paper prints it: fc, cc, alpha, kc with three-sigma uncertainties.
    QJsonObject bouguet{
        {QStringLiteral("fc"), QJsonArray{r->fx, r->fy}},
        {QStringLiteral("cc"), QJsonArray{r->cx, r->cy}},
        {QStringLiteral("alpha"), 0.0},
        {QStringLiteral("kc"), dist},
        {QStringLiteral("fc_3sigma"), QJsonArray{3 * r->stdDev[0], 3 * r->stdDev[1]}},
        {QStringLiteral("cc_3sigma"), QJsonArray{3 * r->stdDev[2], 3 * r->stdDev[3]}},
        {QStringLiteral("kc_3sigma"),
         QJsonArray{3 * r->stdDev[4], 3 * r->stdDev[5], 3 * r->stdDev[6], 3 * r->stdDev[7],
                    3 * r->stdDev[8]}}};
    QJsonObject o{{QStringLiteral("image_size"), QJsonArray{size.width, size.height}},
                  {QStringLiteral("views_found"), found},
                  {QStringLiteral("views_used"), int(r->usedViews.size())},
                  {QStringLiteral("model"), QString::fromLatin1(toString(r->model))},
                  {QStringLiteral("fx"), r->fx},
                  {QStringLiteral("fy"), r->fy},
                  {QStringLiteral("cx"), r->cx},
                  {QStringLiteral("cy"), r->cy},
                  {QStringLiteral("dist"), dist},
                  {QStringLiteral("rms_px"), r->rmsPx},
                  {QStringLiteral("per_view_rms_px"), perView},
                  {QStringLiteral("std"), stdDev},
                  {QStringLiteral("bouguet"), bouguet},
                  {QStringLiteral("rejected"), rejected},
                  {QStringLiteral("elapsed_ms"), elapsed}};

    if (cmd.isSet(QStringLiteral("out"))) {
        CalibrationRecord rec;
        rec.imageWidth = size.width;
        rec.imageHeight = size.height;
        rec.fx = r->fx;
        rec.fy = r->fy;
        rec.cx = r->cx;
        rec.cy = r->cy;
        rec.distortion = r->dist;
        rec.rmsPx = r->rmsPx;
        rec.views = r->usedViews;
        rec.perViewRmsPx = r->perViewRmsPx;
        rec.boardCols = board.innerCorners.width;
        rec.boardRows = board.innerCorners.height;
        rec.squareMm = board.squareMm;
        rec.model = toString(r->model);
        rec.date = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
        const QString out = cmd.value(QStringLiteral("out"));
        if (const std::string err = saveCalibration(rec, out.toStdString()); !err.empty())
            return cmd.failure(QString::fromStdString(err));
        o.insert(QStringLiteral("out"), out);
    }

    QString text;
    QTextStream ts(&text);
    ts << "calibrated " << size.width << " x " << size.height << " from " << r->usedViews.size()
       << " of " << found << " views (" << toString(r->model) << " model), RMS "
       << formatNumber(r->rmsPx, 4) << " px\n";
    ts << "  fc = [" << formatNumber(r->fx, 3) << "; " << formatNumber(r->fy, 3) << "] +- ["
       << formatNumber(3 * r->stdDev[0], 3) << "; " << formatNumber(3 * r->stdDev[1], 3) << "]\n";
    ts << "  cc = [" << formatNumber(r->cx, 3) << "; " << formatNumber(r->cy, 3) << "] +- ["
       << formatNumber(3 * r->stdDev[2], 3) << "; " << formatNumber(3 * r->stdDev[3], 3) << "]\n";
    ts << "  kc = [";
    for (int i = 0; i < 5; ++i)
        ts << (i ? "; " : "") << formatNumber(r->dist[i], 5);
    ts << "]\n";
    for (const QJsonValue& v : rejected)
        ts << "  rejected " << v[QStringLiteral("file")].toString() << ": "
           << v[QStringLiteral("reason")].toString() << '\n';
    ts << "  " << formatNumber(elapsed, 0) << " ms\n";
    return cmd.success(o, text);
}

} // namespace sorter::cli
