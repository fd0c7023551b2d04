// A PostgreSQL server of the test's own: Debian's `initdb` in a temporary folder, `pg_ctl` on a
// free port of 127.0.0.1, a password (SCRAM) for connections from there, fsync off. initdb refuses
// to run as root, so when the tests run as root the server runs as the `postgres` user that
// Debian's package makes (through runuser). Stopped and removed with the object.
#pragma once

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QStringList>
#include <QTcpServer>
#include <QTemporaryDir>

#include <unistd.h>

namespace sorter::testing {

class PgServer {
  public:
    PgServer() {
        const QStringList versions = QDir(QStringLiteral("/usr/lib/postgresql"))
                                         .entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name);
        for (const QString& v : versions)
            if (QFile::exists(QStringLiteral("/usr/lib/postgresql/%1/bin/pg_ctl").arg(v)))
                bin_ = QStringLiteral("/usr/lib/postgresql/%1/bin/").arg(v);
        if (bin_.isEmpty()) {
            why_ = QStringLiteral("PostgreSQL is not installed (Debian: postgresql; "
                                  "bash tools/setup.sh installs it)");
            return;
        }
        root_ = ::geteuid() == 0;
        if (!dir_.isValid() || (root_ && !run(QStringLiteral("chown"),
                                              {QStringLiteral("postgres:"), dir_.path()}, false))) {
            why_ = QStringLiteral("the server's folder cannot be made for the postgres user: ") +
                   output_;
            return;
        }
        QTcpServer probe; // a free port, given back at once
        probe.listen(QHostAddress::LocalHost, 0);
        port_ = probe.serverPort();
        probe.close();
        // Connections over TCP give the password (SCRAM), as a line's server asks.
        QFile pw(dir_.filePath(QStringLiteral("pw")));
        if (!pw.open(QIODevice::WriteOnly) || pw.write(kPassword) < 0 || !pw.flush()) {
            why_ = QStringLiteral("the password file cannot be written");
            return;
        }
        pw.close();
        if (root_)
            run(QStringLiteral("chown"), {QStringLiteral("postgres:"), pw.fileName()}, false);
        if (!run(bin_ + QStringLiteral("initdb"),
                 {QStringLiteral("-D"), data(), QStringLiteral("-U"), QStringLiteral("sorter"),
                  QStringLiteral("--auth-local=trust"), QStringLiteral("--auth-host=scram-sha-256"),
                  QStringLiteral("--pwfile=") + pw.fileName(), QStringLiteral("--no-sync"),
                  QStringLiteral("-E"), QStringLiteral("UTF8"), QStringLiteral("--locale=C")},
                 true)) {
            why_ = QStringLiteral("initdb failed: ") + output_;
            return;
        }
        ok_ = start();
        if (!ok_)
            why_ = QStringLiteral("the server did not start: ") + output_;
    }
    ~PgServer() {
        if (ok_)
            stop();
    }
    PgServer(const PgServer&) = delete;
    PgServer& operator=(const PgServer&) = delete;

    bool ok() const { return ok_; }
    const QString& why() const { return why_; }
    static constexpr const char* kPassword = "sorter-test";
    // The server as a cell names it; `password` other than the server's to see it refused.
    QString url(const QString& password = QString::fromLatin1(kPassword)) const {
        return QStringLiteral("postgresql://sorter:%1@127.0.0.1:%2/postgres")
            .arg(password)
            .arg(port_);
    }

    bool start() {
        return run(bin_ + QStringLiteral("pg_ctl"),
                   {QStringLiteral("-D"), data(), QStringLiteral("-l"),
                    dir_.filePath(QStringLiteral("log")), QStringLiteral("-w"),
                    QStringLiteral("-t"), QStringLiteral("60"), QStringLiteral("-o"),
                    QStringLiteral("-p %1 -c listen_addresses=127.0.0.1 -c "
                                   "unix_socket_directories=%2 -F")
                        .arg(port_)
                        .arg(dir_.path()),
                    QStringLiteral("start")},
                   true);
    }
    bool stop() {
        return run(bin_ + QStringLiteral("pg_ctl"),
                   {QStringLiteral("-D"), data(), QStringLiteral("-m"), QStringLiteral("fast"),
                    QStringLiteral("-w"), QStringLiteral("stop")},
                   true);
    }

  private:
    QString data() const { return dir_.filePath(QStringLiteral("data")); }
    // `tool` with `args`, as the postgres user when `asServer` and the tests run as root.
    bool run(const QString& tool, QStringList args, bool asServer) {
        QProcess p;
        p.setProcessChannelMode(QProcess::MergedChannels);
        if (asServer && root_) {
            args.prepend(tool);
            args.prepend(QStringLiteral("--"));
            args.prepend(QStringLiteral("postgres"));
            args.prepend(QStringLiteral("-u"));
            p.start(QStringLiteral("runuser"), args);
        } else {
            p.start(tool, args);
        }
        const bool done = p.waitForFinished(90000);
        output_ = QString::fromLocal8Bit(p.readAll()).trimmed();
        return done && p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0;
    }

    QTemporaryDir dir_;
    QString bin_, why_, output_;
    int port_ = 0;
    bool root_ = false, ok_ = false;
};

} // namespace sorter::testing
