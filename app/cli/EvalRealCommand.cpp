// sorter-cli eval-real: detection on real photographs against people's labels (a folder with a
// truth.json: per image its size and objects, each with a class, a box and, where drawn, an
// outline polygon and its equivalent diameter).
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "Progress.h"
#include "VisionOptions.h"
#include "core/vision/Detector.h"
#include "io/ImageFile.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTextStream>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include <Eigen/Dense>

namespace sorter::cli {
namespace {

// A found fruit: its equivalent radius within this fraction of the truth's (the labels' outlines
// are good to a few pixels, their boxes somewhat loose).
constexpr double kRadiusTolerance = 0.15;

struct TruthObject {
    QString cls;
    // Its colour where the labels list one: a USDA stage ("stage") or a colour class
    // ("colour"); else what the class says of it ("unripe": green to turning; "ripe", "red":
    // light red or red), or nothing.
    QString stage, colour;
    cv::Rect2d box;
    double diameterPx = 0; // equivalent: from the outline, else the mean of the box's sides
    std::vector<cv::Point2d> polygon;
};

// Intersection over union of a labelled outline and a detection's, filled on the pixel grid
// (vertices placed to 1/8 px).
double outlineIou(const std::vector<cv::Point2d>& truth, const std::vector<cv::Point>& found) {
    constexpr int kShift = 3;
    constexpr double kScale = 1 << kShift;
    std::vector<cv::Point> t, f;
    for (const cv::Point2d& p : truth)
        t.emplace_back(int(std::lround(p.x * kScale)), int(std::lround(p.y * kScale)));
    for (const cv::Point& p : found)
        f.emplace_back(p.x << kShift, p.y << kShift);
    const cv::Rect box = cv::boundingRect(t) | cv::boundingRect(f);
    const cv::Size size((box.width >> kShift) + 3, (box.height >> kShift) + 3);
    const cv::Point offset(-((box.x >> kShift) - 1) << kShift, -((box.y >> kShift) - 1) << kShift);
    cv::Mat a = cv::Mat::zeros(size, CV_8U), b = cv::Mat::zeros(size, CV_8U);
    cv::fillPoly(a, std::vector<std::vector<cv::Point>>{t}, 255, cv::LINE_8, kShift, offset);
    cv::fillPoly(b, std::vector<std::vector<cv::Point>>{f}, 255, cv::LINE_8, kShift, offset);
    const double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
    return uni > 0 ? inter / uni : 0;
}

QString flagsText(std::uint32_t flags) {
    QStringList names;
    for (const std::string& f : flagNames(flags))
        names << QString::fromStdString(f);
    return names.join(QStringLiteral(", "));
}

// What the folder's photos gave, image by image.
struct Tally {
    struct ClassCount {
        int tests = 0, found = 0, flagged = 0;
    };
    std::map<QString, ClassCount> perClass;
    QJsonArray falseDetections, missed, skipped;
    std::vector<double> ious, diaErrPx, diaErrRel, times;
    int images = 0, objects = 0, found = 0, unflagged = 0, flaggedDetections = 0;
    // Every detection's confidence features and whether it is a fruit (centroid in a label's
    // box, equivalent radius within the tolerance, whatever its flags), for the fit and the
    // calibration.
    std::vector<std::array<double, ConfidenceModel::kFeatures>> features;
    std::vector<double> isFruit, confidences;
    // Colour: the measured stages of the found fruit per labelled class, and the agreement with
    // the colours the labels list (or their class implies).
    std::map<QString, std::array<int, kTomatoStages>> stagesPerClass;
    int colourTests = 0, colourAgree = 0;
    QJsonArray colourDisagree;
};

// Whether a measured colour agrees with what the labels say of the fruit; nullopt when they say
// nothing of its colour.
std::optional<bool> colourAgrees(const TruthObject& t, const Detection& d,
                                 const ColourConfig& config) {
    if (!d.colour.measured)
        return std::nullopt;
    const int stage = int(d.colour.stage);
    if (!t.stage.isEmpty()) {
        const auto listed = tomatoStageFromString(t.stage.toStdString());
        return listed ? std::optional<bool>(int(*listed) == stage) : std::nullopt;
    }
    if (!t.colour.isEmpty()) {
        int best = 0;
        for (int k = 1; k < kColourClasses; ++k)
            if (d.colour.share[std::size_t(k)] > d.colour.share[std::size_t(best)])
                best = k;
        return t.colour.toStdString() == config.classNames[std::size_t(best)];
    }
    const QString c = t.cls.toLower();
    if (c == QLatin1String("unripe") || c == QLatin1String("green"))
        return stage <= int(TomatoStage::Turning);
    if (c == QLatin1String("ripe") || c == QLatin1String("red"))
        return stage >= int(TomatoStage::LightRed);
    return std::nullopt;
}

// An image's labelled objects; none if one of them has no usable box.
std::optional<std::vector<TruthObject>> readObjects(const QJsonObject& entry) {
    std::vector<TruthObject> truth;
    for (const QJsonValue& v : entry.value(QStringLiteral("objects")).toArray()) {
        const QJsonObject o = v.toObject();
        const QJsonArray b = o.value(QStringLiteral("bbox_px")).toArray();
        if (b.size() != 4)
            return std::nullopt;
        TruthObject t;
        t.cls = o.value(QStringLiteral("class")).toString(QStringLiteral("fruit"));
        t.stage = o.value(QStringLiteral("stage")).toString();
        t.colour =
            o.value(QStringLiteral("colour")).toString(o.value(QStringLiteral("color")).toString());
        t.box = cv::Rect2d(cv::Point2d(b[0].toDouble(), b[1].toDouble()),
                           cv::Point2d(b[2].toDouble(), b[3].toDouble()));
        const QJsonValue eq = o.value(QStringLiteral("equivalent_diameter_px"));
        t.diameterPx = eq.isDouble() ? eq.toDouble() : 0.5 * (t.box.width + t.box.height);
        if (!(t.diameterPx > 0) || !(t.box.width > 0) || !(t.box.height > 0))
            return std::nullopt;
        for (const QJsonValue& p : o.value(QStringLiteral("polygon_px")).toArray()) {
            const QJsonArray xy = p.toArray();
            if (xy.size() == 2)
                t.polygon.emplace_back(xy[0].toDouble(), xy[1].toDouble());
        }
        truth.push_back(t);
    }
    return truth;
}

// One image's detections against its labels: found or missed (and why), the outlines' IoU, the
// diameters' errors, each detection's confidence features, and the false detections.
void tallyImage(const QString& file, const std::vector<TruthObject>& truth,
                const std::vector<Detection>& detections, const ColourConfig& colour,
                Tally& tally) {
    // One-to-one: each truth takes the tally.unflagged detection inside its box nearest its size.
    std::vector<bool> taken(detections.size(), false);
    for (const TruthObject& t : truth) {
        ++tally.objects;
        Tally::ClassCount& k = tally.perClass[t.cls];
        ++k.tests;
        int best = -1;
        double bestErr = INFINITY;
        int flaggedInBox = -1;
        for (std::size_t i = 0; i < detections.size(); ++i) {
            const Detection& d = detections[i];
            if (taken[i] || !t.box.contains(cv::Point2d(d.centroidPx.x(), d.centroidPx.y())))
                continue;
            const double err = std::abs(d.diameterPx / t.diameterPx - 1.0);
            if (d.flags != kFlagNone) {
                if (flaggedInBox < 0 || d.pixels > detections[std::size_t(flaggedInBox)].pixels)
                    flaggedInBox = int(i);
                continue;
            }
            if (err < bestErr) {
                bestErr = err;
                best = int(i);
            }
        }
        if (best >= 0 && bestErr <= kRadiusTolerance) {
            taken[std::size_t(best)] = true;
            ++tally.found;
            ++k.found;
            const Detection& d = detections[std::size_t(best)];
            tally.diaErrPx.push_back(d.diameterPx - t.diameterPx);
            tally.diaErrRel.push_back(d.diameterPx / t.diameterPx - 1.0);
            if (t.polygon.size() >= 3 && d.outline.size() >= 3)
                tally.ious.push_back(outlineIou(t.polygon, d.outline));
            if (d.colour.measured)
                ++tally.stagesPerClass[t.cls][std::size_t(d.colour.stage)];
            if (const auto agrees = colourAgrees(t, d, colour)) {
                ++tally.colourTests;
                tally.colourAgree += *agrees;
                if (!*agrees)
                    tally.colourDisagree.append(
                        QJsonObject{{QStringLiteral("image"), file},
                                    {QStringLiteral("class"), t.cls},
                                    {QStringLiteral("listed"), !t.stage.isEmpty()    ? t.stage
                                                               : !t.colour.isEmpty() ? t.colour
                                                                                     : t.cls},
                                    {QStringLiteral("colour"), colourJson(d.colour, colour)}});
            }
            continue;
        }
        QString reason;
        if (best >= 0)
            reason = QStringLiteral("diameter %1 of the truth's")
                         .arg(detections[std::size_t(best)].diameterPx / t.diameterPx, 0, 'f', 2);
        else if (flaggedInBox >= 0) {
            reason = QStringLiteral("flagged: ") +
                     flagsText(detections[std::size_t(flaggedInBox)].flags);
            ++k.flagged;
        } else
            reason = QStringLiteral("nothing detected in its box");
        tally.missed.append(QJsonObject{{QStringLiteral("image"), file},
                                        {QStringLiteral("class"), t.cls},
                                        {QStringLiteral("reason"), reason}});
    }
    {
        std::vector<bool> fruitTaken(truth.size(), false);
        for (const Detection& d : detections) {
            bool fruit = false;
            for (std::size_t t = 0; t < truth.size() && !fruit; ++t)
                if (!fruitTaken[t] &&
                    truth[t].box.contains(cv::Point2d(d.centroidPx.x(), d.centroidPx.y())) &&
                    std::abs(d.diameterPx / truth[t].diameterPx - 1.0) <= kRadiusTolerance) {
                    fruitTaken[t] = true;
                    fruit = true;
                }
            tally.features.push_back(ConfidenceModel::features(d));
            tally.isFruit.push_back(fruit ? 1.0 : 0.0);
            tally.confidences.push_back(d.confidence);
        }
    }
    for (std::size_t i = 0; i < detections.size(); ++i) {
        const Detection& d = detections[i];
        if (d.flags != kFlagNone) {
            ++tally.flaggedDetections;
            continue;
        }
        ++tally.unflagged;
        if (taken[i])
            continue;
        const cv::Rect box = cv::boundingRect(d.outline);
        tally.falseDetections.append(
            QJsonObject{{QStringLiteral("image"), file},
                        {QStringLiteral("centroid_px"), toJson(d.centroidPx)},
                        {QStringLiteral("diameter_px"), d.diameterPx},
                        {QStringLiteral("bbox_px"),
                         QJsonArray{box.x, box.y, box.x + box.width, box.y + box.height}},
                        {QStringLiteral("confidence"), d.confidence}});
    }
}

// Detections binned by confidence, each bin's mean confidence against the share of it that is
// fruit; `ece`, the expected calibration error, weighs the gaps by the bins' counts.
QJsonArray calibrationBins(const Tally& tally, double& ece) {
    QJsonArray bins;
    ece = 0;
    for (int b = 0; b < 10; ++b) {
        int n = 0;
        double sumConf = 0, sumFruit = 0;
        for (std::size_t i = 0; i < tally.confidences.size(); ++i)
            if (std::min(9, int(tally.confidences[i] * 10)) == b) {
                ++n;
                sumConf += tally.confidences[i];
                sumFruit += tally.isFruit[i];
            }
        if (n == 0)
            continue;
        ece += std::abs(sumConf - sumFruit) / double(tally.confidences.size());
        bins.append(QJsonObject{{QStringLiteral("from"), b / 10.0},
                                {QStringLiteral("to"), (b + 1) / 10.0},
                                {QStringLiteral("count"), n},
                                {QStringLiteral("mean_confidence"), sumConf / n},
                                {QStringLiteral("fruit_share"), sumFruit / n}});
    }
    return bins;
}

// The confidence model's weights fitted to the labels.
QJsonObject fitConfidence(const Tally& tally) {
    QJsonObject fit;
    {
        // Logistic regression by Newton's method (IRLS), with a ridge that keeps the weights
        // finite where the labels separate the detections cleanly.
        constexpr int K = ConfidenceModel::kFeatures;
        constexpr double kRidge = 1.0;
        Eigen::Matrix<double, K, 1> w = Eigen::Matrix<double, K, 1>::Zero();
        double logLoss = 0;
        for (int it = 0; it < 50; ++it) {
            Eigen::Matrix<double, K, K> H = kRidge * Eigen::Matrix<double, K, K>::Identity();
            H(0, 0) = 1e-9; // the bias is not shrunk
            Eigen::Matrix<double, K, 1> g = -kRidge * w;
            g(0) = 0;
            logLoss = 0;
            for (std::size_t i = 0; i < tally.features.size(); ++i) {
                const Eigen::Map<const Eigen::Matrix<double, K, 1>> x(tally.features[i].data());
                const double p = 1.0 / (1.0 + std::exp(-w.dot(x)));
                g += (tally.isFruit[i] - p) * x;
                H += p * (1 - p) * x * x.transpose();
                logLoss -= tally.isFruit[i] > 0.5 ? std::log(std::max(p, 1e-12))
                                                  : std::log(std::max(1 - p, 1e-12));
            }
            const Eigen::Matrix<double, K, 1> step = H.ldlt().solve(g);
            w += step;
            if (step.norm() < 1e-10)
                break;
        }
        QJsonArray weights;
        for (int k = 0; k < K; ++k)
            weights.append(w(k));
        fit = QJsonObject{{QStringLiteral("weights"), weights},
                          {QStringLiteral("log_loss_per_detection"),
                           tally.features.empty() ? 0.0 : logLoss / double(tally.features.size())},
                          {QStringLiteral("detections"), int(tally.features.size())}};
    }

    return fit;
}

// The text report's lists: fruit missed, false detections, images skipped, the confidence
// calibration's bins and the fitted weights.
void listCases(QTextStream& ts, const Tally& tally, const QJsonArray& bins, double ece,
               const QJsonObject& fit) {
    for (const QJsonValue& m : tally.missed)
        ts << "  missed: " << m[QStringLiteral("image")].toString() << " ("
           << m[QStringLiteral("class")].toString()
           << "): " << m[QStringLiteral("reason")].toString() << '\n';
    for (const QJsonValue& f : tally.falseDetections) {
        const QJsonArray c = f[QStringLiteral("centroid_px")].toArray();
        ts << "  false: " << f[QStringLiteral("image")].toString() << " at ("
           << formatNumber(c[0].toDouble(), 0) << ", " << formatNumber(c[1].toDouble(), 0)
           << ") px, D " << formatNumber(f[QStringLiteral("diameter_px")].toDouble(), 0) << " px\n";
    }
    for (const QJsonValue& s : tally.skipped)
        ts << "  skipped: " << s[QStringLiteral("image")].toString() << ": "
           << s[QStringLiteral("reason")].toString() << '\n';
    ts << "  confidence calibration (expected error " << formatNumber(ece, 4) << "):\n";
    for (const QJsonValue& b : bins)
        ts << "    " << formatNumber(b[QStringLiteral("from")].toDouble(), 1) << " - "
           << formatNumber(b[QStringLiteral("to")].toDouble(), 1) << ": "
           << b[QStringLiteral("count")].toInt() << " detections, mean confidence "
           << formatNumber(b[QStringLiteral("mean_confidence")].toDouble(), 3) << ", fruit "
           << formatNumber(b[QStringLiteral("fruit_share")].toDouble(), 3) << '\n';
    if (!fit.isEmpty()) {
        ts << "  fitted confidence weights:";
        for (const QJsonValue& v : fit[QStringLiteral("weights")].toArray())
            ts << ' ' << formatNumber(v.toDouble(), 6);
        ts << " (log loss "
           << formatNumber(fit[QStringLiteral("log_loss_per_detection")].toDouble(), 4)
           << " per detection)\n";
    }
}

// The folder's figures, as JSON and as text.
std::pair<QJsonObject, QString> report(const Tally& tally, const QString& folder, bool fitWeights) {
    const double recall = tally.objects ? double(tally.found) / tally.objects : 1.0;
    const double precision = tally.unflagged ? double(tally.found) / tally.unflagged : 1.0;
    const double falsePer50 = 50.0 * tally.falseDetections.size() / tally.images;
    double rms = 0, mean = 0;
    for (double e : tally.diaErrPx) {
        rms += e * e;
        mean += e;
    }
    if (!tally.diaErrPx.empty()) {
        rms = std::sqrt(rms / double(tally.diaErrPx.size()));
        mean /= double(tally.diaErrPx.size());
    }
    std::vector<double> absRel;
    for (double e : tally.diaErrRel)
        absRel.push_back(std::abs(e));
    const double iouMedian = medianOf(tally.ious);
    const double iouMin =
        tally.ious.empty() ? 0 : *std::min_element(tally.ious.begin(), tally.ious.end());

    double ece = 0;
    const QJsonArray bins = calibrationBins(tally, ece);
    const QJsonObject fit = fitWeights ? fitConfidence(tally) : QJsonObject{};
    QJsonObject classes;
    QString text;
    QTextStream ts(&text);
    ts << "eval-real: " << tally.images << " images of " << folder << ", " << tally.objects
       << " fruit, " << tally.unflagged << " unflagged and " << tally.flaggedDetections
       << " flagged detections";
    if (!tally.skipped.isEmpty())
        ts << ", " << tally.skipped.size() << " images skipped";
    ts << "\n  class        tests  found  flagged\n";
    for (const auto& [name, k] : tally.perClass) {
        classes.insert(name, QJsonObject{{QStringLiteral("tests"), k.tests},
                                         {QStringLiteral("found"), k.found},
                                         {QStringLiteral("flagged"), k.flagged},
                                         {QStringLiteral("recall"),
                                          k.tests ? double(k.found) / k.tests : 1.0}});
        ts << "  " << name.leftJustified(11) << QString::number(k.tests).rightJustified(6)
           << QString::number(k.found).rightJustified(7)
           << QString::number(k.flagged).rightJustified(9) << '\n';
    }
    ts << "  recall " << formatNumber(recall, 4) << ", precision " << formatNumber(precision, 4)
       << ", false detections " << tally.falseDetections.size() << " ("
       << formatNumber(falsePer50, 2) << " per 50 images)\n";
    ts << "  outline IoU median " << formatNumber(iouMedian, 4) << ", min "
       << formatNumber(iouMin, 4) << " over " << tally.ious.size() << " outlines\n";
    ts << "  equivalent diameter error: median |rel| " << formatNumber(medianOf(absRel), 4)
       << ", rms " << formatNumber(rms, 1) << " px, mean " << formatNumber(mean, 1) << " px\n";
    listCases(ts, tally, bins, ece, fit);
    QJsonObject stages;
    if (!tally.stagesPerClass.empty()) {
        ts << "  measured stage of the found fruit, per class:\n";
        for (const auto& [name, counts] : tally.stagesPerClass) {
            QJsonObject per;
            ts << "    " << name.leftJustified(11);
            for (int k = 0; k < kTomatoStages; ++k) {
                per.insert(QString::fromLatin1(toString(TomatoStage(k))), counts[std::size_t(k)]);
                ts << ' ' << toString(TomatoStage(k)) << ' ' << counts[std::size_t(k)];
            }
            ts << '\n';
            stages.insert(name, per);
        }
    }
    if (tally.colourTests)
        ts << "  colour agreement with the labels "
           << formatNumber(double(tally.colourAgree) / tally.colourTests, 4) << " ("
           << tally.colourAgree << " of " << tally.colourTests << ")\n";
    ts << "  detection time median " << formatNumber(medianOf(tally.times), 1) << " ms\n";

    QJsonObject o{
        {QStringLiteral("folder"), folder},
        {QStringLiteral("images"), tally.images},
        {QStringLiteral("fruits"), tally.objects},
        {QStringLiteral("found"), tally.found},
        {QStringLiteral("recall"), recall},
        {QStringLiteral("precision"), precision},
        {QStringLiteral("unflagged_detections"), tally.unflagged},
        {QStringLiteral("flagged_detections"), tally.flaggedDetections},
        {QStringLiteral("false_detections"), tally.falseDetections},
        {QStringLiteral("false_per_50_images"), falsePer50},
        {QStringLiteral("per_class"), classes},
        {QStringLiteral("stages_per_class"), stages},
        {QStringLiteral("colour_agreement"),
         tally.colourTests ? QJsonValue(double(tally.colourAgree) / tally.colourTests)
                           : QJsonValue()},
        {QStringLiteral("colour_tests"), tally.colourTests},
        {QStringLiteral("colour_disagreements"), tally.colourDisagree},
        {QStringLiteral("missed"), tally.missed},
        {QStringLiteral("outline_iou"),
         QJsonObject{{QStringLiteral("median"), iouMedian},
                     {QStringLiteral("min"), iouMin},
                     {QStringLiteral("count"), int(tally.ious.size())}}},
        {QStringLiteral("diameter_error_px"),
         QJsonObject{{QStringLiteral("rms"), rms},
                     {QStringLiteral("mean"), mean},
                     {QStringLiteral("median_abs_relative"), medianOf(absRel)}}},
        {QStringLiteral("skipped"), tally.skipped},
        {QStringLiteral("confidence_calibration"),
         QJsonObject{{QStringLiteral("bins"), bins}, {QStringLiteral("expected_error"), ece}}},
        {QStringLiteral("detect_ms"),
         QJsonObject{{QStringLiteral("median"), medianOf(tally.times)}}}};
    if (!fit.isEmpty())
        o.insert(QStringLiteral("confidence_fit"), fit);
    return {o, text};
}

} // namespace

int runEvalReal(const QStringList& args) {
    Command cmd(QStringLiteral("eval-real"),
                QStringLiteral("sorter-cli eval-real DIR [--max-images N] [--camera "
                               "uncalibrated|paper] [--px-per-mm P] [--json]"),
                args);
    addCameraOptions(cmd);
    addPhotoCameraOptions(cmd);
    addDetectorOptions(cmd);
    cmd.addOption({QStringLiteral("fit-confidence"),
                   QStringLiteral("Fit the confidence model to these labels and print its "
                                  "weights (for core/vision/Detector.cpp).")});
    cmd.addOption({QStringLiteral("max-images"),
                   QStringLiteral("Evaluate only the first N images (name order)."),
                   QStringLiteral("N")});
    cmd.addQuiet();
    if (!cmd.parse(1, 1))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    int code = kExitOk;
    const auto config = detectorFromOptions(cmd, GradingMode::Physical, code);
    if (!config)
        return code;
    const auto maxImages = cmd.optionNumber(QStringLiteral("max-images"), 1e9);
    if (!maxImages)
        return kExitUsage;
    if (*maxImages < 1)
        return cmd.usageError(QStringLiteral("--max-images must be at least 1"));

    const QDir dir(cmd.positional()[0]);
    QFile truthFile(dir.filePath(QStringLiteral("truth.json")));
    if (!truthFile.open(QIODevice::ReadOnly))
        return cmd.failure(
            QStringLiteral("%1: cannot open (the folder needs a truth.json beside its images)")
                .arg(truthFile.fileName()));
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(truthFile.readAll(), &parseError);
    if (!doc.isObject())
        return cmd.failure(QStringLiteral("%1: not a JSON object (%2)")
                               .arg(truthFile.fileName(), parseError.errorString()));
    const QJsonObject truthJson = doc.object();
    QStringList files = truthJson.keys();
    files.sort();
    if (files.size() > *maxImages)
        files = files.mid(0, int(*maxImages));

    Tally tally;
    std::vector<Detection> detections;
    std::unique_ptr<Detector> detector;
    Progress progress(QStringLiteral("eval-real"), QStringLiteral("images"), int(files.size()),
                      cmd.quiet());
    int done = 0;
    for (const QString& file : files) {
        progress.update(done++);
        const QJsonObject entry = truthJson.value(file).toObject();
        auto skip = [&](const QString& reason) {
            tally.skipped.append(
                QJsonObject{{QStringLiteral("image"), file}, {QStringLiteral("reason"), reason}});
        };
        const std::optional<std::vector<TruthObject>> truth = readObjects(entry);
        if (!truth) {
            skip(QStringLiteral("an object without a bbox_px [x0, y0, x1, y1] of positive size"));
            continue;
        }
        ImageInfo exif;
        const Result<cv::Mat> image = readColorImage(dir.filePath(file).toStdString(), &exif);
        if (!image) {
            skip(QString::fromStdString(image.error()));
            continue;
        }
        const QJsonArray size = entry.value(QStringLiteral("size")).toArray();
        if (size.size() == 2 &&
            (size[0].toInt() != image->cols || size[1].toInt() != image->rows)) {
            skip(QStringLiteral("the image is %1 x %2 but truth.json says %3 x %4")
                     .arg(image->cols)
                     .arg(image->rows)
                     .arg(size[0].toInt())
                     .arg(size[1].toInt()));
            continue;
        }
        const auto camera = photoCameraFromOptions(cmd, image->size(), exif, code);
        if (!camera)
            return code;
        // One detector for the folder (its threads and buffers kept), on each photo's camera.
        if (!detector)
            detector = std::make_unique<Detector>(camera->model, *config);
        else
            detector->setCamera(camera->model);
        if (const std::string err = detector->detect(image.value(), detections); !err.empty()) {
            skip(QString::fromStdString(err));
            continue;
        }
        ++tally.images;
        tally.times.push_back(detector->timings().totalMs);
        tallyImage(file, *truth, detections, config->colour, tally);
    }
    if (tally.images == 0)
        return cmd.failure(QStringLiteral("no image of %1 could be evaluated").arg(dir.path()),
                           QJsonObject{{QStringLiteral("skipped"), tally.skipped}});

    const auto [o, text] = report(tally, dir.path(), cmd.isSet(QStringLiteral("fit-confidence")));
    return cmd.success(o, text);
}

} // namespace sorter::cli
