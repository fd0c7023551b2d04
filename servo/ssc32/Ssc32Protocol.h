// The Lynxmotion SSC-32 / SSC-32U ASCII protocol, both directions, as plain data: the commands the
// driver sends, the parsing of the board's replies, and the board itself as a state machine that
// the simulated controller runs. No I/O here: the serial link feeds and drains these.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace sorter::ssc32 {

constexpr int kChannels = 32;
constexpr int kMinPulseUs = 500, kMaxPulseUs = 2500;
constexpr char kCancel = 0x1b; // <esc>: drops the command being typed

struct ChannelTarget {
    int channel = 0;
    int pulseUs = 1500;
    std::optional<int> speedUsPerS; // S<spd>
};

// "#<ch>P<pw>[S<spd>]...[T<ms>]\r". Empty when a channel or pulse is out of the board's range.
std::optional<std::string> groupMove(const std::vector<ChannelTarget>& targets,
                                     std::optional<int> timeMs);
inline std::string queryMovement() {
    return "Q\r";
}
inline std::string queryPulse(int channel) {
    return "QP" + std::to_string(channel) + "\r";
}
inline std::string queryVersion() {
    return "VER\r";
}
inline std::string cancel() {
    return std::string(1, kCancel);
}

// What the board answers: Q gives '.' (done) or '+' (moving); QP one byte, the pulse / 10; VER a
// line ending in '\r'.
enum class ReplyKind { Movement, Pulse, Version };

struct Reply {
    ReplyKind kind = ReplyKind::Movement;
    bool moving = false; // Movement
    int pulseUs = 0;     // Pulse: byte x 10; 0 when the channel is off
    std::string version; // Version
};

// Incremental parser: the driver says what it expects, then feeds whatever bytes arrive. A reply
// is complete, still pending, or garbage (with the reason). Never throws, never loops.
class ReplyParser {
  public:
    void expect(ReplyKind kind);
    // Consumes bytes from `data` (as many as the reply needs); returns the reply when complete.
    std::optional<Reply> feed(const std::string& data, std::size_t& consumed);
    bool failed() const { return !error_.empty(); }
    const std::string& error() const { return error_; }
    bool idle() const { return !expecting_; }

  private:
    bool expecting_ = false;
    ReplyKind kind_ = ReplyKind::Movement;
    std::string line_;
    std::string error_;
};

// The board: parses commands byte by byte, moves its outputs over time as the SSC-32 does (each
// channel at its S speed or all arriving together after T, whichever is slower), and answers
// queries. Bad commands are ignored as the board ignores them.
class Board {
  public:
    explicit Board(std::string version = "SSC32-V2.50USB");

    // Bytes in; the board's answers (possibly none) out.
    std::string receive(const std::string& bytes);
    // Advances the outputs by `dtS` seconds.
    void advance(double dtS);

    bool moving() const;
    double pulseUs(int channel) const { return current_[std::size_t(channel)]; }
    int commandsExecuted() const { return executed_; }
    int commandsIgnored() const { return ignored_; }

  private:
    std::string execute(const std::string& command);

    std::string version_;
    std::string line_;
    std::array<double, kChannels> current_{}, target_{}, rate_{}; // us, us, us/s
    int executed_ = 0, ignored_ = 0;
};

} // namespace sorter::ssc32
