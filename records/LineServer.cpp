// The line server's tables and the outbox's delivery, through QPSQL.
#include "LineServer.h"

#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QUrl>
#include <QUuid>
#include <QVariant>

#include <algorithm>
#include <set>
#include <utility>

namespace sorter {

namespace {

template <class T> Result<T> fail(const QString& why) {
    return Result<T>::failure(why.toStdString());
}

// The line's schema: a cell's lots by (cell, lot id), its records by (cell, sequence).
const char* const kLineSchema[] = {
    "CREATE TABLE IF NOT EXISTS lots (cell TEXT NOT NULL, lot_id BIGINT NOT NULL, name TEXT NOT "
    "NULL, grower TEXT NOT NULL DEFAULT '', variety TEXT NOT NULL DEFAULT '', note TEXT NOT NULL "
    "DEFAULT '', start_utc TIMESTAMPTZ NOT NULL, end_utc TIMESTAMPTZ, PRIMARY KEY (cell, lot_id))",
    "CREATE TABLE IF NOT EXISTS records (id BIGSERIAL PRIMARY KEY, cell TEXT NOT NULL, sequence "
    "BIGINT NOT NULL, lot_id BIGINT NOT NULL, time_utc TIMESTAMPTZ NOT NULL, x_mm DOUBLE "
    "PRECISION, y_mm DOUBLE PRECISION, diameter_mm DOUBLE PRECISION, flattening DOUBLE PRECISION, "
    "grade INTEGER, grade_name TEXT, bin INTEGER, outcome TEXT NOT NULL, reason TEXT, attempts "
    "INTEGER, cycle_s DOUBLE PRECISION, simulated BOOLEAN NOT NULL, true_diameter_mm DOUBLE "
    "PRECISION, true_bin INTEGER, source TEXT NOT NULL, received_utc TIMESTAMPTZ NOT NULL DEFAULT "
    "now(), UNIQUE (cell, sequence), FOREIGN KEY (cell, lot_id) REFERENCES lots (cell, lot_id))",
    "CREATE INDEX IF NOT EXISTS records_by_lot ON records (cell, lot_id)",
    // Added since: the colour features.
    "ALTER TABLE records ADD COLUMN IF NOT EXISTS hue_deg DOUBLE PRECISION",
    "ALTER TABLE records ADD COLUMN IF NOT EXISTS chroma DOUBLE PRECISION",
    "ALTER TABLE records ADD COLUMN IF NOT EXISTS colour_share DOUBLE PRECISION",
    "ALTER TABLE records ADD COLUMN IF NOT EXISTS stage TEXT",
    "ALTER TABLE records ADD COLUMN IF NOT EXISTS cci DOUBLE PRECISION",
};

QString text(const QString& s) {
    return s.isNull() ? QStringLiteral("") : s;
}

} // namespace

Result<LineServerSpec> LineServerSpec::parse(const QString& url) {
    const QUrl u(url, QUrl::StrictMode);
    if (!u.isValid() ||
        (u.scheme() != QLatin1String("postgresql") && u.scheme() != QLatin1String("postgres")) ||
        u.host().isEmpty() || u.path().size() < 2)
        return fail<LineServerSpec>(
            QStringLiteral("'%1' is not a line server: give postgresql://USER[:PASSWORD]@HOST"
                           "[:PORT]/DATABASE")
                .arg(url));
    LineServerSpec s;
    s.host = u.host();
    s.port = u.port(5432);
    s.database = u.path().mid(1);
    s.user = u.userName();
    s.password = u.password();
    return Result<LineServerSpec>::success(s);
}

QString LineServerSpec::describe() const {
    return QStringLiteral("postgresql://%1%2:%3/%4")
        .arg(user.isEmpty() ? QString() : user + QLatin1Char('@'), host)
        .arg(port)
        .arg(database);
}

LineServer::LineServer(const LineServerSpec& spec)
    : spec_(spec),
      connection_(QStringLiteral("line-") + QUuid::createUuid().toString(QUuid::WithoutBraces)) {}

LineServer::~LineServer() {
    {
        QSqlDatabase db = QSqlDatabase::database(connection_, false);
        if (db.isValid())
            db.close();
    }
    if (QSqlDatabase::contains(connection_))
        QSqlDatabase::removeDatabase(connection_);
}

bool LineServer::isOpen() const {
    return QSqlDatabase::database(connection_, false).isOpen();
}

Result<bool> LineServer::connect() {
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QPSQL")))
        return fail<bool>(QStringLiteral("the line server needs Qt's PostgreSQL driver (Debian: "
                                         "libqt6sql6-psql)"));
    QSqlDatabase db = QSqlDatabase::contains(connection_)
                          ? QSqlDatabase::database(connection_, false)
                          : QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), connection_);
    if (db.isOpen()) {
        QSqlQuery ping(db);
        if (ping.exec(QStringLiteral("SELECT 1")))
            return Result<bool>::success(true);
        db.close(); // the server went away: connect again
    }
    db.setHostName(spec_.host);
    db.setPort(spec_.port);
    db.setDatabaseName(spec_.database);
    db.setUserName(spec_.user);
    db.setPassword(spec_.password);
    // A server that goes silent mid-statement is given up within seconds, not TCP's minutes.
    db.setConnectOptions(QStringLiteral("connect_timeout=3;keepalives=1;keepalives_idle=5;"
                                        "keepalives_interval=2;keepalives_count=2;"
                                        "tcp_user_timeout=5000"));
    if (!db.open()) {
        const QString why = db.lastError().text().trimmed();
        if (why.contains(QLatin1String("authentication"), Qt::CaseInsensitive))
            return fail<bool>(QStringLiteral("the line server %1 refused this cell: %2 (check the "
                                             "user name and password in the URL)")
                                  .arg(spec_.describe(), why));
        return fail<bool>(QStringLiteral("the line server %1 cannot be reached: %2 (is it running, "
                                         "and does it let this cell in?)")
                              .arg(spec_.describe(), why));
    }
    QSqlQuery q(db);
    q.exec(QStringLiteral("SET client_min_messages = warning")); // no NOTICE for tables there
    for (const char* statement : kLineSchema)
        if (!q.exec(QLatin1String(statement))) {
            const QString why = q.lastError().text().trimmed();
            db.close();
            return fail<bool>(
                QStringLiteral("the line server %1: schema: %2").arg(spec_.describe(), why));
        }
    return Result<bool>::success(true);
}

