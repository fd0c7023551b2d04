// The calibration wizard: its pages in order, over one session (see CalibrationPages.h).
#include "CalibrationWizard.h"

namespace sorter::ui {

CalibrationWizard::CalibrationWizard(CalibrationWorker* worker, const CameraModel& nominal,
                                     const QString& savePath, QWidget* parent)
    : QWizard(parent) {
    session_.worker = worker;
    session_.nominal = nominal;
    setObjectName(QStringLiteral("calibrationWizard"));
    setWindowTitle(tr("Camera calibration"));
    setWizardStyle(QWizard::ClassicStyle);
    setMinimumSize(820, 560); // within a 1024 x 600 panel
    setPage(BoardPage, new ui::BoardPage(session_, this));
    capture_ = new ui::CapturePage(session_, this);
    setPage(CapturePage, capture_);
    setPage(CalibratePage, new ui::CalibratePage(session_, this));
    setPage(ResultsPage, new ui::ResultsPage(session_, this));
    setPage(TablePage, new ui::TablePage(session_, this));
    auto* save = new ui::SavePage(session_, savePath, this);
    setPage(SavePage, save);
    connect(save, &ui::SavePage::saved, this, &CalibrationWizard::calibrationSaved);
    // Frames only while the capture page shows.
    connect(this, &QWizard::currentIdChanged, this, [this](int id) {
        if (id != CapturePage)
            capture_->stopFrames();
    });
}

CalibrationWizard::~CalibrationWizard() {
    capture_->stopFrames();
    // The worker finishes what it is doing (a calibration stops at its next round) and goes, in
    // its own thread; nothing here waits for it.
    session_.worker->cancel();
    session_.worker->deleteLater();
}

void CalibrationWizard::setFrameIntervalMs(int ms) {
    capture_->setFrameIntervalMs(ms);
}

} // namespace sorter::ui
