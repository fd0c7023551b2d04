// Calibration on synthetic boards rendered through the paper's camera: the intrinsics come back
// within the bounds, a corrupted view is rejected with the reason, too few views refused.
#include "calibration/BoardDetector.h"
#include "calibration/BoardRenderer.h"
#include "calibration/CalibrationWorker.h"
#include "calibration/Calibrator.h"
#include "calibration/CaptureGuide.h"
#include "calibration/SimulatedBoardCamera.h"
#include "calibration/TablePose.h"
#include "calibration/Uncertainty.h"
#include "core/Angles.h"
#include "io/CalibrationFile.h"
#include "io/ImageFile.h"

#include "tests/support/TestTime.h"

#include <QDir>

#include <QFile>
#include <QScopeGuard>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QThread>
#include <map>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include <QtTest>

using namespace sorter;

using sorter::testing::scaledMs;

namespace {

const BoardSpec kBoard{{9, 6}, 25.0};

struct Views {
    std::vector<CalibrationView> views;
    std::vector<std::vector<cv::Point2f>> truth;
};

Views renderAndDetect(const CameraModel& cam, int count, std::uint64_t seed) {
    Views out;
    for (const BoardView& v : randomBoardViews(cam, kBoard, count, seed)) {
        std::vector<cv::Point2f> truth;
        const cv::Mat image = renderBoard(cam, kBoard, v, &truth);
        const BoardDetection d = detectBoard(image, kBoard);
        if (!d.found)
            continue;
        out.views.push_back({"view" + std::to_string(out.views.size()), d.corners});
        out.truth.push_back(truth);
    }
    return out;
}

} // namespace

class TestCalibration : public QObject {
    Q_OBJECT
  private slots:
    void detectedCornersAreSubPixelAccurate();
    void recoversThePaperCamera();
    void standardDeviationsMatchTheScatter();
    void corruptedViewIsRejected();
    void tooFewViewsAreRefused();
    void noBoardIsReported();
    void blurredBoardIsRefused();
    void calibratesOpenCvSamplePhotos();
    void findsEveryBoardOpenCvsDefaultsFind();
    void refusesABoardOfTheWrongSizeWithinTheBudget();
    void calibrationFileRoundTripsAndRefusesBadFiles();
    void tablePoseFromABoardOnTheTable();
    void guidanceSaysWhatIsMissing();
    void theWizardsSimulatedBoardCoversTheWholeImage();
    void undistortPreviewStraightensTheBoard();
    void workerCapturesCalibratesAndCancelsInItsThread();
};

