#pragma once
// What a healthy observer received over a window of time, read from the frames' headers alone:
// a hundred readers that decoded every robot would take the CPU that this 2-core machine's server
// needs.
#include <chrono>
#include <cstdint>
#include <vector>

#include "ws_client.hpp"

namespace testing_support {

struct FrameTally {
    std::uint64_t received = 0;
    std::uint64_t span = 0;             // ticks from the first frame read to the last
    std::vector<std::uint64_t> missed;  // the ticks in between that never came

    bool kept_at_least(int percent) const { return received * 100 >= span * percent; }
};

// Reads every message for `window`, beginning with the next frame, and tallies the frames.
FrameTally tally_frames(WsClient& client, std::chrono::steady_clock::duration window);

}  // namespace testing_support
