#pragma once
// The lab's operator (`swarmpilot run --pilot route`, `swarmpilot lab`): follows a scenario's
// route as a person at the console does, with the console's own three broadcast commands and no
// more than the console can send. It sees what the console shows (SwarmView: each robot's
// position and heading, through the downlink when the scenario has a link model) and knows the
// scenario's map, route and starting speed and zones; what the zones and speed are now it knows
// only from the commands it sent.
//
// It steers the main group (sim/main_group.hpp), never the centroid of a split swarm. Before a
// narrow passage (a waypoint marked `passage`) it gathers the swarm at the waypoint before it:
// slows to the swarm's minimum speed, shrinks the zones to the passage's scale and holds there
// until every robot is in the group and the group is compact. A robot outside the group and
// behind it along the route for `left_behind_s` is left behind: the pilot takes the group back
// for it, straight to it when the map shows nothing between them, else back along the route to
// the last waypoint in sight; where neither is possible it waits at the minimum speed. After
// `give_up_s` it goes on without that robot, which the run reports as lost. The zones grow only
// while no robot is in a passage. When some robots do not obey its turns (their links are down)
// it steers by the heading of those that do, which lead the rest. Every tuning value below was
// chosen on seeds 1-20 and 101-130; sim/scenarios/README.md gives the zigzag route's alternatives.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "sim/headless_run.hpp"
#include "sim/main_group.hpp"
#include "sim/world.hpp"

namespace sim {

enum class PilotMode {
    travel,  // toward the next waypoint
    gather,  // holding before a passage until the swarm is whole and compact
    fetch,   // taking the group back to a robot left behind
    wait,    // slowed down until a robot left behind catches up
};
// "travel", "gather", "fetch", "wait".
const char* pilot_mode_name(PilotMode mode);

// One decision of the route pilot (each command period) and why it took it.
struct PilotStep {
    std::uint64_t tick = 0;
    PilotMode mode = PilotMode::travel;
    std::size_t waypoint = 0;     // the route index it was heading for
    double link_m = 0;            // m, the link distance that made the main group
    std::size_t group_size = 0;   // robots in the main group it steered
    Vec2 group_centroid;          // m, that group's centroid
    double group_radius_m = 0;    // m, its farthest member from the centroid
    Vec2 aim;                     // m, the point it turned the group toward
    std::size_t left_behind = 0;  // robots left behind and not yet given up
    ManualCommand command;
};

class RoutePilot : public Pilot {
public:
    struct Params {
        // The console's limits (web/js/pilot_input.js): while a key is held it sends 15 commands
        // a second, each of at most 3 degrees of heading, 3 % of speed and 3 % of zone radius.
        double command_hz = 15;
        double max_angle_deg = 3;
        double max_speed_step = 0.03;
        double max_zone_step = 0.03;
        double gain = 0.3;  // degrees of d_angle per degree of heading error, > 0
        // The same while some robots are deaf (below): the few that hear must lead the rest, and
        // a full key's step at the smallest error is what leads them best.
        double deaf_gain = 3.0;
        // m: in the open the group is turned toward the point this far along the route beyond
        // the one nearest its centroid, so that it turns before a waypoint, not after it; in a
        // passage and while gathering, toward the waypoint itself.
        double aim_ahead_m = 3;
        double arrive_m = 1.5;  // m: a waypoint is reached when the group's centroid is this near
        double pass_m = 2.0;    // m: ... or has come this near and moves away again
        double left_behind_s = 3;    // s outside the main group before a robot is left behind
        double give_up_s = 90;       // s left behind before the pilot goes on without it
        double gather_limit_s = 90;  // s at most spent gathering before a passage
        // The group is compact when no member is farther than this many r_ZOA (at the passage's
        // zone scale) from its centroid.
        double compact_zoa = 0.5;
        // A robot is deaf to the angle commands (its link is down) when its response
        // (watch_responses) stays below this fraction of what it was told; a robot that hears
        // turns by mu / (1 + mu) of it, 0.1-0.5, a deaf one by 0 +- 0.05.
        double deaf_response = 0.05;
        double response_memory = 0.97;  // weight of the past per command judged, [0, 1)
    };

    // `scenario`: its route, map, time step, swarm limits and starting speed. A route may be
    // empty: the pilot then sends nothing.
    explicit RoutePilot(const Scenario& scenario);
    RoutePilot(const Scenario& scenario, Params params);

    std::optional<ManualCommand> command(const SwarmView& view) override;

