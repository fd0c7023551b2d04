// The value of a one-value query on an SQLite file, through a connection of the test's own that
// is opened for the query and closed after it (the file may be written by another process
// meanwhile: in WAL mode a reader does not block it). An invalid QVariant when the file does not
// open or the query fails.
#pragma once

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QVariant>

namespace sorter::testing {

inline QVariant sqliteScalar(const QString& path, const QString& sql) {
    const QString name = QStringLiteral("peek");
    QVariant out;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), name);
        db.setDatabaseName(path);
        if (db.open()) {
            QSqlQuery q(db);
            if (q.exec(sql) && q.next())
                out = q.value(0);
        }
        db.close();
    }
    QSqlDatabase::removeDatabase(name);
    return out;
}

} // namespace sorter::testing
