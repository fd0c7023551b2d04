// The SSC-32 driver: blocking exchanges inside the worker thread, in slices of a millisecond or
// two so that an e-stop from another thread is seen at once.
#include "Ssc32Controller.h"

#include <QMetaObject>
#include <QSerialPort>
#include <QThread>

#include <cerrno>
#include <cstring>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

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

Ssc32Controller::Ssc32Controller(const Ssc32Settings& settings, QObject* parent)
    : ServoController(parent), s_(settings) {}

Ssc32Controller::~Ssc32Controller() {
    closePort();
}

QString Ssc32Controller::portError() const {
    const bool gone = port_ && port_->error() == QSerialPort::ResourceError;
    return QStringLiteral("the serial port %1 %2 (%3): check that the controller is plugged in "
                          "and powered, then Reconnect")
        .arg(s_.portName, gone ? QStringLiteral("went away") : QStringLiteral("failed"),
             port_ ? port_->errorString() : QStringLiteral("closed"));
}

void Ssc32Controller::closePort() {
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

void Ssc32Controller::fault(const QString& message) {
    // A move may still run on the board: cancel and hold where it should be by now, if the line
    // still takes bytes. Best effort; the fault is what gets reported.
    if (port_ && port_->isOpen() && moving_) {
        const std::string stop = ssc32::cancel() + holdCommand(estimatePulses());
        port_->write(stop.data(), qint64(stop.size()));
        port_->waitForBytesWritten(20);
    }
    moving_ = false;
    closePort();
    publishState(ServoState::Faulted, message);
}

ServoPulses Ssc32Controller::estimatePulses() const {
    if (!moving_ || segMs_ <= 0)
        return segTo_;
    const double f = std::clamp(double(segClock_.nsecsElapsed()) / 1e6 / segMs_, 0.0, 1.0);
    ServoPulses p{};
    for (std::size_t i = 0; i < p.size(); ++i)
        p[i] = int(std::lround(segFrom_[i] + f * (segTo_[i] - segFrom_[i])));
    return p;
}

std::string Ssc32Controller::holdCommand(const ServoPulses& p) const {
    std::vector<ssc32::ChannelTarget> targets;
    for (int i = 0; i < kServoCount; ++i)
        if (p[std::size_t(i)] >= ssc32::kMinPulseUs && p[std::size_t(i)] <= ssc32::kMaxPulseUs)
            targets.push_back(
                {s_.map.servos[std::size_t(i)].channel, p[std::size_t(i)], std::nullopt});
    return ssc32::groupMove(targets, std::nullopt).value_or(std::string());
}

QString Ssc32Controller::checkReadback(const ServoPulses& p) const {
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& c = s_.map.servos[std::size_t(i)];
        const int v = p[std::size_t(i)];
        if (v != 0 && (v < c.minPulseUs - s_.readbackToleranceUs ||
                       v > c.maxPulseUs + s_.readbackToleranceUs))
            return QStringLiteral("servo %1 reads %2 us on %3, outside its limits [%4, %5] us: "
                                  "check the servo map and the board, then Reconnect")
                .arg(QString::fromStdString(c.name))
                .arg(v)
                .arg(s_.portName)
                .arg(c.minPulseUs)
                .arg(c.maxPulseUs);
    }
    return {};
}

Ssc32Controller::Io Ssc32Controller::pump(int waitMs, QString& error) {
    if (port_->bytesAvailable() == 0 && waitMs > 0)
        port_->waitForReadyRead(waitMs);
    rx_ += port_->readAll().toStdString();
    if (fatal(port_->error())) {
        error = portError();
        return Io::Failed;
    }
    port_->clearError();
    return Io::Ok;
}

Ssc32Controller::Io Ssc32Controller::write(const std::string& bytes, QString& error) {
    if (port_->write(bytes.data(), qint64(bytes.size())) != qint64(bytes.size())) {
        error = portError();
        return Io::Failed;
    }
    QElapsedTimer t;
    t.start();
    while (port_->bytesToWrite() > 0) {
        port_->waitForBytesWritten(2);
        if (fatal(port_->error())) {
            error = portError();
            return Io::Failed;
        }
        port_->clearError();
        if (port_->bytesToWrite() > 0 && t.elapsed() >= s_.writeTimeoutMs) {
            error = QStringLiteral("the serial line to %1 stopped taking bytes: %2 bytes still "
                                   "unsent after %3 ms (flow control or a hung adapter?); "
                                   "check the cable and the adapter, then Reconnect")
                        .arg(s_.portName)
                        .arg(port_->bytesToWrite())
                        .arg(s_.writeTimeoutMs);
            return Io::Failed;
        }
    }
    return Io::Ok;
}

