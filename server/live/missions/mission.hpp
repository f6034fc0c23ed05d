#pragma once
// A mission: one scenario simulated in real time. Each mission ticks on its own strand from a
// drift-free timer (every expiry is the previous one plus the period, so late ticks do not push
// the schedule), encodes one state frame per tick into a shared immutable buffer and hands it to
// every member. It owns the pilot seat: who may steer, hand-over, and what the pilot's commands,
// link changes and pause/resume/reset do. Asio stays in mission.cpp.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "live/api/metrics.hpp"
#include "live/missions/live_frame.hpp"
#include "proto/messages.hpp"
#include "sim/scenario.hpp"
#include "study/situation_probe.hpp"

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

// The mission's handle on a connection, implemented by the WebSocket sessions (native and
// Foxglove). The calls are thread-safe and return at once: the session queues and writes on
// its own strand, and whatever it derives from a frame it derives there, so that many clients
// cost the tick nothing.
class MissionClient {
public:
    virtual ~MissionClient() = default;
    virtual void send_control(SharedBytes message) = 0;   // never dropped
    virtual void send_frame(const LiveFrame& frame) = 0;  // may be replaced by a newer one
    // A frame seen through `view` (PROTOCOL.md "Views"); `frame.bytes` goes instead when the
    // view frame would not be smaller. May be replaced by a newer one.
    virtual void send_view_frame(const LiveFrame& frame, const proto::ViewRequest& view) = 0;
};

// What a cluster node (cluster_node.hpp) puts on NATS for its edges: every frame and every
// message meant for all members, once, whatever number of remote clients there are. Called on the
// mission's strand while the mission has relayed members.
class MissionRelay {
public:
    virtual ~MissionRelay() = default;
    virtual void relay_frame(const LiveFrame& frame) = 0;
    virtual void relay_broadcast(const SharedBytes& message) = 0;
};

struct MissionMember {
    std::int64_t id = 0;
    std::string name;
    proto::Role role = proto::Role::observer;
    std::weak_ptr<MissionClient> client;
    std::optional<std::int64_t> focus;       // the robot whose telemetry follows each frame
    std::optional<proto::ViewRequest> view;  // what of each frame it receives; none: all
    bool foxglove = false;                   // wants LiveFrame::foxglove
    // A client of an edge: frames and broadcasts reach it through the mission's relay, so the
    // mission sends it only what is its alone (welcome, acks, errors, telemetry).
    bool relayed = false;
};

// A trial of an operator study (studies/README.md): its pilot is the participant who holds
// `pilot_key` (an operator of this mission alone), it ends by itself at its end rule (or when its
// pilot leaves), and a participant may not pause, reset or change its links.
struct TrialConfig {
    std::string pilot_key;        // 32 hex digits, fresh for each trial
    bool end_at_goal = true;      // every robot in the scenario's goal (when it has one)
    std::uint64_t last_tick = 0;  // the time limit, in ticks (> 0)
    // Situation-awareness probes, in time order: at each, the trial freezes (no tick) until
    // resume_after_probe(); the event `probe` says which and what it asks.
    std::vector<SituationProbe> probes;
    // Called once, on the mission's strand, when it ends ("goal", "time_limit", "aborted", or
    // "interrupted" when its pilot left), after the recorded session's last rows are committed
    // and before the event `trial_end` goes out: it should store the end at once (a short write).
    std::function<void(const std::string& reason, std::int64_t session)> on_end;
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
    std::optional<TrialConfig> trial;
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
    std::optional<std::string> trial_end;  // a study trial that has ended: why
};

// A trial frozen for its situation-awareness probe `index` (from 0), with the state it froze at.
struct FrozenProbe {
    int index = 0;
    ProbeTruth truth;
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
    // A command published by a Foxglove operator (PROTOCOL.md "Foxglove", teleop): it takes
    // the pilot seat when the seat is free, and is refused while another client holds it.
    void receive_teleop(std::int64_t client_id, proto::Command command);
    // The relay for relayed members (nullptr: none). Thread-safe.
    void set_relay(std::shared_ptr<MissionRelay> relay);

    // A study trial (MissionConfig::trial): whether `key` is its pilot key (constant time), and
    // an end before its end rule (the experimenter's "aborted", a reload's "interrupted") unless
    // it has ended already.
    bool is_trial() const;
    bool accepts_pilot_key(std::string_view key) const;
    void abort_trial(const std::string& reason);
    // The probe the trial is frozen for, if any (thread-safe); and the trial going on once probe
    // `index` is answered (nothing when it is not the one frozen).
    std::optional<FrozenProbe> frozen_probe() const;
    void resume_after_probe(int index);

private:
    struct Impl;
    std::shared_ptr<Impl> impl_;
};

}  // namespace server
