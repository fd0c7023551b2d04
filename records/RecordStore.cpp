// The records' SQLite file: Qt SQL's QSQLITE driver, a connection per store (named uniquely),
// migrations by PRAGMA user_version.
#include "RecordStore.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QUuid>
#include <QVariant>

#include <algorithm>
#include <cmath>

namespace sorter {

namespace {

template <class T> Result<T> fail(const QString& why) {
    return Result<T>::failure(why.toStdString());
}

QString sqlError(const QSqlQuery& q) {
    return q.lastError().text();
}

// Schema version 1: lots, and the records in them.
const char* const kSchemaV1[] = {
    "CREATE TABLE lots (id INTEGER PRIMARY KEY, name TEXT NOT NULL, grower TEXT NOT NULL "
    "DEFAULT '', variety TEXT NOT NULL DEFAULT '', note TEXT NOT NULL DEFAULT '', start_utc TEXT "
    "NOT NULL, end_utc TEXT, is_default INTEGER NOT NULL DEFAULT 0)",
    "CREATE TABLE records (id INTEGER PRIMARY KEY, lot_id INTEGER NOT NULL REFERENCES lots(id), "
    "time_utc TEXT NOT NULL, cell TEXT NOT NULL, sequence INTEGER NOT NULL, x_mm REAL, y_mm REAL, "
    "diameter_mm REAL, flattening REAL, grade INTEGER, grade_name TEXT, bin INTEGER, outcome TEXT "
    "NOT NULL, reason TEXT, attempts INTEGER, cycle_s REAL, simulated INTEGER NOT NULL, "
    "true_diameter_mm REAL, true_bin INTEGER, UNIQUE (cell, sequence))",
    "CREATE INDEX records_by_lot ON records (lot_id, outcome)",
    "CREATE INDEX records_by_time ON records (time_utc)",
};

// Schema version 2: the outbox of the records a line server has not yet confirmed.
const char* const kSchemaV2[] = {
    "CREATE TABLE outbox (record_id INTEGER PRIMARY KEY REFERENCES records(id))",
    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    // The file's own id: the line server tells a file's records from another's of the same cell.
    "INSERT INTO meta (key, value) VALUES ('file_id', lower(hex(randomblob(16))))",
    // Counts the lots' changes (opened, closed, the day's made), and the count the line server
    // has seen: the lots go to it again when the two differ.
    "INSERT INTO meta (key, value) VALUES ('lots_version', '0'), ('lots_sent', '0')",
};

// Schema version 3: the fruit's colour features.
const char* const kSchemaV3[] = {
    "ALTER TABLE records ADD COLUMN hue_deg REAL", "ALTER TABLE records ADD COLUMN chroma REAL",
    "ALTER TABLE records ADD COLUMN colour_share REAL",
    "ALTER TABLE records ADD COLUMN thumbnail BLOB", // a JPEG, when thumbnails are kept
};

// Schema version 4: the skin's colour in calibrated units.
const char* const kSchemaV4[] = {
    "ALTER TABLE records ADD COLUMN stage TEXT",
    "ALTER TABLE records ADD COLUMN cci REAL",
};

const char* const kLotsChanged = "UPDATE meta SET value = CAST(value AS INTEGER) + 1 WHERE key = "
                                 "'lots_version'";

// A null QString binds as NULL: text is stored as text, empty or not.
QString text(const QString& s) {
    return s.isNull() ? QStringLiteral("") : s;
}

QString iso(const QDateTime& t) {
    return t.toUTC().toString(Qt::ISODateWithMs);
}

QDateTime fromIso(const QVariant& v) {
    if (v.isNull())
        return {};
    return QDateTime::fromString(v.toString(), Qt::ISODateWithMs).toUTC();
}

LotInfo lotFrom(const QSqlQuery& q) {
    LotInfo l;
    l.id = q.value(0).toLongLong();
    l.name = q.value(1).toString();
    l.grower = q.value(2).toString();
    l.variety = q.value(3).toString();
    l.note = q.value(4).toString();
    l.startUtc = fromIso(q.value(5));
    l.endUtc = fromIso(q.value(6));
    return l;
}

// Quantile by linear interpolation between closest ranks (sorted input).
double quantile(const std::vector<double>& sorted, double p) {
    if (sorted.empty())
        return 0;
    const double pos = p * double(sorted.size() - 1);
    const std::size_t i = std::size_t(std::floor(pos));
    const std::size_t j = std::min(sorted.size() - 1, i + 1);
    return sorted[i] + (pos - double(i)) * (sorted[j] - sorted[i]);
}

} // namespace

RecordStore::RecordStore()
    : connection_(QStringLiteral("records-") + QUuid::createUuid().toString(QUuid::WithoutBraces)) {
}

RecordStore::~RecordStore() {
    if (QSqlDatabase::contains(connection_)) {
        {
            QSqlDatabase db = QSqlDatabase::database(connection_, false);
            db.close();
        }
        QSqlDatabase::removeDatabase(connection_);
    }
}

bool RecordStore::isOpen() const {
    return QSqlDatabase::contains(connection_) &&
           QSqlDatabase::database(connection_, false).isOpen();
}

Result<bool> RecordStore::open(const QString& path) {
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QSQLITE")))
        return fail<bool>(QStringLiteral("records: Qt's SQLite driver is missing (install "
                                         "libqt6sql6-sqlite)"));
    const QFileInfo info(path);
    if (info.exists()) {
        if (!info.isFile())
            return fail<bool>(QStringLiteral("records: %1 is not a file").arg(path));
        QFile f(path);
        if (!f.open(QIODevice::ReadOnly))
            return fail<bool>(
                QStringLiteral("records: %1 cannot be read; check its permissions").arg(path));
        const QByteArray head = f.read(16);
        if (!head.isEmpty() && head != QByteArray("SQLite format 3\0", 16))
            return fail<bool>(QStringLiteral("records: %1 is not an SQLite database; give another "
                                             "file (it is left as it is)")
                                  .arg(path));
    } else if (!QDir().mkpath(info.absolutePath())) {
        return fail<bool>(QStringLiteral("records: the folder %1 cannot be made; check its "
                                         "permissions or give another file")
                              .arg(info.absolutePath()));
    }
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection_);
    db.setDatabaseName(path);
    if (!db.open())
        return fail<bool>(
            QStringLiteral("records: %1 cannot be opened: %2").arg(path, db.lastError().text()));
    path_ = path;
    QSqlQuery q(db);
    // WAL: a reader never blocks the writer, and a power cut loses at most the transaction in
    // flight; synchronous NORMAL is durable in WAL mode up to the last checkpointed commit (FULL
    // makes each commit durable: the one per record that the issue asks for).
    // The version is read before anything is written: a file this program refuses is left as
    // it was (not even switched to WAL).
    for (const char* pragma : {"PRAGMA busy_timeout=2000", "PRAGMA user_version"})
        if (!q.exec(QLatin1String(pragma))) {
            const QString why = sqlError(q);
            db.close();
            return fail<bool>(
                QStringLiteral("records: %1: %2 (is it a database, and readable?)").arg(path, why));
        }
    if (q.next() && q.value(0).toInt() > kSchemaVersion) {
        const int version = q.value(0).toInt();
        q.finish();
        db.close();
        return fail<bool>(QStringLiteral("records: %1 has schema version %2, newer than this "
                                         "program's %3: use a newer Sorter, or another file")
                              .arg(path_)
                              .arg(version)
                              .arg(kSchemaVersion));
    }
    q.finish();
    for (const char* pragma :
         {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", "PRAGMA foreign_keys=ON"})
        if (!q.exec(QLatin1String(pragma))) {
            const QString why = sqlError(q);
            db.close();
            return fail<bool>(
                QStringLiteral("records: %1: %2 (is it a database, and writable?)").arg(path, why));
        }
    const Result<bool> migrated = migrate();
    if (!migrated) // not left open half made: isOpen() is false, and open() may be tried again
        QSqlDatabase::database(connection_, false).close();
    else if (const Result<QString> id = fileId(); id)
        fileId_ = id.value();
    return migrated;
}

Result<std::pair<qint64, qint64>> RecordStore::lotsVersions() const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    if (!q.exec(QStringLiteral("SELECT key, value FROM meta WHERE key IN ('lots_version', "
                               "'lots_sent')")))
        return fail<std::pair<qint64, qint64>>(QStringLiteral("records: %1").arg(sqlError(q)));
    std::pair<qint64, qint64> v{0, 0};
    while (q.next())
        (q.value(0).toString() == QLatin1String("lots_version") ? v.first : v.second) =
            q.value(1).toLongLong();
    return Result<std::pair<qint64, qint64>>::success(v);
}

Result<bool> RecordStore::setLotsSent(qint64 version) {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    q.prepare(QStringLiteral("UPDATE meta SET value = ? WHERE key = 'lots_sent'"));
    q.addBindValue(QString::number(version));
    if (!q.exec())
        return fail<bool>(QStringLiteral("records: %1").arg(sqlError(q)));
    return Result<bool>::success(true);
}

Result<QStringList> RecordStore::cells() const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    if (!q.exec(QStringLiteral("SELECT DISTINCT cell FROM records ORDER BY cell")))
        return fail<QStringList>(QStringLiteral("records: %1").arg(sqlError(q)));
    QStringList out;
    while (q.next())
        out << q.value(0).toString();
    return Result<QStringList>::success(out);
}

