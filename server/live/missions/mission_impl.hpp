#pragma once
// The inside of a Mission (mission.hpp), for mission.cpp: its life (recording, ticking, sending,
// members) around the pure command rules of mission_rules.hpp, whose outcomes it applies. Private
// to mission.cpp; Asio stays in server .cpp files and this header.
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <cmath>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "db/keyframe.hpp"
#include "db/recorder.hpp"
#include "live/build_id.hpp"
#include "live/missions/drift_free_schedule.hpp"
#include "live/missions/mission.hpp"
#include "live/missions/mission_rules.hpp"
#include "live/wall_clock.hpp"
#include "proto/frame.hpp"
#include "sim/headless_run.hpp"
#include "sim/simulation.hpp"
#include "sim/worker_pool.hpp"

namespace server {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

// What the operator sees of one tick: the frame and the telemetry of the robots someone focuses,
// which a delayed downlink brings back together.
struct Picture {
    LiveFrame frame;
    std::map<std::int64_t, SharedBytes> telemetry;
};

struct Mission::Impl : std::enable_shared_from_this<Impl> {
    Impl(asio::io_context& io, MissionConfig c, ServerMetrics& m)
        : strand(asio::make_strand(io)),
          timer(strand),
          config(std::move(c)),
          metrics(m),
          schedule_times(std::chrono::duration_cast<Clock::duration>(
              std::chrono::duration<double>(config.scenario.dt))),
          tick_seconds(tick_duration_buckets()) {
        // 1/dt to a millionth: dt = 0.0333333333333333 is meant as 30 Hz.
        info = {config.id, config.name, config.scenario.name,
                std::round(1e6 / config.scenario.dt) / 1e6};
        if (config.sim_threads > 1)
            pool = std::make_unique<sim::WorkerPool>(config.sim_threads);
        make_simulation();
        begin_session();
        publish_frame();
        update_status();
    }

    // --- recording ---------------------------------------------------------------------------

    void begin_session() {
        if (!config.recorder)
            return;
        session = config.recorder->begin_session({config.name, config.scenario.source_json,
                                                  config.scenario.seed, std::string(build_id()),
                                                  info.tick_hz, config.scenario.swarm.count});
        session_open = true;
        keyframe_due = true;
        record_tick();
    }

    void end_session(const std::string& reason) {
        if (!config.recorder || !session_open)
            return;
        config.recorder->end_session(session, reason);
        session_open = false;
    }

    // The hash of every tick; a keyframe when one is due and the recorder is not behind (else it
    // stays due and is offered again next tick).
    void record_tick() {
        if (!config.recorder)
            return;
        const auto tick = simulation->tick();
        config.recorder->hash(session, tick, simulation->state_hash());
        if (tick % static_cast<std::uint64_t>(config.keyframe_every_ticks) == 0)
            keyframe_due = true;
        if (keyframe_due)
            keyframe_due =
                !config.recorder->keyframe(session, tick, db::encode_keyframe(simulation->state()));
    }

    // What changes nothing in the simulation; the state-changing inputs have typed calls.
    void record_event(const std::string& kind, const json& fields) {
        if (config.recorder)
            config.recorder->event(session, simulation->tick(), kind, fields.dump());
    }

    // --- ticking -----------------------------------------------------------------------------

    void make_simulation() {
        sim::SimulationOptions options;
        if (pool)
            options.parallel_for = pool->parallel_for();
        simulation = std::make_unique<sim::Simulation>(config.scenario, options);
        downlink.clear();
        steering.pending = {};
        group_tick.reset();
    }

    void schedule() {
        timer.expires_at(schedule_times.next());
        timer.async_wait([self = shared_from_this(), generation = generation](auto ec) {
            if (ec || self->stopped || generation != self->generation)
                return;
            self->tick();
        });
    }

    void restart_schedule() {
        ++generation;  // a wait already due from before pause/resume must not tick twice
        schedule_times.restart(Clock::now());
        schedule();
    }

    void tick() {
        const auto began = Clock::now();
        if (schedule_times.late(began))
            ticks_late.fetch_add(1, std::memory_order_relaxed);
        schedule_times.catch_up(began);
        simulation->step(steering.pending.addressed());
        steering.pending = {};
        record_tick();
        ticks.fetch_add(1, std::memory_order_relaxed);
        publish_frame();
        broadcast_frame();
        if (presence_dirty)
            broadcast_presence();
        update_status();
        tick_seconds.observe(std::chrono::duration<double>(Clock::now() - began).count());
        if (const auto reason = trial_end_due())
            return end_trial(*reason);
        if (probe_due())
            return freeze_for_probe();
        schedule();
    }