void TestCalibration::workerCapturesCalibratesAndCancelsInItsThread() {
    // The wizard's worker over the simulation's board camera, in its own thread as the
    // application runs it: still frames of every pose, a calibration that finds the true camera,
    // a cancelled one, and the board on the table.
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    QThread thread;
    auto* worker = new CalibrationWorker(std::make_unique<SimulatedBoardCamera>(cam));
    worker->moveToThread(&thread);
    connect(&thread, &QThread::finished, worker, &QObject::deleteLater);
    thread.start();
    const auto joinThread = qScopeGuard([&] {
        thread.quit();
        thread.wait(10000);
    });
    QVERIFY(worker->simulated());
    QSignalSpy frames(worker, &CalibrationWorker::frameReady);
    const int count = 12 * SimulatedBoardCamera::kFramesPerPose;
    for (int i = 0; i < count; ++i)
        QMetaObject::invokeMethod(
            worker, [worker] { worker->grab(kBoard); }, Qt::QueuedConnection);
    QTRY_COMPARE_WITH_TIMEOUT(frames.count(), count, scaledMs(60000));
    std::vector<CalibrationView> views;
    for (int i = 0; i < count; ++i) {
        const auto f = frames.at(i).at(0).value<BoardFrame>();
        QVERIFY2(f.error.isEmpty(), qPrintable(f.error));
        QCOMPARE(f.grey.size(), cv::Size(1000, 750));
        // The first frame of a pose follows a move; the others are still.
        QCOMPARE(f.still, f.detection.found && i % SimulatedBoardCamera::kFramesPerPose != 0);
        if (f.still && i % SimulatedBoardCamera::kFramesPerPose == 1)
            views.push_back({"pose " + std::to_string(i), f.detection.corners});
    }
    QVERIFY2(views.size() >= 10, qPrintable(QString::number(views.size())));

    QSignalSpy outcomes(worker, &CalibrationWorker::calibrated);
    QSignalSpy rounds(worker, &CalibrationWorker::progress);
    CalibrationJob job;
    job.id = 1;
    job.views = views;
    job.board = kBoard;
    job.imageSize = cv::Size(1000, 750);
    QMetaObject::invokeMethod(worker, [worker, job] { worker->calibrate(job); });
    QTRY_COMPARE_WITH_TIMEOUT(outcomes.count(), 1, scaledMs(60000));
    const auto ok = outcomes.at(0).at(0).value<CalibrationOutcome>();
    QVERIFY2(ok.ok, qPrintable(ok.error));
    QVERIFY2(std::abs(ok.result.fx - cam.fx) < 0.005 * cam.fx,
             qPrintable(QString::number(ok.result.fx)));
    QCOMPARE(ok.undistorted.size(), cv::Size(1000, 750)); // the last frame, undistorted
    // The uncertainty map comes with the result, worked out in the worker's thread.
    QCOMPARE(ok.uncertainty.imageSize, cv::Size(1000, 750));
    QVERIFY(ok.uncertainty.maxPx > ok.uncertainty.rmsPx && ok.uncertainty.rmsPx > 0);
    QVERIFY(rounds.count() >= 2); // round 0 ... and done
    QCOMPARE(rounds.last().at(0).toInt(), rounds.last().at(1).toInt());

    // Cancelled as the first round is announced: no result.
    const auto cancelOnce = connect(
        worker, &CalibrationWorker::progress, worker, [worker] { worker->cancel(2); },
        Qt::DirectConnection);
    CalibrationJob second = job;
    second.id = 2;
    QMetaObject::invokeMethod(worker, [worker, second] { worker->calibrate(second); });
    QTRY_COMPARE_WITH_TIMEOUT(outcomes.count(), 2, scaledMs(60000));
    disconnect(cancelOnce);
    const auto cancelled = outcomes.at(1).at(0).value<CalibrationOutcome>();
    QVERIFY(!cancelled.ok);
    QVERIFY(cancelled.cancelled);

    // Cancelled while it still waits behind frames: it does not run; the next job does.
    for (int i = 0; i < 6; ++i)
        QMetaObject::invokeMethod(
            worker, [worker] { worker->grab(kBoard); }, Qt::QueuedConnection);
    CalibrationJob queued = job;
    queued.id = 5;
    QMetaObject::invokeMethod(worker, [worker, queued] { worker->calibrate(queued); });
    worker->cancel(5);
    CalibrationJob next = job;
    next.id = 6;
    QMetaObject::invokeMethod(worker, [worker, next] { worker->calibrate(next); });
    QTRY_COMPARE_WITH_TIMEOUT(outcomes.count(), 4, scaledMs(60000));
    QVERIFY(outcomes.at(2).at(0).value<CalibrationOutcome>().cancelled);
    QVERIFY(outcomes.at(3).at(0).value<CalibrationOutcome>().ok);

    // The board laid on the table: the pose through the calibrated camera.
    QSignalSpy tables(worker, &CalibrationWorker::tableFound);
    TableJob table{kBoard, cam, Eigen::Vector2d(-100, 62.5), toRecord(ok.result, kBoard, "")};
    table.calibrated.fx = ok.result.fx;
    table.calibrated.fy = ok.result.fy;
    table.calibrated.cx = ok.result.cx;
    table.calibrated.cy = ok.result.cy;
    QMetaObject::invokeMethod(worker, [worker, table] { worker->findTable(table); });
    QTRY_COMPARE_WITH_TIMEOUT(tables.count(), 1, scaledMs(30000));
    const auto found = tables.at(0).at(0).value<TableOutcome>();
    QVERIFY2(found.pose.has_value(), qPrintable(found.error));
    QVERIFY(found.uncertainty.hasMm && found.uncertainty.rmsMm > 0);
    qInfo("table: uncertainty %.3f mm RMS, %.3f mm at worst", found.uncertainty.rmsMm,
          found.uncertainty.maxMm);
    qInfo("table: camera %.2f mm above it (true %.2f), fx %.2f px (true %.2f)",
          found.pose->cameraHeightMm, cam.heightAboveTableMm(), ok.result.fx, cam.fx);
    // Measured 0.03 mm off at 1000 x 750. The focal length's 0.5 % bound alone would allow 3.5 mm
    // of height; 1 mm holds what this calibration gives with room for the renderer's noise.
    QVERIFY2(std::abs(found.pose->cameraHeightMm - cam.heightAboveTableMm()) < 1,
             qPrintable(QString::number(found.pose->cameraHeightMm)));
}

void TestCalibration::detectedCornersAreSubPixelAccurate() {
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    const Views v = renderAndDetect(cam, 4, 5);
    QCOMPARE(int(v.views.size()), 4);
    // A 9 x 6 board looks the same turned half a turn: the detector may start from either end.
    double worst = 0;
    for (std::size_t i = 0; i < v.views.size(); ++i) {
        const std::size_t n = v.truth[i].size();
        double forward = 0, reversed = 0;
        for (std::size_t k = 0; k < n; ++k) {
            forward = std::max(forward, double(cv::norm(v.views[i].corners[k] - v.truth[i][k])));
            reversed =
                std::max(reversed, double(cv::norm(v.views[i].corners[k] - v.truth[i][n - 1 - k])));
        }
        worst = std::max(worst, std::min(forward, reversed));
    }
    qInfo("worst corner error %.3f px", worst);
    QVERIFY(worst < 0.2);
}