Result<QString> RecordStore::fileId() const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    if (!q.exec(QStringLiteral("SELECT value FROM meta WHERE key = 'file_id'")) || !q.next())
        return fail<QString>(
            QStringLiteral("records: %1 has no file id: %2").arg(path_, sqlError(q)));
    return Result<QString>::success(q.value(0).toString());
}

Result<bool> RecordStore::migrate() {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    QSqlQuery q(db);
    if (!q.exec(QStringLiteral("PRAGMA user_version")) || !q.next())
        return fail<bool>(QStringLiteral("records: %1: %2").arg(path_, sqlError(q)));
    const int version = q.value(0).toInt();
    q.finish();
    if (version > kSchemaVersion) {
        db.close();
        return fail<bool>(QStringLiteral("records: %1 has schema version %2, newer than this "
                                         "program's %3: use a newer Sorter, or another file")
                              .arg(path_)
                              .arg(version)
                              .arg(kSchemaVersion));
    }
    if (version == kSchemaVersion)
        return Result<bool>::success(true);
    // Each step in one transaction, the version set inside it: a migration is whole or absent.
    if (!db.transaction())
        return fail<bool>(QStringLiteral("records: %1: %2").arg(path_, db.lastError().text()));
    auto run = [&](const auto& statements) {
        for (const char* statement : statements)
            if (!q.exec(QLatin1String(statement)))
                return false;
        return true;
    };
    if ((version < 1 && !run(kSchemaV1)) || (version < 2 && !run(kSchemaV2)) ||
        (version < 3 && !run(kSchemaV3)) || (version < 4 && !run(kSchemaV4))) {
        const QString why = sqlError(q);
        db.rollback();
        return fail<bool>(QStringLiteral("records: %1: schema: %2").arg(path_, why));
    }
    if (!q.exec(QStringLiteral("PRAGMA user_version = %1").arg(kSchemaVersion)) || !db.commit()) {
        const QString why = sqlError(q);
        db.rollback();
        return fail<bool>(QStringLiteral("records: %1: %2 (is the disk full, or the file "
                                         "read-only?)")
                              .arg(path_, why));
    }
    return Result<bool>::success(true);
}

