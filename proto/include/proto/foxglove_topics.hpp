#pragma once
// What a swarm looks like to Foxglove (PROTOCOL.md "Foxglove"): the channels, their JSON
// schemas, and the JSON messages on them, for the live socket and for MCAP files alike.
//   /swarm/robots   foxglove.PointCloud, one a tick: float32 x, y, heading, mu, link per robot
//   /world          foxglove.SceneUpdate: bounds, walls, obstacles, goal box, route
//   /swarm/metrics  swarmpilot.SwarmMetrics: the swarm's figures of the tick, for Plot panels
//   /swarm/events   swarmpilot.Event: take/release control, links, pause, reset, joins
//   /swarm/commands swarmpilot.Command: the pilot's commands as recorded (MCAP only)
// and the client channel an operator publishes on, /swarm/command (swarmpilot.ManualCommand).
// Times are simulation time, tick x dt, in nanoseconds: a pause stops them, a replay repeats them.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "proto/foxglove_protocol.hpp"
#include "proto/messages.hpp"
#include "sim/manual_command.hpp"
#include "sim/scenario.hpp"

namespace sim {
class Simulation;
}

namespace proto::foxglove {

// Channel ids, the same on the socket and in MCAP files.
enum ChannelId : std::uint32_t { robots = 1, world = 2, metrics = 3, events = 4, commands = 5 };

inline constexpr std::string_view kCommandTopic = "/swarm/command";
inline constexpr std::string_view kFrameId = "world";

// The channels of a live session (robots, world, metrics, events) or of an MCAP file (the same
// and commands).
std::vector<Channel> live_channels();
std::vector<Channel> file_channels();

// The simulation time of `tick` in ns.
std::uint64_t time_ns(std::uint64_t tick, double dt);

// --- /swarm/robots -----------------------------------------------------------------------------

// Bytes a robot takes in the point cloud: five little-endian float32, x and y (m), heading
// (rad, counter-clockwise from +x), mu (0 .. mu_max; 0 before the first step) and link (1 up,
// 0 down).
inline constexpr std::size_t kPointStride = 20;

// The robots' points, from the simulation's full-precision state (not the quantised frame).
void pack_robot_points(const sim::Simulation& simulation, std::string& out);
// The foxglove.PointCloud JSON of `points` (pack_robot_points) at `time_ns`.
std::string robots_message(std::string_view points, std::uint64_t time_ns);

// --- /world ------------------------------------------------------------------------------------

// The foxglove.SceneUpdate JSON that draws the scenario's static world at `time_ns`: the bounds,
// free-standing walls and obstacles as lines, the goal box, the route through its waypoints.
std::string world_message(const sim::Scenario& scenario, std::uint64_t time_ns);

// --- /swarm/metrics ----------------------------------------------------------------------------

struct SwarmSample {
    std::uint64_t tick = 0;
    std::uint64_t time_ns = 0;
    double mean_mu = 0, min_mu = 0;  // 0 before the first step
    double polarization = 0;
    double largest_group_fraction = 0;
    std::uint64_t largest_group_tick = 0;  // the tick largest_group_fraction was computed at
    std::uint64_t robot_contacts = 0, wall_contacts = 0;  // pairs and robots that began touching
    std::optional<std::int64_t> pilot;                    // client id of the pilot
    bool paused = false;
};

// The figures of the simulation's current tick. The largest group costs a pass over the
// neighbour pairs (about 0.1 ms at 1,000 robots, 5 ms at 10,000): a caller that cannot afford it
// every tick passes the last value it computed instead.
SwarmSample swarm_sample(const sim::Simulation& simulation,
                         std::optional<double> largest_group_fraction = std::nullopt);
std::string metrics_message(const SwarmSample& sample);

// --- /swarm/events and /swarm/commands ---------------------------------------------------------

// {"tick":T,"kind":K, ...fields}: `fields_json` is a JSON object's text, a recorded event's
// payload or a native `event` message (whose own tick, kind and type are not copied).
std::string event_message(std::uint64_t tick, std::string_view kind, std::string_view fields_json);
std::string command_message(std::uint64_t tick, std::int64_t seq, std::string_view client,
                            const sim::ManualCommand& command);

// --- /swarm/command (published by an operator) -------------------------------------------------

// {"d_angle_deg": deg, "d_speed": fraction, "d_zones": fraction, "group": name}, each optional
// (0; no group: every group the operator pilots), nothing else; validated like the native
// `command` message (seq left 0). Never throws: a string says what is wrong.
std::variant<Command, std::string> parse_command_payload(std::string_view payload);

}  // namespace proto::foxglove