void TestCalibration::recoversThePaperCamera() {
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    const Views v = renderAndDetect(cam, 18, 11);
    QVERIFY(v.views.size() >= 15);
    const auto r = calibrateViews(v.views, kBoard, {cam.imageWidth, cam.imageHeight});
    QVERIFY2(r.ok(), r.error().c_str());
    qInfo("fx %.3f (%.3f) fy %.3f (%.3f) cx %.3f (%.3f) cy %.3f (%.3f) rms %.4f px, %zu views, %zu "
          "rejected",
          r->fx, cam.fx, r->fy, cam.fy, r->cx, cam.cx, r->cy, cam.cy, r->rmsPx, r->usedViews.size(),
          r->rejected.size());
    // The bounds: fx, fy within 0.2 %, cx, cy within 1 px at 4000 x 3000 (0.25 px here),
    // RMS below 0.15 px.
    QVERIFY(std::abs(r->fx / cam.fx - 1) < 0.002);
    QVERIFY(std::abs(r->fy / cam.fy - 1) < 0.002);
    QVERIFY(std::abs(r->cx - cam.cx) < 0.25);
    QVERIFY(std::abs(r->cy - cam.cy) < 0.25);
    QVERIFY(r->rmsPx < 0.15);
    QVERIFY(r->rejected.empty());
    for (double s : r->stdDev)
        QVERIFY(std::isfinite(s) && s >= 0);
}

void TestCalibration::standardDeviationsMatchTheScatter() {
    // 100 calibrations of the same 15 views with fresh corner noise of 0.1 px: the reported
    // standard deviation of fx must match the scatter of fx. OpenCV 4.6 alone reports ~1.4 x (its
    // residual variance uses the point count, not twice it); the corrected value measured 1.01 x
    // over 200 runs. With 100 runs the scatter itself is known to ~7 %, hence [0.8, 1.25].
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    const auto views = randomBoardViews(cam, kBoard, 15, 5);
    std::vector<std::vector<cv::Point2f>> truth;
    for (const BoardView& v : views) {
        std::vector<cv::Point2f> c;
        for (const cv::Point3f& p : kBoard.objectPoints()) {
            const Eigen::Vector3d pc = v.T_cam_board * Eigen::Vector3d(p.x, p.y, p.z);
            const Eigen::Vector2d px = cam.normalizedToPixel({pc.x() / pc.z(), pc.y() / pc.z()});
            c.emplace_back(float(px.x()), float(px.y()));
        }
        truth.push_back(c);
    }
    std::mt19937 rng(1);
    std::normal_distribution<float> noise(0, 0.1f);
    CalibrationOptions options;
    options.outlierFactor = 1e9; // keep every view: the statistics are the point here
    std::vector<double> fx;
    double reported = 0;
    // Three rays (the centre, off-centre, near a corner) through the true camera, and a table
    // 600 mm below, tilted 5 deg: where each trial's camera puts those rays in the image and on the
    // table scatters as the covariance predicts.
    const std::vector<cv::Point3d> rays{{0, 0, 1}, {0.25, -0.15, 1}, {0.55, 0.4, 1}};
    CalibrationRecord tablePose;
    tablePose.hasTablePose = true;
    tablePose.T_cam_table = Eigen::Translation3d(30, -20, 600) *
                            Eigen::AngleAxisd(degToRad(5.0), Eigen::Vector3d::UnitX());
    std::vector<std::vector<Eigen::Vector2d>> seen(rays.size()), onTable(rays.size());
    std::vector<Eigen::Matrix2d> predictedPx(rays.size(), Eigen::Matrix2d::Zero()),
        predictedMm(rays.size(), Eigen::Matrix2d::Zero());
    const auto truePixel = [&cam](const cv::Point3d& d) {
        const Eigen::Vector2d px = cam.normalizedToPixel({d.x / d.z, d.y / d.z});
        return cv::Point2d(px.x(), px.y());
    };
    for (int trial = 0; trial < 100; ++trial) {
        std::vector<CalibrationView> vs;
        for (const auto& c : truth) {
            auto noisy = c;
            for (cv::Point2f& p : noisy)
                p += cv::Point2f(noise(rng), noise(rng));
            vs.push_back({"v", noisy});
        }
        const auto r = calibrateViews(vs, kBoard, {1000, 750}, options);
        QVERIFY(r.ok());
        fx.push_back(r->fx);
        reported += r->stdDev[0];
        // The covariance's diagonal is the reported deviations squared (1e-6 relative: the same
        // Jacobian, built two ways).
        QVERIFY(r->hasCovariance);
        for (int i = 0; i < 9; ++i)
            QVERIFY2(std::abs(std::sqrt(r->covariance[std::size_t(i * 10)]) -
                              r->stdDev[std::size_t(i)]) <=
                         1e-6 * r->stdDev[std::size_t(i)] + 1e-15,
                     qPrintable(QStringLiteral("parameter %1").arg(i)));
        CalibrationRecord rec = toRecord(r.value(), kBoard, "");
        rec.hasTablePose = true;
        rec.T_cam_table = tablePose.T_cam_table;
        const cv::Mat K = (cv::Mat_<double>(3, 3) << r->fx, 0, r->cx, 0, r->fy, r->cy, 0, 0, 1);
        const cv::Mat D(1, 5, CV_64F, const_cast<double*>(r->dist.data()));
        for (std::size_t k = 0; k < rays.size(); ++k) {
            std::vector<cv::Point2d> px;
            cv::projectPoints(std::vector<cv::Point3d>{rays[k]}, cv::Mat::zeros(3, 1, CV_64F),
                              cv::Mat::zeros(3, 1, CV_64F), K, D, px);
            seen[k].emplace_back(px[0].x, px[0].y);
            predictedPx[k] += pixelCovariance(rec, truePixel(rays[k])) / 100.0;
            // The table point this camera sees at the true pixel.
            std::vector<cv::Point2d> in{truePixel(rays[k])}, ray;
            cv::undistortPoints(in, ray, K, D);
            const Eigen::Vector3d d(ray[0].x, ray[0].y, 1);
            const Eigen::Matrix3d R = rec.T_cam_table.linear();
            const Eigen::Vector3d t = rec.T_cam_table.translation();
            const Eigen::Vector3d X = d * (R.col(2).dot(t) / R.col(2).dot(d));
            onTable[k].push_back((R.transpose() * (X - t)).head<2>());
            const auto mm = tableCovariance(rec, truePixel(rays[k]));
            QVERIFY(mm);
            predictedMm[k] += *mm / 100.0;
        }
    }
    // The worst-direction deviation of each scatter against the prediction: with 100 samples an
    // eigenvalue's root is known to ~10 %, hence [0.75, 1.33].
    const auto scatter = [](const std::vector<Eigen::Vector2d>& xs) {
        Eigen::Vector2d mean = Eigen::Vector2d::Zero();
        for (const auto& x : xs)
            mean += x / double(xs.size());
        Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
        for (const auto& x : xs)
            c += (x - mean) * (x - mean).transpose() / double(xs.size() - 1);
        return worstSigma(c);
    };
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const double px = scatter(seen[k]) / worstSigma(predictedPx[k]);
        const double mm = scatter(onTable[k]) / worstSigma(predictedMm[k]);
        qInfo("ray %zu: projection %.4f px scatter / %.4f px predicted (%.3f); on the table "
              "%.4f mm / %.4f mm (%.3f)",
              k, scatter(seen[k]), worstSigma(predictedPx[k]), px, scatter(onTable[k]),
              worstSigma(predictedMm[k]), mm);
        QVERIFY(px > 0.75 && px < 1.33);
        QVERIFY(mm > 0.75 && mm < 1.33);
    }
    double mean = 0, var = 0;
    for (double f : fx)
        mean += f / double(fx.size());
    for (double f : fx)
        var += (f - mean) * (f - mean) / double(fx.size() - 1);
    const double ratio = reported / double(fx.size()) / std::sqrt(var);
    qInfo("sd(fx): scatter %.4f px, reported %.4f px, ratio %.3f", std::sqrt(var),
          reported / double(fx.size()), ratio);
    QVERIFY(ratio > 0.8 && ratio < 1.25);
}

