// The records' SQLite store: the schema made and versioned, records in lots and read back whole,
// the report's counts and quantiles, CSV as RFC 4180 asks, and bad files refused untouched.
#include "records/RecordStore.h"
#include "tests/support/SqlitePeek.h"

#include <QFile>
#include <QFileInfo>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/resource.h>

#include <algorithm>
#include <csignal>

using namespace sorter;

namespace {

FruitRecord fruit(const QString& outcome, double diameter, int grade, const QString& gradeName,
                  int bin) {
    FruitRecord r;
    r.cell = QStringLiteral("cell-1");
    r.xMm = -120.5;
    r.yMm = 33.25;
    r.diameterMm = diameter;
    r.flattening = 0.12;
    r.grade = grade;
    r.gradeName = gradeName;
    r.bin = bin;
    r.outcome = outcome;
    r.attempts = 1;
    r.cycleS = 1.9;
    r.simulated = true;
    r.trueDiameterMm = diameter + 0.3;
    r.trueBin = bin;
    r.hueDeg = 31.5;
    r.chroma = 58.25;
    r.colourShare = 0.875;
    r.stage = QStringLiteral("light_red");
    r.cci = 12.25;
    return r;
}

using sorter::testing::sqliteScalar;

} // namespace

class TestRecords : public QObject {
    Q_OBJECT
  private slots:
    void recordsGoIntoLotsAndReadBackWhole();
    void reportCountsAndQuantiles();
    void csvQuotesAsRfc4180Asks();
    void badFilesAreRefusedAndLeftAlone();
    void aVersionOneFileMigratesAndKeepsItsRecords();
    void theOutboxQueuesOnlyWhileOnAndEmptiesWhenConfirmed();
    void aFullDiskRefusesARecordAndKeepsEveryOneWritten();
};

void TestRecords::recordsGoIntoLotsAndReadBackWhole() {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("sub/records.db")); // the folder is made
    {
        RecordStore store;
        const auto opened = store.open(path);
        QVERIFY2(opened.ok(), opened.error().c_str());
        // No lot open: the day's default lot takes them; sequences count per cell from 1.
        const auto a =
            store.append(fruit(QStringLiteral("sorted"), 55.2, 1, QStringLiteral("medium"), 1));
        QVERIFY2(a.ok(), a.error().c_str());
        QCOMPARE(a->sequence, qint64(1));
        const qint64 dayLot = a->lotId;
        const auto lot = store.openLot(QStringLiteral("L-0042"), QStringLiteral("Finca Sol"),
                                       QStringLiteral("Roma"), QStringLiteral("first pick, rain"));
        QVERIFY2(lot.ok(), lot.error().c_str());
        QVERIFY(lot.value() != dayLot);
        FruitRecord missed = fruit(QStringLiteral("missed"), 61.0, 2, QStringLiteral("large"), 2);
        missed.reason = QStringLiteral("not grasped after 3 attempts");
        missed.attempts = 3;
        missed.trueBin.reset();
        missed.thumbnailJpeg = QByteArray("\xff\xd8 a picture");
        const auto b = store.append(missed);
        QVERIFY2(b.ok(), b.error().c_str());
        QCOMPARE(b->lotId, lot.value());
        QCOMPARE(b->sequence, qint64(2));
        QVERIFY(store.closeLot().value());
        const auto lots = store.lots();
        QCOMPARE(int(lots->size()), 2);
        QVERIFY(!lots->back().open());
        QCOMPARE(store.findLot(QStringLiteral("L-0042"))->grower, QStringLiteral("Finca Sol"));
        const auto inLot = store.records(lot.value());
        QCOMPARE(int(inLot->size()), 1);
        const FruitRecord& r = inLot->front();
        QCOMPARE(r.outcome, QStringLiteral("missed"));
        QCOMPARE(r.reason, missed.reason);
        QCOMPARE(r.attempts, 3);
        QCOMPARE(r.diameterMm, 61.0);
        QCOMPARE(r.xMm, -120.5);
        QVERIFY(r.trueDiameterMm && std::abs(*r.trueDiameterMm - 61.3) < 1e-12);
        QVERIFY(!r.trueBin);
        QCOMPARE(r.hueDeg.value_or(-1), 31.5);
        QCOMPARE(r.chroma.value_or(-1), 58.25);
        QCOMPARE(r.colourShare.value_or(-1), 0.875);
        QCOMPARE(r.stage, QStringLiteral("light_red"));
        QCOMPARE(r.cci.value_or(-1), 12.25);
        QVERIFY(r.thumbnailJpeg.isEmpty()); // records() leaves the pictures out
        QCOMPARE(store.thumbnail(r.cell, r.sequence).value(), missed.thumbnailJpeg);
        QVERIFY(r.thumbnailJpeg.isEmpty()); // records() leaves the pictures out
        QCOMPARE(store.thumbnail(r.cell, r.sequence).value(), QByteArray("\xff\xd8 a picture"));
        QVERIFY(std::abs(r.timeUtc.msecsTo(QDateTime::currentDateTimeUtc())) < 60000);
        // The same cell and sequence twice is refused (the key a line's server relies on).
        FruitRecord again = missed;
        again.sequence = 2;
        QVERIFY(!store.append(again).ok());
    }
    // WAL mode, the schema's version, and the file whole.
    QCOMPARE(sqliteScalar(path, QStringLiteral("PRAGMA journal_mode")).toString(),
             QStringLiteral("wal"));
    QCOMPARE(sqliteScalar(path, QStringLiteral("PRAGMA user_version")).toInt(),
             RecordStore::kSchemaVersion);
    QCOMPARE(sqliteScalar(path, QStringLiteral("PRAGMA integrity_check")).toString(),
             QStringLiteral("ok"));
    // Opened again: nothing migrated twice, the records still there.
    RecordStore again;
    QVERIFY(again.open(path).ok());
    QCOMPARE(int(again.lots()->size()), 2);
}