Ssc32Controller::Io Ssc32Controller::ask(const std::string& command, ssc32::ReplyKind kind,
                                         ssc32::Reply& reply, QString& error, bool interruptible) {
    // The answer to a question an e-stop interrupted is still on its way and comes first: wait
    // for it and drop it. Any other stale byte is never the answer to a new question.
    QElapsedTimer stale;
    stale.start();
    while (rx_.size() < staleBytes_ && stale.elapsed() < s_.replyTimeoutMs)
        if (pump(1, error) == Io::Failed)
            return Io::Failed;
    if (rx_.size() < staleBytes_ && pump(0, error) == Io::Failed) // a late wake-up: look again
        return Io::Failed;
    if (rx_.size() < staleBytes_) {
        staleBytes_ = 0;
        error = QStringLiteral("no answer from the controller on %1 within %2 ms (to Q): check "
                               "power, cable and baud rate (%3), then Reconnect")
                    .arg(s_.portName)
                    .arg(s_.replyTimeoutMs)
                    .arg(s_.baudRate);
        return Io::Failed;
    }
    staleBytes_ = 0;
    if (pump(0, error) == Io::Failed)
        return Io::Failed;
    rx_.clear();
    if (const Io w = write(command, error); w != Io::Ok)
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
            return Io::Ok;
        }
        if (parser.failed()) {
            error = QStringLiteral("%1 (answering %2 on %3): check the baud rate (%4) and that "
                                   "the board is an SSC-32, then Reconnect")
                        .arg(QString::fromStdString(parser.error()), kindName(kind), s_.portName)
                        .arg(s_.baudRate);
            return Io::Failed;
        }
        if (interruptible && estop_) {
            staleBytes_ = kind == ssc32::ReplyKind::Movement ? 1 : 0; // Q answers one byte
            return Io::Interrupted;
        }
        if (t.elapsed() >= s_.replyTimeoutMs) {
            // This thread may have woken late on a busy machine: what has arrived by now counts
            // before the board is called silent.
            const std::size_t had = rx_.size();
            if (pump(0, error) == Io::Failed)
                return Io::Failed;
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
            return Io::Failed;
        }
        if (pump(2, error) == Io::Failed)
            return Io::Failed;
    }
}

std::optional<ServoPulses> Ssc32Controller::readPulses(QString& error) {
    ServoPulses p{};
    for (int i = 0; i < kServoCount; ++i) {
        ssc32::Reply r;
        if (ask(ssc32::queryPulse(s_.map.servos[std::size_t(i)].channel), ssc32::ReplyKind::Pulse,
                r, error, false) != Io::Ok)
            return std::nullopt;
        p[std::size_t(i)] = r.pulseUs;
    }
    // What the board says it generates is checked before anything is commanded from it.
    if (const QString bad = checkReadback(p); !bad.isEmpty()) {
        error = bad;
        return std::nullopt;
    }
    return p;
}

void Ssc32Controller::raiseThreadPriority() {
    // A late thread of ours must not be taken for a dead board: the serial thread runs at nice
    // -5 where the process may raise it (root, CAP_SYS_NICE); elsewhere it stays as it is.
    if (priorityTried_)
        return;
    priorityTried_ = true;
    if (!s_.raisePriority) {
        priorityNote_ = QStringLiteral("the serial thread keeps its priority (not raised)");
        return;
    }
    errno = 0;
    if (::setpriority(PRIO_PROCESS, pid_t(::syscall(SYS_gettid)), -5) != 0)
        priorityNote_ = QStringLiteral("the serial thread keeps its priority (%1)")
                            .arg(QString::fromLocal8Bit(std::strerror(errno)));
    else
        priorityNote_ = QStringLiteral("the serial thread runs at nice -5");
}

