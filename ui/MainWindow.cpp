// Main window: layout and wiring. Everything that reaches a worker goes through a queued call.
#include "MainWindow.h"

#include "ColourTeacher.h"

#include "ArmCalibrationDialog.h"
#include "CalibrationWizard.h"
#include "CellPanel.h"
#include "CellView.h"
#include "GradingPanel.h"
#include "JogPanel.h"
#include "LiveView.h"
#include "LogPanel.h"
#include "ModelPanel.h"
#include "RecordsPanel.h"
#include "StateBanner.h"
#include "StatisticsPanel.h"
#include "core/Angles.h"

#include <QAction>
#include <QDockWidget>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSplitter>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>

namespace sorter::ui {
namespace {

// A panel in a frameless scroll area: taller than the side panel (a 1024 x 600 screen), it
// scrolls down as a page does; it never makes the window taller.
QScrollArea* scrolled(QWidget* panel, QWidget* parent) {
    auto* area = new QScrollArea(parent);
    area->setWidget(panel);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    return area;
}

} // namespace

MainWindow::MainWindow(const CellHandles& cell, QWidget* parent)
    : QMainWindow(parent), cell_(cell), c_(cell.cell) {
    setObjectName(QStringLiteral("mainWindow"));
    setWindowTitle(tr("Sorter - fruit sorting cell"));
    registerLoopMetaTypes();
    live_ = new LiveView(this);
    buildPanels();
    buildFrame();
    connectCell();
    connectPanels();
    connectDocuments();
    refreshProfiles(true);
    addFruit_->setVisible(c_->simulatedController());
    buildMenus();
    onLoopState(c_->loopState(), {});
    onServoState(c_->servoState(), c_->servoMessage());
    auto* frameWatch = new QTimer(this);
    connect(frameWatch, &QTimer::timeout, this, &MainWindow::watchFrames);
    frameWatch->start(1000);
}

void MainWindow::buildPanels() {
    const LoopConfig& cfg = c_->config(); // the cell's: the one configuration shown and used
    tabs_ = new QTabWidget(this);
    tabs_->setObjectName(QStringLiteral("panels"));

    auto* run = new QWidget(tabs_);
    auto* rl = new QVBoxLayout(run);
    cellView_ = new CellView(cfg.arm, cfg.layout, cfg.pick, cell_.viewMm, run);
    rl->addWidget(cellView_, 1);
    stats_ = new StatisticsPanel(run);
    rl->addWidget(stats_);
    tabs_->addTab(scrolled(run, tabs_), tr("Run"));

    grading_ = new GradingPanel(cfg.detector, tabs_);
    grading_->setGradeTableFolder(cell_.gradeTableFolder); // where "Open table..." starts
    grading_->setCamera(cell_.camera);
    showGrading();
    tabs_->addTab(scrolled(grading_, tabs_), tr("Grading"));
    jog_ = new JogPanel(cfg.map, cfg.pick, tabs_);
    tabs_->addTab(scrolled(jog_, tabs_), tr("Jog"));
    connection_ = new ConnectionPanel(tabs_);
    connection_->setControllerChoices(Cell::controllerChoices());
    tabs_->addTab(scrolled(connection_, tabs_), tr("Connection"));
    model_ = new ModelPanel(cfg.arm, tabs_);
    model_->showCamera(cell_.camera, {}, std::nullopt);
    model_->showArm(c_->cellFile());
    connect(model_, &ModelPanel::locateArmRequested, this, &MainWindow::openArmCalibration);
    tabs_->addTab(scrolled(model_, tabs_), tr("Model"));
    cellPanel_ = new CellPanel(cfg.arm, c_->cellFile(), cell_.cellPath, tabs_);
    tabs_->addTab(scrolled(cellPanel_, tabs_), tr("Cell"));
    records_ = new RecordsPanel(tabs_);
    if (!c_->keepsRecords())
        records_->showNoRecords();
    tabs_->addTab(scrolled(records_, tabs_), tr("Records"));
    // Every tab's name in view: the side panel is never narrower than its tab bar.
    tabs_->setMinimumWidth(tabs_->tabBar()->sizeHint().width() + 8);
    connect(cellPanel_, &CellPanel::useRequested, this, &MainWindow::cellUseRequested);
    connect(cellPanel_, &CellPanel::cellSaved, this, [this](const QString& path) {
        log_->append(LogLevel::Info,
                     tr("cell file saved to %1; the arm runs on it from the next start").arg(path));
        emit cellFileSaved(path);
    });
}

void MainWindow::buildFrame() {
    auto* split = new QSplitter(Qt::Horizontal, this);
    split->addWidget(live_);
    split->addWidget(tabs_);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    split->setChildrenCollapsible(false);
    // The state, always in view above the panels.
    auto* centre = new QWidget(this);
    auto* column = new QVBoxLayout(centre);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    banner_ = new StateBanner(centre);
    column->addWidget(banner_);
    column->addWidget(split, 1);
    setCentralWidget(centre);

    log_ = new LogPanel(this);
    auto* dock = new QDockWidget(tr("Log"), this);
    dock->setObjectName(QStringLiteral("logDock"));
    dock->setWidget(log_);
    dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
    addDockWidget(Qt::BottomDockWidgetArea, dock);
    resizeDocks({dock}, {130}, Qt::Vertical);

    buildToolBar();
    loopLabel_ = new QLabel(this);
    servoLabel_ = new QLabel(this);
    rateLabel_ = new QLabel(this);
    statusBar()->addWidget(loopLabel_);
    statusBar()->addWidget(servoLabel_);
    statusBar()->addPermanentWidget(rateLabel_);
    startupLabel_ = new QLabel(this);
    startupLabel_->setObjectName(QStringLiteral("startupWarning"));
    startupLabel_->setStyleSheet(QStringLiteral("color: #b00020; font-weight: bold"));
    startupLabel_->hide();
    statusBar()->addPermanentWidget(startupLabel_);
}

void MainWindow::connectCell() {
    // The cell's signals: frames, states, statistics, the drawing, the log.
    connect(c_, &Cell::liveFrame, this, [this](const LiveFrame& f) {
        lastFrame_.start();
        live_->setFrame(f);
        grading_->setCurrent(f.detections);
        connection_->setCameraState(tr("frame %1 at %2 fps").arg(f.sequence).arg(f.fps, 0, 'f', 1));
        rateLabel_->setText(
            tr("%1 fps, detection %2 ms").arg(f.fps, 0, 'f', 1).arg(f.detectMs, 0, 'f', 1));
    });
    connect(c_, &Cell::loopStateChanged, this, &MainWindow::onLoopState);
    connect(c_, &Cell::servoStateChanged, this, &MainWindow::onServoState);
    connect(c_, &Cell::statisticsChanged, stats_, &StatisticsPanel::setStatistics);
    connect(c_, &Cell::cycleFinished, this, [this](const CycleReport& r) {
        grading_->addHandled(r.diameterMm, r.colourMeasured
                                               ? r.skinHueDeg
                                               : std::numeric_limits<double>::quiet_NaN());
    });
    connect(c_, &Cell::cellChanged, cellView_, &CellView::setSnapshot);
    connect(c_, &Cell::recordsChanged, records_, &RecordsPanel::show);
    connect(c_, &Cell::recordsSaved, records_, &RecordsPanel::showSaved);
    connect(records_, &RecordsPanel::openLotRequested, c_, &Cell::openLot);
    connect(records_, &RecordsPanel::closeLotRequested, c_, &Cell::closeLot);
    connect(records_, &RecordsPanel::exportRequested, c_, &Cell::exportRecords);
    connect(records_, &RecordsPanel::reportRequested, c_, &Cell::saveLotReport);
    connect(records_, &RecordsPanel::thumbnailsToggled, c_, &Cell::setThumbnails);
    records_->setThumbnails(c_->config().thumbnails);
    connect(c_, &Cell::armMoved, cellView_, &CellView::setAngles);
    connect(c_, &Cell::logMessage, log_, &LogPanel::append);
    connect(c_, &Cell::cellApplied, this, &MainWindow::cellApplied);
    connect(c_, &Cell::cellRefused, this, &MainWindow::cellRefused);
    connect(c_, &Cell::controllerReplaced, this,
            [this](bool simulated) { addFruit_->setVisible(simulated); });
    connect(c_, &Cell::cameraOpened, connection_,
            [this](const QString& what, const QString& note, const QString& warning) {
                connection_->setCameraControls(note.isEmpty()
                                                   ? tr("%1 (nothing to lock)").arg(what)
                                                   : QStringLiteral("%1: %2").arg(what, note),
                                               warning);
            });
}

void MainWindow::connectPanels() {
    // The panels' requests, to the cell.
    connect(stats_, &StatisticsPanel::resetRequested, c_, &Cell::resetStatistics);
    connect(grading_, &GradingPanel::configChanged, this, [this](const DetectorConfig& c) {
        c_->setGrading(c); // the cell's configuration is the one shown
        showGrading();
        emit gradingChanged(c);
    });
    connect(jog_, &JogPanel::jogRequested, c_, &Cell::jog);
    connect(jog_, &JogPanel::cartesianJogRequested, c_, &Cell::jogCartesian);
    connect(c_, &Cell::jogAnswered, jog_, &JogPanel::showCartesianAnswer);
    // A fruit clicked while the operator teaches colours is a sample of the chosen class.
    connect(live_, &LiveView::fruitClicked, this, [this](const Detection& d) {
        if (grading_->colourTeacher()->teaching())
            grading_->colourTeacher()->addSample(d);
    });
    connect(live_, &LiveView::regionChosen, this, [this](const QRect& r) {
        DetectorConfig c = grading_->config();
        c.colour.greyCardPx = cv::Rect(r.x(), r.y(), r.width(), r.height());
        if (const std::string bad = c.validate(); !bad.empty()) {
            log_->append(LogLevel::Warning,
                         tr("grey card not set: %1").arg(QString::fromStdString(bad)));
            return;
        }
        setGrading(c);
        emit gradingChanged(c);
        log_->append(LogLevel::Info,
                     tr("grey card set at (%1, %2), %3 x %4 px: the fruit's colours are balanced "
                        "from it while it shows clear")
                         .arg(r.x())
                         .arg(r.y())
                         .arg(r.width())
                         .arg(r.height()));
    });
    connect(live_, &LiveView::choosingCancelled, this, [this] {
        log_->append(LogLevel::Info, tr("grey card not chosen"));
        if (!grading_->config().colour.greyCardPx)
            c_->layGreyCard(false);
    });
    connect(c_, &Cell::tableColourMeasured, this,
            [this](bool ok, double r, double g, double b, const QString& why) {
                if (!ok) {
                    log_->append(LogLevel::Warning,
                                 tr("the table's colour was not calibrated: %1").arg(why));
                    return;
                }
                // Kept with the grading (and its settings): every frame is balanced back to it.
                DetectorConfig c = grading_->config();
                c.colour.tableWhite = Eigen::Vector3d(r, g, b);
                setGrading(c);
                emit gradingChanged(c);
                const Lab lab = linearRgbToLab(r, g, b);
                log_->append(LogLevel::Info,
                             tr("the table's colour is calibrated: L*a*b* %1, %2, %3; colours "
                                "are read as under this light from now on")
                                 .arg(lab.L, 0, 'f', 1)
                                 .arg(lab.a, 0, 'f', 1)
                                 .arg(lab.b, 0, 'f', 1));
            });
    connect(c_, &Cell::poseChanged, jog_, &JogPanel::setPose);
    connect(grading_, &GradingPanel::profileRequested, this, &MainWindow::loadProfileFile);
    connect(grading_, &GradingPanel::saveProfileRequested, this, &MainWindow::saveProfileAs);
    connect(grading_, &GradingPanel::gradeTableRequested, this, &MainWindow::loadGradeTableFile);
    connect(connection_, &ConnectionPanel::applyRequested, this,
            &MainWindow::sourcesChangeRequested);
    connect(connection_, &ConnectionPanel::connectRequested, this,
            [this](const SourceSettings& wanted) {
                // Connect to what the panel names: a changed kind, port or baud rate is applied
                // first (the new controller then connects); the camera stays as applied.
                const SourceSettings& now = c_->sources();
                if (wanted.controllerKind() == now.controllerKind() &&
                    wanted.serialPort == now.serialPort && wanted.baudRate == now.baudRate) {
                    c_->connectController();
                    return;
                }
                SourceSettings next = now;
                next.controller = wanted.controllerKind();
                next.serialPort = wanted.serialPort;
                next.baudRate = wanted.baudRate;
                emit sourcesChangeRequested(next);
            });
    connect(connection_, &ConnectionPanel::disconnectRequested, c_, &Cell::disconnectController);
    connect(connection_, &ConnectionPanel::enableRequested, c_, &Cell::enableController);
}

void MainWindow::connectDocuments() {
    // Files are read and written by the cell's documents, off this thread; their answers here.
    Documents* files = c_->documents();
    connect(files, &Documents::profileRead, this,
            [this](const QString&, const Profile& p, const QString& error) {
                if (error.isEmpty())
                    applyProfile(p);
                else
                    refuse(tr("profile not loaded: %1").arg(error));
            });
    connect(files, &Documents::profileWritten, this, &MainWindow::profileWritten);
    connect(files, &Documents::profilesListed, this, &MainWindow::showProfiles);
    connect(files, &Documents::calibrationRead, this,
            [this](const QString& path, const CalibrationRecord& record, const QString& error) {
                if (error.isEmpty())
                    applyCalibration(path, record);
                else
                    refuse(tr("calibration not applied: %1").arg(error));
            });
    connect(files, &Documents::gradeTableRead, this,
            [this](const QString& path, const GradeTable& table, const QString& error) {
                if (error.isEmpty()) {
                    applyGradeTable(path, table);
                } else {
                    grading_->showProblem(tr("grade table not opened: %1").arg(error));
                    refuse(grading_->problem());
                }
            });
}

MainWindow::~MainWindow() = default;

void MainWindow::buildToolBar() {
    auto* bar = addToolBar(tr("Run"));
    bar->setObjectName(QStringLiteral("runBar"));
    bar->setMovable(false);
    auto add = [&](QPushButton*& b, const QString& text, const QString& name, const QString& tip) {
        b = new QPushButton(text, bar);
        b->setObjectName(name);
        b->setToolTip(tip);
        bar->addWidget(b);
    };
    add(start_, tr("Start"), QStringLiteral("startButton"), tr("Sort until the table is clear"));
    add(pause_, tr("Pause"), QStringLiteral("pauseButton"), tr("Hold after the current move"));
    add(stop_, tr("Stop"), QStringLiteral("stopButton"), tr("Stop after the current fruit"));
    add(step_, tr("Step"), QStringLiteral("stepButton"), tr("Sort one fruit"));
    add(rearm_, tr("Re-arm"), QStringLiteral("rearmButton"),
        tr("After an E-STOP or a fault: enable the arm again"));
    add(addFruit_, tr("Drop 6 fruit"), QStringLiteral("addFruitButton"),
        tr("Simulation: a new batch on the table"));
    QPushButton* calibrate = nullptr;
    add(calibrate, tr("Calibrate camera..."), QStringLiteral("calibrateCamera"),
        tr("The calibration wizard, on the camera chosen in Connection (in simulation, a "
           "rendered board)"));
    connect(calibrate, &QPushButton::clicked, this, &MainWindow::openCalibrationWizard);
    bar->addSeparator();
    estop_ = new QPushButton(tr("E-STOP  (Esc)"), bar);
    estop_->setObjectName(QStringLiteral("estopButton"));
    estop_->setMinimumSize(150, 40);
    estop_->setStyleSheet(QStringLiteral("QPushButton { background: #d00000; color: white; "
                                         "font-weight: bold; font-size: 15px; border-radius: 6px; "
                                         "padding: 4px 12px; } QPushButton:pressed { background: "
                                         "#900000; }"));
    auto* spacer = new QWidget(bar);
    spacer->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    bar->addWidget(spacer);
    bar->addWidget(estop_);
    connect(start_, &QPushButton::clicked, c_, &Cell::start);
    connect(pause_, &QPushButton::clicked, c_, &Cell::pause);
    connect(stop_, &QPushButton::clicked, c_, &Cell::stop);
    connect(step_, &QPushButton::clicked, c_, &Cell::step);
    connect(rearm_, &QPushButton::clicked, c_, &Cell::rearm);
    connect(addFruit_, &QPushButton::clicked, c_, [this] { c_->addFruit(6); });
    connect(estop_, &QPushButton::pressed, this, &MainWindow::emergencyStop);
}

void MainWindow::cellApplied(const CellFile& cell) {
    // The cell has taken it into its configuration before saying so.
    const LoopConfig& cfg = c_->config();
    jog_->setCell(cfg.map, cfg.pick);
    cellView_->setCell(cfg.layout, cfg.pick);
    cellPanel_->cellApplied(cell);
    model_->showArm(cell);
    log_->append(LogLevel::Info, tr("the arm runs on the edited cell now; enable it again"));
}

void MainWindow::cellRefused(const QString& why) {
    cellPanel_->cellRefused(why);
    log_->append(LogLevel::Warning, tr("cell not used: %1").arg(why));
}

void MainWindow::loadCalibrationFile(const QString& path) {
    c_->documents()->readCalibration(path);
}

void MainWindow::applyCalibration(const QString& path, const CalibrationRecord& record) {
    const CameraModel camera = record.applyTo(cell_.camera);
    c_->setCameraModel(camera);
    grading_->setCamera(camera);
    model_->showCamera(camera, path, record);
    log_->append(LogLevel::Info,
                 tr("calibration %1 applied (RMS %2 px%3)")
                     .arg(path)
                     .arg(record.rmsPx, 0, 'f', 3)
                     .arg(record.hasTablePose ? tr(", with the table pose") : QString()));
    emit calibrationChanged(path);
}

void MainWindow::refuse(const QString& message) {
    log_->append(LogLevel::Warning, message);
    emit fileRefused(message);
}

void MainWindow::warnAtStart(const QString& what, const QString& message) {
    log_->append(LogLevel::Warning, message);
    if (!startupProblems_.contains(what))
        startupProblems_ << what;
    startupLabel_->setText(tr("Started with problems: %1 (see the Log)")
                               .arg(startupProblems_.join(QStringLiteral(", "))));
    startupLabel_->setToolTip(startupLabel_->toolTip().isEmpty()
                                  ? message
                                  : startupLabel_->toolTip() + QLatin1Char('\n') + message);
    startupLabel_->show();
}

void MainWindow::refreshProfiles(bool atStart) {
    c_->documents()->listProfiles(cell_.profileFolders, atStart ? 1 : 0);
}

void MainWindow::showProfiles(const ProfileList& profiles, const QStringList& skipped,
                              int atStart) {
    grading_->setProfiles(profiles, profileName_);
    if (atStart) { // where they came from: the installed ones, or the source tree's
        QStringList from;
        for (const auto& p : profiles)
            if (const QString dir = QFileInfo(QString::fromStdString(p.second)).absolutePath();
                !from.contains(dir))
                from << dir;
        log_->append(LogLevel::Info, tr("%n profile(s) from %1", "", int(profiles.size()))
                                         .arg(from.join(QStringLiteral(", "))));
    }
    for (const QString& why : skipped) {
        const QString message = tr("profile left out: %1 (fix or remove the file; the other "
                                   "profiles and the defaults are in use)")
                                    .arg(why);
        if (atStart)
            warnAtStart(tr("profile"), message);
        else
            log_->append(LogLevel::Warning, message);
    }
}

void MainWindow::showGrading() {
    // Everything that names or colours the grades follows the grading panel.
    live_->setGradeNames(grading_->gradeNames());
    stats_->setBins(grading_->binNames(), grading_->binLegend());
    cellView_->setGrading(grading_->config());
}

QString MainWindow::gradingProblem() const {
    return grading_->problem();
}

void MainWindow::loadGradeTableFile(const QString& path) {
    c_->documents()->readGradeTable(path);
}

void MainWindow::applyGradeTable(const QString& path, const GradeTable& table) {
    grading_->useGradeTable(table); // applied through configChanged
    log_->append(LogLevel::Info, tr("grade table '%1' (%2 grades) from %3")
                                     .arg(QString::fromStdString(table.name))
                                     .arg(table.grades.size())
                                     .arg(path));
    emit gradeTableApplied(path);
}

void MainWindow::loadProfileFile(const QString& path) {
    c_->documents()->readProfile(path);
}

void MainWindow::applyProfile(const Profile& p) {
    DetectorConfig c = c_->config().detector;
    c.grading = p.grading;
    c.shape = p.shape;
    c.colours = p.colours;
    c.maxAspect = p.maxAspect;
    c.minConfidence = p.minConfidence;
    // The colour classes named for the fruit; the table's calibrated colour and the grey card
    // stay (they belong to the cell, not the fruit).
    const auto tableWhite = c.colour.tableWhite;
    const auto greyCard = c.colour.greyCardPx;
    c.colour = p.fruit == FruitKind::Orange ? ColourConfig::forOranges() : ColourConfig{};
    c.colour.tableWhite = tableWhite;
    c.colour.greyCardPx = greyCard;
    c.colour.hueBoundsDeg = p.colourBoundsDeg;
    setGrading(c);
    live_->setFruitKind(p.fruit);
    stats_->setFruitKind(p.fruit);
    profileName_ = QString::fromStdString(p.name);
    c_->setFruitKind(p.fruit);
    refreshProfiles();
    log_->append(LogLevel::Info, tr("profile '%1' (%2): %3 grading")
                                     .arg(profileName_, QLatin1String(toString(p.fruit)),
                                          QLatin1String(toString(p.grading.mode))));
    emit profileChanged(profileName_);
    emit gradingChanged(c);
}

void MainWindow::saveProfileAs(const QString& name) {
    if (cell_.profileFolders.isEmpty())
        return;
    static const QRegularExpression safe(QStringLiteral("^[A-Za-z0-9_ -]{1,40}$"));
    if (!safe.match(name).hasMatch()) {
        log_->append(LogLevel::Warning, tr("profile names are letters, digits, spaces, - and _"));
        return;
    }
    Profile p;
    p.name = name.toStdString();
    const LoopConfig& cfg = c_->config();
    p.grading = cfg.detector.grading;
    p.shape = cfg.detector.shape;
    p.colours = cfg.detector.colours;
    p.maxAspect = cfg.detector.maxAspect;
    p.minConfidence = cfg.detector.minConfidence;
    p.colourBoundsDeg = cfg.detector.colour.hueBoundsDeg;
    p.fruit = cfg.batchSpec.kind;
    c_->documents()->writeProfile(p, cell_.profileFolders.last(),
                                  QString(name).replace(QLatin1Char(' '), QLatin1Char('_')) +
                                      QStringLiteral(".yaml"));
}

void MainWindow::profileWritten(const QString& path, const Profile& p, const QString& error) {
    if (!error.isEmpty()) {
        log_->append(LogLevel::Error, tr("profile not saved: %1").arg(error));
        emit fileRefused(error);
        return;
    }
    profileName_ = QString::fromStdString(p.name);
    refreshProfiles();
    log_->append(LogLevel::Info, tr("profile '%1' saved to %2").arg(profileName_, path));
    emit profileChanged(profileName_);
}

void MainWindow::setGrading(const DetectorConfig& config) {
    if (!config.validate().empty())
        return;
    c_->setGrading(config);
    grading_->setConfig(config);
    showGrading();
    const auto& card = config.colour.greyCardPx;
    live_->setGreyCard(card ? QRect(card->x, card->y, card->width, card->height) : QRect());
    if (greyCardOff_)
        greyCardOff_->setEnabled(card.has_value());
}

void MainWindow::chooseGreyCard() {
    c_->layGreyCard(true); // in simulation; on hardware the operator lays it
    live_->chooseRegion(tr("Drag a rectangle inside the grey card lying on the table (a "
                           "right click cancels)"));
    log_->append(LogLevel::Info, tr("grey card: drag a rectangle inside it in the live view"));
}

void MainWindow::stopUsingGreyCard() {
    live_->cancelChoosing();
    DetectorConfig c = grading_->config();
    if (!c.colour.greyCardPx)
        return;
    c.colour.greyCardPx.reset();
    setGrading(c);
    emit gradingChanged(c);
    c_->layGreyCard(false);
    log_->append(LogLevel::Info, tr("the grey card is no longer used: colours are balanced from "
                                    "the table"));
}

CalibrationWizard* MainWindow::openCalibrationWizard() {
    if (!wizard_) {
        QString why;
        CalibrationWorker* worker = c_->newCalibrationWorker(&why);
        if (!worker) {
            log_->append(LogLevel::Warning, tr("calibration wizard not opened: %1").arg(why));
            return nullptr;
        }
        wizard_ = new CalibrationWizard(worker, cell_.camera, cell_.calibrationPath, this);
        wizard_->setAttribute(Qt::WA_DeleteOnClose);
        connect(wizard_, &CalibrationWizard::calibrationSaved, this, [this](const QString& path) {
            log_->append(LogLevel::Info, tr("calibration saved to %1").arg(path));
            loadCalibrationFile(path); // detection uses it from the next frame
        });
    }
    wizard_->show();
    wizard_->raise();
    return wizard_;
}

ArmCalibrationDialog* MainWindow::openArmCalibration() {
    if (!armDialog_) {
        armDialog_ = new ArmCalibrationDialog(c_, cell_.cellPath, this);
        armDialog_->setAttribute(Qt::WA_DeleteOnClose);
        connect(armDialog_, &ArmCalibrationDialog::applied, this,
                [this](const QString& summary) { log_->append(LogLevel::Info, summary); });
    }
    armDialog_->show();
    armDialog_->raise();
    return armDialog_;
}

bool MainWindow::showPanel(const QString& name) {
    // By its English name (as --tab takes it, in any language) or by its tab's text.
    static const QStringList keys = {QStringLiteral("run"),    QStringLiteral("grading"),
                                     QStringLiteral("jog"),    QStringLiteral("connection"),
                                     QStringLiteral("model"),  QStringLiteral("cell"),
                                     QStringLiteral("records")};
    for (int i = 0; i < tabs_->count(); ++i)
        if (tabs_->tabText(i).compare(name, Qt::CaseInsensitive) == 0 ||
            keys.value(i).compare(name, Qt::CaseInsensitive) == 0) {
            tabs_->setCurrentIndex(i);
            return true;
        }
    return false;
}

void MainWindow::emergencyStop() {
    // The controller first, from this thread (it is thread-safe and puts the stop on the wire at
    // once); then the loop, which drops its cycle.
    c_->emergencyStop();
    log_->append(LogLevel::Error, tr("E-STOP pressed"));
}

void MainWindow::onLoopState(LoopState state, const QString& message) {
    if (!message.isEmpty())
        loopReason_ = message;
    else if (state != loopState_)
        loopReason_.clear();
    loopState_ = state;
    loopLabel_->setText(tr("Loop: %1").arg(StateBanner::loopWord(state)));
    if (!message.isEmpty())
        statusBar()->showMessage(message, 8000);
    updateEnables();
    showState();
}

void MainWindow::onServoState(ServoState state, const QString& message) {
    servoState_ = state;
    servoReason_ = message;
    servoLabel_->setText(tr("Arm: %1").arg(StateBanner::armWord(state)));
    connection_->setServoState(state, message); // the cell logs every change
    updateEnables();
    showState();
}

void MainWindow::updateEnables() {
    const bool idle = loopState_ == LoopState::Idle;
    const bool enabled = servoState_ == ServoState::Enabled;
    const bool running = loopState_ == LoopState::Detecting || loopState_ == LoopState::Picking ||
                         loopState_ == LoopState::Placing || loopState_ == LoopState::Homing;
    start_->setEnabled((idle && enabled) || loopState_ == LoopState::Paused);
    step_->setEnabled(idle && enabled);
    pause_->setEnabled(running);
    stop_->setEnabled(running || loopState_ == LoopState::Paused);
    rearm_->setEnabled(loopState_ == LoopState::EStopped || loopState_ == LoopState::Faulted ||
                       servoState_ == ServoState::EStopped || servoState_ == ServoState::Connected);
    for (const auto& [button, act] : loopControls_) // empty until the menus are built
        act->setEnabled(button->isEnabled());
    const bool jogOk = enabled && (idle || loopState_ == LoopState::Paused);
    jog_->setJogEnabled(jogOk, jogOk ? QString()
                                     : tr("Jogging needs the arm enabled and the loop idle or "
                                          "paused (now: arm %1, loop %2).")
                                           .arg(StateBanner::armWord(servoState_),
                                                StateBanner::loopWord(loopState_)));
}

} // namespace sorter::ui
