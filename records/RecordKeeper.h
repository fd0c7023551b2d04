// The cell's records, kept in a thread of their own: a RecordStore opened there, a record per
// finished test appended in the order the tests ended, lots opened and closed, exports and
// reports. Its owner calls it by queued calls only and hears from it by signals carrying values.
// A record that cannot be written (a full disk, a folder made read-only) is kept, in order, and
// written before any later one once the file takes it again: nothing is dropped while the
// program runs.
#pragma once

#include "FruitRecord.h"
#include "LineServer.h"
#include "RecordStore.h"

#include <QMetaType>
#include <QObject>
#include <QTimer>

#include <deque>
#include <memory>
#include <vector>

namespace sorter {

// What the window shows of the records.
struct RecordsView {
    QString path;
    bool ready = false;  // the file is open and took the last record
    QString error;       // why not, and what to do
    int pending = 0;     // records finished but not yet written
    QString server;      // the line server (its URL without the password); empty: none
    QString serverError; // why the line server does not take records now
    int outbox = 0;      // records on file that the line server has not yet confirmed
    std::vector<LotInfo> lots;
    LotReport current;               // the open lot, or the day's default lot
    std::vector<FruitRecord> newest; // the current lot's last records, newest first
    static constexpr int kNewest = 30;
};

class RecordKeeper : public QObject {
    Q_OBJECT
  public:
    explicit RecordKeeper(QObject* parent = nullptr);
    ~RecordKeeper() override;

    // All of these run in the keeper's thread (call them queued).
    // Before open(): every record is also queued in the file's outbox for the line server (the
    // LineSender, in a thread of its own, sends it).
    void keepOutbox() { store_.setOutbox(true); }
    void open(const QString& path);
    void append(const sorter::FruitRecord& record);
    // The records kept back, written now if the file takes them.
    void retry();
    void openLot(const QString& name, const QString& grower, const QString& variety,
                 const QString& note);
    void closeLot();
    // The lot's records as CSV, or its report as .pdf or .html; answered by saved().
    void exportCsv(qint64 lotId, const QString& path);
    void saveReport(qint64 lotId, const QString& path);
    // At the end: the records kept back written once more; the ones that still cannot be are
    // given, as CSV rows, in the log (the last place left to put them).
    void finish();

  signals:
    void changed(const sorter::RecordsView& view);
    // A record on file (its lot and sequence filled in).
    void written(const sorter::FruitRecord& record);
    // A record could not be written: it is kept back, with those after it. `error` says why and
    // what to do.
    void failed(const QString& error);
    void saved(const QString& path, const QString& error);
    // After open() and retry(): whether the records can be written now (empty), or why not.
    void readiness(const QString& error);
    void logLine(const QString& text, bool error);

  private:
    bool drain(); // writes the kept records in order; false at the first refusal
    void refreshSoon();
    void refresh();

    RecordStore store_;
    QString path_; // the file asked for (open or not)
    std::deque<FruitRecord> pending_;
    QString error_;
    QTimer* refresh_ = nullptr;
};

// Sends a records file's outbox to the line server, from a thread of its own with its own
// connection to the file, so that a slow or silent server never delays the records themselves.
// Nudged when records or lots change; while the server is away it tries every 5 s.
class LineSender : public QObject {
    Q_OBJECT
  public:
    LineSender(const LineServerSpec& spec, const QString& path, QObject* parent = nullptr);
    ~LineSender() override;

    // In the sender's thread (queued).
    void start();
    void nudge();

  signals:
    // The server's state: `error` empty while it takes records; `waiting` in the outbox.
    void state(const QString& server, const QString& error, int waiting);
    void logLine(const QString& text, bool error);

  private:
    void send();

    LineServerSpec spec_;
    QString path_;
    RecordStore store_;
    std::unique_ptr<LineServer> server_;
    QString error_;
    QTimer *soon_ = nullptr, *retry_ = nullptr;
};

void registerRecordMetaTypes();

} // namespace sorter

Q_DECLARE_METATYPE(sorter::FruitRecord)
Q_DECLARE_METATYPE(sorter::RecordsView)