Result<int> LineServer::send(const std::vector<FruitRecord>& records,
                             const std::vector<LotInfo>& lots, const QString& source) {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    if (!db.isOpen())
        return fail<int>(
            QStringLiteral("the line server %1 is not connected").arg(spec_.describe()));
    if (records.empty())
        return Result<int>::success(0);
    if (!db.transaction())
        return fail<int>(db.lastError().text());
    QSqlQuery q(db);
    auto failed = [&](const QString& what, const QString& why) {
        db.rollback();
        db.close(); // a broken connection is made again next time
        return fail<int>(
            QStringLiteral("the line server %1: %2: %3").arg(spec_.describe(), what, why));
    };
    // The lots as the cell has them now, under each cell that recorded into them.
    std::set<std::pair<QString, qint64>> used;
    for (const FruitRecord& r : records)
        used.insert({text(r.cell), r.lotId});
    for (const auto& [cell, lotId] : used) {
        const auto it = std::find_if(lots.begin(), lots.end(),
                                     [id = lotId](const LotInfo& l) { return l.id == id; });
        if (it == lots.end())
            return failed(QStringLiteral("lot %1").arg(lotId), QStringLiteral("not given"));
        if (const QString e = upsertLot(q, cell, *it); !e.isEmpty())
            return failed(QStringLiteral("lot %1").arg(lotId), e);
    }
    const bool prepared = q.prepare(QStringLiteral(
        "INSERT INTO records (cell, sequence, lot_id, time_utc, x_mm, y_mm, diameter_mm, "
        "flattening, grade, grade_name, bin, outcome, reason, attempts, cycle_s, simulated, "
        "true_diameter_mm, true_bin, source, hue_deg, chroma, colour_share, stage, cci) VALUES (?, "
        "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (cell, "
        "sequence) DO NOTHING"));
    if (!prepared)
        return failed(QStringLiteral("records"), q.lastError().text().trimmed());
    QSqlQuery owner(db);
    owner.prepare(QStringLiteral("SELECT source FROM records WHERE cell = ? AND sequence = ?"));
    int added = 0;
    for (const FruitRecord& r : records) {
        const QVariant values[] = {text(r.cell),
                                   r.sequence,
                                   r.lotId,
                                   r.timeUtc,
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
                                   r.simulated,
                                   r.trueDiameterMm ? QVariant(*r.trueDiameterMm) : QVariant(),
                                   r.trueBin ? QVariant(*r.trueBin) : QVariant(),
                                   text(source),
                                   r.hueDeg ? QVariant(*r.hueDeg) : QVariant(),
                                   r.chroma ? QVariant(*r.chroma) : QVariant(),
                                   r.colourShare ? QVariant(*r.colourShare) : QVariant(),
                                   r.stage.isEmpty() ? QVariant() : QVariant(r.stage),
                                   r.cci ? QVariant(*r.cci) : QVariant()};
        for (const QVariant& v : values)
            q.addBindValue(v);
        const QString what = QStringLiteral("fruit %1 of %2").arg(r.sequence).arg(r.cell);
        if (!q.exec())
            return failed(what, q.lastError().text().trimmed());
        if (q.numRowsAffected() > 0) {
            ++added;
            continue;
        }
        // Already there: sent before (kept as it is), or another file's under the same name.
        owner.addBindValue(text(r.cell));
        owner.addBindValue(r.sequence);
        if (!owner.exec() || !owner.next())
            return failed(what, owner.lastError().text().trimmed());
        if (owner.value(0).toString() != source)
            return failed(what, QStringLiteral("the server holds another records file's fruit %1 "
                                               "under the cell name '%2': give this cell a name "
                                               "of its own (--cell-name), then sync again")
                                    .arg(r.sequence)
                                    .arg(r.cell));
    }
    if (!db.commit())
        return failed(QStringLiteral("commit"), db.lastError().text().trimmed());
    return Result<int>::success(added);
}

