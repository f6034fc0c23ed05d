#pragma once
// The command rules of a live mission (PROTOCOL.md, "Client to server"): who may send each
// message, what it changes, what it records and who is told. Pure: no I/O, no clock, no
// simulation. The mission (mission_impl.hpp) takes a snapshot of its facts when a message
// arrives, asks these rules, and applies the outcome in a fixed order: the rows into the
// session the message arrived in, then the changes to the simulation and the run, then the
// messages in the order the rules said them, then a frame outside the tick when asked for.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "db/recorded_inputs.hpp"
#include "live/missions/pilot_seat.hpp"
#include "proto/messages.hpp"
#include "sim/geometry.hpp"
#include "sim/manual_command.hpp"
#include "sim/radio_link.hpp"

namespace server {

// What the rules keep between messages.
struct SteeringState {
    PilotSeat seat;
    sim::TickCommands pending;  // what the next tick applies
    bool paused = false;
};

// What the rules read of the mission when a message arrives.
struct MissionFacts {
    std::uint64_t tick = 0;                   // the newest tick; commands act from tick + 1
    std::size_t robots = 0;                   // robot indices are 0 .. robots - 1
    std::optional<sim::LinkConditions> link;  // none: the scenario has no link model
    sim::Box world;                           // m, the scenario's bounds
    // A study's trial: it runs to its end rule, so no one pauses, resets or changes its links.
    bool study_trial = false;
    std::vector<std::string> groups = {"all"};  // the swarm's groups, by index
};

// Who sent the message.
struct Sender {
    std::int64_t id = 0;
    std::string name;
    proto::Role role = proto::Role::observer;
};

// The rows the recorder is given, in the order they happen (db/recorder.hpp).
struct CommandRow {
    std::uint64_t tick = 0;  // the tick the command acts on
    std::int64_t seq = 0;
    std::string client;  // "<id> <name>"
    sim::ManualCommand command;
    std::optional<std::string> group;  // none: every group
};
struct LinkChangeRow {
    std::uint64_t tick = 0;
    db::LinkChange change;
};
struct ActionRow {
    std::uint64_t tick = 0;
    db::MissionAction action = db::MissionAction::pause;
    std::int64_t by = 0;
};
struct EventRow {
    std::uint64_t tick = 0;
    std::string kind;
    std::string payload_json;  // an object
};
using RecordedRow = std::variant<CommandRow, LinkChangeRow, ActionRow, EventRow>;

// A message the rules send: to the sender, to every member, or the presence list (which the
// mission writes, as only it knows the members).
struct Outgoing {
    enum class To { sender, everyone, presence };
    To to = To::sender;
    std::string text;  // empty for presence
};

// What the run does after a mission verb.
enum class RunChange { none, pause, resume, reset };

struct RuleOutcome {
    std::vector<RecordedRow> rows;
    std::optional<db::LinkChange> links;                 // robots whose link is set up or down
    std::optional<sim::LinkConditions> link_conditions;  // the link model's new conditions
    RunChange run = RunChange::none;
    std::vector<Outgoing> messages;
    bool show_now = false;  // a frame now, outside the tick (paused, or after a reset)
    // The sender's new focus or view (outer none: unchanged), and its frame or telemetry now.
    std::optional<std::optional<std::int64_t>> focus;
    std::optional<std::optional<proto::ViewRequest>> view;
    std::optional<proto::ErrorCode> refused;  // the error sent, counted as a rejection
    bool command_accepted = false;
};

// What `message` from `sender` does. Changes `state` only as the outcome says.
RuleOutcome apply_rule(SteeringState& state, const MissionFacts& facts, const Sender& sender,
                       const proto::ClientMessage& message);

// A Foxglove operator's command (PROTOCOL.md "Foxglove", teleop): it has no take_control, so its
// first command takes a free seat; while another client holds the seat it is refused.
RuleOutcome apply_teleop(SteeringState& state, const MissionFacts& facts, const Sender& sender,
                         const proto::Command& command);

}  // namespace server
