// The SSC-32 reply parser, fed what a board (or line noise) might send, in pieces of any size.
// The first byte chooses what is asked for and how the bytes are split.
#include "servo/ssc32/Ssc32Protocol.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0)
        return 0;
    using sorter::ssc32::ReplyKind;
    const ReplyKind kinds[] = {ReplyKind::Movement, ReplyKind::Pulse, ReplyKind::Version};
    sorter::ssc32::ReplyParser parser;
    const std::size_t chunk = 1 + (data[0] >> 2) % 16;
    std::size_t k = data[0] % 3, at = 1;
    parser.expect(kinds[k]);
    std::string pending;
    while (at < size || !pending.empty()) {
        if (at < size) {
            const std::size_t n = std::min(chunk, size - at);
            pending.append(reinterpret_cast<const char*>(data + at), n);
            at += n;
        }
        std::size_t used = 0;
        const auto reply = parser.feed(pending, used);
        if (used > pending.size())
            __builtin_trap();
        pending.erase(0, used);
        if (parser.failed()) {
            if (parser.error().empty())
                __builtin_trap();
            break; // the driver faults here
        }
        if (reply) {
            if (reply->kind != kinds[k])
                __builtin_trap();
            if (reply->kind == ReplyKind::Pulse && reply->pulseUs != 0 &&
                (reply->pulseUs < 500 || reply->pulseUs > 2500))
                __builtin_trap(); // the parser only passes pulses a servo can have
            k = (k + 1) % 3;
            parser.expect(kinds[k]);
        } else if (used == 0 && at >= size) {
            break; // waiting for more than there is
        }
    }
    return 0;
}
