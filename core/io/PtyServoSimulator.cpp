// The pty side: posix_openpt, a poll loop with a 2 ms tick that advances the board in real time.
#include "PtyServoSimulator.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>

namespace sorter {

bool simFaultFromString(const std::string& text, SimFault& fault) {
    const std::pair<const char*, SimFault> names[] = {{"none", SimFault::None},
                                                      {"drop", SimFault::Drop},
                                                      {"delay", SimFault::Delay},
                                                      {"garbage", SimFault::Garbage},
                                                      {"hangup", SimFault::Hangup}};
    for (const auto& [name, f] : names)
        if (text == name) {
            fault = f;
            return true;
        }
    return false;
}

PtyServoSimulator::PtyServoSimulator(std::uint64_t seed, SimFault fault)
    : seed_(seed), fault_(fault) {
    // The paper's servos: a static error of up to +-3 deg each, fixed for the seed.
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> err(-3.0, 3.0);
    for (double& e : error_deg_)
        e = err(rng);
}

PtyServoSimulator::~PtyServoSimulator() {
    if (master_ >= 0)
        ::close(master_);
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
    // Raw on our side too: no echo, no line editing, bytes as they are.
    termios t{};
    if (::tcgetattr(master_, &t) == 0) {
        ::cfmakeraw(&t);
        ::tcsetattr(master_, TCSANOW, &t);
    }
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    return true;
}

int PtyServoSimulator::serve() {
    using clock = std::chrono::steady_clock;
    auto last = clock::now();
    std::mt19937_64 rng(seed_ ^ 0xA5A5A5A5ull);
    std::uniform_int_distribution<int> byte(0, 255);
    std::deque<std::pair<clock::time_point, std::string>> outbox; // delayed replies
    int commands = 0;
    char buf[512];
    while (!stop_) {
        pollfd p{master_, POLLIN, 0};
        ::poll(&p, 1, 2);
        const auto now = clock::now();
        board_.advance(std::chrono::duration<double>(now - last).count());
        last = now;
        if (p.revents & POLLIN) {
            const ssize_t n = ::read(master_, buf, sizeof buf);
            if (n > 0) {
                const std::string in(buf, std::size_t(n));
                for (char c : in)
                    commands += c == '\r';
                std::string out = board_.receive(in);
                if (!out.empty()) {
                    switch (fault_) {
                    case SimFault::None:
                    case SimFault::Hangup:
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
                    if (!out.empty() && ::write(master_, out.data(), out.size()) < 0 &&
                        errno != EAGAIN)
                        return 1;
                }
                if (fault_ == SimFault::Hangup && commands >= 3)
                    return 0; // the device goes away, as an unplugged board does
            }
        }
        while (!outbox.empty() && outbox.front().first <= now) {
            const std::string& s = outbox.front().second;
            if (::write(master_, s.data(), s.size()) < 0 && errno != EAGAIN)
                return 1;
            outbox.pop_front();
        }
    }
    return 0;
}

} // namespace sorter
