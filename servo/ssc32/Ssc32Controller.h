// The SSC-32 / SSC-32U driver over QSerialPort. It runs in its own worker thread (its owner moves
// it there) and creates its port in that thread on connect. Every exchange has a timeout; a move is
// confirmed by polling Q and checked by reading back QP; any I/O failure ends in Faulted with a
// message, and a reconnect starts afresh.
#pragma once

#include "servo/ServoController.h"
#include "servo/ssc32/Ssc32Protocol.h"

#include <QElapsedTimer>

#include <chrono>
#include <optional>
#include <string>

class QSerialPort;

namespace sorter {

struct Ssc32Settings {
    QString portName;
    qint32 baudRate = 115200;
    int replyTimeoutMs = 250;     // for an answer to Q, QP or VER
    int writeTimeoutMs = 250;     // for the bytes of one command to leave
    int pollIntervalMs = 20;      // Q while a move runs
    int moveMarginMs = 500;       // a move must be confirmed this long after its planned end
    int readbackToleranceUs = 10; // QP reports the pulse / 10, rounded
    // The serial thread at nice -5 where the process may raise it (root, CAP_SYS_NICE). Off: it
    // keeps the priority it has, as for an operator without those rights.
    bool raisePriority = true;
    ServoMap map;
    ServoPulses restPulses{1500, 1500, 1500, 1500, 1500}; // for channels that generate nothing
};

class Ssc32Controller : public ServoController {
    Q_OBJECT
  public:
    explicit Ssc32Controller(const Ssc32Settings& settings, QObject* parent = nullptr);
    ~Ssc32Controller() override;

    void emergencyStop() override;

  public slots:
    void connectController() override;
    void disconnectController() override;
    void enable() override;
    void disable() override;
    void move(quint64 id, const QList<sorter::ServoSegment>& segments) override;
    // New port, baud rate or servo map: disconnects first; Connect again to use them.
    void reconfigure(const sorter::Ssc32Settings& settings);

  private:
    enum class Io { Ok, Failed, Interrupted };

    Io write(const std::string& bytes, QString& error);
    Io ask(const std::string& command, ssc32::ReplyKind kind, ssc32::Reply& reply, QString& error,
           bool interruptible);
    Io pump(int waitMs, QString& error);
    void raiseThreadPriority();
    bool priorityTried_ = false;
    QString priorityNote_;
    std::optional<ServoPulses> readPulses(QString& error);
    bool serviceEStop();
    void fault(const QString& message);
    void closePort();
    QString portError() const;
    // Where the board's interpolation has the servos now, from the last segment sent.
    ServoPulses estimatePulses() const;
    std::string holdCommand(const ServoPulses& pulses) const;
    QString checkReadback(const ServoPulses& pulses) const;

    Ssc32Settings s_;
    QSerialPort* port_ = nullptr;
    std::string rx_;
    std::size_t staleBytes_ = 0; // answer bytes of an interrupted question still to come
    std::atomic<bool> estop_{false};
    // The segment under way: from, to, its time, since when.
    ServoPulses segFrom_{}, segTo_{};
    int segMs_ = 0;
    QElapsedTimer segClock_;
    bool moving_ = false;
};

} // namespace sorter

Q_DECLARE_METATYPE(sorter::Ssc32Settings)