void TestCalibration::corruptedViewIsRejected() {
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    Views v = renderAndDetect(cam, 12, 21);
    QVERIFY(v.views.size() >= 10);
    // Half the corners of one view shifted by 3 px, as a moved board would leave them.
    CalibrationView& bad = v.views[4];
    bad.name = "shifted";
    for (std::size_t k = 0; k < bad.corners.size() / 2; ++k)
        bad.corners[k] += cv::Point2f(3.0f, -2.0f);
    const auto r = calibrateViews(v.views, kBoard, {cam.imageWidth, cam.imageHeight});
    QVERIFY2(r.ok(), r.error().c_str());
    QCOMPARE(int(r->rejected.size()), 1);
    QCOMPARE(r->rejected[0].name, std::string("shifted"));
    QVERIFY(QString::fromStdString(r->rejected[0].reason).contains(QLatin1String("outlier")));
    QVERIFY(r->rmsPx < 0.15);
}

void TestCalibration::tooFewViewsAreRefused() {
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    const Views v = renderAndDetect(cam, 2, 3);
    const auto r = calibrateViews(v.views, kBoard, {cam.imageWidth, cam.imageHeight});
    QVERIFY(!r.ok());
    QVERIFY(QString::fromStdString(r.error()).contains(QLatin1String("at least 3")));
}

void TestCalibration::noBoardIsReported() {
    const cv::Mat blank(750, 1000, CV_8U, cv::Scalar(128));
    const BoardDetection d = detectBoard(blank, kBoard);
    QVERIFY(!d.found);
    QVERIFY(QString::fromStdString(d.reason).contains(QLatin1String("9 x 6")));
    // The wrong board size is not found either.
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    const cv::Mat image = renderBoard(cam, kBoard, randomBoardViews(cam, kBoard, 1, 9).front());
    QVERIFY(detectBoard(image, kBoard).found);
    QVERIFY(!detectBoard(image, BoardSpec{{7, 5}, 25.0}).found);
}

