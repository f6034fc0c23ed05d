// The command rules of a live mission, one per message (mission_rules.hpp).
#include "live/missions/mission_rules.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace server {
namespace {

using json = nlohmann::json;

json optional_id(std::optional<std::int64_t> id) {
    return id ? json(*id) : json(nullptr);
}

// One message's outcome as the rules write it.
class Rules {
public:
    Rules(SteeringState& state, const MissionFacts& facts, const Sender& sender)
        : state_(state), facts_(facts), sender_(sender) {}

    RuleOutcome take() { return std::move(out_); }

    void on(const proto::Command& c) {
        if (!require_pilot("command", c.seq))
            return;
        std::optional<int> group;
        if (c.group) {
            const auto named = std::find(facts_.groups.begin(), facts_.groups.end(), *c.group);
            if (named == facts_.groups.end()) {
                std::string known;
                for (const auto& g : facts_.groups)
                    known += (known.empty() ? "" : ", ") + g;
                refuse(proto::ErrorCode::bad_value,
                       "command.group: names no group of this mission (" + known + ")", c.seq);
                return;
            }
            group = static_cast<int>(named - facts_.groups.begin());
        }
        sim::TickCommands merged = state_.pending;
        merged.add(c.command, group);
        for (int g = 0; g < static_cast<int>(facts_.groups.size()); ++g) {
            if (const auto problem = sim::validate_command(merged.for_group(g)); !problem.empty()) {
                refuse(proto::ErrorCode::bad_value,
                       "command: together with the commands already taken for tick " +
                           std::to_string(facts_.tick + 1) +
                           (facts_.groups.size() > 1 ? " to group " + facts_.groups[g] : "") +
                           ", " + problem,
                       c.seq);
                return;
            }
        }
        state_.pending = merged;
        out_.rows.emplace_back(
            std::in_place_type<CommandRow>,
            CommandRow{facts_.tick + 1, c.seq, std::to_string(sender_.id) + " " + sender_.name,
                       c.command, c.group});
        out_.command_accepted = true;
        reply(proto::make_ack(c.seq, facts_.tick + 1));
    }

    void teleop(const proto::Command& c) {
        if (!state_.seat.pilot() && sender_.role == proto::Role::operator_)
            on(proto::TakeControl{});
        if (state_.seat.pilot() && !state_.seat.may_steer(sender_.id)) {
            refuse(proto::ErrorCode::forbidden,
                   "command: client " + std::to_string(*state_.seat.pilot()) +
                       " holds the pilot seat; the command was not applied",
                   c.seq);
            return;
        }
        on(c);
    }

    void on(const proto::TakeControl&) {
        const auto result = state_.seat.take(sender_.id, sender_.role);
        if (result.outcome == PilotSeat::Take::needs_operator) {
            refuse(proto::ErrorCode::forbidden,
                   "take_control: needs the operator role (hello with the operator token)");
            return;
        }
        if (result.outcome == PilotSeat::Take::already_pilot)
            return;
        state_.pending = {};  // the previous pilot's last commands do not act for the new one
        event("take_control", {{"pilot", sender_.id},
                               {"name", sender_.name},
                               {"previous", optional_id(result.previous)}});
        out_.messages.push_back({Outgoing::To::presence, {}});
    }

    // A study's trial runs to its end rule under the conditions its protocol set.
    bool refused_in_trial(const char* what) {
        if (facts_.study_trial)
            refuse(proto::ErrorCode::forbidden,
                   std::string(what) + ": not in a study's trial, which runs to its end rule");
        return facts_.study_trial;
    }

    void on(const proto::ReleaseControl&) {
        if (!require_pilot("release_control"))
            return;
        state_.seat.release(sender_.id);
        event("release_control", {{"previous", sender_.id}, {"reason", "released"}});
        out_.messages.push_back({Outgoing::To::presence, {}});
    }

    void on(const proto::SetLinks& links) {
        if (!require_pilot("set_links"))
            return;
        if (refused_in_trial("set_links"))
            return;
        const auto count = static_cast<std::int64_t>(facts_.robots);
        for (std::size_t k = 0; k < links.robots.size(); ++k) {
            const auto robot = links.robots[k];
            if (robot >= count) {
                refuse(proto::ErrorCode::bad_value, "set_links.robots[" + std::to_string(k) +
                                                        "]: no robot " + std::to_string(robot) +
                                                        " (the mission has " +
                                                        std::to_string(count) + ")");
                return;
            }
        }
        const db::LinkChange change{links.robots, links.up, sender_.id};
        out_.rows.emplace_back(std::in_place_type<LinkChangeRow>,
                               LinkChangeRow{facts_.tick, change});
        out_.links = change;
        announce("links", {{"robots", links.robots}, {"up", links.up}, {"by", sender_.id}});
        out_.show_now = state_.paused;
    }

