#include "review/mcap_export.hpp"

#include <nlohmann/json.hpp>

#include "proto/foxglove_topics.hpp"
#include "review/mcap_writer.hpp"

namespace server {

namespace fg = proto::foxglove;
using json = nlohmann::json;

namespace {

// The pilot seat as the recorded take/release events leave it.
void follow_pilot(const db::RecordedEvent& e, std::optional<std::int64_t>& pilot) {
    const json fields = json::parse(e.payload, nullptr, false);
    if (e.kind == "take_control" && fields.is_object() && fields.contains("pilot"))
        pilot = fields["pilot"].get<std::int64_t>();
    else if (e.kind == "release_control")
        pilot.reset();
}

class SessionMcap {
public:
    SessionMcap(const std::filesystem::path& out, const db::SessionLog& log,
                const McapExport& options)
        : writer_(out, {options.exporter, "", 1 << 20, 3}) {
        for (const auto& c : fg::file_channels()) {
            const auto schema = writer_.add_schema(c.schema_name, c.schema_encoding, c.schema);
            channel_[c.id] = writer_.add_channel(c.topic, c.encoding, schema);
        }
        const auto& s = log.session;
        writer_.write_metadata("swarmpilot", {{"session", std::to_string(s.id)},
                                              {"mission", s.mission_name},
                                              {"scenario", s.scenario_json},
                                              {"seed", std::to_string(s.seed)},
                                              {"robots", std::to_string(s.robots)},
                                              {"tick_hz", json(s.tick_hz).dump()},
                                              {"recorded_by", s.build_id},
                                              {"exported_by", options.exporter},
                                              {"started_at", s.started_at},
                                              {"end_reason", s.end_reason.value_or("")}});
    }

    void world(const sim::Scenario& scenario) {
        writer_.write_message(channel_[fg::world], 0, fg::world_message(scenario, 0));
    }

    // What the log holds for `tick`: events, then the commands that act on it.
    void inputs(const db::SessionLog& log, std::uint64_t tick, double dt) {
        const auto ns = fg::time_ns(tick, dt);
        while (next_event_ < log.events.size() && log.events[next_event_].tick <= tick) {
            const auto& e = log.events[next_event_++];
            follow_pilot(e, pilot_);
            writer_.write_message(channel_[fg::events], fg::time_ns(e.tick, dt),
                                  fg::event_message(e.tick, e.kind, e.payload));
        }
        while (next_command_ < log.commands.size() && log.commands[next_command_].tick <= tick) {
            const auto& c = log.commands[next_command_++];
            writer_.write_message(channel_[fg::commands], ns,
                                  fg::command_message(c.tick, c.seq, c.client, c.command));
        }
    }

    void state(const sim::Simulation& simulation) {
        auto sample = fg::swarm_sample(simulation);
        sample.pilot = pilot_;
        fg::pack_robot_points(simulation, points_);
        writer_.write_message(channel_[fg::robots], sample.time_ns,
                              fg::robots_message(points_, sample.time_ns));
        writer_.write_message(channel_[fg::metrics], sample.time_ns, fg::metrics_message(sample));
    }

    void close() { writer_.close(); }

private:
    McapWriter writer_;
    std::uint16_t channel_[fg::commands + 1] = {};
    std::size_t next_event_ = 0, next_command_ = 0;
    std::optional<std::int64_t> pilot_;
    std::string points_;
};

}  // namespace

bool export_session_mcap(db::SessionStore& store, std::int64_t id, const McapExport& options,
                         const std::filesystem::path& out, const Progress& progress) {
    auto cursor = open_cursor(store, id);
    if (!cursor)
        return false;
    const auto& log = cursor->log();
    const double dt = cursor->simulation().scenario().dt;
    const auto every = static_cast<std::uint64_t>(std::max(1, options.every));
    SessionMcap file(out, log, options);
    file.world(cursor->simulation().scenario());
    file.inputs(log, 0, dt);
    file.state(cursor->simulation());
    while (cursor->step()) {
        const auto tick = cursor->tick();
        file.inputs(log, tick, dt);
        if (tick % every == 0 || tick == cursor->last_tick())
            file.state(cursor->simulation());
        if (progress && tick % 1000 == 0)
            progress(tick, cursor->last_tick());
    }
    file.close();
    return true;
}

}  // namespace server