    std::size_t waypoint() const { return next_; }
    PilotMode mode() const { return mode_; }
    // Robots the pilot went on without and that have not come back into the group since, in
    // the order it gave up on them.
    const std::vector<std::uint32_t>& lost() const { return lost_; }
    // Every command it sent, in order.
    const std::vector<PilotStep>& steps() const { return steps_; }

private:
    // Notes who is outside `group` since when; returns the robots left behind that the pilot
    // still looks after (not lost, and behind the group along the route unless it gathers).
    std::vector<std::uint32_t> left_behind(const SwarmView& view, const MainGroup& group);
    void give_up_on(std::uint32_t robot);
    // Moves on from waypoints the group has reached, starting or ending a gather.
    void follow_route(const SwarmView& view, const MainGroup& group,
                      const std::vector<std::uint32_t>& behind);
    // After a fetch: heads for the first waypoint ahead of the group along the route, so that a
    // group taken back through a passage gathers before it again.
    void rejoin_route(const MainGroup& group);
    // Where to take the group to fetch `straggler`: to it when the map shows open floor between
    // them, else back along the route to the last waypoint behind the group if that is in
    // sight; nullopt when neither (the pilot then waits).
    std::optional<Vec2> way_back_to(const MainGroup& group, const Vec2& straggler) const;
    // Whether the group has reached route[k] (k + 1 < route size): come near, passed it, or
    // cut the corner to the next waypoint.
    bool reached(std::size_t k, const MainGroup& group);
    // Every robot not given up on is in the group.
    bool whole(const SwarmView& view, const MainGroup& group) const;
    // Whether `p` lies within arrive_m of a leg of the route marked as a passage.
    bool in_passage(const Vec2& p) const;
    // No robot not given up on is in a passage.
    bool none_in_passage(const SwarmView& view) const;
    bool gathered(const SwarmView& view, const MainGroup& group) const;
    // Learns which robots obey the angle commands, as a person sees robots twitch when a key is
    // pressed: the turn a robot makes in the tick a command acts on, less the turn of the tick
    // after, per radian commanded. Needs the pictures of the three ticks from a command on.
    void watch_responses(const SwarmView& view);
    // Whether the robot has been seen not to obey the angle commands.
    bool deaf(std::uint32_t robot) const;
    struct Reference {
        Vec2 heading;               // unit, or zero when the headings cancel
        bool leaders_only = false;  // some members are deaf: the heading is the others'
    };
    // The heading to correct: when some members of the group are deaf, the mean of the others'
    // (the robots that can lead the rest), else the whole group's.
    Reference steered_heading(const SwarmView& view, const MainGroup& group) const;
    // The command that turns `reference` toward `aim` from `centroid` and moves the speed and
    // zone scale toward `speed` and `scale`, each within the console's step; sent at `tick`.
    ManualCommand steer(std::uint64_t tick, const Reference& reference, const Vec2& centroid,
                        const Vec2& aim, double speed, double scale);
    double route_progress(const Vec2& p) const;
    // The point of the route `progress` m along it (its end beyond that).
    Vec2 ahead_on_route(double progress) const;

    Scenario scenario_;
    World world_;
    Params params_;
    std::vector<Vec2> polyline_;  // the route's points
    std::vector<double> walked_;  // m along the route to each of them
    std::uint64_t period_ticks_;
    std::size_t next_ = 0;
    PilotMode mode_ = PilotMode::travel;
    bool gathering_ = false;  // at route[next_], before the passage to route[next_ + 1]
    std::uint64_t gather_since_ = 0;
    double closest_ = 0;  // m, the group's closest approach to route[next_] so far
    double speed_;        // m/s, what the commands sent so far made of the starting speed
    double scale_ = 1.0;  // the zone scale the commands sent so far made
    std::optional<Vec2> last_centroid_;
    std::vector<std::optional<std::uint64_t>> outside_since_;  // by robot: out of the group
    std::vector<std::optional<std::uint64_t>> behind_since_;   // by robot: left behind
    std::vector<std::uint8_t> is_lost_;                        // by robot
    std::vector<std::uint32_t> lost_;
    std::vector<PilotStep> steps_;
    // watch_responses(): the last pictures' headings by picture tick, the angle commands sent
    // (tick, rad) not yet judged, and per robot the decayed sums of response x command and of
    // command squared.
    std::deque<std::pair<std::uint64_t, std::vector<double>>> recent_headings_;
    std::deque<std::pair<std::uint64_t, double>> unjudged_;
    std::vector<double> response_sum_, command_sum_;
};

}  // namespace sim
