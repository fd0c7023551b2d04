// The cell's one camera. It owns the device and hands its frames to whoever asks: the sorting
// loop (and the live view it feeds) in the loop's thread, and through share() the calibration
// wizard's worker in its own. Nobody else opens the device, so nothing is lent and given back.
//
// Who may read when: while the loop sorts it has the camera alone (a shared client's open or
// read fails, saying so); the loop does not start sorting while a client is attached. Both rules
// are decided under one lock, so a client and a start cannot both win.
//
// Thread-safe.
#pragma once

#include "io/FrameSource.h"

#include <QMutex>

#include <memory>
#include <optional>
#include <string>

namespace sorter {

class CameraService : public std::enable_shared_from_this<CameraService> {
  public:
    static std::shared_ptr<CameraService> create(std::unique_ptr<FrameSource> source);
    CameraService(const CameraService&) = delete;
    CameraService& operator=(const CameraService&) = delete;

    // Another camera. Clients of the old one are refused from now on (they must be made again).
    void replace(std::unique_ptr<FrameSource> source);

    // The owner's side: the source itself, under the lock.
    bool open();
    void close();
    bool read(Frame& frame);
    SourceState state() const;
    std::string message() const;
    std::string describe() const;
    std::string note() const;
    std::string warning() const;
    std::optional<CameraModel> knownModel() const;
    // Sorting: the camera for the loop alone. False (and nothing changes) while a client is
    // attached; then `why` says so.
    bool beginExclusive(std::string* why = nullptr);
    void endExclusive();
    bool exclusive() const;

    // A frame source for another thread, reading this camera. Its close() leaves the device
    // open for the others; destroying it detaches it.
    std::unique_ptr<FrameSource> share();
    int clients() const;

  private:
    explicit CameraService(std::unique_ptr<FrameSource> source);
    class Client;
    friend class Client;

    mutable QMutex mutex_;
    std::unique_ptr<FrameSource> source_;
    int generation_ = 0; // which source the clients were made for
    int clients_ = 0;
    bool exclusive_ = false;
};

} // namespace sorter
