#pragma once
// A WebSocket of the native protocol (PROTOCOL.md): JSON text from the client, frames to it. What
// a node's socket (node_socket.cpp) and an edge's (edge_socket.cpp) send alike; each says what a
// message means. Private to those two files (it brings Beast in).
#include <memory>

#include "live/hub.hpp"
#include "live/missions/live_frame.hpp"
#include "live/missions/mission.hpp"
#include "live/transport/websocket_session.hpp"

namespace server {

class NativeSocket : public WebSocketSession, public MissionClient {
public:
    NativeSocket(Transport&& transport, std::shared_ptr<Hub> hub)
        : WebSocketSession(std::move(transport), std::move(hub), WireProtocol::native) {}

    // MissionClient: any thread.
    void send_control(SharedBytes message) override {
        post_to_strand([self = self(), m = std::move(message)] { self->queue_control(m); });
    }
    void send_frame(const LiveFrame& frame) override {
        post_to_strand([self = self(), f = frame.bytes] { self->queue_frame(f); });
    }
    void send_view_frame(const LiveFrame& frame, const proto::ViewRequest& view) override {
        post_to_strand(
            [self = self(), frame, view] { self->queue_frame(view_bytes(frame, view)); });
    }

protected:
    std::shared_ptr<NativeSocket> self() {
        return std::static_pointer_cast<NativeSocket>(shared_from_this());
    }
    // This socket as the mission sees it.
    std::weak_ptr<MissionClient> as_client() { return self(); }
    bool accepts_binary() const override { return false; }
    bool needs_greeting() const override { return true; }  // the hello

    void count_role(proto::Role role) {
        count_as(role == proto::Role::replay      ? &hub().metrics().replay_viewers
                 : role == proto::Role::operator_ ? &wire().operators
                                                  : &wire().observers);
    }
};

}  // namespace server