Result<qint64> RecordStore::openLot(const QString& name, const QString& grower,
                                    const QString& variety, const QString& note) {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    if (!db.isOpen())
        return fail<qint64>(QStringLiteral("records: no database open"));
    if (name.trimmed().isEmpty())
        return fail<qint64>(QStringLiteral("a lot needs a name"));
    if (!db.transaction())
        return fail<qint64>(db.lastError().text());
    QSqlQuery q(db);
    q.prepare(QStringLiteral("UPDATE lots SET end_utc = ? WHERE end_utc IS NULL"));
    q.addBindValue(iso(QDateTime::currentDateTimeUtc()));
    bool ok = q.exec();
    QSqlQuery insert(db);
    insert.prepare(QStringLiteral(
        "INSERT INTO lots (name, grower, variety, note, start_utc) VALUES (?, ?, ?, ?, ?)"));
    for (const QString& v : {name.trimmed(), grower, variety, note})
        insert.addBindValue(v.isNull() ? QStringLiteral("") : v); // a null QString binds NULL
    insert.addBindValue(iso(QDateTime::currentDateTimeUtc()));
    ok = ok && insert.exec();
    const qint64 id = ok ? insert.lastInsertId().toLongLong() : 0;
    ok = ok && q.exec(QLatin1String(kLotsChanged));
    if (!ok || !db.commit()) {
        const QString why = ok ? db.lastError().text() : sqlError(insert) + sqlError(q);
        db.rollback();
        return fail<qint64>(QStringLiteral("records: the lot was not opened: %1").arg(why));
    }
    return Result<qint64>::success(id);
}