void TestCalibration::blurredBoardIsRefused() {
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    BoardView v = randomBoardViews(cam, kBoard, 1, 13).front();
    const BoardDetection sharp = detectBoard(renderBoard(cam, kBoard, v), kBoard);
    QVERIFY(sharp.found);
    qInfo("sharp board: edge sigma %.2f px at %.1f px corner spacing", sharp.blurPx,
          sharp.spacingPx);
    QVERIFY(sharp.blurPx < 1.5);
    v.blurSigmaPx = 4.5;
    const BoardDetection blurred = detectBoard(renderBoard(cam, kBoard, v), kBoard);
    QVERIFY(!blurred.found);
    QVERIFY2(QString::fromStdString(blurred.reason).contains(QLatin1String("blurred")),
             blurred.reason.c_str());
}

void TestCalibration::calibratesOpenCvSamplePhotos() {
    // OpenCV's own sample photos (Debian opencv-doc, installed by tools/setup.sh): 9 x 6 corners.
    const QDir dir(QStringLiteral("/usr/share/doc/opencv-doc/examples/data"));
    const QStringList files =
        dir.entryList({QStringLiteral("left[0-9][0-9].jpg")}, QDir::Files, QDir::Name);
    QVERIFY2(files.size() >= 10,
             "opencv-doc's left01.jpg ... left14.jpg are missing: run tools/setup.sh deps");
    std::vector<CalibrationView> views;
    cv::Size size;
    for (const QString& f : files) {
        const auto image = readImage8Bit(dir.filePath(f).toStdString());
        QVERIFY2(image.ok(), image.error().c_str());
        size = image->size();
        const BoardDetection d = detectBoard(image.value(), kBoard);
        if (d.found)
            views.push_back({f.toStdString(), d.corners});
    }
    QVERIFY(views.size() >= 10);
    const auto r = calibrateViews(views, kBoard, size);
    QVERIFY2(r.ok(), r.error().c_str());
    qInfo("%zu photos: RMS %.4f px, fx %.2f fy %.2f cx %.2f cy %.2f", views.size(), r->rmsPx, r->fx,
          r->fy, r->cx, r->cy);
    QVERIFY(r->rmsPx < 0.3);
}

void TestCalibration::findsEveryBoardOpenCvsDefaultsFind() {
    // What cv::findChessboardCorners finds with its default flags, the detector's sequence must
    // find too: OpenCV's sample photos (all of left*, right*), and rendered boards of three sizes
    // at 640 x 480 and 1280 x 960, sharp and blurred.
    struct Case {
        std::string name;
        cv::Mat grey;
        BoardSpec board;
    };
    std::vector<Case> cases;
    const QDir dir(QStringLiteral("/usr/share/doc/opencv-doc/examples/data"));
    const QStringList files = dir.entryList(
        {QStringLiteral("left*.jpg"), QStringLiteral("right*.jpg")}, QDir::Files, QDir::Name);
    QVERIFY2(files.size() >= 20, "opencv-doc's sample photos are missing: run tools/setup.sh deps");
    for (const QString& f : files) {
        const auto image = readImage8Bit(dir.filePath(f).toStdString());
        QVERIFY2(image.ok(), image.error().c_str());
        cv::Mat grey = image.value();
        if (grey.channels() == 3)
            cv::cvtColor(image.value(), grey, cv::COLOR_BGR2GRAY);
        cases.push_back({f.toStdString(), grey, kBoard});
    }
    for (const cv::Size corners : {cv::Size(9, 6), cv::Size(7, 5), cv::Size(11, 8)})
        for (const int width : {640, 1280}) {
            const BoardSpec board{corners, 20.0};
            const CameraModel cam = CameraModel::paper().scaledTo(width, width * 3 / 4);
            std::uint64_t seed = 40;
            for (BoardView v : randomBoardViews(cam, board, 3, seed++)) {
                v.blurSigmaPx = cases.size() % 2 ? 0.7 : 1.6;
                cases.push_back({"rendered " + std::to_string(corners.width) + "x" +
                                     std::to_string(corners.height) + " at " +
                                     std::to_string(width),
                                 renderBoard(cam, board, v), board});
            }
        }
    int openCvFound = 0, bothFound = 0;
    std::map<std::string, int> byStage;
    for (const Case& c : cases) {
        std::vector<cv::Point2f> theirs;
        const bool openCv = cv::findChessboardCorners(c.grey, c.board.innerCorners, theirs);
        const BoardDetection ours = detectBoard(c.grey, c.board);
        if (ours.found)
            ++byStage[ours.detector];
        if (!openCv)
            continue;
        ++openCvFound;
        QVERIFY2(ours.found, (c.name + ": " + ours.reason).c_str());
        ++bothFound;
    }
    for (const auto& [stage, n] : byStage)
        qInfo("found by %s: %d", stage.c_str(), n);
    qInfo("%zu images: OpenCV's defaults found %d boards, the sequence found all %d of them",
          cases.size(), openCvFound, bothFound);
    QVERIFY(openCvFound >= 40); // the sample photos and most renderings: the test has teeth
}

