// The main window's menu bar, the cell's keys, the state banner and the frame watch, and quitting:
// File, Cell, View and Help; Quit asks first while the arm moves, stops it, and is logged.
#include "MainWindow.h"

#include "CellPanel.h"
#include "LiveView.h"
#include "LogPanel.h"
#include "RecordsPanel.h"
#include "StateBanner.h"

#include <Eigen/Core>
#include <opencv2/core/version.hpp>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QStatusBar>
#include <QTabWidget>
#include <QTextBrowser>
#include <QTimer>
#include <QVBoxLayout>

namespace sorter::ui {

QString operatorGuideMarkdown(const QString& readme) {
    // From the operator's section of the README to the section after the wizard's, without the
    // screenshots (their files are not in the program).
    const qsizetype from = readme.indexOf(QStringLiteral("\n## The operator application"));
    if (from < 0)
        return {};
    qsizetype to = readme.indexOf(QStringLiteral("\n## Packaging"), from);
    if (to < 0)
        to = readme.size();
    QString guide = readme.mid(from + 1, to - from - 1);
    guide.remove(QRegularExpression(QStringLiteral("!\\[[^\\]]*\\]\\([^)]*\\)")));
    return guide;
}

namespace {

bool sorting(LoopState s) {
    return !atRest(s); // Detecting, Picking, Placing, Homing, or Paused mid-cycle
}

} // namespace

void MainWindow::buildMenus() {
    auto action = [this](QMenu* menu, const QString& text, const QList<QKeySequence>& keys,
                         auto slot) {
        QAction* a = menu->addAction(text);
        a->setShortcuts(keys);
        a->setShortcutContext(Qt::WindowShortcut);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    QMenu* file = menuBar()->addMenu(tr("&File"));
    action(file, tr("Open profile..."), {}, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open a fruit profile"), cell_.profileFolders.value(0),
            tr("Profiles (*.yaml *.yml);;All files (*)"));
        if (!path.isEmpty())
            loadProfileFile(path);
    });
    action(file, tr("Save profile as..."), {}, [this] {
        bool ok = false;
        const QString name =
            QInputDialog::getText(this, tr("Save the profile"), tr("Name of the profile:"),
                                  QLineEdit::Normal, profileName_, &ok);
        if (ok && !name.trimmed().isEmpty())
            saveProfileAs(name.trimmed());
    });
    action(file, tr("Open grade table..."), {}, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open a grade table"), cell_.gradeTableFolder,
                                         tr("Grade tables (*.yaml *.yml);;All files (*)"));
        if (!path.isEmpty())
            loadGradeTableFile(path);
    });
    action(file, tr("Open calibration..."), {}, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open a camera calibration"), cell_.calibrationPath,
            tr("Calibrations (*.yaml *.yml);;All files (*)"));
        if (!path.isEmpty())
            loadCalibrationFile(path);
    });
    file->addSeparator();
    action(file, tr("Save the cell file as..."), {}, [this] { cellPanel_->saveAs(); });
    exportAct_ =
        action(file, tr("Export the lot as CSV..."), {}, [this] { records_->askExport(); });
    reportAct_ =
        action(file, tr("Save the lot's report..."), {}, [this] { records_->askReport(); });
    // Only when there are records to export.
    connect(file, &QMenu::aboutToShow, this, [this] {
        const bool can = c_->keepsRecords() && records_->canExport();
        exportAct_->setEnabled(can);
        reportAct_->setEnabled(can);
    });
    file->addSeparator();
    action(file, tr("&Quit"), {QKeySequence(Qt::CTRL | Qt::Key_Q)}, [this] { close(); });

    QMenu* cell = menuBar()->addMenu(tr("&Cell"));
    loopControls_ = {
        {start_, action(cell, tr("Start"), {QKeySequence(Qt::Key_F5)}, [this] { c_->start(); })},
        {pause_, action(cell, tr("Pause"), {QKeySequence(Qt::Key_F6)}, [this] { c_->pause(); })},
        {stop_, action(cell, tr("Stop"), {QKeySequence(Qt::Key_F7)}, [this] { c_->stop(); })},
        {step_, action(cell, tr("Step"), {QKeySequence(Qt::Key_F8)}, [this] { c_->step(); })},
        {rearm_, action(cell, tr("Re-arm"), {QKeySequence(Qt::CTRL | Qt::Key_R)},
                        [this] { c_->rearm(); })}};
    cell->addSeparator();
    // Esc stops the arm wherever the focus is, even as it closes a drop-down list: stopping when
    // unsure is the safe side.
    action(cell, tr("E-STOP"), {QKeySequence(Qt::Key_Escape), QKeySequence(Qt::Key_Pause)},
           [this] { emergencyStop(); });
    cell->addSeparator();
    action(cell, tr("Calibrate camera..."), {}, [this] { openCalibrationWizard(); });
    action(cell, tr("Locate the arm..."), {}, [this] { openArmCalibration(); });
    action(cell, tr("Calibrate the table's colour"), {}, [this] { c_->measureTableColour(); });
    action(cell, tr("Use a grey card..."), {}, [this] { chooseGreyCard(); });
    greyCardOff_ =
        action(cell, tr("Stop using the grey card"), {}, [this] { stopUsingGreyCard(); });
    greyCardOff_->setEnabled(false);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    for (int i = 0; i < tabs_->count(); ++i)
        action(view, tabs_->tabText(i), {QKeySequence(Qt::ALT | Qt::Key(Qt::Key_1 + i))},
               [this, i] { tabs_->setCurrentIndex(i); });
    view->addSeparator();
    if (auto* dock = findChild<QDockWidget*>(QStringLiteral("logDock")))
        view->addAction(dock->toggleViewAction());

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    action(help, tr("Operator's guide"), {QKeySequence(Qt::Key_F1)}, [this] { showGuide(); });
    action(help, tr("About Sorter"), {}, [this] { showAbout(); });

    // The tool bar's buttons say their keys.
    for (const auto& [button, act] : loopControls_)
        button->setToolTip(QStringLiteral("%1 (%2)").arg(
            button->toolTip(), act->shortcut().toString(QKeySequence::NativeText)));
}

