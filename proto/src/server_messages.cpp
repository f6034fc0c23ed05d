// The server's messages to its clients (welcome, ack, presence, event, replay_status, robot,
// pong) as JSON text, as PROTOCOL.md gives them.
#include <nlohmann/json.hpp>

#include "json_text.hpp"
#include "proto/messages.hpp"

namespace proto {

using nlohmann::json;

std::string make_welcome(std::int64_t client_id, Role role, const MissionInfo& mission,
                         std::optional<std::int64_t> pilot) {
    return dump({{"type", "welcome"},
                 {"protocol", kProtocolVersion},
                 {"client_id", client_id},
                 {"role", role},
                 {"mission",
                  {{"id", mission.id},
                   {"name", mission.name},
                   {"scenario", mission.scenario},
                   {"tick_hz", number(mission.tick_hz)}}},
                 {"pilot", pilot ? json(*pilot) : json(nullptr)}});
}

std::string make_ack(std::int64_t seq, std::uint64_t tick) {
    return dump({{"type", "ack"}, {"seq", seq}, {"tick", tick}});
}

std::string make_presence(const std::vector<ClientInfo>& clients,
                          std::optional<std::int64_t> pilot) {
    json list = json::array();
    std::size_t observers = 0;
    for (const auto& c : clients) {
        if (c.role == Role::observer && ++observers > kPresenceObserversNamed)
            continue;
        list.push_back({{"id", c.id}, {"name", c.name}, {"role", c.role}});
    }
    return dump({{"type", "presence"},
                 {"clients", list},
                 {"count", clients.size()},
                 {"pilot", pilot ? json(*pilot) : json(nullptr)}});
}

std::string make_event(const std::string& kind, std::uint64_t tick, const json& fields) {
    json j = fields.is_object() ? fields : json::object();
    j["type"] = "event";
    j["kind"] = kind;
    j["tick"] = tick;
    return dump(j);
}

std::string make_replay_status(const ReplayStatus& s) {
    return dump(
        {{"type", "replay_status"},
         {"session", s.session},
         {"tick", s.tick},
         {"last_tick", s.last_tick},
         {"playing", s.playing},
         {"speed", number(s.speed)},
         {"hashes_checked", s.hashes_checked},
         {"divergence_tick", s.divergence_tick ? json(*s.divergence_tick) : json(nullptr)}});
}

std::string make_robot_telemetry(const RobotTelemetry& r) {
    const auto decided = [&](double v) { return r.decided ? json(v) : json(nullptr); };
    json j = {{"type", "robot"},
              {"tick", r.tick},
              {"robot", r.robot},
              {"mu", decided(r.mu)},
              {"d_o", decided(r.obstacle_distance)},
              {"d_n", decided(r.separation)},
              {"speed", r.speed},
              {"zone_scale", r.zone_scale},
              {"zones", {{"zor", r.zor}, {"zoo", r.zoo}, {"zoa", r.zoa}}},
              {"link_up", r.link_up}};
    if (r.has_link_model) {
        j["hops"] = r.hops ? json(*r.hops) : json(nullptr);
        j["recent_loss"] = r.recent_loss ? json(*r.recent_loss) : json(nullptr);
    }
    return dump(j);
}

std::string make_pong(double t, double server_time) {
    return dump({{"type", "pong"}, {"t", number(t)}, {"server_time", server_time}});
}

}  // namespace proto
