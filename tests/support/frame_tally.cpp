#include "frame_tally.hpp"

#include <cstring>
#include <string>

namespace testing_support {
namespace {

// The tick is the header's second 8-byte field (PROTOCOL.md "State frames").
std::uint64_t tick_of(const std::string& frame) {
    std::uint64_t tick = 0;
    std::memcpy(&tick, frame.data() + 8, sizeof tick);
    return tick;
}

}  // namespace

FrameTally tally_frames(WsClient& client, std::chrono::steady_clock::duration window) {
    FrameTally tally;
    const auto first = tick_of(client.read_frame());
    const auto until = std::chrono::steady_clock::now() + window;
    std::uint64_t last = first;
    tally.received = 1;
    while (std::chrono::steady_clock::now() < until) {
        const auto tick = tick_of(client.read_frame());
        for (auto gap = last + 1; gap < tick; ++gap)
            tally.missed.push_back(gap);
        last = tick;
        ++tally.received;
    }
    tally.span = last - first + 1;
    return tally;
}

}  // namespace testing_support
