// The pty side: posix_openpt, a poll loop with a 1 ms tick that advances the board in real time.
#include "PtyServoSimulator.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>

namespace sorter {

bool simFaultFromString(const std::string& text, SimFault& fault) {
    const std::pair<const char*, SimFault> names[] = {
        {"none", SimFault::None},       {"drop", SimFault::Drop},     {"delay", SimFault::Delay},
        {"garbage", SimFault::Garbage}, {"hangup", SimFault::Hangup}, {"stall", SimFault::Stall}};
    for (const auto& [name, f] : names)
        if (text == name) {
            fault = f;
            return true;
        }
    return false;
}

PtyServoSimulator::PtyServoSimulator(std::uint64_t seed, SimFault fault, const ServoMap& map)
    : fault_(fault), seed_(seed), servos_(map, seed) {}

PtyServoSimulator::~PtyServoSimulator() {
    closeFds();
}

void PtyServoSimulator::closeFds() {
    if (slave_ >= 0)
        ::close(slave_);
    if (master_ >= 0)
        ::close(master_);
    slave_ = master_ = -1;
}

bool PtyServoSimulator::open() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
        error_ = std::string("cannot open a pseudo-terminal: ") + std::strerror(errno);
        return false;
    }
    const char* name = ::ptsname(master_);
    if (!name) {
        error_ = std::string("cannot name the pseudo-terminal: ") + std::strerror(errno);
        return false;
    }
    path_ = name;
    // Holding the slave open keeps the master readable while no client is connected (otherwise
    // it reports a hangup at every poll) and lets the stall fault stop the line.
    slave_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    // Raw on both sides: no echo, no line editing, bytes as they are.
    for (int fd : {master_, slave_}) {
        termios t{};
        if (fd >= 0 && ::tcgetattr(fd, &t) == 0) {
            ::cfmakeraw(&t);
            ::tcsetattr(fd, TCSANOW, &t);
        }
    }
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    return true;
}

void PtyServoSimulator::setFault(SimFault fault) {
    pendingFault_ = int(fault);
}

std::vector<PtyServoSimulator::Received> PtyServoSimulator::received() const {
    std::lock_guard lock(mutex_);
    return log_;
}

void PtyServoSimulator::clearReceived() {
    std::lock_guard lock(mutex_);
    log_.clear();
}

ServoPulses PtyServoSimulator::pulses() const {
    std::lock_guard lock(mutex_);
    return servos_.pulses();
}

ServoAngles PtyServoSimulator::actualAngles() const {
    std::lock_guard lock(mutex_);
    return servos_.actualAngles();
}

int PtyServoSimulator::commandsIgnored() const {
    std::lock_guard lock(mutex_);
    return servos_.board().commandsIgnored();
}

int PtyServoSimulator::serve() {
    auto last = Clock::now();
    std::mt19937_64 rng(seed_ ^ 0xA5A5A5A5ull);
    std::uniform_int_distribution<int> byte(0, 255);
    std::deque<std::pair<Clock::time_point, std::string>> outbox; // delayed replies
    int commands = 0;
    std::string partial; // the command being typed, for the log
    std::string unsent;  // answers the line has not taken yet
    char buf[512];
    while (!stop_) {
        if (const int f = pendingFault_.exchange(-1); f >= 0) {
            fault_ = SimFault(f);
            commands = 0;
            if (slave_ >= 0)
                ::tcflow(slave_, TCOON);
        }
        pollfd p{master_, POLLIN, 0};
        ::poll(&p, 1, 1);
        const auto now = Clock::now();
        std::string out;
        {
            std::lock_guard lock(mutex_);
            servos_.board().advance(std::chrono::duration<double>(now - last).count());
            last = now;
            if (p.revents & POLLIN) {
                const ssize_t n = ::read(master_, buf, sizeof buf);
                if (n > 0) {
                    if (log_.size() > 100000) // a long-running simulator keeps the recent half
                        log_.erase(log_.begin(), log_.begin() + 50000);
                    const std::string in(buf, std::size_t(n));
                    for (char c : in) {
                        if (c == ssc32::kCancel) {
                            log_.push_back({now, std::string(1, c)});
                            partial.clear();
                            continue;
                        }
                        partial += c;
                        if (c == '\r') {
                            ++commands;
                            log_.push_back({now, partial});
                            partial.clear();
                        }
                    }
                    out = servos_.board().receive(in);
                }
            }
        }
        if (!out.empty()) {
            switch (fault_) {
            case SimFault::None:
            case SimFault::Hangup:
            case SimFault::Stall:
                break;
            case SimFault::Drop:
                out.clear(); // the board stays silent
                break;
            case SimFault::Delay:
                outbox.emplace_back(now + std::chrono::milliseconds(800), out);
                out.clear();
                break;
            case SimFault::Garbage:
                for (char& c : out)
                    c = char(byte(rng));
                break;
            }
            unsent += out;
        }
        if (fault_ == SimFault::Hangup && commands >= 3) {
            closeFds(); // the device goes away, as an unplugged board does
            return 0;
        }
        if (fault_ == SimFault::Stall && commands >= 3 && slave_ >= 0)
            ::tcflow(slave_, TCOOFF); // the line stops: the client's writes no longer drain
        while (!outbox.empty() && outbox.front().first <= now) {
            unsent += outbox.front().second;
            outbox.pop_front();
        }
        // What the line does not take now goes out at the next turn, in order.
        if (!unsent.empty()) {
            const ssize_t n = ::write(master_, unsent.data(), unsent.size());
            if (n > 0)
                unsent.erase(0, std::size_t(n));
            else if (n < 0 && errno != EAGAIN && errno != EINTR)
                return 1;
        }
    }
    return 0;
}

} // namespace sorter