Result<bool> RecordStore::closeLot() {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    QSqlQuery q(db);
    q.prepare(
        QStringLiteral("UPDATE lots SET end_utc = ? WHERE end_utc IS NULL AND is_default = 0"));
    q.addBindValue(iso(QDateTime::currentDateTimeUtc()));
    if (!q.exec())
        return fail<bool>(QStringLiteral("records: the lot was not closed: %1").arg(sqlError(q)));
    const bool closed = q.numRowsAffected() > 0;
    if (closed && !q.exec(QLatin1String(kLotsChanged)))
        return fail<bool>(QStringLiteral("records: %1").arg(sqlError(q)));
    return Result<bool>::success(closed);
}

Result<qint64> RecordStore::currentLot() {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    if (!db.isOpen())
        return fail<qint64>(QStringLiteral("records: no database open"));
    QSqlQuery q(db);
    if (q.exec(QStringLiteral("SELECT id FROM lots WHERE end_utc IS NULL AND is_default = 0 ORDER "
                              "BY id DESC LIMIT 1")) &&
        q.next())
        return Result<qint64>::success(q.value(0).toLongLong());
    // The day's default lot, by its name.
    const QString day = QDateTime::currentDateTimeUtc().date().toString(Qt::ISODate);
    q.prepare(QStringLiteral("SELECT id FROM lots WHERE is_default = 1 AND name = ?"));
    q.addBindValue(day);
    if (q.exec() && q.next())
        return Result<qint64>::success(q.value(0).toLongLong());
    QSqlQuery insert(db);
    insert.prepare(QStringLiteral("INSERT INTO lots (name, note, start_utc, is_default) VALUES "
                                  "(?, 'the day''s default lot', ?, 1)"));
    insert.addBindValue(day);
    insert.addBindValue(iso(QDateTime::currentDateTimeUtc()));
    if (!insert.exec())
        return fail<qint64>(
            QStringLiteral("records: the day's lot was not made: %1").arg(sqlError(insert)));
    const qint64 id = insert.lastInsertId().toLongLong();
    insert.exec(QLatin1String(kLotsChanged)); // at worst the server learns of it with its records
    return Result<qint64>::success(id);
}

