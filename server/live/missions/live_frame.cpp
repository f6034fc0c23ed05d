#include "live/missions/live_frame.hpp"

#include "proto/frame.hpp"

namespace server {

const std::string& FoxgloveTick::robots_json() const {
    std::call_once(robots_once_, [this] {
        robots_json_ = proto::foxglove::robots_message(points, sample.time_ns);
    });
    return robots_json_;
}

SharedBytes view_bytes(const LiveFrame& frame, const proto::ViewRequest& view) {
    auto bytes = proto::encode_view_of(*frame.state, view);
    return bytes ? make_shared_bytes(std::move(*bytes)) : frame.bytes;
}

}  // namespace server