void TestRecords::reportCountsAndQuantiles() {
    QTemporaryDir dir;
    RecordStore store;
    QVERIFY(store.open(dir.filePath(QStringLiteral("r.db"))).ok());
    const auto opened = store.openLot(QStringLiteral("L"), {}, {}, {}); // no grower, no note
    QVERIFY2(opened.ok(), opened.error().c_str());
    const qint64 lot = opened.value();
    // 10 sorted fruit of 41 ... 59 mm (two grades), one missed, one out of grade.
    for (int i = 0; i < 10; ++i) {
        const double d = 41 + 2 * i;
        QVERIFY(store
                    .append(fruit(QStringLiteral("sorted"), d, d < 50 ? 0 : 1,
                                  d < 50 ? QStringLiteral("small") : QStringLiteral("medium"),
                                  d < 50 ? 0 : 1))
                    .ok());
    }
    FruitRecord missed = fruit(QStringLiteral("missed"), 52, 1, QStringLiteral("medium"), 1);
    missed.reason = QStringLiteral("not grasped");
    QVERIFY(store.append(missed).ok());
    QVERIFY(store
                .append(fruit(QStringLiteral("out_of_grade"), 90, -1,
                              QStringLiteral("out of grade"), -1))
                .ok());
    const auto rep = store.report(lot);
    QVERIFY2(rep.ok(), rep.error().c_str());
    QCOMPARE(rep->fruit, 12);
    QCOMPARE(rep->perOutcome.at(QStringLiteral("sorted")), 10);
    QCOMPARE(rep->perOutcome.at(QStringLiteral("missed")), 1);
    QCOMPARE(rep->perGrade.at(QStringLiteral("small")), 5);
    QCOMPARE(rep->perGrade.at(QStringLiteral("medium")), 6);
    QCOMPARE(rep->perBin.at(0), 5); // only sorted fruit count in a bin
    QCOMPARE(rep->perBin.at(1), 5);
    QCOMPARE(rep->missReasons.at(QStringLiteral("not grasped")), 1);
    // 12 diameters: 41, 43, ..., 59, 52, 90. Median of the sorted twelve: (51 + 52) / 2.
    QCOMPARE(rep->diameterMin, 41.0);
    QCOMPARE(rep->diameterMax, 90.0);
    QCOMPARE(rep->diameterP50, 51.5);
    int histogramTotal = 0;
    for (int n : rep->histogram)
        histogramTotal += n;
    QCOMPARE(histogramTotal, 12);
    QCOMPARE(rep->histogramFromMm, 40.0);
}