QString LineServer::upsertLot(QSqlQuery& q, const QString& cell, const LotInfo& l) {
    q.prepare(QStringLiteral(
        "INSERT INTO lots (cell, lot_id, name, grower, variety, note, start_utc, end_utc) VALUES "
        "(?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (cell, lot_id) DO UPDATE SET name = EXCLUDED.name, "
        "grower = EXCLUDED.grower, variety = EXCLUDED.variety, note = EXCLUDED.note, end_utc = "
        "EXCLUDED.end_utc"));
    for (const QVariant& v :
         {QVariant(cell), QVariant(l.id), QVariant(text(l.name)), QVariant(text(l.grower)),
          QVariant(text(l.variety)), QVariant(text(l.note)), QVariant(l.startUtc),
          l.endUtc.isValid() ? QVariant(l.endUtc) : QVariant()})
        q.addBindValue(v);
    return q.exec() ? QString() : q.lastError().text().trimmed();
}

Result<bool> LineServer::sendLots(const QStringList& cells, const std::vector<LotInfo>& lots) {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    if (!db.isOpen() || !db.transaction())
        return fail<bool>(
            QStringLiteral("the line server %1 is not connected").arg(spec_.describe()));
    QSqlQuery q(db);
    for (const QString& cell : cells)
        for (const LotInfo& l : lots)
            if (const QString e = upsertLot(q, cell, l); !e.isEmpty()) {
                db.rollback();
                db.close();
                return fail<bool>(QStringLiteral("the line server %1: lot %2: %3")
                                      .arg(spec_.describe())
                                      .arg(l.id)
                                      .arg(e));
            }
    if (!db.commit()) {
        const QString e = db.lastError().text().trimmed();
        db.rollback();
        db.close();
        return fail<bool>(QStringLiteral("the line server %1: %2").arg(spec_.describe(), e));
    }
    return Result<bool>::success(true);
}

