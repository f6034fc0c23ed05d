#pragma once
// A mission: one scenario simulated in real time. Each mission ticks on its own strand from a
// drift-free timer (every expiry is the previous one plus the period, so late ticks do not push
// the schedule), encodes one state frame per tick into a shared immutable buffer and hands it to
// every member. It owns the pilot seat: who may steer, hand-over, and what the pilot's commands,
// link changes and pause/resume/reset do. Asio stays in mission.cpp.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "live/metrics.hpp"
#include "live/outbound_queue.hpp"
#include "proto/messages.hpp"
#include "sim/scenario.hpp"

namespace db {
class Recorder;
}

namespace proto {
struct StateFrame;
}

namespace boost::asio {
class io_context;
}

namespace server {

// The mission's handle on a connection, implemented by the WebSocket session. Both calls are
// thread-safe and return at once: the session queues and writes on its own strand.
class MissionClient {
public:
    virtual ~MissionClient() = default;
    virtual void send_control(SharedBytes message) = 0;  // never dropped
    virtual void send_frame(SharedBytes frame) = 0;      // may be replaced by a newer one
    // A frame seen through `view` (PROTOCOL.md "Views"), encoded by the client on its own
    // thread so that many views cost the tick nothing; `whole` (the frame's bytes) goes instead
    // when the view frame would not be smaller. May be replaced by a newer one.
    virtual void send_view_frame(std::shared_ptr<const proto::StateFrame> frame, SharedBytes whole,
                                 const proto::ViewRequest& view) = 0;
};

struct MissionMember {
    std::int64_t id = 0;
    std::string name;
    proto::Role role = proto::Role::observer;
    std::weak_ptr<MissionClient> client;
    std::optional<std::int64_t> focus;       // the robot whose telemetry follows each frame
    std::optional<proto::ViewRequest> view;  // what of each frame it receives; none: all
};

struct MissionConfig {
    std::int64_t id = 0;
    std::string name;
    sim::Scenario scenario;
    int sim_threads = 1;  // threads for the simulation's phases, 1 .. 64
    // Records the mission's sessions (nullptr: not recorded). Each start and each reset begins a
    // session; commands, events and a state hash every tick go in, and a keyframe every
    // `keyframe_every_ticks` ticks.
    db::Recorder* recorder = nullptr;
    int keyframe_every_ticks = 150;
};

// A snapshot for the HTTP API.
struct MissionStatus {
    proto::MissionInfo info;
    std::uint64_t seed = 0;
    std::uint64_t tick = 0;
    double time = 0;  // s of simulated time
    bool paused = false;
    std::int64_t session = 0;  // the recorded session now being written, 0 when not recorded
    std::size_t robots = 0;
    std::size_t clients = 0;
    std::optional<std::int64_t> pilot;
};

class Mission {
public:
    // Throws sim::ScenarioError when the scenario cannot be placed (see sim::Simulation).
    Mission(boost::asio::io_context& io, MissionConfig config, ServerMetrics& metrics);
    ~Mission();
    Mission(const Mission&) = delete;
    Mission& operator=(const Mission&) = delete;

    void start();  // begins ticking at 1/dt Hz
    void stop();   // stops ticking for good; members are closed by their sessions
    // Ends the recorded session with reason "shutdown". Call once the io threads have stopped.
    void end_recording();

    const proto::MissionInfo& info() const;
    const sim::Scenario& scenario() const;
    MissionStatus status() const;    // thread-safe
    MissionMetrics metrics() const;  // thread-safe

    // Thread-safe; each runs on the mission's strand. join() sends the member its welcome, the
    // latest frame and everyone a new presence.
    void join(MissionMember member);
    void leave(std::int64_t client_id);
    // A message of a member that has joined: command, take_control, release_control, set_links,
    // mission or focus. The reply (ack, robot or error) goes to that member.
    void receive(std::int64_t client_id, proto::ClientMessage message);

private:
    struct Impl;
    std::shared_ptr<Impl> impl_;
};

}  // namespace server
