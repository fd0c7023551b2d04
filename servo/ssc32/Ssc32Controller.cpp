// The SSC-32 board: blocking exchanges inside the controller's thread, in slices of a millisecond
// or two so that an e-stop from another thread is seen at once.
#include "servo/ssc32/Ssc32Controller.h"

#include <QElapsedTimer>
#include <QSerialPort>

#include <cerrno>
#include <cstring>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace sorter {
namespace {

bool fatal(QSerialPort::SerialPortError e) {
    return e != QSerialPort::NoError && e != QSerialPort::TimeoutError;
}

const char* kindName(ssc32::ReplyKind k) {
    switch (k) {
    case ssc32::ReplyKind::Movement:
        return "Q";
    case ssc32::ReplyKind::Pulse:
        return "QP";
    case ssc32::ReplyKind::Version:
        return "VER";
    }
    return "?";
}

} // namespace

BoardControllerSettings boardSettingsOf(const Ssc32Settings& s) {
    BoardControllerSettings b;
    b.map = s.map;
    b.restPulses = s.restPulses;
    b.pollIntervalMs = s.pollIntervalMs;
    b.moveMarginMs = s.moveMarginMs;
    return b;
}

Ssc32Controller::Ssc32Controller(const Ssc32Settings& settings, QObject* parent)
    : BoardController(boardSettingsOf(settings), std::make_unique<Ssc32Board>(settings), parent) {}

void Ssc32Controller::reconfigure(const Ssc32Settings& settings) {
    replaceBoard(boardSettingsOf(settings), std::make_unique<Ssc32Board>(settings),
                 QStringLiteral("settings changed (%1 at %2 baud): Connect to use them")
                     .arg(settings.portName)
                     .arg(settings.baudRate));
}

Ssc32Board::Ssc32Board(const Ssc32Settings& settings) : s_(settings) {}

Ssc32Board::~Ssc32Board() {
    close();
}

QString Ssc32Board::portError() const {
    const bool gone = port_ && port_->error() == QSerialPort::ResourceError;
    return QStringLiteral("the serial port %1 %2 (%3): check that the controller is plugged in "
                          "and powered, then Reconnect")
        .arg(s_.portName, gone ? QStringLiteral("went away") : QStringLiteral("failed"),
             port_ ? port_->errorString() : QStringLiteral("closed"));
}

bool Ssc32Board::isOpen() const {
    return port_ && port_->isOpen();
}

void Ssc32Board::close() {
    if (!port_)
        return;
    // Stalled bytes are dropped, not waited for. Bytes already written stay: they may be the
    // cancel and hold that stop the arm (a flush of the output would discard them).
    if (port_->isOpen() && port_->bytesToWrite() > 0)
        port_->clear(QSerialPort::Output);
    port_->close();
    delete port_;
    port_ = nullptr;
    rx_.clear();
    staleBytes_ = 0;
}

std::optional<std::string> Ssc32Board::encode(const GroupMove& m) const {
    std::vector<ssc32::ChannelTarget> targets;
    for (std::size_t i = 0; i < std::size_t(kServoCount); ++i) {
        if (m.pulses[i] == 0)
            continue;
        ssc32::ChannelTarget t{s_.map.servos[i].channel, m.pulses[i], std::nullopt};
        if (m.speedUsPerS[i] > 0)
            t.speedUsPerS = m.speedUsPerS[i];
        targets.push_back(t);
    }
    if (targets.empty())
        return std::nullopt;
    return ssc32::groupMove(targets, m.durationMs);
}

void Ssc32Board::abandon(const ServoPulses& hold) {
    if (!isOpen())
        return;
    GroupMove h;
    h.pulses = hold;
    const std::string stop = ssc32::cancel() + encode(h).value_or(std::string());
    port_->write(stop.data(), qint64(stop.size()));
    port_->waitForBytesWritten(20);
}

