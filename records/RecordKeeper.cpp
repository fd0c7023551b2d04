// The records' thread: writes in order, keeps back what the file refuses, and tells the window.
#include "RecordKeeper.h"

#include "LotReportDocument.h"

namespace sorter {

void registerRecordMetaTypes() {
    qRegisterMetaType<FruitRecord>();
    qRegisterMetaType<RecordsView>();
}

RecordKeeper::RecordKeeper(QObject* parent) : QObject(parent) {
    registerRecordMetaTypes();
    refresh_ = new QTimer(this); // a child: moves with the keeper to its thread
    refresh_->setSingleShot(true);
    refresh_->setInterval(500); // the view at most twice a second, however fast fruit come
    connect(refresh_, &QTimer::timeout, this, &RecordKeeper::refresh);
}

RecordKeeper::~RecordKeeper() = default;

void RecordKeeper::open(const QString& path) {
    path_ = path;
    const Result<bool> opened = store_.open(path);
    error_ = opened ? QString()
                    : tr("records cannot be kept in %1: %2. Sorting waits until they can: free "
                         "the disk or choose another records file (sorter --records FILE).")
                          .arg(path, QString::fromStdString(opened.error()));
    if (!error_.isEmpty())
        emit logLine(error_, true);
    else
        emit logLine(tr("records: %1").arg(path), false);
    refresh();
    emit readiness(error_);
}

bool RecordKeeper::drain() {
    while (!pending_.empty()) {
        const Result<FruitRecord> done = store_.append(pending_.front());
        if (!done) {
            error_ = tr("a record could not be written to %1: %2. Sorting pauses; %3 record(s) "
                        "are kept and will be written first. Free the disk or make the folder "
                        "writable, then Start.")
                         .arg(store_.path(), QString::fromStdString(done.error()))
                         .arg(pending_.size());
            return false;
        }
        pending_.pop_front();
        emit written(done.value());
    }
    error_.clear();
    return true;
}

void RecordKeeper::append(const FruitRecord& record) {
    pending_.push_back(record);
    if (!store_.isOpen()) {
        error_ = tr("records are not kept (no records file is open); %1 record(s) wait in memory")
                     .arg(pending_.size());
        emit failed(error_);
        refreshSoon();
        return;
    }
    const bool hadError = !error_.isEmpty();
    if (!drain()) {
        emit failed(error_);
        emit logLine(error_, true);
    } else if (hadError) {
        emit logLine(tr("records: written again to %1").arg(store_.path()), false);
    }
    refreshSoon();
}

void RecordKeeper::retry() {
    if (!store_.isOpen()) { // the file was refused at the start: try it again
        if (!path_.isEmpty())
            open(path_);
        return;
    }
    const bool hadError = !error_.isEmpty();
    if (!drain()) {
        emit failed(error_);
    } else if (hadError) {
        emit logLine(tr("records: written again to %1").arg(store_.path()), false);
    }
    refresh();
    emit readiness(error_);
}

void RecordKeeper::openLot(const QString& name, const QString& grower, const QString& variety,
                           const QString& note) {
    const Result<qint64> lot = store_.openLot(name, grower, variety, note);
    emit logLine(lot ? tr("lot %1 opened: %2").arg(lot.value()).arg(name)
                     : tr("the lot was not opened: %1").arg(QString::fromStdString(lot.error())),
                 !lot);
    refresh();
}

void RecordKeeper::closeLot() {
    const Result<qint64> lot = store_.currentLot();
    const Result<bool> closed = store_.closeLot();
    emit logLine(closed
                     ? tr("lot %1 closed; records go to the day's lot until another is opened")
                           .arg(lot ? lot.value() : 0)
                     : tr("the lot was not closed: %1").arg(QString::fromStdString(closed.error())),
                 !closed);
    refresh();
}

void RecordKeeper::exportCsv(qint64 lotId, const QString& path) {
    const Result<std::vector<FruitRecord>> all = store_.records(lotId);
    const Result<int> done =
        all ? sorter::exportCsv(all.value(), path) : Result<int>::failure(all.error());
    emit saved(path, done ? QString() : QString::fromStdString(done.error()));
}

void RecordKeeper::saveReport(qint64 lotId, const QString& path) {
    const Result<LotReport> report = store_.report(lotId);
    const Result<qint64> done =
        report ? saveLotReport(report.value(), path) : Result<qint64>::failure(report.error());
    emit saved(path, done ? QString() : QString::fromStdString(done.error()));
}

void RecordKeeper::finish() {
    if (!pending_.empty() && !(store_.isOpen() && drain())) {
        qWarning("%s records could not be written to %s; as CSV (%s):",
                 qPrintable(QString::number(pending_.size())), qPrintable(path_),
                 qPrintable(csvHeader()));
        for (const FruitRecord& r : pending_)
            qWarning("%s", qPrintable(csvRow(r)));
    }
    refresh_->stop();
}

void RecordKeeper::refreshSoon() {
    if (!refresh_->isActive())
        refresh_->start();
}

void RecordKeeper::refresh() {
    RecordsView v;
    v.path = path_;
    v.error = error_;
    v.ready = store_.isOpen() && error_.isEmpty();
    v.pending = int(pending_.size());
    if (store_.outboxOn() && store_.isOpen())
        if (const Result<int> n = store_.outboxSize())
            v.outbox = n.value();
    if (store_.isOpen()) {
        if (const auto lots = store_.lots())
            v.lots = lots.value();
        // The lot records go to now (the day's default lot is made when first needed).
        if (const Result<qint64> lot = store_.currentLot()) {
            if (const auto report = store_.report(lot.value()))
                v.current = report.value();
            if (const auto newest = store_.records(lot.value(), RecordsView::kNewest)) {
                v.newest = newest.value();
                for (FruitRecord& r : v.newest)
                    if (const Result<QByteArray> t = store_.thumbnail(r.cell, r.sequence))
                        r.thumbnailJpeg = t.value();
            }
        }
    }
    emit changed(v);
}

LineSender::LineSender(const LineServerSpec& spec, const QString& path, QObject* parent)
    : QObject(parent), spec_(spec), path_(path) {
    soon_ = new QTimer(this); // children: they move with the sender to its thread
    soon_->setSingleShot(true);
    soon_->setInterval(100); // records that come together go together
    connect(soon_, &QTimer::timeout, this, &LineSender::send);
    retry_ = new QTimer(this);
    retry_->setSingleShot(true);
    retry_->setInterval(5000);
    connect(retry_, &QTimer::timeout, this, &LineSender::send);
}

LineSender::~LineSender() = default;

void LineSender::start() {
    server_ = std::make_unique<LineServer>(spec_);
    send(); // what waited in the outbox since the last session
}

void LineSender::nudge() {
    if (error_.isEmpty() && !soon_->isActive())
        soon_->start(); // while the server is away, the retry timer sends
}

void LineSender::send() {
    if (!server_)
        return;
    if (!store_.isOpen()) {
        store_.setOutbox(true);
        if (const Result<bool> opened = store_.open(path_); !opened) {
            error_ = QString::fromStdString(opened.error());
            emit state(spec_.describe(), error_, -1);
            retry_->start();
            return;
        }
    }
    const Result<int> sent = flushOutbox(store_, *server_);
    const Result<int> left = store_.outboxSize();
    const int waiting = left ? left.value() : -1;
    if (!sent) {
        if (error_.isEmpty())
            emit logLine(tr("%1; the records wait in this cell's file (%2 so far) and are sent "
                            "when it is back")
                             .arg(QString::fromStdString(sent.error()))
                             .arg(waiting),
                         true);
        error_ = QString::fromStdString(sent.error());
        retry_->start();
    } else if (!error_.isEmpty()) {
        error_.clear();
        emit logLine(tr("the line server %1 takes records again: those that waited are sent")
                         .arg(spec_.describe()),
                     false);
    }
    emit state(spec_.describe(), error_, waiting);
}

} // namespace sorter