    // --- a study's trial -----------------------------------------------------------------------

    // "goal" once every robot is in the goal (when the trial ends there), "time_limit" at the
    // last tick.
    std::optional<std::string> trial_end_due() const {
        if (!config.trial)
            return std::nullopt;
        const auto& scenario = config.scenario;
        if (config.trial->end_at_goal && scenario.goal &&
            sim::robots_in_box(*simulation, *scenario.goal) == scenario.swarm.count)
            return "goal";
        if (simulation->tick() >= config.trial->last_tick)
            return "time_limit";
        return std::nullopt;
    }

    // Stops for good, ends the session and says why, once.
    void end_trial(const std::string& reason) {
        if (!config.trial || trial_ended)
            return;
        trial_ended = true;
        stopped = true;
        timer.cancel();
        record_event("trial_end", {{"reason", reason}});
        end_session(reason);
        if (config.recorder)
            config.recorder->flush();
        // The trial's row before the event: a participant's page that asks what comes next on
        // the event finds this trial over.
        if (config.trial->on_end)
            config.trial->on_end(reason, session);
        announce("trial_end", {{"reason", reason}, {"session", session}});
        std::lock_guard lock(status_mutex);
        status.trial_end = reason;
    }

    // --- a trial's situation-awareness probes ------------------------------------------------

    bool probe_due() const {
        if (!config.trial || next_probe >= config.trial->probes.size())
            return false;
        const double at_s = config.trial->probes[next_probe].at_s;
        return simulation->tick() >=
               static_cast<std::uint64_t>(std::llround(at_s / config.scenario.dt));
    }

    // No tick until the probe is answered. The recorded event keeps the truth the answers are
    // scored against; the announced one says only what is asked.
    void freeze_for_probe() {
        const int index = static_cast<int>(next_probe++);
        const SituationProbe& probe = config.trial->probes[static_cast<std::size_t>(index)];
        const ProbeTruth truth =
            probe_truth(simulation->robots(), config.scenario, simulation->tick());
        {
            std::lock_guard lock(status_mutex);
            frozen = FrozenProbe{index, truth};
        }
        const json ask = asked_by(probe);
        record_event("probe", {{"index", index},
                               {"ask", ask},
                               {"cut_off", truth.cut_off},
                               {"centre", {truth.centre.x(), truth.centre.y()}}});
        announce("probe", {{"index", index}, {"ask", ask}});
    }

    void resume_after_probe(int index) {
        {
            std::lock_guard lock(status_mutex);
            if (trial_ended || !frozen || frozen->index != index)
                return;
            frozen.reset();
        }
        event("probe_answered", {{"index", index}});
        restart_schedule();
    }

    // --- sending -----------------------------------------------------------------------------

    void publish_frame() {
        auto state = std::make_shared<proto::StateFrame>(
            proto::frame_from_simulation(*simulation, proto::FrameKind::live, steering.paused));
        state->sent_at = unix_now();
        auto bytes = std::make_shared<std::string>();
        proto::encode_frame(*state, *bytes);
        Picture fresh{{std::move(state), std::move(bytes),
                       foxglove_members > 0 ? make_foxglove_tick() : nullptr},
                      watched_telemetry()};
        Picture shown = downlink_picture(std::move(fresh));
        last = std::move(shown.frame);
        last_telemetry = std::move(shown.telemetry);
    }

    // The `robot` message of each robot someone focuses, once per robot, of this tick.
    std::map<std::int64_t, SharedBytes> watched_telemetry() const {
        std::map<std::int64_t, SharedBytes> telemetry;
        for (const auto& member : members) {
            if (member.focus && !telemetry.contains(*member.focus))
                telemetry.emplace(*member.focus, make_shared_bytes(focus_telemetry(*member.focus)));
        }
        return telemetry;
    }

    std::string focus_telemetry(std::int64_t robot) const {
        return proto::make_robot_telemetry(
            proto::robot_telemetry(*simulation, static_cast<std::size_t>(robot)));
    }

