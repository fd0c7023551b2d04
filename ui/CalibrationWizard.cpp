// Calibration wizard. Reading and board detection of each frame, the calibration, the table pose
// and the undistorted preview are the worker's, in its thread; the GUI thread only shows them.
#include "CalibrationWizard.h"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>

#include <opencv2/imgproc.hpp>

#include <functional>

namespace sorter::ui {
namespace {

// A page whose completeness is a question the wizard answers.
class StepPage : public QWizardPage {
  public:
    StepPage(const QString& title, const QString& subTitle, std::function<bool()> complete)
        : complete_(std::move(complete)) {
        setTitle(title);
        setSubTitle(subTitle);
    }
    bool isComplete() const override { return complete_ ? complete_() : true; }
    void changed() { emit completeChanged(); }

  private:
    std::function<bool()> complete_;
};

QImage toImage(const cv::Mat& grey) {
    return QImage(grey.data, grey.cols, grey.rows, int(grey.step), QImage::Format_Grayscale8)
        .convertToFormat(QImage::Format_RGB32);
}

QPixmap fitted(const QImage& image, const QSize& box) {
    return QPixmap::fromImage(image.scaled(box, Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

} // namespace

CalibrationWizard::CalibrationWizard(CalibrationWorker* worker, const CameraModel& nominal,
                                     const QString& savePath, QWidget* parent)
    : QWizard(parent), worker_(worker), camera_(nominal), defaultPath_(savePath) {
    setObjectName(QStringLiteral("calibrationWizard"));
    setWindowTitle(tr("Camera calibration"));
    setWizardStyle(QWizard::ClassicStyle);
    setOption(QWizard::NoBackButtonOnLastPage);
    setMinimumSize(900, 640);

    // 1. The board.
    auto* boardPage = new StepPage(tr("The chessboard"),
                                   tr("Count the inner corners (where four squares meet) and "
                                      "measure one square."),
                                   nullptr);
    auto* bf = new QFormLayout(boardPage);
    cols_ = new QSpinBox(boardPage);
    cols_->setObjectName(QStringLiteral("boardCols"));
    cols_->setRange(3, 30);
    cols_->setValue(9);
    rows_ = new QSpinBox(boardPage);
    rows_->setObjectName(QStringLiteral("boardRows"));
    rows_->setRange(3, 30);
    rows_->setValue(6);
    square_ = new QDoubleSpinBox(boardPage);
    square_->setObjectName(QStringLiteral("boardSquare"));
    square_->setRange(2, 200);
    square_->setDecimals(2);
    square_->setValue(25);
    square_->setSuffix(QStringLiteral(" mm"));
    bf->addRow(tr("Inner corners across"), cols_);
    bf->addRow(tr("Inner corners down"), rows_);
    bf->addRow(tr("Square side"), square_);
    auto* source = new QLabel(tr("Camera: %1.").arg(worker_->sourceDescription()), boardPage);
    source->setObjectName(QStringLiteral("wizardSource"));
    source->setWordWrap(true);
    bf->addRow(source);
    setPage(BoardPage, boardPage);

    // 2. Capture.
    auto* capturePage =
        new StepPage(tr("Capture views"),
                     tr("Show the board all over the image, near and far, tilted each way. "
                        "Capture when the corners are drawn; auto-capture takes still views "
                        "that add coverage."),
                     [this] { return views_.size() >= 6; });
    auto* cg = new QGridLayout(capturePage);
    live_ = new QLabel(capturePage);
    live_->setObjectName(QStringLiteral("captureLive"));
    live_->setMinimumSize(480, 360);
    live_->setAlignment(Qt::AlignCenter);
    live_->setStyleSheet(QStringLiteral("background: #202020"));
    coverage_ = new QLabel(capturePage);
    coverage_->setObjectName(QStringLiteral("coverageMap"));
    coverage_->setFixedSize(240, 180);
    guidance_ = new QLabel(capturePage);
    guidance_->setObjectName(QStringLiteral("captureGuidance"));
    guidance_->setWordWrap(true);
    viewList_ = new QListWidget(capturePage);
    viewList_->setObjectName(QStringLiteral("capturedViews"));
    captureButton_ = new QPushButton(tr("Capture"), capturePage);
    captureButton_->setObjectName(QStringLiteral("captureButton"));
    removeButton_ = new QPushButton(tr("Remove view"), capturePage);
    auto_ = new QCheckBox(tr("Auto-capture"), capturePage);
    auto_->setObjectName(QStringLiteral("autoCapture"));
    auto_->setChecked(true);
    auto* side = new QVBoxLayout;
    side->addWidget(coverage_);
    side->addWidget(viewList_, 1);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(captureButton_);
    buttons->addWidget(removeButton_);
    buttons->addWidget(auto_);
    side->addLayout(buttons);
    cg->addWidget(live_, 0, 0);
    cg->addLayout(side, 0, 1);
    cg->addWidget(guidance_, 1, 0, 1, 2);
    cg->setColumnStretch(0, 1);
    setPage(CapturePage, capturePage);
    connect(captureButton_, &QPushButton::clicked, this, [this] { capture(false); });
    connect(removeButton_, &QPushButton::clicked, this, [this, capturePage] {
        const int row = viewList_->currentRow();
        if (row < 0 || row >= int(views_.size()))
            return;
        views_.erase(views_.begin() + row);
        viewQuality_.erase(viewQuality_.begin() + row);
        refreshViews();
        capturePage->changed();
    });

    frameTimer_ = new QTimer(this);
    frameTimer_->setInterval(120);
    connect(frameTimer_, &QTimer::timeout, this, &CalibrationWizard::nextFrame);
    connect(worker_, &CalibrationWorker::frameReady, this,
            [this, capturePage](const BoardFrame& f) {
                onFrame(f);
                capturePage->changed();
            });

    // 3. Calibrate.
    auto* calibratePage = new StepPage(tr("Calibrate"),
                                       tr("Zhang's method over the captured views; views that do "
                                          "not fit the others are dropped, with the reason."),
                                       [this] { return result_.has_value() && !busy(); });
    auto* cl = new QVBoxLayout(calibratePage);
    auto* mf = new QFormLayout;
    model_ = new QComboBox(calibratePage);
    model_->addItem(tr("full: k1, k2, p1, p2, k3"), int(DistortionModel::Full));
    model_->addItem(tr("k1, k2, p1, p2"), int(DistortionModel::K1K2P));
    model_->addItem(tr("k1, k2"), int(DistortionModel::K1K2));
    model_->addItem(tr("k1 only (the paper's eq. (10))"), int(DistortionModel::K1));
    mf->addRow(tr("Distortion model"), model_);
    cl->addLayout(mf);
    progress_ = new QProgressBar(calibratePage);
    progress_->setRange(0, 1);
    progress_->setValue(0);
    cl->addWidget(progress_);
    auto* cb = new QHBoxLayout;
    calibrateButton_ = new QPushButton(tr("Calibrate"), calibratePage);
    calibrateButton_->setObjectName(QStringLiteral("calibrateButton"));
    cancelButton_ = new QPushButton(tr("Cancel"), calibratePage);
    cancelButton_->setEnabled(false);
    cb->addWidget(calibrateButton_);
    cb->addWidget(cancelButton_);
    cb->addStretch(1);
    cl->addLayout(cb);
    calibrateStatus_ = new QLabel(calibratePage);
    calibrateStatus_->setObjectName(QStringLiteral("calibrateStatus"));
    calibrateStatus_->setWordWrap(true);
    cl->addWidget(calibrateStatus_);
    cl->addStretch(1);
    setPage(CalibratePage, calibratePage);
    connect(calibrateButton_, &QPushButton::clicked, this, &CalibrationWizard::startCalibration);
    connect(cancelButton_, &QPushButton::clicked, this, [this] {
        cancelled_ = true; // the solver stops before its next round; a result is dropped
        worker_->cancel(jobId_);
        calibrateStatus_->setText(tr("Cancelling: the solver stops after its current round..."));
        cancelButton_->setEnabled(false);
    });
    connect(worker_, &CalibrationWorker::progress, this, [this](int round, int maxRounds) {
        progress_->setRange(0, maxRounds);
        progress_->setValue(round);
    });
    connect(worker_, &CalibrationWorker::calibrated, this,
            [this, calibratePage](const CalibrationOutcome& outcome) {
                onCalibrated(outcome);
                calibratePage->changed();
            });

    // 4. Results.
    auto* resultsPage = new StepPage(tr("Results"), tr("What the calibration found."), nullptr);
    auto* rg = new QGridLayout(resultsPage);
    intrinsics_ = new QLabel(resultsPage);
    intrinsics_->setObjectName(QStringLiteral("intrinsics"));
    intrinsics_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    intrinsics_->setWordWrap(true);
    verdict_ = new QLabel(resultsPage);
    verdict_->setObjectName(QStringLiteral("verdict"));
    verdict_->setWordWrap(true);
    preview_ = new QLabel(resultsPage);
    preview_->setMinimumSize(320, 240);
    preview_->setAlignment(Qt::AlignCenter);
    auto* chart = new QChart;
    chart->legend()->hide();
    chart->setTitle(tr("RMS reprojection error per view (px)"));
    perView_ = new QChartView(chart, resultsPage);
    perView_->setMinimumHeight(200);
    rg->addWidget(intrinsics_, 0, 0);
    rg->addWidget(preview_, 0, 1);
    rg->addWidget(perView_, 1, 0, 1, 2);
    rg->addWidget(verdict_, 2, 0, 1, 2);
    setPage(ResultsPage, resultsPage);

    // 5. Table pose.
    auto* tablePage =
        new StepPage(tr("Table pose"),
                     tr("Lay the board flat on the table where the fruit lie; the camera's "
                        "height and tilt follow from one view. Optional: without it the cell "
                        "keeps the camera's placement it has."),
                     nullptr);
    auto* tl = new QVBoxLayout(tablePage);
    tableImage_ = new QLabel(tablePage);
    tableImage_->setMinimumSize(400, 300);
    tableImage_->setAlignment(Qt::AlignCenter);
    auto* where = new QHBoxLayout;
    where->addWidget(new QLabel(tr("First corner (ringed) on the table at"), tablePage));
    cornerX_ = new QDoubleSpinBox(tablePage);
    cornerY_ = new QDoubleSpinBox(tablePage);
    int k = 0;
    for (QDoubleSpinBox* b : {cornerX_, cornerY_}) {
        b->setObjectName(QStringLiteral("tableCorner%1").arg(k++));
        b->setRange(-2000, 2000);
        b->setDecimals(1);
        b->setSuffix(QStringLiteral(" mm"));
    }
    cornerX_->setPrefix(QStringLiteral("x "));
    cornerY_->setPrefix(QStringLiteral("y "));
    where->addWidget(cornerX_);
    where->addWidget(cornerY_);
    where->addWidget(
        new QLabel(tr("(table frame; x along the board's rows of corners)"), tablePage));
    where->addStretch(1);
    findButton_ = new QPushButton(tr("Find the board on the table"), tablePage);
    findButton_->setObjectName(QStringLiteral("findTable"));
    tableStatus_ = new QLabel(tablePage);
    tableStatus_->setObjectName(QStringLiteral("tableStatus"));
    tableStatus_->setWordWrap(true);
    tl->addWidget(tableImage_, 1);
    tl->addLayout(where);
    tl->addWidget(findButton_, 0, Qt::AlignLeft);
    tl->addWidget(tableStatus_);
    setPage(TablePage, tablePage);
    connect(findButton_, &QPushButton::clicked, this, &CalibrationWizard::findTable);
    connect(worker_, &CalibrationWorker::tableFound, this,
            [this, tablePage](const TableOutcome& outcome) {
                onTable(outcome);
                tablePage->changed();
            });

    // 6. Save.
    auto* savePage = new StepPage(tr("Save"), tr("Written atomically as OpenCV YAML."), nullptr);
    auto* sl = new QFormLayout(savePage);
    path_ = new QLineEdit(defaultPath_, savePage);
    path_->setObjectName(QStringLiteral("savePath"));
    saveStatus_ = new QLabel(savePage);
    saveStatus_->setObjectName(QStringLiteral("saveStatus"));
    saveStatus_->setWordWrap(true);
    sl->addRow(tr("File"), path_);
    sl->addRow(saveStatus_);
    setPage(SavePage, savePage);
}

CalibrationWizard::~CalibrationWizard() {
    frameTimer_->stop();
    // The worker finishes what it is doing (a calibration stops at its next round) and goes, in
    // its own thread; nothing here waits for it.
    worker_->cancel();
    worker_->deleteLater();
}

void CalibrationWizard::setFrameIntervalMs(int ms) {
    frameTimer_->setInterval(ms);
}

bool CalibrationWizard::busy() const {
    return calibrating_;
}

cv::Size CalibrationWizard::imageSize() const {
    if (last_ && !last_->grey.empty())
        return last_->grey.size();
    return {camera_.imageWidth, camera_.imageHeight};
}

BoardSpec CalibrationWizard::board() const {
    BoardSpec b;
    b.innerCorners = cv::Size(cols_->value(), rows_->value());
    b.squareMm = square_->value();
    return b;
}

void CalibrationWizard::initializePage(int id) {
    QWizard::initializePage(id);
    if (id == CapturePage) {
        frameTimer_->start();
    } else {
        frameTimer_->stop();
    }
    if (id == ResultsPage)
        showResults();
    if (id == TablePage && !tablePose_) {
        // Centred on the table's origin until the operator says where it lies.
        const BoardSpec b = board();
        cornerX_->setValue(-b.squareMm * (b.innerCorners.width - 1) / 2);
        cornerY_->setValue(b.squareMm * (b.innerCorners.height - 1) / 2);
    }
    if (id == SavePage)
        saveStatus_->setText(tr("Finish saves the calibration%1.")
                                 .arg(tablePose_ ? tr(" with the table pose") : QString()));
}

bool CalibrationWizard::validateCurrentPage() {
    if (currentId() == SavePage)
        return save();
    return QWizard::validateCurrentPage();
}

void CalibrationWizard::nextFrame() {
    if (grabbing_)
        return; // one frame at a time: a slow camera is not queued up
    grabbing_ = true;
    QMetaObject::invokeMethod(
        worker_, [w = worker_, b = board()] { w->grab(b); }, Qt::QueuedConnection);
}

QImage CalibrationWizard::drawFrame(const BoardFrame& f) const {
    QImage img = toImage(f.grey);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    if (f.detection.found) {
        p.setPen(QPen(QColor(0, 220, 0), std::max(2, img.width() / 400)));
        QPolygonF line;
        for (const cv::Point2f& c : f.detection.corners)
            line << QPointF(c.x, c.y);
        p.drawPolyline(line);
        for (const QPointF& q : line)
            p.drawEllipse(q, img.width() / 250.0, img.width() / 250.0);
        // The first corner, ringed: the one the table pose places. It reads the board with its
        // columns running to the right in the image, whichever end the detector started from.
        const int across = cols_->value();
        const bool reversed = line.size() >= across && line[across - 1].x() < line.front().x();
        p.setPen(QPen(QColor(255, 140, 0), std::max(3, img.width() / 250)));
        p.drawEllipse(reversed ? line.back() : line.front(), img.width() / 70.0,
                      img.width() / 70.0);
    } else {
        p.setPen(QColor(255, 80, 80));
        QFont font = p.font();
        font.setPixelSize(std::max(14, img.height() / 30));
        p.setFont(font);
        p.drawText(img.rect().adjusted(10, 10, -10, -10), Qt::AlignTop | Qt::AlignLeft,
                   tr("No board: %1").arg(QString::fromStdString(f.detection.reason)));
    }
    return img;
}

void CalibrationWizard::onFrame(const BoardFrame& f) {
    grabbing_ = false;
    if (!f.error.isEmpty() || f.grey.empty()) {
        live_->setPixmap({});
        live_->setText(f.error);
        live_->setStyleSheet(QStringLiteral("background: #202020; color: #ff8080"));
        captureButton_->setEnabled(false);
        return;
    }
    live_->setStyleSheet(QStringLiteral("background: #202020"));
    last_ = f;
    live_->setPixmap(fitted(drawFrame(f), live_->size()));
    captureButton_->setEnabled(f.detection.found);
    if (!auto_->isChecked() || !f.detection.found || !f.still)
        return;
    // Auto-capture: a still board, not the view last captured (its corners moved by more than
    // a square on average), that adds coverage.
    if (lastCaptured_.size() == f.detection.corners.size()) {
        double moved = 0;
        for (std::size_t i = 0; i < lastCaptured_.size(); ++i)
            moved += cv::norm(lastCaptured_[i] - f.detection.corners[i]);
        if (moved / double(lastCaptured_.size()) < f.detection.spacingPx)
            return;
    }
    std::vector<CalibrationView> with = views_;
    with.push_back(
        {QStringLiteral("view %1").arg(captureCount_ + 1).toStdString(), f.detection.corners});
    const cv::Size size = f.grey.size();
    const CoverageReport now = assessCoverage(views_, board(), size);
    const CoverageReport next = assessCoverage(with, board(), size);
    const bool adds =
        next.coveredFraction > now.coveredFraction + 1e-9 ||
        next.scaleRatio > now.scaleRatio * 1.05 || next.tiltXMaxDeg > now.tiltXMaxDeg + 3 ||
        next.tiltXMinDeg < now.tiltXMinDeg - 3 || next.tiltYMaxDeg > now.tiltYMaxDeg + 3 ||
        next.tiltYMinDeg < now.tiltYMinDeg - 3 || views_.size() < 3;
    if (adds)
        capture(true);
}

void CalibrationWizard::capture(bool automatic) {
    if (!last_ || !last_->detection.found)
        return;
    ++captureCount_;
    views_.push_back({QStringLiteral("view %1%2")
                          .arg(captureCount_)
                          .arg(automatic ? tr(" auto") : QString())
                          .toStdString(),
                      last_->detection.corners});
    viewQuality_.push_back(last_->detection);
    lastCaptured_ = last_->detection.corners;
    refreshViews();
    if (auto* page = dynamic_cast<StepPage*>(this->page(CapturePage)))
        page->changed();
}

void CalibrationWizard::refreshViews() {
    viewList_->clear();
    for (std::size_t i = 0; i < views_.size(); ++i)
        viewList_->addItem(tr("%1: %2 px squares, blur %3 px")
                               .arg(QString::fromStdString(views_[i].name))
                               .arg(viewQuality_[i].spacingPx, 0, 'f', 0)
                               .arg(viewQuality_[i].blurPx, 0, 'f', 2));
    const CoverageReport r = assessCoverage(views_, board(), imageSize());
    QImage map(r.gridCols, r.gridRows, QImage::Format_RGB32);
    for (int y = 0; y < r.gridRows; ++y)
        for (int x = 0; x < r.gridCols; ++x) {
            const int n =
                r.cornersPerCell.empty() ? 0 : r.cornersPerCell[std::size_t(y * r.gridCols + x)];
            map.setPixelColor(x, y,
                              n == 0   ? QColor(70, 70, 70)
                              : n < 10 ? QColor(200, 170, 40)
                                       : QColor(40, 170, 60));
        }
    coverage_->setPixmap(QPixmap::fromImage(map.scaled(coverage_->size())));
    QStringList missing;
    for (const std::string& m : r.missing)
        missing << QString::fromStdString(m);
    guidance_->setText(
        tr("%1 views, %2% of the image covered, tilt %3..%4 / %5..%6 deg, scale "
           "x%7. %8")
            .arg(views_.size())
            .arg(100 * r.coveredFraction, 0, 'f', 0)
            .arg(r.tiltXMinDeg, 0, 'f', 0)
            .arg(r.tiltXMaxDeg, 0, 'f', 0)
            .arg(r.tiltYMinDeg, 0, 'f', 0)
            .arg(r.tiltYMaxDeg, 0, 'f', 0)
            .arg(r.scaleRatio, 0, 'f', 2)
            .arg(r.goodEnough ? tr("Enough to calibrate.") : missing.join(QStringLiteral(" "))));
}

void CalibrationWizard::startCalibration() {
    if (busy())
        return;
    calibrating_ = true;
    cancelled_ = false;
    result_.reset();
    undistorted_ = cv::Mat();
    progress_->setRange(0, 0); // busy until the first round reports
    calibrateButton_->setEnabled(false);
    cancelButton_->setEnabled(true);
    calibrateStatus_->setText(tr("Calibrating %1 views...").arg(views_.size()));
    CalibrationJob job;
    job.id = ++jobId_;
    job.options.model = DistortionModel(model_->currentData().toInt());
    job.views = views_;
    job.board = board();
    job.imageSize = imageSize();
    QMetaObject::invokeMethod(
        worker_, [w = worker_, job] { w->calibrate(job); }, Qt::QueuedConnection);
}

void CalibrationWizard::onCalibrated(const CalibrationOutcome& outcome) {
    calibrating_ = false;
    progress_->setRange(0, 1);
    progress_->setValue(0);
    calibrateButton_->setEnabled(true);
    cancelButton_->setEnabled(false);
    if (cancelled_ || outcome.cancelled) {
        calibrateStatus_->setText(tr("Cancelled. Capture more views or calibrate again."));
        return;
    }
    if (!outcome.ok) {
        calibrateStatus_->setText(tr("The calibration failed: %1. Capture more varied views and "
                                     "try again.")
                                      .arg(outcome.error));
        return;
    }
    progress_->setValue(1);
    result_ = outcome.result;
    undistorted_ = outcome.undistorted;
    QString rejected;
    for (const RejectedView& v : result_->rejected)
        rejected += tr("\n  dropped %1: %2")
                        .arg(QString::fromStdString(v.name), QString::fromStdString(v.reason));
    calibrateStatus_->setText(tr("Done: RMS %1 px over %2 views.%3")
                                  .arg(result_->rmsPx, 0, 'f', 3)
                                  .arg(result_->usedViews.size())
                                  .arg(rejected));
}

void CalibrationWizard::showResults() {
    if (!result_)
        return;
    const CalibrationResult& r = *result_;
    intrinsics_->setText(
        tr("fc = [%1; %2] \u00b1 [%3; %4] px\ncc = [%5; %6] \u00b1 [%7; %8] px\nkc = [%9]\nRMS "
           "%10 px (3 \u03c3 shown)")
            .arg(r.fx, 0, 'f', 2)
            .arg(r.fy, 0, 'f', 2)
            .arg(3 * r.stdDev[0], 0, 'f', 2)
            .arg(3 * r.stdDev[1], 0, 'f', 2)
            .arg(r.cx, 0, 'f', 2)
            .arg(r.cy, 0, 'f', 2)
            .arg(3 * r.stdDev[2], 0, 'f', 2)
            .arg(3 * r.stdDev[3], 0, 'f', 2)
            .arg(QStringLiteral("%1, %2, %3, %4, %5")
                     .arg(r.dist[0], 0, 'f', 4)
                     .arg(r.dist[1], 0, 'f', 4)
                     .arg(r.dist[2], 0, 'f', 4)
                     .arg(r.dist[3], 0, 'f', 4)
                     .arg(r.dist[4], 0, 'f', 4))
            .arg(r.rmsPx, 0, 'f', 3));
    auto* set = new QBarSet(tr("RMS"));
    QStringList names;
    double top = 0.1;
    for (std::size_t i = 0; i < r.perViewRmsPx.size(); ++i) {
        *set << r.perViewRmsPx[i];
        names << QString::number(i + 1);
        top = std::max(top, r.perViewRmsPx[i]);
    }
    QChart* chart = perView_->chart();
    chart->removeAllSeries();
    for (QAbstractAxis* a : chart->axes())
        chart->removeAxis(a);
    auto* series = new QBarSeries;
    series->append(set);
    chart->addSeries(series);
    auto* ax = new QBarCategoryAxis;
    ax->append(names);
    auto* ay = new QValueAxis;
    ay->setRange(0, top * 1.2);
    chart->addAxis(ax, Qt::AlignBottom);
    chart->addAxis(ay, Qt::AlignLeft);
    series->attachAxis(ax);
    series->attachAxis(ay);
    const bool good = r.rmsPx < 0.5 && r.stdDev[0] * 3 < 0.01 * r.fx;
    verdict_->setText(good ? tr("Verdict: good. Sub-pixel error and focal length known to better "
                                "than 1%.")
                           : tr("Verdict: usable with care: RMS %1 px; capture more varied "
                                "views for a tighter result.")
                                 .arg(r.rmsPx, 0, 'f', 2));
    verdict_->setStyleSheet(good ? QStringLiteral("color: #006000; font-weight: bold")
                                 : QStringLiteral("color: #a06000; font-weight: bold"));
    if (!undistorted_.empty()) {
        preview_->setPixmap(fitted(toImage(undistorted_), preview_->minimumSize()));
        preview_->setToolTip(tr("The last frame, undistorted"));
    }
}

void CalibrationWizard::findTable() {
    if (!result_)
        return;
    TableJob job;
    job.board = board();
    job.calibrated = toRecord(*result_, job.board, {}).applyTo(camera_);
    job.firstCornerMm = {cornerX_->value(), cornerY_->value()};
    findButton_->setEnabled(false);
    tableStatus_->setText(worker_->simulated()
                              ? tr("Looking for the board (the simulation lays it on the table)...")
                              : tr("Looking for the board on the table..."));
    QMetaObject::invokeMethod(
        worker_, [w = worker_, job] { w->findTable(job); }, Qt::QueuedConnection);
}

void CalibrationWizard::onTable(const TableOutcome& outcome) {
    findButton_->setEnabled(true);
    if (!outcome.frame.grey.empty())
        tableImage_->setPixmap(fitted(drawFrame(outcome.frame), tableImage_->minimumSize()));
    if (!outcome.pose) {
        tablePose_.reset();
        tableStatus_->setText(outcome.error);
        return;
    }
    tablePose_ = outcome.pose;
    tableStatus_->setText(tr("Camera %1 mm above the table, tilted %2 deg; board RMS %3 px.")
                              .arg(tablePose_->cameraHeightMm, 0, 'f', 1)
                              .arg(tablePose_->tiltDeg, 0, 'f', 2)
                              .arg(tablePose_->rmsPx, 0, 'f', 3));
}

bool CalibrationWizard::save() {
    if (!result_) {
        saveStatus_->setText(tr("Nothing to save: calibrate first."));
        return false;
    }
    CalibrationRecord rec = toRecord(
        *result_, board(), QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString());
    if (tablePose_) {
        rec.hasTablePose = true;
        rec.T_cam_table = tablePose_->T_cam_table;
    }
    const QString path = path_->text().trimmed();
    QDir().mkpath(QFileInfo(path).absolutePath()); // the app's data folder on a first save
    if (const std::string e = saveCalibration(rec, path.toStdString()); !e.empty()) {
        saveStatus_->setText(tr("Not saved: %1").arg(QString::fromStdString(e)));
        return false;
    }
    const Result<CalibrationRecord> back = loadCalibration(path.toStdString());
    if (!back) {
        saveStatus_->setText(
            tr("Saved, but it does not read back: %1").arg(QString::fromStdString(back.error())));
        return false;
    }
    saved_ = path;
    emit calibrationSaved(path);
    return true;
}

} // namespace sorter::ui
