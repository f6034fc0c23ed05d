#pragma once
// Running a scenario to the end without a clock (`swarmpilot run`, the lab): as fast as the CPU
// allows, with an optional scripted pilot, measuring the metrics of ARCHITECTURE.md section 3. No
// I/O: the caller observes each tick and writes what it wants.
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "sim/contact_causes.hpp"
#include "sim/simulation.hpp"

namespace sim {

// What the console shows of the swarm, and so all that a pilot may look at: where each robot is
// and which way it points, as the frame draws them. Never mu, zones, speeds or links: a pilot
// knows those only from the commands it sent.
struct SwarmView {
    std::uint64_t tick = 0;  // now
    double time = 0;         // s, now
    // The tick the rest shows: `tick` itself, or older when the link model's downlink delays the
    // operator's picture (control.link.downlink).
    std::uint64_t picture_tick = 0;
    std::vector<Vec2> positions;   // m, by robot index
    std::vector<double> headings;  // rad, by robot index
};

SwarmView view_of(const Simulation& simulation);

// What the operator sees at each tick: the current view, or, with a delayed downlink, the
// latest one that has arrived by now. Feed it every tick in order.
class OperatorPicture {
public:
    SwarmView next(const Simulation& simulation);

private:
    std::deque<SwarmView> recent_;  // views not yet superseded at the operator, oldest first
};

// A stand-in for the person at the console.
class Pilot {
public:
    virtual ~Pilot() = default;
    // Called once per tick; what it returns is broadcast and applied in the next step.
    virtual std::optional<ManualCommand> command(const SwarmView& view) = 0;
    // The same, for a pilot that addresses groups (sim/scenario.hpp): by default command(),
    // to every group.
    virtual std::vector<AddressedCommand> commands(const SwarmView& view) {
        const auto c = command(view);
        return c ? std::vector<AddressedCommand>{{*c, std::nullopt}}
                 : std::vector<AddressedCommand>{};
    }
};

struct RunLimits {
    std::uint64_t ticks = 0;  // run exactly this many ticks (when until_goal is false)
    // Stop at the first tick with every robot in the goal box, or at the scenario's
    // goal.time_limit_s, after which reaching it no longer counts.
    bool until_goal = false;
    std::uint64_t max_ticks = 0;  // with until_goal: give up after this many
};

struct RunReport {
    std::uint64_t ticks = 0;
    double sim_time = 0;
    int robots = 0;
    bool goal_reached = false;
    std::optional<std::uint64_t> goal_tick;
    int robots_in_goal = 0;
    std::uint64_t wall_contacts = 0;
    std::uint64_t robot_contacts = 0;
    double polarization = 0;            // mean over the last quarter of the ticks
    double angular_momentum = 0;        // mean over the last quarter of the ticks
    double mean_mu = 0;                 // over every robot and tick
    double largest_group_fraction = 0;  // at the end
    double coverage_m2 = 0;
    double path_deviation_m = 0;  // mean distance of the centroid from the route polyline
    std::uint64_t state_hash = 0;
    // Every robot contact that began, with its cause (sim/contact_causes.hpp), when the
    // simulation explains contacts (SimulationOptions::explain_contacts); else empty.
    bool contacts_explained = false;
    std::vector<ContactRecord> contact_records;
    std::array<std::uint64_t, kContactCauses> contacts_by_cause{};
};

// Called with the simulation at tick 0 and after every step.
using TickObserver = std::function<void(const Simulation&)>;

RunReport run_headless(Simulation& simulation, const RunLimits& limits, Pilot* pilot = nullptr,
                       const TickObserver& observer = {});

int robots_in_box(const Simulation& simulation, const Box& box);

}  // namespace sim
