#pragma once
// One tick of a live mission as its members get it (ARCHITECTURE.md section 6): the frame, its
// encoded bytes shared by every client, and the Foxglove extras while a Foxglove client watches.
#include <memory>
#include <mutex>
#include <string>

#include "live/shared_bytes.hpp"
#include "proto/foxglove_topics.hpp"
#include "proto/view_frame.hpp"

namespace proto {
struct StateFrame;
}

namespace server {

// What Foxglove clients get besides the frame (PROTOCOL.md "Foxglove"): the robots at full
// precision and the swarm's figures of the tick. Made only while a Foxglove client is a member.
struct FoxgloveTick {
    std::string points;  // proto::foxglove::pack_robot_points
    proto::foxglove::SwarmSample sample;

    // The /swarm/robots message of `points`, made by the first client that asks and shared by
    // the others. Thread-safe.
    const std::string& robots_json() const;

private:
    mutable std::once_flag robots_once_;
    mutable std::string robots_json_;
};

// One tick's output, shared by every member: the frame, its bytes, and the Foxglove extras.
struct LiveFrame {
    std::shared_ptr<const proto::StateFrame> state;
    SharedBytes bytes;
    std::shared_ptr<const FoxgloveTick> foxglove;  // nullptr while no Foxglove client is a member
};

// The bytes a client with `view` gets of `frame`: the view's frame, or the shared whole frame when
// the view leaves nothing out (proto::encode_view_of). The one place for that choice.
SharedBytes view_bytes(const LiveFrame& frame, const proto::ViewRequest& view);

}  // namespace server