void Ssc32Controller::connectController() {
    closePort();
    if (const std::string bad = s_.map.validate(); !bad.empty()) {
        publishState(
            ServoState::Faulted,
            QStringLiteral("the servo map is unusable: %1").arg(QString::fromStdString(bad)));
        return;
    }
    raiseThreadPriority();
    port_ = new QSerialPort(this); // created here, in the thread that uses it
    port_->setPortName(s_.portName);
    port_->setBaudRate(s_.baudRate);
    port_->setDataBits(QSerialPort::Data8);
    port_->setParity(QSerialPort::NoParity);
    port_->setStopBits(QSerialPort::OneStop);
    port_->setFlowControl(QSerialPort::NoFlowControl);
    if (!port_->open(QIODevice::ReadWrite)) {
        const QString why = port_->errorString();
        fault(QStringLiteral("cannot open %1 (%2): check the port name and that you may use it "
                             "(the dialout group), then Reconnect")
                  .arg(s_.portName, why));
        return;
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
    QString error;
    ssc32::Reply ver;
    if (ask(ssc32::queryVersion(), ssc32::ReplyKind::Version, ver, error, false) != Io::Ok) {
        fault(error);
        return;
    }
    const std::optional<ServoPulses> p = readPulses(error);
    if (!p) {
        fault(error);
        return;
    }
    segFrom_ = segTo_ = *p;
    moving_ = false;
    publishPulses(*p);
    publishState(ServoState::Connected, QStringLiteral("%1 on %2 at %3 baud (%4)")
                                            .arg(QString::fromStdString(ver.version), s_.portName)
                                            .arg(s_.baudRate)
                                            .arg(priorityNote_));
}

void Ssc32Controller::disconnectController() {
    closePort();
    publishState(ServoState::Disconnected, QStringLiteral("disconnected from %1").arg(s_.portName));
}

void Ssc32Controller::reconfigure(const Ssc32Settings& settings) {
    closePort();
    s_ = settings;
    publishState(ServoState::Disconnected,
                 QStringLiteral("settings changed (%1 at %2 baud): Connect to use them")
                     .arg(s_.portName)
                     .arg(s_.baudRate));
}

void Ssc32Controller::enable() {
    if (refuseEnable())
        return;
    if (serviceEStop())
        return; // an e-stop pressed after this Enable wins
    QString error;
    const std::optional<ServoPulses> p = readPulses(error);
    if (!p) {
        fault(error);
        return;
    }
    // Hold what is generated (no jump); bring silent channels to rest at a quarter speed.
    std::vector<ssc32::ChannelTarget> targets;
    ServoPulses start = *p;
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& c = s_.map.servos[std::size_t(i)];
        // QP reads to 10 us: where it agrees with the last command, hold that exactly.
        const int known = segTo_[std::size_t(i)];
        const int read = (*p)[std::size_t(i)];
        ssc32::ChannelTarget t{
            c.channel, known > 0 && std::abs(read - known) <= s_.readbackToleranceUs ? known : read,
            std::nullopt};
        if (t.pulseUs == 0) {
            t.pulseUs = s_.restPulses[std::size_t(i)];
            t.speedUsPerS = std::max(1, int(std::abs(c.usPerDeg) * c.maxSpeedDegPerS / 4));
        }
        start[std::size_t(i)] = t.pulseUs;
        targets.push_back(t);
    }
    const std::optional<std::string> cmd = ssc32::groupMove(targets, std::nullopt);
    if (!cmd) {
        fault(QStringLiteral("enable: the board generates pulses outside 500 - 2500 us"));
        return;
    }
    if (serviceEStop())
        return;
    if (write(*cmd, error) != Io::Ok) {
        fault(error);
        return;
    }
    segFrom_ = segTo_ = start;
    moving_ = false;
    publishPulses(start);
    publishState(ServoState::Enabled, QStringLiteral("enabled on %1").arg(s_.portName));
}

void Ssc32Controller::disable() {
    if (state() == ServoState::Enabled)
        publishState(ServoState::Connected,
                     QStringLiteral("disabled: motion refused until Enable"));
}

void Ssc32Controller::emergencyStop() {
    estop_ = true;
    // Idle, the worker's event loop runs this at once; in a move, its wait loop sees the flag.
    QMetaObject::invokeMethod(
        this, [this] { serviceEStop(); }, Qt::QueuedConnection);
}

bool Ssc32Controller::serviceEStop() {
    if (!estop_.exchange(false))
        return false;
    const ServoState st = state();
    // Already held (a second press, or the loop's stop after the GUI's), or no link: nothing
    // more to put on the wire.
    if (!port_ || (st != ServoState::Enabled && st != ServoState::Connected))
        return true;
    // At once: <esc> drops any half-sent command, and the hold (every servo to where the
    // trajectory has it now, without a time) stops the board's interpolation.
    const ServoPulses hold = estimatePulses();
    QString error;
    if (write(ssc32::cancel(), error) != Io::Ok) {
        fault(QStringLiteral("e-stop could not reach the controller: ") + error);
        return true;
    }
    if (const std::string h = holdCommand(hold); !h.empty() && write(h, error) != Io::Ok) {
        fault(QStringLiteral("e-stop: the hold could not be sent: ") + error);
        return true;
    }
    moving_ = false;
    segFrom_ = segTo_ = hold;
    // Then check where the board holds.
    const std::optional<ServoPulses> p = readPulses(error);
    if (!p) {
        fault(QStringLiteral("e-stop sent, but the positions could not be read back: ") + error);
        return true;
    }
    publishPulses(*p);
    publishState(ServoState::EStopped,
                 QStringLiteral("E-STOP: motion cancelled, the servos hold where they are; "
                                "motion is refused until Enable"));
    return true;
}