BoardIo Ssc32Board::pump(int waitMs, QString& error) {
    if (port_->bytesAvailable() == 0 && waitMs > 0)
        port_->waitForReadyRead(waitMs);
    rx_ += port_->readAll().toStdString();
    if (fatal(port_->error())) {
        error = portError();
        return BoardIo::Failed;
    }
    port_->clearError();
    return BoardIo::Ok;
}

BoardIo Ssc32Board::write(const std::string& bytes, QString& error) {
    if (port_->write(bytes.data(), qint64(bytes.size())) != qint64(bytes.size())) {
        error = portError();
        return BoardIo::Failed;
    }
    QElapsedTimer t;
    t.start();
    while (port_->bytesToWrite() > 0) {
        port_->waitForBytesWritten(2);
        if (fatal(port_->error())) {
            error = portError();
            return BoardIo::Failed;
        }
        port_->clearError();
        if (port_->bytesToWrite() > 0 && t.elapsed() >= s_.writeTimeoutMs) {
            error = QStringLiteral("the serial line to %1 stopped taking bytes: %2 bytes still "
                                   "unsent after %3 ms (flow control or a hung adapter?); "
                                   "check the cable and the adapter, then Reconnect")
                        .arg(s_.portName)
                        .arg(port_->bytesToWrite())
                        .arg(s_.writeTimeoutMs);
            return BoardIo::Failed;
        }
    }
    return BoardIo::Ok;
}

BoardIo Ssc32Board::ask(const std::string& command, ssc32::ReplyKind kind, ssc32::Reply& reply,
                        QString& error, bool interruptible) {
    // The answer to a question an e-stop interrupted is still on its way and comes first: wait
    // for it and drop it. Any other stale byte is never the answer to a new question.
    QElapsedTimer stale;
    stale.start();
    while (rx_.size() < staleBytes_ && stale.elapsed() < s_.replyTimeoutMs)
        if (pump(1, error) == BoardIo::Failed)
            return BoardIo::Failed;
    if (rx_.size() < staleBytes_ && pump(0, error) == BoardIo::Failed) // a late wake-up: look again
        return BoardIo::Failed;
    if (rx_.size() < staleBytes_) {
        staleBytes_ = 0;
        error = QStringLiteral("no answer from the controller on %1 within %2 ms (to Q): check "
                               "power, cable and baud rate (%3), then Reconnect")
                    .arg(s_.portName)
                    .arg(s_.replyTimeoutMs)
                    .arg(s_.baudRate);
        return BoardIo::Failed;
    }
    staleBytes_ = 0;
    if (pump(0, error) == BoardIo::Failed)
        return BoardIo::Failed;
    rx_.clear();
    if (const BoardIo w = write(command, error); w != BoardIo::Ok)
        return w;
    ssc32::ReplyParser parser;
    parser.expect(kind);
    QElapsedTimer t;
    t.start();
    while (true) {
        std::size_t used = 0;
        const std::optional<ssc32::Reply> r = parser.feed(rx_, used);
        rx_.erase(0, used);
        if (r) {
            reply = *r;
            return BoardIo::Ok;
        }
        if (parser.failed()) {
            error = QStringLiteral("%1 (answering %2 on %3): check the baud rate (%4) and that "
                                   "the board is an SSC-32, then Reconnect")
                        .arg(QString::fromStdString(parser.error()), kindName(kind), s_.portName)
                        .arg(s_.baudRate);
            return BoardIo::Failed;
        }
        if (interruptible && interrupted()) {
            staleBytes_ = kind == ssc32::ReplyKind::Movement ? 1 : 0; // Q answers one byte
            return BoardIo::Interrupted;
        }
        if (t.elapsed() >= s_.replyTimeoutMs) {
            // This thread may have woken late on a busy machine: what has arrived by now counts
            // before the board is called silent.
            const std::size_t had = rx_.size();
            if (pump(0, error) == BoardIo::Failed)
                return BoardIo::Failed;
            if (rx_.size() > had)
                continue;
            error = QStringLiteral("no answer from the controller on %1 within %2 ms (to %3%4): "
                                   "check power, cable and baud rate (%5), then Reconnect")
                        .arg(s_.portName)
                        .arg(s_.replyTimeoutMs)
                        .arg(kindName(kind))
                        .arg(rx_.empty() || kind != ssc32::ReplyKind::Version
                                 ? QString()
                                 : QStringLiteral(", a partial answer came"))
                        .arg(s_.baudRate);
            return BoardIo::Failed;
        }
        if (pump(2, error) == BoardIo::Failed)
            return BoardIo::Failed;
    }
}