void TestRecords::csvQuotesAsRfc4180Asks() {
    FruitRecord r = fruit(QStringLiteral("missed"), 50, 0, QStringLiteral("small, \"A\""), 0);
    r.reason = QStringLiteral("line one\nline two");
    const QString row = csvRow(r);
    QVERIFY2(row.contains(QStringLiteral("\"small, \"\"A\"\"\"")), qPrintable(row));
    QVERIFY(row.contains(QStringLiteral("\"line one\nline two\"")));
    QCOMPARE(csvHeader().count(QLatin1Char(',')), 22);
    QVERIFY2(row.endsWith(QLatin1String(",31.50,58.25,0.8750,light_red,12.25")), qPrintable(row));
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("lot.csv"));
    QCOMPARE(
        exportCsv({r, fruit(QStringLiteral("sorted"), 55, 1, QStringLiteral("medium"), 1)}, path)
            .value(),
        2);
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray all = f.readAll();
    QVERIFY(all.startsWith(csvHeader().toUtf8() + "\r\n"));
    QCOMPARE(all.count("\r\n"), 3); // header and two rows (the quoted line break is a bare \n)
}

void TestRecords::badFilesAreRefusedAndLeftAlone() {
    QTemporaryDir dir;
    // Not SQLite: refused, the file untouched.
    const QString text = dir.filePath(QStringLiteral("notes.db"));
    QFile f(text);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("these are my notes, not a database\n");
    f.close();
    RecordStore a;
    const auto r = a.open(text);
    QVERIFY(!r.ok());
    QVERIFY2(QString::fromStdString(r.error()).contains(QLatin1String("not an SQLite")),
             r.error().c_str());
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.readAll(), QByteArray("these are my notes, not a database\n"));
    f.close();
    // A newer schema than this program knows: refused, its version left as it was.
    const QString newer = dir.filePath(QStringLiteral("newer.db"));
    {
        RecordStore b;
        QVERIFY(b.open(newer).ok());
    }
    {
        QSqlDatabase db =
            QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("bump"));
        db.setDatabaseName(newer);
        QVERIFY(db.open());
        QSqlQuery q(db);
        QVERIFY(q.exec(
            QStringLiteral("PRAGMA user_version = %1").arg(RecordStore::kSchemaVersion + 1)));
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("bump"));
    RecordStore c;
    const auto n = c.open(newer);
    QVERIFY(!n.ok());
    QVERIFY2(QString::fromStdString(n.error()).contains(QLatin1String("newer")), n.error().c_str());
    QCOMPARE(sqliteScalar(newer, QStringLiteral("PRAGMA user_version")).toInt(),
             RecordStore::kSchemaVersion + 1);
    // A folder that cannot be made (a file stands where it would go).
    RecordStore d;
    const auto m = d.open(text + QStringLiteral("/inside/records.db"));
    QVERIFY(!m.ok());
    QVERIFY2(QString::fromStdString(m.error()).contains(QLatin1String("folder")),
             m.error().c_str());
    // No store open: appending says so.
    RecordStore e;
    QVERIFY(!e.append(fruit(QStringLiteral("sorted"), 50, 0, QStringLiteral("small"), 0)).ok());
}