Result<FruitRecord> RecordStore::append(FruitRecord r) {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    if (!db.isOpen())
        return fail<FruitRecord>(QStringLiteral("records: no database open"));
    const Result<qint64> lot = currentLot();
    if (!lot)
        return Result<FruitRecord>::failure(lot.error());
    r.lotId = lot.value();
    if (!r.timeUtc.isValid())
        r.timeUtc = QDateTime::currentDateTimeUtc();
    if (!db.transaction())
        return fail<FruitRecord>(db.lastError().text());
    QSqlQuery q(db);
    if (r.sequence <= 0) {
        q.prepare(
            QStringLiteral("SELECT COALESCE(MAX(sequence), 0) + 1 FROM records WHERE cell = ?"));
        q.addBindValue(r.cell);
        if (!q.exec() || !q.next()) {
            const QString why = sqlError(q);
            db.rollback();
            return fail<FruitRecord>(QStringLiteral("records: %1").arg(why));
        }
        r.sequence = q.value(0).toLongLong();
        q.finish();
    }
    q.prepare(QStringLiteral(
        "INSERT INTO records (lot_id, time_utc, cell, sequence, x_mm, y_mm, diameter_mm, "
        "flattening, grade, grade_name, bin, outcome, reason, attempts, cycle_s, simulated, "
        "true_diameter_mm, true_bin, hue_deg, chroma, colour_share, thumbnail, stage, cci) VALUES "
        "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
    const QVariant values[] = {r.lotId,
                               iso(r.timeUtc),
                               text(r.cell),
                               r.sequence,
                               r.xMm,
                               r.yMm,
                               r.diameterMm,
                               r.flattening,
                               r.grade,
                               text(r.gradeName),
                               r.bin,
                               text(r.outcome),
                               text(r.reason),
                               r.attempts,
                               r.cycleS,
                               int(r.simulated),
                               r.trueDiameterMm ? QVariant(*r.trueDiameterMm) : QVariant(),
                               r.trueBin ? QVariant(*r.trueBin) : QVariant(),
                               r.hueDeg ? QVariant(*r.hueDeg) : QVariant(),
                               r.chroma ? QVariant(*r.chroma) : QVariant(),
                               r.colourShare ? QVariant(*r.colourShare) : QVariant(),
                               r.thumbnailJpeg.isEmpty() ? QVariant() : QVariant(r.thumbnailJpeg),
                               r.stage.isEmpty() ? QVariant() : QVariant(r.stage),
                               r.cci ? QVariant(*r.cci) : QVariant()};
    for (const QVariant& v : values)
        q.addBindValue(v);
    bool ok = q.exec();
    if (ok && outbox_) { // in the same transaction: on file means queued for the server
        const QVariant id = q.lastInsertId();
        q.prepare(QStringLiteral("INSERT INTO outbox (record_id) VALUES (?)"));
        q.addBindValue(id);
        ok = q.exec();
    }
    if (!ok || !db.commit()) {
        const QString why = sqlError(q).isEmpty() ? db.lastError().text() : sqlError(q);
        db.rollback();
        return fail<FruitRecord>(QStringLiteral("records: fruit %1 of %2 not written: %3 (is the "
                                                "disk full, or the file read-only?)")
                                     .arg(r.sequence)
                                     .arg(r.cell, why));
    }
    return Result<FruitRecord>::success(r);
}

Result<std::vector<LotInfo>> RecordStore::lots() const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    if (!q.exec(QStringLiteral(
            "SELECT id, name, grower, variety, note, start_utc, end_utc FROM lots ORDER BY id")))
        return fail<std::vector<LotInfo>>(QStringLiteral("records: %1").arg(sqlError(q)));
    std::vector<LotInfo> out;
    while (q.next())
        out.push_back(lotFrom(q));
    return Result<std::vector<LotInfo>>::success(out);
}

Result<LotInfo> RecordStore::findLot(const QString& idOrName) const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    bool isId = false;
    const qint64 id = idOrName.toLongLong(&isId);
    q.prepare(isId ? QStringLiteral("SELECT id, name, grower, variety, note, start_utc, end_utc "
                                    "FROM lots WHERE id = ?")
                   : QStringLiteral("SELECT id, name, grower, variety, note, start_utc, end_utc "
                                    "FROM lots WHERE name = ? ORDER BY id DESC LIMIT 1"));
    q.addBindValue(isId ? QVariant(id) : QVariant(idOrName));
    if (!q.exec())
        return fail<LotInfo>(QStringLiteral("records: %1").arg(sqlError(q)));
    if (!q.next())
        return fail<LotInfo>(
            QStringLiteral("no lot %1 (see sorter-cli records lots)").arg(idOrName));
    return Result<LotInfo>::success(lotFrom(q));
}

Result<std::vector<FruitRecord>> RecordStore::records(qint64 lotId, int newest) const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    q.prepare(QStringLiteral(
                  "SELECT lot_id, time_utc, cell, sequence, x_mm, y_mm, diameter_mm, flattening, "
                  "grade, grade_name, bin, outcome, reason, attempts, cycle_s, simulated, "
                  "true_diameter_mm, true_bin, hue_deg, chroma, colour_share, stage, cci FROM "
                  "records WHERE lot_id = ? "
                  "ORDER BY id%1")
                  .arg(newest > 0 ? QStringLiteral(" DESC LIMIT %1").arg(newest) : QString()));
    q.addBindValue(lotId);
    if (!q.exec())
        return fail<std::vector<FruitRecord>>(QStringLiteral("records: %1").arg(sqlError(q)));
    std::vector<FruitRecord> out;
    while (q.next())
        out.push_back(recordFrom(q));
    return Result<std::vector<FruitRecord>>::success(out);
}

Result<QByteArray> RecordStore::thumbnail(const QString& cell, qint64 sequence) const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    q.prepare(QStringLiteral("SELECT thumbnail FROM records WHERE cell = ? AND sequence = ?"));
    q.addBindValue(text(cell));
    q.addBindValue(sequence);
    if (!q.exec())
        return fail<QByteArray>(QStringLiteral("records: %1").arg(sqlError(q)));
    return Result<QByteArray>::success(q.next() ? q.value(0).toByteArray() : QByteArray());
}