void Ssc32Controller::move(quint64 id, const QList<ServoSegment>& segments) {
    MoveResult r;
    r.id = id;
    serviceEStop(); // a stop requested before this move started wins
    for (const ServoSegment& s : segments)
        r.plannedMs += s.durationMs;
    r.error = checkMove(s_.map, segments, ssc32::kMinPulseUs, ssc32::kMaxPulseUs);
    if (!r.error.isEmpty()) {
        emit moveFinished(r);
        return;
    }
    QElapsedTimer total;
    total.start();
    QString error;
    auto stopped = [&] {
        serviceEStop();
        r.stopped = true;
        r.error = QStringLiteral("stopped by the e-stop");
        r.elapsedMs = double(total.nsecsElapsed()) / 1e6;
        r.readback = lastPulses();
        emit moveFinished(r);
    };
    auto failed = [&](const QString& why) {
        r.error = why;
        r.elapsedMs = double(total.nsecsElapsed()) / 1e6;
        fault(why);
        emit moveFinished(r);
    };
    // Segments follow one another on time, so a sampled line is one continuous motion; Q is polled
    // meanwhile to watch the link, and confirms the end of the last segment, finely once it is due.
    qint64 scheduleMs = 0;
    for (int k = 0; k < segments.size(); ++k) {
        const ServoSegment& seg = segments[k];
        const bool last = k + 1 == segments.size();
        std::vector<ssc32::ChannelTarget> targets;
        for (int i = 0; i < kServoCount; ++i)
            targets.push_back(
                {s_.map.servos[std::size_t(i)].channel, seg.pulses[std::size_t(i)], std::nullopt});
        const std::optional<std::string> cmd = ssc32::groupMove(targets, seg.durationMs);
        if (!cmd)
            return failed(QStringLiteral("internal: a checked move did not encode"));
        if (estop_)
            return stopped();
        segFrom_ = estimatePulses();
        if (write(*cmd, error) != Io::Ok)
            return failed(error);
        segTo_ = seg.pulses;
        segMs_ = seg.durationMs;
        segClock_.start();
        moving_ = true;
        r.commanded = seg.pulses;
        // The board runs a segment from when it gets it: the plan's clock follows the bytes
        // that actually went out, not the time this thread meant to send them.
        scheduleMs = std::max(scheduleMs, total.elapsed()) + seg.durationMs;
        qint64 nextPollMs = std::min(total.elapsed() + s_.pollIntervalMs, scheduleMs);
        while (true) {
            if (estop_)
                return stopped();
            const qint64 elapsed = total.elapsed();
            if (!last && elapsed >= scheduleMs)
                break; // the next segment takes over from wherever this one is
            if (elapsed >= nextPollMs) {
                ssc32::Reply q;
                const qint64 askedAt = total.elapsed(); // what the answer describes
                const Io io =
                    ask(ssc32::queryMovement(), ssc32::ReplyKind::Movement, q, error, true);
                if (io == Io::Interrupted)
                    continue;
                if (io == Io::Failed)
                    return failed(error);
                const qint64 now = total.elapsed();
                if (last && !q.moving)
                    break;
                if (last && askedAt > scheduleMs + s_.moveMarginMs)
                    return failed(QStringLiteral("the controller on %1 still reports motion %2 ms "
                                                 "after the move should have ended: check for a "
                                                 "stalled servo, then Reconnect")
                                      .arg(s_.portName)
                                      .arg(now - scheduleMs));
                nextPollMs =
                    now >= scheduleMs ? now + 2 : std::min(now + s_.pollIntervalMs, scheduleMs);
            }
            QThread::usleep(500);
        }
    }
    moving_ = false;
    const std::optional<ServoPulses> rb = readPulses(error);
    if (!rb)
        return failed(error);
    r.readback = *rb;
    r.elapsedMs = double(total.nsecsElapsed()) / 1e6;
    publishPulses(*rb);
    for (int i = 0; i < kServoCount; ++i)
        if (std::abs((*rb)[std::size_t(i)] - r.commanded[std::size_t(i)]) > s_.readbackToleranceUs)
            return failed(QStringLiteral("servo %1 reads back %2 us after the move, but %3 us was "
                                         "commanded: the board did not take the command; check "
                                         "the board and its firmware, then Reconnect")
                              .arg(QString::fromStdString(s_.map.servos[std::size_t(i)].name))
                              .arg((*rb)[std::size_t(i)])
                              .arg(r.commanded[std::size_t(i)]));
    r.ok = true;
    emit moveFinished(r);
}

} // namespace sorter