QTEST_GUILESS_MAIN(TestRecords)
void TestRecords::aVersionOneFileMigratesAndKeepsItsRecords() {
    // A file as version 1 of the schema left it (lots and records, no outbox or meta): opened,
    // it is brought to the present version in one step, its record kept, an id of its own made.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("v1.db"));
    {
        QSqlDatabase db =
            QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("v1"));
        db.setDatabaseName(path);
        QVERIFY(db.open());
        QSqlQuery q(db);
        for (const char* sql :
             {"CREATE TABLE lots (id INTEGER PRIMARY KEY, name TEXT NOT NULL, grower TEXT NOT NULL "
              "DEFAULT '', variety TEXT NOT NULL DEFAULT '', note TEXT NOT NULL DEFAULT '', "
              "start_utc TEXT NOT NULL, end_utc TEXT, is_default INTEGER NOT NULL DEFAULT 0)",
              "CREATE TABLE records (id INTEGER PRIMARY KEY, lot_id INTEGER NOT NULL REFERENCES "
              "lots(id), time_utc TEXT NOT NULL, cell TEXT NOT NULL, sequence INTEGER NOT NULL, "
              "x_mm REAL, y_mm REAL, diameter_mm REAL, flattening REAL, grade INTEGER, grade_name "
              "TEXT, bin INTEGER, outcome TEXT NOT NULL, reason TEXT, attempts INTEGER, cycle_s "
              "REAL, simulated INTEGER NOT NULL, true_diameter_mm REAL, true_bin INTEGER, UNIQUE "
              "(cell, sequence))",
              "INSERT INTO lots (name, start_utc) VALUES ('old lot', '2026-01-02T03:04:05.000Z')",
              "INSERT INTO records (lot_id, time_utc, cell, sequence, diameter_mm, outcome, "
              "simulated) VALUES (1, '2026-01-02T03:05:00.000Z', 'cell-1', 1, 57.5, 'sorted', 0)",
              "PRAGMA user_version = 1"})
            QVERIFY2(q.exec(QLatin1String(sql)), sql);
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("v1"));
    RecordStore store;
    QVERIFY(store.open(path).ok());
    QCOMPARE(sqliteScalar(path, QStringLiteral("PRAGMA user_version")).toInt(),
             RecordStore::kSchemaVersion);
    QCOMPARE(store.fileIdentity().size(), 32); // 16 random bytes in hex
    const auto old = store.records(1);
    QVERIFY(old.ok());
    QCOMPARE(int(old->size()), 1);
    QCOMPARE(old.value()[0].diameterMm, 57.5);
    QVERIFY(!old.value()[0].hueDeg && !old.value()[0].colourShare); // not measured then
    QVERIFY(old.value()[0].stage.isEmpty() && !old.value()[0].cci);
    QCOMPARE(store.outboxSize().value(), 0); // made before there was an outbox: not queued
    // A record appended now continues the cell's sequence.
    store.setOutbox(true);
    const auto next =
        store.append(fruit(QStringLiteral("sorted"), 60, 1, QStringLiteral("medium"), 2));
    QVERIFY(next.ok());
    QCOMPARE(next->sequence, qint64(2));
    QCOMPARE(store.outboxSize().value(), 1);
}