void MainWindow::showGuide() {
    QFile readme(QStringLiteral(":/sorter/help/README.md"));
    QString guide;
    if (readme.open(QIODevice::ReadOnly))
        guide = operatorGuideMarkdown(QString::fromUtf8(readme.readAll()));
    auto* dialog = new QDialog(this);
    dialog->setObjectName(QStringLiteral("operatorGuide"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowTitle(tr("Operator's guide"));
    auto* layout = new QVBoxLayout(dialog);
    auto* text = new QTextBrowser(dialog);
    if (guide.isEmpty())
        text->setPlainText(tr("The guide is missing from this build; see README.md."));
    else
        text->setMarkdown(guide);
    layout->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    layout->addWidget(buttons);
    const QSize room = size() * 0.9;
    dialog->resize(std::min(room.width(), 900), std::min(room.height(), 700));
    dialog->show();
}

void MainWindow::showAbout() {
    const QString text =
        tr("<h3>Sorter %1</h3><p>The operator application of a machine-vision fruit-sorting "
           "cell.</p><p>Built with:</p><ul><li>Qt %2 (LGPL 3)</li><li>OpenCV %3 (Apache "
           "2.0)</li><li>Eigen %4.%5.%6 (MPL 2.0)</li><li>SQLite, through Qt SQL (public "
           "domain)</li></ul>")
            .arg(QApplication::applicationVersion(), QLatin1String(qVersion()),
                 QLatin1String(CV_VERSION))
            .arg(EIGEN_WORLD_VERSION)
            .arg(EIGEN_MAJOR_VERSION)
            .arg(EIGEN_MINOR_VERSION);
    QMessageBox::about(this, tr("About Sorter"), text);
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (sorting(loopState_) && !quitting_) {
        const auto answer = QMessageBox::question(
            this, tr("Quit Sorter"), tr("The arm is sorting. Stop it where it is, and quit?"),
            QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
        event->ignore();
        if (answer != QMessageBox::Yes) {
            log_->append(LogLevel::Info, tr("quit cancelled: the sort goes on"));
            return;
        }
        stopTheArmAndClose(tr("quit while sorting"));
        return;
    }
    log_->append(LogLevel::Info, tr("window closed (%1)").arg(loopStateWord(loopState_)));
    QMainWindow::closeEvent(event);
}

void MainWindow::stopTheArmAndClose(const QString& why) {
    if (!sorting(loopState_) || quitting_) {
        close();
        return;
    }
    log_->append(LogLevel::Warning, tr("%1: the arm is stopped first").arg(why));
    quitting_ = true;
    c_->emergencyStop();
    // Closed once the loop says it is at rest (or after 3 s, whatever it says).
    quitClock_.start();
    auto* watch = new QTimer(this);
    connect(watch, &QTimer::timeout, this, [this, watch] {
        if (!atRest(loopState_) && quitClock_.elapsed() < 3000)
            return;
        watch->stop();
        close();
    });
    watch->start(20);
}

void MainWindow::watchFrames() {
    // A camera that stops delivering says so, instead of its last frame rate.
    if (!lastFrame_.isValid())
        return;
    const qint64 ms = lastFrame_.elapsed();
    const bool expected = c_->config().liveFps > 0 || sorting(loopState_);
    if (!expected || ms < 2000) {
        live_->setStale({});
        return;
    }
    const QString notice = tr("no frames for %1 s").arg(ms / 1000);
    live_->setStale(notice);
    rateLabel_->setText(notice);
    connection_->setCameraState(notice);
}

void MainWindow::showState() {
    const bool armStopped =
        servoState_ == ServoState::EStopped || servoState_ == ServoState::Faulted;
    const QString reason = armStopped && !servoReason_.isEmpty() ? servoReason_ : loopReason_;
    banner_->showState(loopState_, servoState_, reason);
    // The E-STOP button says when the cell is stopped; Re-arm, the way back, stands out.
    const bool stopped = banner_->text().tone == BannerText::Tone::Stopped ||
                         banner_->text().tone == BannerText::Tone::Faulted;
    estop_->setText(stopped ? tr("STOPPED  (Re-arm: Ctrl+R)") : tr("E-STOP  (Esc)"));
    estop_->setProperty("stopped", stopped);
    estop_->setStyleSheet(
        stopped ? QStringLiteral("QPushButton { background: #4a0000; color: #ffd600; "
                                 "font-weight: bold; font-size: 15px; border: 3px solid #ffd600; "
                                 "border-radius: 6px; padding: 4px 12px; }")
                : QStringLiteral("QPushButton { background: #d00000; color: white; "
                                 "font-weight: bold; font-size: 15px; border-radius: 6px; "
                                 "padding: 4px 12px; } QPushButton:pressed { background: "
                                 "#900000; }"));
    rearm_->setStyleSheet(stopped ? QStringLiteral("QPushButton { background: #ffd600; "
                                                   "font-weight: bold; }")
                                  : QString());
}

} // namespace sorter::ui