    // What the viewers see: the newest picture, or with a delayed downlink (control.link.downlink)
    // the newest the radio has brought back by now; the pictures on their way wait in `downlink`.
    // A paused mission shows its newest: the radio does not pause with it.
    Picture downlink_picture(Picture fresh) {
        if (!downlink_delays()) {
            downlink.clear();
            return fresh;
        }
        downlink.push_back(std::move(fresh));
        const std::uint64_t seen = simulation->radio()->seen_tick(simulation->tick());
        while (downlink.size() > 1 && downlink.front().frame.state->tick < seen)
            downlink.pop_front();
        return downlink.front();
    }

    bool downlink_delays() const { return simulation->radio() && !steering.paused; }

    // The largest group is recomputed every kGroupEveryTicks ticks: at 10,000 robots it costs
    // 4-5 ms, too much for every tick. The sample says which tick its value is of.
    static constexpr std::uint64_t kGroupEveryTicks = 10;

    std::shared_ptr<const FoxgloveTick> make_foxglove_tick() {
        auto extras = std::make_shared<FoxgloveTick>();
        proto::foxglove::pack_robot_points(*simulation, extras->points);
        const auto tick = simulation->tick();
        const bool due = !group_tick || tick - *group_tick >= kGroupEveryTicks;
        extras->sample = proto::foxglove::swarm_sample(
            *simulation, due ? std::nullopt : std::optional<double>(group_fraction));
        if (due) {
            group_tick = tick;
            group_fraction = extras->sample.largest_group_fraction;
        }
        extras->sample.largest_group_tick = *group_tick;
        extras->sample.pilot = steering.seat.pilot();
        extras->sample.paused = steering.paused;
        return extras;
    }

    // The latest frame as `to` wants it: whole, or through its view. A relayed member's frames
    // go through the relay.
    void send_frame(const MissionMember& to) {
        if (to.relayed)
            return;
        auto client = to.client.lock();
        if (client && to.view)
            client->send_view_frame(last, *to.view);
        else if (client)
            client->send_frame(last);
    }

    void broadcast_frame() {
        for (const auto& member : members) {
            send_frame(member);
            if (member.focus)
                send_telemetry(member);
        }
        if (relay && relayed_members > 0)
            relay->relay_frame(last);
    }

    // The focused robot as of the frame shown. Through a delayed downlink, a robot focused since
    // that picture was taken is told of when a picture with it arrives.
    void send_telemetry(const MissionMember& to) {
        auto client = to.client.lock();
        if (!client)
            return;
        if (const auto it = last_telemetry.find(*to.focus); it != last_telemetry.end())
            client->send_control(it->second);
        else if (!downlink_delays())
            client->send_control(make_shared_bytes(focus_telemetry(*to.focus)));
    }

    void broadcast_control(const std::string& text) {
        const SharedBytes message = make_shared_bytes(text);
        for (const auto& member : members) {
            auto client = member.client.lock();
            if (client && !member.relayed)
                client->send_control(message);
        }
        if (relay && relayed_members > 0)
            relay->relay_broadcast(message);
    }

    void broadcast_presence() {
        presence_dirty = false;
        std::vector<proto::ClientInfo> clients;
        clients.reserve(members.size());
        for (const auto& m : members)
            clients.push_back({m.id, m.name, m.role});
        broadcast_control(proto::make_presence(clients, steering.seat.pilot()));
    }

    // Presence goes out with the next tick, so that a crowd joining at once costs one message a
    // tick rather than one per join; a paused mission, or a trial frozen for a probe, has no
    // ticks and sends it at once (frozen is written on this strand alone: no lock to read it).
    void presence_changed() {
        presence_dirty = true;
        if (steering.paused || frozen)
            broadcast_presence();
    }

    void announce(const std::string& kind, const json& fields) {
        broadcast_control(proto::make_event(kind, simulation->tick(), fields));
    }

    void event(const std::string& kind, const json& fields) {
        record_event(kind, fields);
        announce(kind, fields);
    }

    MissionMember* find(std::int64_t id) {
        for (auto& m : members) {
            if (m.id == id)
                return &m;
        }
        return nullptr;
    }

    void reply(const MissionMember& to, const std::string& text) {
        if (auto client = to.client.lock())
            client->send_control(make_shared_bytes(text));
    }