void TestCalibration::refusesABoardOfTheWrongSizeWithinTheBudget() {
    // Asked for a size that is not the board's, the detector says so and stops when its budget is
    // spent: no stage starts after it, and the classic search (seconds, or tens of seconds at
    // full resolution, on a wrong size) is waited for no longer. So the whole search takes at most
    // the budget plus the one stage that was running when it ran out, plus the refinement (150 ms
    // allowed: cornerSubPix and the grid checks take a few ms here).
    const BoardSearch search{0.08, 1500};
    int refused = 0;
    for (const cv::Size actual : {cv::Size(9, 6), cv::Size(12, 9)}) {
        const BoardSpec board{actual, 20.0};
        const CameraModel cam = CameraModel::paper().scaledTo(1280, 960);
        const cv::Mat image = renderBoard(cam, board, randomBoardViews(cam, board, 1, 7).front());
        for (const cv::Size asked :
             {cv::Size(7, 5), cv::Size(8, 6), cv::Size(6, 5), cv::Size(10, 7), cv::Size(9, 5)}) {
            if (asked == actual)
                continue;
            const BoardDetection d = detectBoard(image, BoardSpec{asked, 20.0}, search);
            const std::string what =
                std::to_string(asked.width) + "x" + std::to_string(asked.height) + " asked of " +
                std::to_string(actual.width) + "x" + std::to_string(actual.height);
            QVERIFY2(!d.found, (what + ": found by " + d.detector).c_str());
            QVERIFY2(!d.reason.empty(), what.c_str());
            QCOMPARE(d.tried.size(), d.stageMs.size());
            const double longest = *std::max_element(d.stageMs.begin(), d.stageMs.end());
            qInfo("%s: %.0f ms, %zu stages, longest %.0f ms: %s", what.c_str(), d.elapsedMs,
                  d.tried.size(), longest, d.reason.c_str());
            QVERIFY2(d.elapsedMs <= search.budgetMs + longest + 150, what.c_str());
            ++refused;
        }
    }
    QCOMPARE(refused, 10);
}

void TestCalibration::calibrationFileRoundTripsAndRefusesBadFiles() {
    QTemporaryDir dir;
    CalibrationRecord rec;
    rec.imageWidth = 1000;
    rec.imageHeight = 750;
    rec.fx = 773.9;
    rec.fy = 774.2;
    rec.cx = 494.6;
    rec.cy = 371.0;
    rec.distortion = {-0.002, -0.03, 0.003, 0.0, 0.001};
    rec.rmsPx = 0.04;
    rec.views = {"a.png", "b.png"};
    rec.perViewRmsPx = {0.03, 0.05};
    rec.boardCols = 9;
    rec.boardRows = 6;
    rec.squareMm = 25;
    rec.model = "full";
    rec.date = "2026-12-13T00:00:00Z";
    const std::string path = dir.filePath("calib.yaml").toStdString();
    QCOMPARE(saveCalibration(rec, path), std::string());
    const auto back = loadCalibration(path);
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->fx, rec.fx);
    QCOMPARE(back->cy, rec.cy);
    QCOMPARE(back->distortion[4], rec.distortion[4]);
    QCOMPARE(back->views.size(), size_t(2));
    QCOMPARE(back->perViewRmsPx[1], 0.05);
    QVERIFY(!back->hasCovariance);
    // The intrinsics' covariance goes through the file whole; a negative variance is refused.
    rec.hasCovariance = true;
    for (int i = 0; i < 81; ++i)
        rec.covariance[std::size_t(i)] =
            i % 10 == 0 ? 0.01 * (i + 1) : 1e-4 * ((i / 9 + i % 9) % 7); // symmetric
    QCOMPARE(saveCalibration(rec, path), std::string());
    const auto withCov = loadCalibration(path);
    QVERIFY2(withCov.ok(), withCov.error().c_str());
    QVERIFY(withCov->hasCovariance);
    QVERIFY(withCov->covariance == rec.covariance);
    rec.covariance[1] += 1e-3; // no longer symmetric
    QCOMPARE(saveCalibration(rec, path), std::string());
    QVERIFY(!loadCalibration(path).ok());
    rec.covariance[1] -= 1e-3;
    rec.covariance[10] = -1;
    QCOMPARE(saveCalibration(rec, path), std::string());
    QVERIFY(!loadCalibration(path).ok());
    rec.hasCovariance = false;
    QCOMPARE(saveCalibration(rec, path), std::string());
    // The camera model takes the calibration; the 4000 x 3000 pixel pitch scales to 1000 x 750.
    const CameraModel cam = back->applyTo(CameraModel::paper());
    QCOMPARE(cam.imageWidth, 1000);
    QVERIFY(std::abs(cam.pixelPitchXMm - 4 * 1.12e-3) < 1e-12);
    // Malformed: no camera matrix, a matrix of the wrong shape, negative focal length, not YAML.
    const std::pair<const char*, const char*> bad[] = {
        {"%YAML:1.0\nimage_width: 1000\nimage_height: 750\n", "camera_matrix"},
        {"%YAML:1.0\nimage_width: 1000\nimage_height: 750\ncamera_matrix: !!opencv-matrix\n   "
         "rows: 2\n   cols: 2\n   dt: d\n   data: [ 1., 0., 0., 1. ]\ndistortion_coefficients: "
         "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n",
         "camera_matrix"},
        {"%YAML:1.0\nimage_width: 1000\nimage_height: 750\ncamera_matrix: !!opencv-matrix\n   "
         "rows: 3\n   cols: 3\n   dt: d\n   data: [ -5., 0., 500., 0., 700., 370., 0., 0., 1. "
         "]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: "
         "[ 0., 0., 0., 0., 0. ]\n",
         "focal"},
        {"{ not yaml at all", "malformed"},
    };
    for (const auto& [contents, fragment] : bad) {
        const QString p = dir.filePath("bad.yaml");
        QFile f(p);
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write(contents);
        f.close();
        const auto r = loadCalibration(p.toStdString());
        QVERIFY(!r.ok());
        QVERIFY2(QString::fromStdString(r.error()).contains(QLatin1String(fragment)),
                 r.error().c_str());
    }
}