Result<std::vector<FruitRecord>> RecordStore::outbox(int limit) const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    q.prepare(QStringLiteral(
        "SELECT r.lot_id, r.time_utc, r.cell, r.sequence, r.x_mm, r.y_mm, r.diameter_mm, "
        "r.flattening, r.grade, r.grade_name, r.bin, r.outcome, r.reason, r.attempts, r.cycle_s, "
        "r.simulated, r.true_diameter_mm, r.true_bin, r.hue_deg, r.chroma, r.colour_share, "
        "r.stage, r.cci FROM outbox o JOIN records r ON r.id = o.record_id ORDER BY o.record_id "
        "LIMIT ?"));
    q.addBindValue(limit);
    if (!q.exec())
        return fail<std::vector<FruitRecord>>(
            QStringLiteral("records: the outbox: %1").arg(sqlError(q)));
    std::vector<FruitRecord> out;
    while (q.next())
        out.push_back(recordFrom(q));
    return Result<std::vector<FruitRecord>>::success(out);
}

Result<int> RecordStore::outboxSize() const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    if (!q.exec(QStringLiteral("SELECT COUNT(*) FROM outbox")) || !q.next())
        return fail<int>(QStringLiteral("records: the outbox: %1").arg(sqlError(q)));
    return Result<int>::success(q.value(0).toInt());
}

Result<bool> RecordStore::confirmSent(const std::vector<FruitRecord>& sent) {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    if (!db.transaction())
        return fail<bool>(db.lastError().text());
    QSqlQuery q(db);
    q.prepare(QStringLiteral("DELETE FROM outbox WHERE record_id = (SELECT id FROM records WHERE "
                             "cell = ? AND sequence = ?)"));
    for (const FruitRecord& r : sent) {
        q.addBindValue(text(r.cell));
        q.addBindValue(r.sequence);
        if (!q.exec()) {
            const QString why = sqlError(q);
            db.rollback();
            return fail<bool>(QStringLiteral("records: the outbox: %1").arg(why));
        }
    }
    if (!db.commit()) {
        const QString why = db.lastError().text();
        db.rollback();
        return fail<bool>(QStringLiteral("records: the outbox: %1").arg(why));
    }
    return Result<bool>::success(true);
}

FruitRecord RecordStore::recordFrom(const QSqlQuery& q) {
    FruitRecord r;
    r.lotId = q.value(0).toLongLong();
    r.timeUtc = fromIso(q.value(1));
    r.cell = q.value(2).toString();
    r.sequence = q.value(3).toLongLong();
    r.xMm = q.value(4).toDouble();
    r.yMm = q.value(5).toDouble();
    r.diameterMm = q.value(6).toDouble();
    r.flattening = q.value(7).toDouble();
    r.grade = q.value(8).toInt();
    r.gradeName = q.value(9).toString();
    r.bin = q.value(10).toInt();
    r.outcome = q.value(11).toString();
    r.reason = q.value(12).toString();
    r.attempts = q.value(13).toInt();
    r.cycleS = q.value(14).toDouble();
    r.simulated = q.value(15).toInt() != 0;
    if (!q.value(16).isNull())
        r.trueDiameterMm = q.value(16).toDouble();
    if (!q.value(17).isNull())
        r.trueBin = q.value(17).toInt();
    auto number = [&q](int i) {
        return q.value(i).isNull() ? std::nullopt : std::optional<double>(q.value(i).toDouble());
    };
    r.hueDeg = number(18);
    r.chroma = number(19);
    r.colourShare = number(20);
    r.stage = q.value(21).isNull() ? QString() : q.value(21).toString();
    r.cci = number(22);
    return r;
}

