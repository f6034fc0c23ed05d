// The command rules of a mission: what each message of a member does, who may send it, what it
// records and what everyone is told (PROTOCOL.md, "Client to server").
#include "live/missions/mission_impl.hpp"

namespace server {

void Mission::Impl::on(MissionMember& m, const proto::Command& c) {
    if (!require_pilot(m, "command", c.seq))
        return;
    const sim::ManualCommand merged = sim::merge_commands(pending, c.command);
    if (const auto problem = sim::validate_command(merged); !problem.empty()) {
        refuse(m, proto::ErrorCode::bad_value,
               "command: together with the commands already taken for tick " +
                   std::to_string(simulation->tick() + 1) + ", " + problem,
               c.seq);
        return;
    }
    pending = merged;
    if (config.recorder) {
        config.recorder->command(session, simulation->tick() + 1, c.seq,
                                 std::to_string(m.id) + " " + m.name, c.command);
    }
    metrics.commands_accepted.fetch_add(1, std::memory_order_relaxed);
    reply(m, proto::make_ack(c.seq, simulation->tick() + 1));
}

// A Foxglove operator has no take_control: its first command takes a free seat.
void Mission::Impl::teleop(MissionMember& m, const proto::Command& c) {
    if (!seat.pilot() && m.role == proto::Role::operator_)
        on(m, proto::TakeControl{});
    if (seat.pilot() && !seat.may_steer(m.id)) {
        refuse(m, proto::ErrorCode::forbidden,
               "command: client " + std::to_string(*seat.pilot()) +
                   " holds the pilot seat; the command was not applied",
               c.seq);
        return;
    }
    on(m, c);
}

void Mission::Impl::on(MissionMember& m, const proto::TakeControl&) {
    const auto result = seat.take(m.id, m.role);
    if (result.outcome == PilotSeat::Take::needs_operator) {
        refuse(m, proto::ErrorCode::forbidden,
               "take_control: needs the operator role (hello with the operator token)");
        return;
    }
    if (result.outcome == PilotSeat::Take::already_pilot)
        return;
    pending = {};  // the previous pilot's last commands do not act for the new one
    event("take_control",
          {{"pilot", m.id}, {"name", m.name}, {"previous", optional_id(result.previous)}});
    broadcast_presence();
    update_status();
}

void Mission::Impl::on(MissionMember& m, const proto::ReleaseControl&) {
    if (!require_pilot(m, "release_control"))
        return;
    seat.release(m.id);
    event("release_control", {{"previous", m.id}, {"reason", "released"}});
    broadcast_presence();
    update_status();
}

void Mission::Impl::on(MissionMember& m, const proto::SetLinks& links) {
    if (!require_pilot(m, "set_links"))
        return;
    const auto count = static_cast<std::int64_t>(simulation->robots().size());
    for (std::size_t k = 0; k < links.robots.size(); ++k) {
        const auto robot = links.robots[k];
        if (robot >= count) {
            refuse(m, proto::ErrorCode::bad_value,
                   "set_links.robots[" + std::to_string(k) + "]: no robot " +
                       std::to_string(robot) + " (the mission has " + std::to_string(count) + ")");
            return;
        }
    }
    for (const auto robot : links.robots)
        simulation->set_link(static_cast<int>(robot), links.up);
    if (config.recorder)
        config.recorder->link_change(session, simulation->tick(), {links.robots, links.up, m.id});
    announce("links", {{"robots", links.robots}, {"up", links.up}, {"by", m.id}});
    if (paused)
        show_now();
}

// The link panel: the conditions take effect from the next tick, are recorded as the event
// "link_conditions" (db/recorded_inputs.hpp) with the complete conditions, and announced.
void Mission::Impl::on(MissionMember& m, const proto::SetLinkConditions& change) {
    if (!require_pilot(m, "set_link_conditions"))
        return;
    const sim::RadioLink* radio = simulation->radio();
    if (!radio) {
        refuse(m, proto::ErrorCode::bad_value,
               "set_link_conditions: this mission's scenario has no link model (control.link)");
        return;
    }
    sim::LinkConditions conditions = radio->conditions();
    conditions.loss = change.loss.value_or(conditions.loss);
    conditions.uplink = change.uplink.value_or(conditions.uplink);
    conditions.downlink = change.downlink.value_or(conditions.downlink);
    simulation->set_link_conditions(conditions);
    json fields = json::parse(sim::link_conditions_json(conditions));
    fields["by"] = m.id;
    event("link_conditions", fields);
    if (paused)
        show_now();
}

// Click-to-go's intent: recorded and announced, so that a review and the observers see where
// the pilot meant to go; it changes nothing in the simulation (the console steers by
// ordinary commands).
void Mission::Impl::on(MissionMember& m, const proto::GoTo& g) {
    if (!require_pilot(m, "go_to"))
        return;
    const sim::Box& b = config.scenario.world.bounds;
    if (g.target && !b.contains({(*g.target)[0], (*g.target)[1]})) {
        refuse(m, proto::ErrorCode::bad_value, "go_to.target: must lie inside the world");
        return;
    }
    json fields = {{"by", m.id},
                   {"target", g.target ? json{(*g.target)[0], (*g.target)[1]} : json(nullptr)}};
    if (g.reason)
        fields["reason"] = *g.reason;
    event("go_to", fields);
}

void Mission::Impl::on(MissionMember& m, const proto::MissionAction& a) {
    if (!require_pilot(m, "mission"))
        return;
    switch (a.action) {
        case proto::MissionVerb::pause:
            if (paused)
                return;
            paused = true;
            ++generation;
            timer.cancel();
            record_action(db::MissionAction::pause, m.id);
            announce("pause", {{"by", m.id}});
            show_now();
            return;
        case proto::MissionVerb::resume:
            if (!paused)
                return;
            paused = false;
            record_action(db::MissionAction::resume, m.id);
            announce("resume", {{"by", m.id}});
            restart_schedule();
            update_status();
            return;
        case proto::MissionVerb::reset: {
            // A reset ends the recorded session; the fresh run is a session of its own. The
            // event carries the tick it happened at, the ended session's last one.
            const auto at = simulation->tick();
            record_action(db::MissionAction::reset, m.id);
            end_session("reset");
            make_simulation();
            begin_session();
            broadcast_control(proto::make_event("reset", at, {{"by", m.id}}));
            show_now();
            return;
        }
    }
}

// Anyone may watch one robot closely; it changes nothing in the mission.
void Mission::Impl::on(MissionMember& m, const proto::Focus& f) {
    const auto count = static_cast<std::int64_t>(simulation->robots().size());
    if (f.robot && *f.robot >= count) {
        refuse(m, proto::ErrorCode::bad_value,
               "focus.robot: no robot " + std::to_string(*f.robot) + " (the mission has " +
                   std::to_string(count) + ")");
        return;
    }
    m.focus = f.robot;
    if (m.focus)
        send_telemetry(m);
}

// Anyone may narrow what they receive to a view; it changes nothing in the mission. The
// next frame is the view's at once, also while paused.
void Mission::Impl::on(MissionMember& m, const proto::View& v) {
    m.view = v.view;
    send_frame(m);
}

}  // namespace server
