// The SSC-32 / SSC-32U over QSerialPort: the board (its bytes, its answers, its timeouts) behind
// the shared BoardController. The controller runs in its own worker thread (its owner moves it
// there) and the board creates its port in that thread on connect. A move is confirmed by polling
// Q and checked by reading back QP.
#pragma once

#include "servo/BoardController.h"
#include "servo/ssc32/Ssc32Protocol.h"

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
    int readbackToleranceUs = 10; // QP reports the pulse / 10
    // The serial thread at nice -5 where the process may raise it (root, CAP_SYS_NICE). Off: it
    // keeps the priority it has, as for an operator without those rights.
    bool raisePriority = true;
    ServoMap map;
    ServoPulses restPulses{1500, 1500, 1500, 1500, 1500}; // for channels that generate nothing
};

class Ssc32Board : public ServoBoard {
  public:
    explicit Ssc32Board(const Ssc32Settings& settings);
    ~Ssc32Board() override;

    QString link() const override { return s_.portName; }
    int minPulseUs() const override { return ssc32::kMinPulseUs; }
    int maxPulseUs() const override { return ssc32::kMaxPulseUs; }
    int readbackToleranceUs() const override { return s_.readbackToleranceUs; }
    QString prepareThread() override;
    BoardIo open(QString& identity, QString& error) override;
    void close() override;
    bool isOpen() const override;
    BoardIo readPulses(ServoPulses& pulses, QString& error) override;
    BoardIo send(const GroupMove& move, QString& error) override;
    BoardIo moving(bool& underWay, QString& error) override;
    BoardIo cancel(QString& error) override;
    void abandon(const ServoPulses& hold) override;

  private:
    BoardIo write(const std::string& bytes, QString& error);
    BoardIo ask(const std::string& command, ssc32::ReplyKind kind, ssc32::Reply& reply,
                QString& error, bool interruptible);
    BoardIo pump(int waitMs, QString& error);
    std::optional<std::string> encode(const GroupMove& move) const;
    QString portError() const;

    Ssc32Settings s_;
    QSerialPort* port_ = nullptr;
    std::string rx_;
    std::size_t staleBytes_ = 0; // answer bytes of an interrupted question still to come
};

class Ssc32Controller : public BoardController {
    Q_OBJECT
  public:
    explicit Ssc32Controller(const Ssc32Settings& settings, QObject* parent = nullptr);

  public slots:
    // New port, baud rate or servo map: disconnects first; Connect again to use them.
    void reconfigure(const sorter::Ssc32Settings& settings);
};

// What the shared controller takes of the SSC-32's settings.
BoardControllerSettings boardSettingsOf(const Ssc32Settings& settings);

} // namespace sorter

Q_DECLARE_METATYPE(sorter::Ssc32Settings)