void TestCalibration::tablePoseFromABoardOnTheTable() {
    for (bool tilted : {false, true}) {
        // At 2000 x 1500 a 250 mm board 650 mm away spans ~600 px: corners good to ~0.05 px.
        CameraModel cam = CameraModel::paper(650).scaledTo(2000, 1500);
        if (tilted) {
            Eigen::Isometry3d T = cam.T_cam_table;
            T.linear() =
                Eigen::AngleAxisd(degToRad(8), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                T.linear();
            cam.T_cam_table = T;
        }
        // The board lies on the table with its first corner at (-100, -60) mm.
        Eigen::Isometry3d T_table_board = Eigen::Isometry3d::Identity();
        T_table_board.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
        T_table_board.translation() = Eigen::Vector3d(-100, -60, 0);
        BoardView view;
        view.T_cam_board = cam.T_cam_table * T_table_board;
        const BoardDetection d = detectBoard(renderBoard(cam, kBoard, view), kBoard);
        QVERIFY(d.found);
        const auto pose = estimateTablePose(cam, kBoard, d.corners, Eigen::Vector3d(-100, -60, 0));
        QVERIFY2(pose.ok(), pose.error().c_str());
        const Eigen::AngleAxisd dR(pose->T_cam_table.linear().transpose() *
                                   cam.T_cam_table.linear());
        const double dt = (pose->T_cam_table.translation() - cam.T_cam_table.translation()).norm();
        qInfo("%s: height %.3f mm (true %.3f), tilt %.3f deg, rotation off by %.4f deg, "
              "translation by %.3f mm, rms %.3f px",
              tilted ? "tilted" : "straight", pose->cameraHeightMm, cam.heightAboveTableMm(),
              pose->tiltDeg, radToDeg(dR.angle()), dt, pose->rmsPx);
        // One board seen nearly face-on pins its tilt only through a foreshortening of a fraction
        // of a pixel: a tenth of a degree and half a millimetre of height is what it gives.
        QVERIFY(std::abs(pose->cameraHeightMm - cam.heightAboveTableMm()) < 0.5);
        QVERIFY(radToDeg(dR.angle()) < 0.2);
        QVERIFY(dt < 1.0);
        QVERIFY(std::abs(pose->tiltDeg - (tilted ? 8.0 : 0.0)) < 0.2);
        // Either end of the corner list gives the same table frame.
        std::vector<cv::Point2f> reversed(d.corners.rbegin(), d.corners.rend());
        const auto again = estimateTablePose(cam, kBoard, reversed, Eigen::Vector3d(-100, -60, 0));
        QVERIFY(again.ok());
        QVERIFY((again->T_cam_table.matrix() - pose->T_cam_table.matrix()).cwiseAbs().maxCoeff() <
                1e-6);
    }
}

void TestCalibration::theWizardsSimulatedBoardCoversTheWholeImage() {
    // The simulated camera's tour: each region of the image visited (random poses alone never
    // reached the top right or the bottom left of the wizard's image, and its coverage stalled
    // near 50 %), tilted each way, near and far.
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    const std::vector<BoardView> poses = touringBoardViews(cam, kBoard, 24, 7);
    QCOMPARE(int(poses.size()), 24);
    std::vector<CalibrationView> views;
    for (const BoardView& v : poses) {
        CalibrationView c{"tour", {}};
        for (int j = 0; j < kBoard.innerCorners.height; ++j)
            for (int i = 0; i < kBoard.innerCorners.width; ++i) {
                const Eigen::Vector3d p =
                    v.T_cam_board * Eigen::Vector3d(i * kBoard.squareMm, j * kBoard.squareMm, 0);
                const Eigen::Vector2d px = cam.normalizedToPixel({p.x() / p.z(), p.y() / p.z()});
                c.corners.emplace_back(float(px.x()), float(px.y()));
            }
        views.push_back(c);
    }
    const CoverageReport r = assessCoverage(views, kBoard, {1000, 750});
    QVERIFY2(r.goodEnough, r.missing.empty() ? "" : r.missing.front().c_str());
    QVERIFY2(r.coveredFraction >= 0.85, qPrintable(QString::number(r.coveredFraction)));
    // The first nine, far and nearly flat, already reach every corner of the image.
    const CoverageReport nine = assessCoverage(
        std::vector<CalibrationView>(views.begin(), views.begin() + 9), kBoard, {1000, 750});
    for (const std::string& m : nine.missing)
        QVERIFY2(m.find("corners of the image") == std::string::npos, m.c_str());
}

void TestCalibration::guidanceSaysWhatIsMissing() {
    const CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    // A good session: varied views.
    const Views good = renderAndDetect(cam, 24, 11);
    const CoverageReport g = assessCoverage(good.views, kBoard, {1000, 750});
    QVERIFY2(g.goodEnough, g.missing.empty() ? "" : g.missing.front().c_str());
    // Three face-on views in the middle: everything is missing, said in words.
    Views poor;
    for (double x : {-10.0, 0.0, 10.0}) {
        BoardView v;
        v.T_cam_board.translation() = Eigen::Vector3d(x - 100, -60, 700);
        const BoardDetection d = detectBoard(renderBoard(cam, kBoard, v), kBoard);
        QVERIFY(d.found);
        poor.views.push_back({"front", d.corners});
    }
    const CoverageReport p = assessCoverage(poor.views, kBoard, {1000, 750});
    QVERIFY(!p.goodEnough);
    const QString all = QString::fromStdString(
        std::accumulate(p.missing.begin(), p.missing.end(), std::string(),
                        [](std::string a, const std::string& b) { return a + b + "; "; }));
    for (const char* phrase : {"more views", "corners of the image", "right edge", "left edge",
                               "top edge", "bottom edge", "nearer to and farther"})
        QVERIFY2(all.contains(QLatin1String(phrase)), qPrintable(all));
    // The tilt's sign: the board turned so that its right edge is nearer reads as positive.
    BoardView turned;
    turned.T_cam_board.linear() =
        Eigen::AngleAxisd(degToRad(25), Eigen::Vector3d::UnitY()).toRotationMatrix();
    turned.T_cam_board.translation() = Eigen::Vector3d(-100, -60, 650);
    const BoardDetection d = detectBoard(renderBoard(cam, kBoard, turned), kBoard);
    QVERIFY(d.found);
    const CoverageReport one = assessCoverage({{"turned", d.corners}}, kBoard, {1000, 750});
    qInfo("board turned 25 deg about y reads as %.1f deg (nominal focal length)",
          one.views[0].tiltYDeg);
    QVERIFY(one.views[0].tiltYDeg > 15 && one.views[0].tiltYDeg < 35);
}

void TestCalibration::undistortPreviewStraightensTheBoard() {
    // Strong barrel distortion bends the board's rows; undistorted, its corners fit a homography.
    CameraModel cam = CameraModel::paper().scaledTo(1000, 750);
    cam.distortion = {-0.25, 0.05, 0, 0, 0};
    BoardView v;
    v.T_cam_board.translation() = Eigen::Vector3d(-150, -100, 450);
    const cv::Mat image = renderBoard(cam, kBoard, v);
    const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.25, 0.05, 0, 0, 0);
    UndistortPreview preview(K, D, image.size());
    cv::Mat straight;
    preview.apply(image, straight);
    auto residual = [&](const cv::Mat& img) {
        const BoardDetection d = detectBoard(img, kBoard);
        if (!d.found)
            return 1e9;
        std::vector<cv::Point2f> plane;
        for (const cv::Point3f& p : kBoard.objectPoints())
            plane.emplace_back(p.x, p.y);
        const cv::Mat H = cv::findHomography(plane, d.corners);
        std::vector<cv::Point2f> mapped;
        cv::perspectiveTransform(plane, mapped, H);
        double worst = 0;
        for (std::size_t i = 0; i < mapped.size(); ++i)
            worst = std::max(worst, double(cv::norm(mapped[i] - d.corners[i])));
        return worst;
    };
    const double before = residual(image), after = residual(straight);
    qInfo("homography residual: %.2f px distorted, %.3f px undistorted", before, after);
    QVERIFY(before > 1.0);
    QVERIFY(after < 0.3);
}

QTEST_GUILESS_MAIN(TestCalibration)
#include "tst_calibration.moc"
