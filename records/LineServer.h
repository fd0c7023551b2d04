// The packing line's PostgreSQL server (Qt SQL's QPSQL driver): every cell sends its records
// there, with its name, and the line's report is asked of it. A cell's own SQLite file stays the
// record of truth: what it sends goes through the file's outbox, oldest first, and each record is
// stored on the server once, keyed by (cell, sequence), however often it is sent. A connection
// belongs to the thread that opened it.
#pragma once

#include "FruitRecord.h"
#include "RecordStore.h"

#include "core/Result.h"

#include <QString>
#include <QStringList>

class QSqlQuery;

#include <map>
#include <vector>

namespace sorter {

struct LineServerSpec {
    QString host = QStringLiteral("localhost");
    int port = 5432;
    QString database, user, password;

    // postgresql://USER[:PASSWORD]@HOST[:PORT]/DATABASE (the form libpq takes).
    static Result<LineServerSpec> parse(const QString& url);
    QString describe() const; // the URL without the password
};

// One cell's share of the line, or the whole line's.
struct LineCellReport {
    QString cell;
    int fruit = 0, sorted = 0;
    std::map<QString, int> perGrade;
    QDateTime firstUtc, lastUtc;
};

struct LineReport {
    std::vector<LineCellReport> cells; // by name
    LineCellReport total;              // its cell is empty
};

class LineServer {
  public:
    explicit LineServer(const LineServerSpec& spec);
    ~LineServer();
    LineServer(const LineServer&) = delete;
    LineServer& operator=(const LineServer&) = delete;

    const LineServerSpec& spec() const { return spec_; }
    // Connects (a 3 s timeout) and makes the tables if they are not there. Refused, saying what
    // to check.
    Result<bool> connect();
    bool isOpen() const;
    // The records (with the lots they belong to) in one transaction, in the order given; those
    // the server has already are left as they are. The number the server did not have.
    // `source` is the records file's own id: a record of the same cell and sequence from another
    // file is refused (two files under one cell name), not taken for a resend.
    Result<int> send(const std::vector<FruitRecord>& records, const std::vector<LotInfo>& lots,
                     const QString& source);
    // The lots as they are now (their ends among them), under each of `cells`.
    Result<bool> sendLots(const QStringList& cells, const std::vector<LotInfo>& lots);
    // The line's report: every cell's records, or one lot's by name across the cells.
    Result<LineReport> report(const QString& lotName = {}) const;
    // A cell's records on the server, in the order it stored them (for checks).
    Result<std::vector<qint64>> sequences(const QString& cell) const;

  private:
    static QString upsertLot(QSqlQuery& q, const QString& cell, const LotInfo& lot);
    LineServerSpec spec_;
    QString connection_;
};

// Sends what `store`'s outbox holds to `server`, oldest first, in batches of `batch`, each taken
// off the outbox once the server has committed it. The records sent (newly stored or already
// there), or why it stopped: what was not sent stays in the outbox for the next time.
Result<int> flushOutbox(RecordStore& store, LineServer& server, int batch = 200);

} // namespace sorter