void TestRecords::theOutboxQueuesOnlyWhileOnAndEmptiesWhenConfirmed() {
    QTemporaryDir dir;
    RecordStore store;
    QVERIFY(store.open(dir.filePath(QStringLiteral("o.db"))).ok());
    QVERIFY(store.append(fruit(QStringLiteral("sorted"), 50, 0, QStringLiteral("small"), 1)).ok());
    QCOMPARE(store.outboxSize().value(), 0);
    store.setOutbox(true);
    for (double d : {51.0, 52.0, 53.0})
        QVERIFY(
            store.append(fruit(QStringLiteral("sorted"), d, 0, QStringLiteral("small"), 1)).ok());
    const auto queued = store.outbox(2); // the oldest two, in order
    QVERIFY(queued.ok());
    QCOMPARE(int(queued->size()), 2);
    QCOMPARE(queued.value()[0].sequence, qint64(2));
    QCOMPARE(queued.value()[1].diameterMm, 52.0);
    QVERIFY(store.confirmSent(queued.value()).ok());
    QCOMPARE(store.outboxSize().value(), 1);
    QCOMPARE(store.outbox(10).value()[0].sequence, qint64(4));
    // A lot opened or closed is a change of the lots for the server to learn.
    const auto before = store.lotsVersions().value();
    QVERIFY(store.openLot(QStringLiteral("L-7"), {}, {}, {}).ok());
    QVERIFY(store.closeLot().ok());
    const auto after = store.lotsVersions().value();
    QCOMPARE(after.first, before.first + 2);
    QCOMPARE(after.second, before.second);
    QVERIFY(store.setLotsSent(after.first).ok());
    QCOMPARE(store.lotsVersions().value().second, after.first);
}

#include "tst_records.moc"

void TestRecords::aFullDiskRefusesARecordAndKeepsEveryOneWritten() {
    // A full disk as the file system reports it to SQLite: no file of this process may grow past
    // a size (RLIMIT_FSIZE, with SIGXFSZ ignored so that the write fails instead of ending the
    // process), so the write-ahead log's next pages are refused as on a disk with no room.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("records.db"));
    int written = 0;
    {
        RecordStore store;
        QVERIFY(store.open(path).ok());
        for (; written < 5; ++written)
            QVERIFY(
                store.append(fruit(QStringLiteral("sorted"), 60, 1, QStringLiteral("medium"), 2)));
        rlimit old{};
        QCOMPARE(getrlimit(RLIMIT_FSIZE, &old), 0);
        void (*oldHandler)(int) = std::signal(SIGXFSZ, SIG_IGN);
        const auto sizeOf = [&](const QString& suffix) { return QFileInfo(path + suffix).size(); };
        rlimit full = old;
        full.rlim_cur =
            rlim_t(std::max(sizeOf(QString()), sizeOf(QStringLiteral("-wal"))) + 64 * 1024);
        QCOMPARE(setrlimit(RLIMIT_FSIZE, &full), 0);
        QString refusal;
        FruitRecord refused;
        for (int i = 0; i < 10000 && refusal.isEmpty(); ++i) {
            FruitRecord r = fruit(QStringLiteral("sorted"), 60, 1, QStringLiteral("medium"), 2);
            r.reason = QString(200, QLatin1Char('x')); // a few hundred bytes a record
            const Result<FruitRecord> a = store.append(r);
            if (a)
                ++written;
            else {
                refusal = QString::fromStdString(a.error());
                refused = r;
            }
        }
        QCOMPARE(setrlimit(RLIMIT_FSIZE, &old), 0);
        std::signal(SIGXFSZ, oldHandler);
        QVERIFY2(!refusal.isEmpty(), "the file size limit never refused a write");
        QVERIFY2(refusal.contains(QStringLiteral("not written")) &&
                     refusal.contains(QStringLiteral("disk full")),
                 qPrintable(refusal));
        // Room again: the refused record goes in after the others, with the next number.
        const Result<FruitRecord> again = store.append(refused);
        QVERIFY2(again.ok(), again.error().c_str());
        ++written;
        QCOMPARE(again.value().sequence, qint64(written));
    }
    QCOMPARE(sqliteScalar(path, QStringLiteral("PRAGMA integrity_check")).toString(),
             QStringLiteral("ok"));
    QCOMPARE(sqliteScalar(path, QStringLiteral("SELECT COUNT(*) FROM records")).toInt(), written);
    QCOMPARE(sqliteScalar(path, QStringLiteral("SELECT MAX(sequence) FROM records")).toInt(),
             written);
}