Result<LineReport> LineServer::report(const QString& lotName) const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    const QString where = lotName.isEmpty()
                              ? QString()
                              : QStringLiteral(" JOIN lots l ON l.cell = r.cell AND l.lot_id = "
                                               "r.lot_id WHERE l.name = ?");
    q.prepare(QStringLiteral("SELECT r.cell, r.grade_name, COUNT(*), SUM(CASE WHEN r.outcome = "
                             "'sorted' THEN 1 ELSE 0 END), MIN(r.time_utc), MAX(r.time_utc) FROM "
                             "records r%1 GROUP BY r.cell, r.grade_name ORDER BY r.cell, "
                             "r.grade_name")
                  .arg(where));
    if (!lotName.isEmpty())
        q.addBindValue(lotName);
    if (!q.exec())
        return fail<LineReport>(QStringLiteral("the line server %1: %2")
                                    .arg(spec_.describe(), q.lastError().text().trimmed()));
    LineReport rep;
    auto add = [](LineCellReport& c, const QString& grade, int n, int sorted, const QDateTime& a,
                  const QDateTime& b) {
        c.fruit += n;
        c.sorted += sorted;
        c.perGrade[grade] += n;
        if (!c.firstUtc.isValid() || a < c.firstUtc)
            c.firstUtc = a;
        if (!c.lastUtc.isValid() || b > c.lastUtc)
            c.lastUtc = b;
    };
    while (q.next()) {
        const QString cell = q.value(0).toString();
        if (rep.cells.empty() || rep.cells.back().cell != cell) {
            rep.cells.emplace_back();
            rep.cells.back().cell = cell;
        }
        const QDateTime a = q.value(4).toDateTime().toUTC(), b = q.value(5).toDateTime().toUTC();
        add(rep.cells.back(), q.value(1).toString(), q.value(2).toInt(), q.value(3).toInt(), a, b);
        add(rep.total, q.value(1).toString(), q.value(2).toInt(), q.value(3).toInt(), a, b);
    }
    return Result<LineReport>::success(rep);
}

Result<std::vector<qint64>> LineServer::sequences(const QString& cell) const {
    QSqlQuery q(QSqlDatabase::database(connection_, false));
    q.prepare(QStringLiteral("SELECT sequence FROM records WHERE cell = ? ORDER BY id"));
    q.addBindValue(cell);
    if (!q.exec())
        return fail<std::vector<qint64>>(q.lastError().text());
    std::vector<qint64> out;
    while (q.next())
        out.push_back(q.value(0).toLongLong());
    return Result<std::vector<qint64>>::success(out);
}

// The lots again (an end, a new one) when they changed since the server last had them.
static Result<bool> flushLots(RecordStore& store, LineServer& server) {
    const Result<std::pair<qint64, qint64>> v = store.lotsVersions();
    if (!v)
        return Result<bool>::failure(v.error());
    if (v->first == v->second)
        return Result<bool>::success(true);
    const Result<QStringList> cells = store.cells();
    const Result<std::vector<LotInfo>> lots = store.lots();
    if (!cells || !lots)
        return Result<bool>::failure(cells ? lots.error() : cells.error());
    if (!cells->isEmpty()) { // else they go with their first records
        if (const Result<bool> up = server.connect(); !up)
            return up;
        if (const Result<bool> sent = server.sendLots(cells.value(), lots.value()); !sent)
            return sent;
    }
    return store.setLotsSent(v->first);
}

Result<int> flushOutbox(RecordStore& store, LineServer& server, int batch) {
    int sent = 0;
    for (;;) {
        const Result<std::vector<FruitRecord>> next = store.outbox(batch);
        if (!next)
            return Result<int>::failure(next.error());
        if (next->empty()) {
            if (const Result<bool> lots = flushLots(store, server); !lots)
                return Result<int>::failure(lots.error());
            return Result<int>::success(sent);
        }
        if (const Result<bool> up = server.connect(); !up)
            return Result<int>::failure(up.error());
        std::set<qint64> lotIds;
        for (const FruitRecord& r : next.value())
            lotIds.insert(r.lotId);
        std::vector<LotInfo> lots;
        for (const qint64 id : lotIds) {
            const Result<LotInfo> lot = store.findLot(QString::number(id));
            if (!lot)
                return Result<int>::failure(lot.error());
            lots.push_back(lot.value());
        }
        const Result<int> done = server.send(next.value(), lots, store.fileIdentity());
        if (!done)
            return Result<int>::failure(done.error());
        // Committed there: off the outbox here. A crash between the two sends them again, and
        // the server keeps the first.
        if (const Result<bool> off = store.confirmSent(next.value()); !off)
            return Result<int>::failure(off.error());
        sent += int(next->size());
    }
}

} // namespace sorter