    void update_status() {
        std::lock_guard lock(status_mutex);
        status.info = info;
        status.seed = config.scenario.seed;
        status.session = session;
        status.tick = simulation->tick();
        status.time = simulation->time();
        status.paused = steering.paused;
        status.robots = simulation->robots().size();
        status.clients = members.size();
        status.pilot = steering.seat.pilot();
    }

    // --- members -----------------------------------------------------------------------------

    void join(MissionMember member) {
        members.push_back(member);
        if (member.foxglove && foxglove_members++ == 0)
            last.foxglove = make_foxglove_tick();
        relayed_members += member.relayed ? 1 : 0;
        record_event("join", {{"client", member.id},
                              {"name", member.name},
                              {"role", proto::role_name(member.role)}});
        reply(member, proto::make_welcome(member.id, member.role, info, steering.seat.pilot()));
        // The link panel's last change, which the scenario the console reads does not show.
        if (const sim::RadioLink* radio = simulation->radio()) {
            reply(member,
                  proto::make_event("link_conditions", simulation->tick(),
                                    json::parse(sim::link_conditions_json(radio->conditions()))));
        }
        send_frame(member);
        if (member.relayed && relay)
            relay->relay_frame(last);  // the newest frame again, for a paused mission too
        presence_changed();
        update_status();
    }

    void leave(std::int64_t id) {
        std::erase_if(members, [&](const MissionMember& m) {
            if (m.id != id)
                return false;
            foxglove_members -= m.foxglove ? 1 : 0;
            relayed_members -= m.relayed ? 1 : 0;
            return true;
        });
        record_event("leave", {{"client", id}});
        if (steering.seat.leave(id)) {
            event("release_control", {{"previous", id}, {"reason", "disconnected"}});
            // A participant whose page went (a reload, a crash) flies the trial again from its
            // start, never on from its middle.
            if (config.trial)
                end_trial("interrupted");
        }
        presence_changed();
        update_status();
    }

    // --- what members ask --------------------------------------------------------------------

    MissionFacts facts() const {
        const sim::RadioLink* radio = simulation->radio();
        return {simulation->tick(),
                simulation->robots().size(),
                radio ? std::optional(radio->conditions()) : std::nullopt,
                config.scenario.world.bounds,
                config.trial.has_value(),
                sim::group_names(config.scenario.swarm)};
    }

    // The outcome of a member's message, in the order mission_rules.hpp gives (mission.cpp).
    void apply(MissionMember& from, const RuleOutcome& outcome);
    void record(const RecordedRow& row);
    void change_run(RunChange run);

    // Outside the tick (paused, or a reset): a frame now, so that viewers see the change.
    void show_now() {
        publish_frame();
        broadcast_frame();
        if (presence_dirty)
            broadcast_presence();
        update_status();
    }

    asio::strand<asio::io_context::executor_type> strand;
    asio::steady_timer timer;
    MissionConfig config;
    ServerMetrics& metrics;
    proto::MissionInfo info;

    std::unique_ptr<sim::WorkerPool> pool;
    std::unique_ptr<sim::Simulation> simulation;
    std::vector<MissionMember> members;
    SteeringState steering;  // the pilot seat, the next tick's command, paused or not
    LiveFrame last;          // the latest frame, with its bytes and Foxglove extras
    std::map<std::int64_t, SharedBytes> last_telemetry;  // `last`'s tick: the focused robots
    std::deque<Picture> downlink;  // pictures still on their way to the viewers, oldest first
    int foxglove_members = 0;      // members that want LiveFrame::foxglove
    int relayed_members = 0;       // members served through `relay`
    std::shared_ptr<MissionRelay> relay;
    std::optional<std::uint64_t> group_tick;  // when group_fraction was computed
    double group_fraction = 0;
    bool presence_dirty = false;
    std::int64_t session = 0;
    bool session_open = false;
    bool keyframe_due = false;
    bool stopped = false;
    bool trial_ended = false;
    std::size_t next_probe = 0;         // of config.trial->probes
    std::optional<FrozenProbe> frozen;  // under status_mutex
    DriftFreeSchedule schedule_times;   // the tick timer's expiries
    std::uint64_t generation = 0;

    Histogram tick_seconds;
    std::atomic<std::uint64_t> ticks{0}, ticks_late{0};
    mutable std::mutex status_mutex;
    MissionStatus status;
};

}  // namespace server
