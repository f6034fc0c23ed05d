#pragma once
// What a client's messages mean in the native protocol (PROTOCOL.md): the hello (role, token,
// mission or recording), and where each later message goes (its mission, its replay, or a pong at
// once). One per client, whoever carries its bytes: a WebSocket of this server
// (node_socket.cpp), or a client of an edge reached over NATS (cluster_node.cpp), so that
// both obey exactly the same rules. Call it from one thread or strand at a time.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "live/hub.hpp"
#include "live/missions/mission.hpp"
#include "live/native/native_front.hpp"
#include "proto/error.hpp"
#include "proto/messages.hpp"

namespace server {

class ReplayViewer;

class NativeSession {
public:
    // `reply` queues a control message for the client; `greeted` runs once the hello is
    // accepted, with the role taken. A relayed client (an edge's) gets its frames and broadcasts
    // through the mission's relay.
    NativeSession(Hub& hub, std::int64_t client_id, std::weak_ptr<MissionClient> client,
                  std::function<void(SharedBytes)> reply, std::function<void(proto::Role)> greeted,
                  bool relayed, std::string address);
    ~NativeSession();  // leaves the mission, stops the replay
    NativeSession(const NativeSession&) = delete;
    NativeSession& operator=(const NativeSession&) = delete;

    void on_text(std::string_view text);
    // An error to the client, counted in the metrics.
    void refuse(proto::ErrorCode code, const std::string& message,
                std::optional<std::int64_t> ref_seq = std::nullopt);
    bool greeted() const { return mission_ || replay_; }

private:
    void on_hello(const proto::Hello& hello);
    void open_replay(std::int64_t session, const proto::Hello& hello);

    Hub& hub_;
    const std::int64_t id_;
    std::weak_ptr<MissionClient> client_;
    std::function<void(SharedBytes)> reply_;
    std::function<void(proto::Role)> greeted_;
    const bool relayed_;
    const std::string address_;  // the client's IP, or "edge NAME": the token throttle counts by it
    const NativeFront front_;    // what comes before this session's own handling
    std::shared_ptr<Mission> mission_;
    std::unique_ptr<ReplayViewer> replay_;
};

}  // namespace server