Result<LotReport> RecordStore::report(qint64 lotId) const {
    LotReport rep;
    const Result<LotInfo> lot = findLot(QString::number(lotId));
    if (!lot)
        return Result<LotReport>::failure(lot.error());
    rep.lot = lot.value();
    const Result<std::vector<FruitRecord>> all = records(lotId);
    if (!all)
        return Result<LotReport>::failure(all.error());
    std::vector<double> diameters;
    int sorted = 0;
    bool allSimulated = !all->empty();
    double cycleS = 0;
    for (const FruitRecord& r : all.value()) {
        allSimulated = allSimulated && r.simulated;
        cycleS += r.cycleS;
        ++rep.fruit;
        ++rep.perOutcome[r.outcome];
        ++rep.perGrade[r.gradeName];
        if (r.outcome == QLatin1String("sorted"))
            ++rep.perBin[r.bin], ++sorted;
        else if (!r.reason.isEmpty())
            ++rep.missReasons[r.reason];
        if (r.diameterMm > 0)
            diameters.push_back(r.diameterMm);
        if (!rep.firstUtc.isValid() || r.timeUtc < rep.firstUtc)
            rep.firstUtc = r.timeUtc;
        if (!rep.lastUtc.isValid() || r.timeUtc > rep.lastUtc)
            rep.lastUtc = r.timeUtc;
    }
    std::sort(diameters.begin(), diameters.end());
    if (!diameters.empty()) {
        rep.diameterMin = diameters.front();
        rep.diameterMax = diameters.back();
        rep.diameterP10 = quantile(diameters, 0.1);
        rep.diameterP50 = quantile(diameters, 0.5);
        rep.diameterP90 = quantile(diameters, 0.9);
        rep.histogramFromMm = 5 * std::floor(rep.diameterMin / 5);
        rep.histogram.assign(std::size_t((rep.diameterMax - rep.histogramFromMm) / 5) + 1, 0);
        for (double d : diameters)
            ++rep.histogram[std::size_t((d - rep.histogramFromMm) / 5)];
    }
    const double minutes = allSimulated ? cycleS / 60.0
                           : rep.firstUtc.isValid()
                               ? double(rep.firstUtc.msecsTo(rep.lastUtc)) / 60000.0
                               : 0.0;
    rep.fruitPerMinute = minutes > 0 ? sorted / minutes : 0.0;
    return Result<LotReport>::success(rep);
}

QString defaultRecordsPath() {
    return QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation) +
           QStringLiteral("/Sorter/Sorter/records.db");
}

QString csvHeader() {
    return QStringLiteral("time_utc,lot,cell,sequence,x_mm,y_mm,diameter_mm,flattening,grade,"
                          "grade_name,bin,outcome,reason,attempts,cycle_s,simulated,"
                          "true_diameter_mm,true_bin,hue_deg,chroma,colour_share,stage,cci");
}

namespace {

// A field as RFC 4180 asks: quoted when it holds a comma, a quote or a line break, quotes doubled.
QString csvField(const QString& s) {
    if (!s.contains(QLatin1Char(',')) && !s.contains(QLatin1Char('"')) &&
        !s.contains(QLatin1Char('\n')) && !s.contains(QLatin1Char('\r')))
        return s;
    QString q = s;
    q.replace(QLatin1String("\""), QLatin1String("\"\""));
    return QLatin1Char('"') + q + QLatin1Char('"');
}

QString number(double v, int decimals) {
    return QString::number(v, 'f', decimals);
}

} // namespace

QString csvRow(const FruitRecord& r) {
    const QStringList fields{iso(r.timeUtc),
                             QString::number(r.lotId),
                             csvField(r.cell),
                             QString::number(r.sequence),
                             number(r.xMm, 2),
                             number(r.yMm, 2),
                             number(r.diameterMm, 2),
                             number(r.flattening, 4),
                             QString::number(r.grade),
                             csvField(r.gradeName),
                             QString::number(r.bin),
                             csvField(r.outcome),
                             csvField(r.reason),
                             QString::number(r.attempts),
                             number(r.cycleS, 3),
                             r.simulated ? QStringLiteral("1") : QStringLiteral("0"),
                             r.trueDiameterMm ? number(*r.trueDiameterMm, 2) : QString(),
                             r.trueBin ? QString::number(*r.trueBin) : QString(),
                             r.hueDeg ? number(*r.hueDeg, 2) : QString(),
                             r.chroma ? number(*r.chroma, 2) : QString(),
                             r.colourShare ? number(*r.colourShare, 4) : QString(),
                             csvField(r.stage),
                             r.cci ? number(*r.cci, 2) : QString()};
    return fields.join(QLatin1Char(','));
}

Result<int> exportCsv(const std::vector<FruitRecord>& records, const QString& path) {
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly))
        return fail<int>(QStringLiteral("%1 cannot be written: %2").arg(path, f.errorString()));
    QByteArray out = csvHeader().toUtf8() + "\r\n";
    for (const FruitRecord& r : records)
        out += csvRow(r).toUtf8() + "\r\n";
    if (f.write(out) != out.size() || !f.commit())
        return fail<int>(QStringLiteral("%1 was not written: %2 (is the disk full?)")
                             .arg(path, f.errorString()));
    return Result<int>::success(int(records.size()));
}

} // namespace sorter