    // The link panel: the conditions take effect from the next tick, are recorded as the event
    // "link_conditions" (db/recorded_inputs.hpp) with the complete conditions, and announced.
    void on(const proto::SetLinkConditions& change) {
        if (!require_pilot("set_link_conditions"))
            return;
        if (refused_in_trial("set_link_conditions"))
            return;
        if (!facts_.link) {
            refuse(proto::ErrorCode::bad_value,
                   "set_link_conditions: this mission's scenario has no link model "
                   "(control.link)");
            return;
        }
        sim::LinkConditions conditions = *facts_.link;
        conditions.loss = change.loss.value_or(conditions.loss);
        conditions.uplink = change.uplink.value_or(conditions.uplink);
        conditions.downlink = change.downlink.value_or(conditions.downlink);
        out_.link_conditions = conditions;
        json fields = json::parse(sim::link_conditions_json(conditions));
        fields["by"] = sender_.id;
        event("link_conditions", fields);
        out_.show_now = state_.paused;
    }

    // Click-to-go's intent: recorded and announced, so that a review and the observers see
    // where the pilot meant to go; it changes nothing in the simulation (the console steers by
    // ordinary commands).
    void on(const proto::GoTo& g) {
        if (!require_pilot("go_to"))
            return;
        if (g.target && !facts_.world.contains({(*g.target)[0], (*g.target)[1]})) {
            refuse(proto::ErrorCode::bad_value, "go_to.target: must lie inside the world");
            return;
        }
        json fields = {{"by", sender_.id},
                       {"target", g.target ? json{(*g.target)[0], (*g.target)[1]} : json(nullptr)}};
        if (g.reason)
            fields["reason"] = *g.reason;
        event("go_to", fields);
    }

    void on(const proto::MissionAction& a) {
        if (!require_pilot("mission"))
            return;
        if (refused_in_trial("mission"))
            return;
        switch (a.action) {
            case proto::MissionVerb::pause:
                if (state_.paused)
                    return;
                state_.paused = true;
                act(db::MissionAction::pause, RunChange::pause);
                announce("pause", {{"by", sender_.id}});
                out_.show_now = true;
                return;
            case proto::MissionVerb::resume:
                if (!state_.paused)
                    return;
                state_.paused = false;
                act(db::MissionAction::resume, RunChange::resume);
                announce("resume", {{"by", sender_.id}});
                return;
            case proto::MissionVerb::reset:
                // A reset ends the recorded session; the fresh run is a session of its own. The
                // event carries the tick it happened at, the ended session's last one.
                state_.pending = {};
                act(db::MissionAction::reset, RunChange::reset);
                announce("reset", {{"by", sender_.id}});
                out_.show_now = true;
                return;
        }
    }

    // Anyone may watch one robot closely; it changes nothing in the mission.
    void on(const proto::Focus& f) {
        const auto count = static_cast<std::int64_t>(facts_.robots);
        if (f.robot && *f.robot >= count) {
            refuse(proto::ErrorCode::bad_value,
                   "focus.robot: no robot " + std::to_string(*f.robot) + " (the mission has " +
                       std::to_string(count) + ")");
            return;
        }
        out_.focus = f.robot;
    }

    // Anyone may narrow what they receive to a view; it changes nothing in the mission. The
    // next frame is the view's at once, also while paused.
    void on(const proto::View& v) { out_.view = v.view; }

    template <class Other>
    void on(const Other&) {
        refuse(proto::ErrorCode::forbidden, "this message is not for a live mission");
    }

private:
    bool require_pilot(const char* what, std::optional<std::int64_t> ref_seq = std::nullopt) {
        if (state_.seat.may_steer(sender_.id))
            return true;
        refuse(proto::ErrorCode::forbidden,
               std::string(what) + ": only the pilot may do this; an operator sends take_control",
               ref_seq);
        return false;
    }

    void refuse(proto::ErrorCode code, const std::string& message,
                std::optional<std::int64_t> ref_seq = std::nullopt) {
        out_.refused = code;
        reply(proto::make_error_message(code, message, ref_seq));
    }

    void reply(std::string text) {
        out_.messages.push_back({Outgoing::To::sender, std::move(text)});
    }

    void announce(const std::string& kind, const json& fields) {
        out_.messages.push_back(
            {Outgoing::To::everyone, proto::make_event(kind, facts_.tick, fields)});
    }

    void event(const std::string& kind, const json& fields) {
        out_.rows.emplace_back(std::in_place_type<EventRow>,
                               EventRow{facts_.tick, kind, fields.dump()});
        announce(kind, fields);
    }

    void act(db::MissionAction action, RunChange run) {
        out_.rows.emplace_back(std::in_place_type<ActionRow>,
                               ActionRow{facts_.tick, action, sender_.id});
        out_.run = run;
    }

    SteeringState& state_;
    const MissionFacts& facts_;
    const Sender& sender_;
    RuleOutcome out_;
};

}  // namespace

RuleOutcome apply_rule(SteeringState& state, const MissionFacts& facts, const Sender& sender,
                       const proto::ClientMessage& message) {
    Rules rules(state, facts, sender);
    std::visit([&](const auto& m) { rules.on(m); }, message);
    return rules.take();
}

RuleOutcome apply_teleop(SteeringState& state, const MissionFacts& facts, const Sender& sender,
                         const proto::Command& command) {
    Rules rules(state, facts, sender);
    rules.teleop(command);
    return rules.take();
}

}  // namespace server