BoardIo Ssc32Board::readPulses(ServoPulses& p, QString& error) {
    for (std::size_t i = 0; i < std::size_t(kServoCount); ++i) {
        ssc32::Reply r;
        if (const BoardIo io = ask(ssc32::queryPulse(s_.map.servos[i].channel),
                                   ssc32::ReplyKind::Pulse, r, error, false);
            io != BoardIo::Ok)
            return io;
        p[i] = r.pulseUs;
    }
    return BoardIo::Ok;
}

BoardIo Ssc32Board::send(const GroupMove& move, QString& error) {
    const std::optional<std::string> cmd = encode(move);
    if (!cmd) {
        error = QStringLiteral("internal: a checked move did not encode");
        return BoardIo::Failed;
    }
    return write(*cmd, error);
}

BoardIo Ssc32Board::moving(bool& underWay, QString& error) {
    ssc32::Reply q;
    const BoardIo io = ask(ssc32::queryMovement(), ssc32::ReplyKind::Movement, q, error, true);
    if (io == BoardIo::Ok)
        underWay = q.moving;
    return io;
}

BoardIo Ssc32Board::cancel(QString& error) {
    return write(ssc32::cancel(), error);
}

QString Ssc32Board::prepareThread() {
    // A late thread of ours must not be taken for a dead board: the serial thread runs at nice
    // -5 where the process may raise it (root, CAP_SYS_NICE); elsewhere it stays as it is.
    if (!s_.raisePriority)
        return QStringLiteral("the serial thread keeps its priority (not raised)");
    errno = 0;
    if (::setpriority(PRIO_PROCESS, pid_t(::syscall(SYS_gettid)), -5) != 0)
        return QStringLiteral("the serial thread keeps its priority (%1)")
            .arg(QString::fromLocal8Bit(std::strerror(errno)));
    return QStringLiteral("the serial thread runs at nice -5");
}

BoardIo Ssc32Board::open(QString& identity, QString& error) {
    close();
    port_ = new QSerialPort(); // created here, in the thread that uses it
    port_->setPortName(s_.portName);
    port_->setBaudRate(s_.baudRate);
    port_->setDataBits(QSerialPort::Data8);
    port_->setParity(QSerialPort::NoParity);
    port_->setStopBits(QSerialPort::OneStop);
    port_->setFlowControl(QSerialPort::NoFlowControl);
    if (!port_->open(QIODevice::ReadWrite)) {
        error = QStringLiteral("cannot open %1 (%2): check the port name and that you may use it "
                               "(the dialout group), then Reconnect")
                    .arg(s_.portName, port_->errorString());
        close();
        return BoardIo::Failed;
    }
    // Bytes still on their way from before (a late answer to an earlier session) are not
    // answers to this one: drop them until the line has been quiet for 30 ms.
    port_->clear(QSerialPort::Input);
    {
        QElapsedTimer quiet, total;
        quiet.start();
        total.start();
        while (quiet.elapsed() < 30 && total.elapsed() < 500) {
            if (port_->waitForReadyRead(5)) {
                port_->readAll();
                quiet.restart();
            }
        }
        rx_.clear();
    }
    ssc32::Reply ver;
    if (const BoardIo io = ask(ssc32::queryVersion(), ssc32::ReplyKind::Version, ver, error, false);
        io != BoardIo::Ok)
        return io;
    identity = QStringLiteral("%1 on %2 at %3 baud")
                   .arg(QString::fromStdString(ver.version), s_.portName)
                   .arg(s_.baudRate);
    return BoardIo::Ok;
}

} // namespace sorter
