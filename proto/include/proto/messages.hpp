#pragma once
// JSON control messages (PROTOCOL.md): client messages parsed and validated into typed structs,
// server messages built. Nothing here throws on bad input: a parse gives a message or an error
// whose text names the field.
#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "proto/error.hpp"
#include "sim/manual_command.hpp"
#include "sim/radio_link.hpp"

namespace proto {

inline constexpr std::size_t kMaxTextMessageBytes = 4096;
inline constexpr int kMaxJsonDepth = 8;
inline constexpr std::size_t kMaxNameBytes = 64;
inline constexpr std::size_t kMaxTokenBytes = 128;
inline constexpr std::size_t kMaxLinkRobots = 10000;
inline constexpr std::int64_t kMaxReplayStep = 100000;             // ticks one replay step may move
inline constexpr int kMinViewPixels = 16, kMaxViewPixels = 16384;  // a view's pixels, per axis
inline constexpr double kMaxViewCoordinate = 1e7;                  // m, |rect| bounds

// A connection's role; on the wire "observer", "operator", "replay".
enum class Role { observer, operator_, replay };
std::string role_name(Role role);

struct Hello {
    Role role = Role::observer;  // Role::replay exactly when `replay` is set
    std::optional<std::string> token;
    std::optional<std::string> name;
    std::optional<std::int64_t> mission;
    std::optional<std::int64_t> replay;  // set: a replay viewer
    // In a cluster, the node that owns the mission or the session (names as --node-name takes
    // them); a node refuses a hello meant for another, a server outside a cluster any.
    std::optional<std::string> node;
};
struct Command {
    std::int64_t seq = 0;
    sim::ManualCommand command;
    // The group it is meant for (a name of the scenario's swarm.groups); none: every group the
    // sender pilots.
    std::optional<std::string> group;
};
struct TakeControl {};
struct ReleaseControl {};
struct SetLinks {
    std::vector<std::int64_t> robots;
    bool up = false;
};
// The pilot's link panel: what it names changes, the rest stays (a scenario with control.link).
struct SetLinkConditions {
    std::optional<sim::PacketLoss> loss;
    std::optional<sim::LinkDelay> uplink, downlink;
};
// Click-to-go's intent: where the pilot's console is steering the swarm (m), or nullopt when
// that ended, with why ("arrived", "cancelled"). The commands themselves come as `command`.
struct GoTo {
    std::optional<std::array<double, 2>> target;
    std::optional<std::string> reason;
};
enum class MissionVerb { pause, resume, reset };
struct MissionAction {
    MissionVerb action = MissionVerb::pause;
};
enum class ReplayVerb { play, pause, seek, speed, step };
struct ReplayControl {
    ReplayVerb action = ReplayVerb::play;
    std::optional<std::int64_t> tick;   // seek
    std::optional<double> speed;        // speed, 0.25 .. 16
    std::optional<std::int64_t> ticks;  // step: +-1 .. kMaxReplayStep, default 1
};
struct Ping {
    double t = 0;
};
// Asks for one robot's telemetry (a `robot` message with every frame); no robot: stop.
struct Focus {
    std::optional<std::int64_t> robot;
};

// The part of the world a client draws and on how many pixels (PROTOCOL.md "Views"): frames then
// carry the robots inside it in full and a density grid of the rest. None: whole frames.
struct ViewRequest {
    double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // m, x0 < x1, y0 < y1
    int width_px = 0, height_px = 0;        // kMinViewPixels .. kMaxViewPixels
};
struct View {
    std::optional<ViewRequest> view;
};

using ClientMessage =
    std::variant<Hello, Command, TakeControl, ReleaseControl, SetLinks, SetLinkConditions, GoTo,
                 MissionAction, ReplayControl, Ping, Focus, View>;

struct ParseError {
    ErrorCode code = ErrorCode::bad_json;
    std::string message;
    std::optional<std::int64_t> ref_seq;
};

using ParseResult = std::variant<ClientMessage, ParseError>;

// The nesting depth of objects and arrays in JSON text, strings skipped; stops counting past
// kMaxJsonDepth. Checked before parsing, so that deep input never reaches the parser's recursion.
int json_nesting_depth(std::string_view text);

// Parses one client text message. Never throws.
ParseResult parse_client_message(std::string_view text) noexcept;

// The canonical JSON text of a client message (what proto.js builds; round-trips through
// parse_client_message).
std::string encode_client_message(const ClientMessage& message);

// Server messages.
struct MissionInfo {
    std::int64_t id = 0;
    std::string name;
    std::string scenario;
    double tick_hz = 30;
};
struct ClientInfo {
    std::int64_t id = 0;
    std::string name;
    Role role = Role::observer;
};

std::string make_welcome(std::int64_t client_id, Role role, const MissionInfo& mission,
                         std::optional<std::int64_t> pilot);
std::string make_ack(std::int64_t seq, std::uint64_t tick);
// Presence goes to every member whenever the set changes, so a list of every member would cost
// members² bytes in a crowd (40 MB a tick for 1,000 observers joining at once). It names every
// operator and the first kPresenceObserversNamed observers (in the order given); `count` is the
// number of clients in all.
constexpr std::size_t kPresenceObserversNamed = 64;
std::string make_presence(const std::vector<ClientInfo>& clients,
                          std::optional<std::int64_t> pilot);
// `fields`: a JSON object whose members go into the event beside type, kind and tick.
std::string make_event(const std::string& kind, std::uint64_t tick, const nlohmann::json& fields);
std::string make_pong(double t, double server_time);

// Where a replay viewer's cursor is (sent after every replay action and at the end).
struct ReplayStatus {
    std::int64_t session = 0;
    std::uint64_t tick = 0, last_tick = 0;
    bool playing = false;
    double speed = 1;
    std::uint64_t hashes_checked = 0;
    std::optional<std::uint64_t> divergence_tick;  // the first tick whose hash did not match
};
std::string make_replay_status(const ReplayStatus& status);

// One robot as the simulation sees it, for the robot a client focuses on: what eq. 10's fuzzy
// weight came from (paper Fig. 7). Distances in m, the zone radii at the robot's zone scale.
struct RobotTelemetry {
    std::uint64_t tick = 0;
    std::int64_t robot = 0;
    bool decided = false;  // false at tick 0, before the first step: mu, d_O, d_N are null
    double mu = 0;
    double obstacle_distance = 0;  // d_O: to the nearest wall point, r_ZOA when none within it
    double separation = 0;         // d_N: mean distance to the 4 nearest (a missing one: r_ZOA)
    double speed = 0;              // m/s
    double zone_scale = 1;
    double zor = 0, zoo = 0, zoa = 0;  // m
    bool link_up = true;
    // With a link model only: the robots a command passes through to reach this one (nullopt:
    // out of reach), and the share of the last 8 commands it lost (nullopt: none sent yet).
    bool has_link_model = false;
    std::optional<int> hops;
    std::optional<double> recent_loss;
};
std::string make_robot_telemetry(const RobotTelemetry& robot);

}  // namespace proto
