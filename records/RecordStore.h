// The cell's records in SQLite through Qt SQL: a file (WAL mode), a schema versioned with
// migrations (PRAGMA user_version), one transaction per record, indexes for the reports. A
// store belongs to the thread that opened it (a Qt SQL connection must not change threads).
#pragma once

#include "FruitRecord.h"
#include "core/Result.h"

#include <QString>
#include <QStringList>

class QSqlQuery;

#include <utility>
#include <vector>

namespace sorter {

class RecordStore {
  public:
    static constexpr int kSchemaVersion = 4;

    RecordStore();
    ~RecordStore();
    RecordStore(const RecordStore&) = delete;
    RecordStore& operator=(const RecordStore&) = delete;

    // Opens (or creates, with its folder) the database at `path` and brings its schema up to
    // date. Refused, with what to do: not an SQLite file, a schema newer than this program
    // knows, a folder or file that cannot be written. Nothing is changed in a file refused.
    Result<bool> open(const QString& path);
    bool isOpen() const;
    QString path() const { return path_; }
    // The open file's own id (random, made with the file's schema version 2), which the line
    // server keeps beside each record.
    const QString& fileIdentity() const { return fileId_; }

    // A lot opened now (the one open before is closed); its id.
    Result<qint64> openLot(const QString& name, const QString& grower, const QString& variety,
                           const QString& note);
    Result<bool> closeLot();
    // The open lot, or today's default lot (made when first needed).
    Result<qint64> currentLot();

    // One record, in its own transaction, in the current lot (its lotId is set). Its sequence is
    // the cell's next when 0.
    Result<FruitRecord> append(FruitRecord record);

    Result<std::vector<LotInfo>> lots() const;
    // A lot by id, or by name (the latest of that name).
    Result<LotInfo> findLot(const QString& idOrName) const;
    // A lot's records in the order they were written; with `newest` > 0, only its last `newest`
    // records, newest first.
    Result<std::vector<FruitRecord>> records(qint64 lotId, int newest = 0) const;
    Result<LotReport> report(qint64 lotId) const;
    // A record's thumbnail (empty: none kept). records() leaves them out, for the reports' sake.
    Result<QByteArray> thumbnail(const QString& cell, qint64 sequence) const;

    // The outbox (for a line server): while on, each record appended is queued in the same
    // transaction; outbox() gives the oldest `limit` queued, confirmSent() takes them off once the
    // server has committed them.
    void setOutbox(bool on) { outbox_ = on; }
    bool outboxOn() const { return outbox_; }
    Result<std::vector<FruitRecord>> outbox(int limit) const;
    Result<int> outboxSize() const;
    Result<bool> confirmSent(const std::vector<FruitRecord>& sent);
    // The lots' change count and the count last sent to the line server.
    Result<std::pair<qint64, qint64>> lotsVersions() const;
    Result<bool> setLotsSent(qint64 version);
    Result<QStringList> cells() const; // the cell names the file's records carry

  private:
    Result<bool> migrate();
    static FruitRecord recordFrom(const QSqlQuery& q); // a row of the records' 21 columns
    Result<QString> fileId() const;
    QString fileId_;
    QString connection_;
    bool outbox_ = false;
    QString path_;
};

// Where the operator application keeps its records: records.db in the data folder Qt gives the
// application "Sorter" of the organisation "Sorter", whichever program asks (sorter-cli too).
QString defaultRecordsPath();

// The records as CSV (RFC 4180: a header row, fields quoted where they hold a comma, a quote or
// a line break; ISO 8601 times; mm). Written atomically.
Result<int> exportCsv(const std::vector<FruitRecord>& records, const QString& path);
// One record as a CSV row (no line end), and the header.
QString csvHeader();
QString csvRow(const FruitRecord& r);

} // namespace sorter
