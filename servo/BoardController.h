// A servo controller over one ServoBoard: the protocol-independent part of every board. It runs in
// its own worker thread (its owner moves it there), opens the board there on connect, and turns the
// board's answers into the ServoController life: a move is sent as timed segments back to back,
// its end is confirmed by polling and checked by reading the pulses back; the e-stop cancels and
// holds where the servos are; any I/O failure ends in Faulted with the board's message, and a
// reconnect starts afresh.
#pragma once

#include "servo/ServoBoard.h"
#include "servo/ServoController.h"

#include <QElapsedTimer>

#include <memory>
#include <optional>

namespace sorter {

struct BoardControllerSettings {
    ServoMap map;
    ServoPulses restPulses{1500, 1500, 1500, 1500, 1500}; // for servos that generate nothing
    int pollIntervalMs = 20; // asks whether the move is done this often while it runs
    int moveMarginMs = 500;  // a move must be confirmed this long after its planned end
};

class BoardController : public ServoController {
    Q_OBJECT
  public:
    BoardController(const BoardControllerSettings& settings, std::unique_ptr<ServoBoard> board,
                    QObject* parent = nullptr);
    ~BoardController() override;

    void emergencyStop() override;

  public slots:
    void connectController() override;
    void disconnectController() override;
    void enable() override;
    void disable() override;
    void move(quint64 id, const QList<sorter::ServoSegment>& segments) override;

  protected:
    // Another board or other settings (a new port, baud rate or servo map): disconnects first,
    // says so; Connect again to use them. In the controller's thread.
    void replaceBoard(const BoardControllerSettings& settings, std::unique_ptr<ServoBoard> board,
                      const QString& message);
    const ServoBoard& board() const { return *board_; }

  private:
    std::optional<ServoPulses> readPulses(QString& error);
    QString checkReadback(const ServoPulses& pulses) const;
    bool serviceEStop();
    void fault(const QString& message);
    // Where the board's interpolation has the servos now, from the last segment sent.
    ServoPulses estimatePulses() const;
    GroupMove holdAt(const ServoPulses& pulses) const;

    BoardControllerSettings s_;
    std::unique_ptr<ServoBoard> board_;
    bool prepared_ = false;
    QString threadNote_;
    std::atomic<bool> estop_{false};
    // The segment under way: from, to, its time, since when.
    ServoPulses segFrom_{}, segTo_{};
    int segMs_ = 0;
    QElapsedTimer segClock_;
    bool moving_ = false;
};

} // namespace sorter
