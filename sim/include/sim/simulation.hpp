#pragma once
// The swarm simulation: one scenario, advanced one fixed tick at a time (ARCHITECTURE.md section
// 2).
//
// A tick has two phases so that no robot sees a half-updated neighbour:
//   1. sense and decide, for every robot from the previous state only: zones (eq. 1-3),
//      the nearest obstacle point, combination (eq. 4), steering angle (eq. 5), the fuzzy
//      weight mu and, on a tick with an angle command it receives, the final angle (eq. 10),
//      clamped to the turning rate again. This phase may run on several threads.
//   2. act: turn, apply the command's speed and zone changes (eq. 6-9, clamped to the
//      scenario's limits), move without ever crossing a wall, push solid robots apart
//      (sim/contact_solver.hpp), count contacts.
// Same scenario + seed + commands per tick => the same state, bit for bit, on the same build.
#include <cstdint>
#include <span>
#include <vector>

#include "sim/behavior.hpp"
#include "sim/contact_solver.hpp"
#include "sim/manual_command.hpp"
#include "sim/neighbor_grid.hpp"
#include "sim/parallel_for.hpp"
#include "sim/radio_link.hpp"
#include "sim/scenario.hpp"

namespace sim {

struct RobotState {
    Vec2 position;          // m
    double heading = 0;     // rad, (-pi, pi], counter-clockwise from +x
    double speed = 0;       // m/s
    double zone_scale = 1;  // the current radii are the scenario's zones times this
    bool link_up = true;    // receives the operator's broadcast
    bool touching_wall = false;
    bool touching_robot = false;  // another robot's disc within kTouchMargin_m
    std::uint16_t group = 0;      // its group: an index into the scenario's swarm.groups
};

// What phase 1 decided for a robot in the last tick (for metrics, plots and frames).
struct RobotDecision {
    double alpha_s = 0;            // rad, eq. 5
    double alpha = 0;              // rad, applied this tick: eq. 10 clamped, or alpha_s
    double mu = 0;                 // fuzzy weight of the manual angle, [0, mu_max]
    double obstacle_distance = 0;  // m to the nearest wall point, r_ZOA when none within it
    double separation = 0;         // m, mean distance to the 4 nearest (missing: r_ZOA)
    SteeringRule rule = SteeringRule::none;
    bool commanded = false;  // an angle command reached it and turned it this tick (eq. 10)
};

struct ContactCounts {
    std::uint64_t wall = 0;   // times a robot began touching a wall
    std::uint64_t robot = 0;  // times two robots began touching (each pair once)
};

enum class NeighborSearch { grid, all_pairs };  // all_pairs: the O(N^2) reference

struct SimulationOptions {
    ParallelFor parallel_for;  // empty: one thread
    NeighborSearch search = NeighborSearch::grid;
    // false: robots pass through each other and robot contacts go uncounted. Only for measuring
    // what contact resolution costs (sim_step_bench); no run or recording uses it.
    bool solid_robots = true;
    // Keep the pairs of robots that began touching in each step (contacts_begun()), to explain
    // contacts; off, the step does no such work.
    bool explain_contacts = false;
};

// The complete mutable state: enough to resume a run exactly (keyframes).
struct SimulationState {
    std::uint64_t tick = 0;
    std::vector<RobotState> robots;
    ContactCounts contacts;
    LinkState link;  // empty without a link model (control.link)
};

// The simulation model that a recording was made with: a recording re-simulates exactly only
// under the same model (db/schema.cpp says what each changed). Model 2: solid robots, eq. 10
// only with an angle command, the final angle clamped to the turning rate, failed links lose
// every channel by default.
inline constexpr int kModelVersion = 2;

// K distinct robots out of `count`, chosen by the seed alone (the same K for the same seed,
// the K of a larger K among them), in ascending order. 0 <= k <= count.
std::vector<int> pick_robots(std::uint64_t seed, int count, int k);

// Cuts the links of k robots chosen by pick_robots from scenario.seed, beside any that the
// scenario's control.failed_links already names. Throws std::invalid_argument when k is not in
// [0, swarm.count].
void fail_links_from_seed(Scenario& scenario, int k);

class Simulation {
public:
    // Places the swarm: uniformly in the spawn box, clear of walls and of each other, from the
    // scenario's seed. Throws ScenarioError when the spawn box has no room for that.
    explicit Simulation(Scenario scenario, SimulationOptions options = {});

    // Advances one tick; `command` is what the operator sends this tick: without a link model
    // the robots with a working link hear it now, with one each robot hears it when and if the
    // radio delivers it (sim/radio_link.hpp). The command must have passed validate_command().
    // It goes to every group.
    void step(const ManualCommand& command = {});
    // The same, with commands addressed to groups: a robot obeys what was sent to its group and
    // to every group (merged, as two commands within a tick are), and nothing else. Each group
    // index is < group_count(scenario().swarm).
    void step(std::span<const AddressedCommand> commands);

    std::uint64_t tick() const { return state_.tick; }
    double time() const { return static_cast<double>(state_.tick) * scenario_.dt; }
    std::span<const RobotState> robots() const { return state_.robots; }
    std::span<const RobotDecision> decisions() const { return decisions_; }
    // Each robot's unit direction of movement (cos, sin of its heading), kept up to date so that
    // readers need no trigonometry.
    std::span<const Vec2> directions() const { return directions_; }
    const ContactCounts& contacts() const { return state_.contacts; }
    // The pairs that began touching in the last step, ascending (as many as contacts().robot
    // grew by); empty unless SimulationOptions::explain_contacts.
    std::span<const ContactPair> contacts_begun() const { return contacts_begun_; }
    bool explains_contacts() const { return options_.explain_contacts && options_.solid_robots; }
    const Scenario& scenario() const { return scenario_; }
    const World& world() const { return world_; }

    // Cuts or restores one robot's link; false (and nothing changes) when there is no such robot.
    bool set_link(int robot, bool up);

    // The scenario's radio link, nullptr without control.link.
    const RadioLink* radio() const { return link_ ? &*link_ : nullptr; }
    // Changes the link's loss and delays from the next tick on; false without a link model.
    bool set_link_conditions(const LinkConditions& conditions);

    const SimulationState& state() const { return state_; }
    // Resumes from a state taken from a simulation of the same scenario; false (and nothing
    // changes) when the robot count differs or a robot's group is not the scenario's.
    bool restore(const SimulationState& state);

    // 64-bit FNV-1a over the whole state (tick, every robot's every field, contact counts); a
    // robot's group only when it is not the first, so hashes of runs without groups stay as
    // they were.
    std::uint64_t state_hash() const;

private:
    void spawn();
    void refresh_directions();
    void decide(std::size_t begin, std::size_t end);
    void act(std::size_t begin, std::size_t end);
    // Sends this tick's commands (sent_) over the link model and works out what each robot hears
    // now.
    void transmit();
    void update_reach();
    // Robot i's group; without groups 0 at once, so that a swarm without them reads no robot's
    // state out of order for it (phase 1 visits robots in grid order).
    std::size_t group_of(std::uint32_t i) const {
        return sent_.size() == 1 ? 0 : state_.robots[i].group;
    }
    void record_contacts_begun();
    // Takes the positions the contact solver left, and the contact flags.
    void settle(std::size_t begin, std::size_t end);
    // Scratch space for sense(): the candidates in range of one robot, in visiting order.
    struct Perceived {
        std::vector<Vec2> offsets, directions;
    };
    // Adds the perceived neighbours of the robot in slot q to `sums`.
    void sense(std::size_t q, ZoneSums& sums, Perceived& perceived) const;
    // What phase 1 reads of each robot, copied in the order it visits them ("slots": the grid's
    // cell order, or index order for the all-pairs search), so that its reads are sequential.
    struct Slots {
        std::vector<std::uint32_t> robot;  // the robot in each slot
        std::vector<Vec2> positions, directions;
        std::vector<double> zone_scale;
        std::vector<std::uint8_t> link_up;
        // Fills the rest from `robot`.
        void gather(std::span<const RobotState> robots, std::span<const Vec2> robot_directions,
                    const ParallelFor& parallel_for);
    };

    Scenario scenario_;
    SimulationOptions options_;
    World world_;
    FuzzyController fuzzy_;
    SimulationState state_;
    std::vector<RobotDecision> decisions_;
    std::vector<Vec2> positions_;   // phase-1 snapshot for the grid
    std::vector<Vec2> directions_;  // unit headings of the current state (kept by act())
    Slots slots_;
    std::vector<Vec2> moved_to_;  // phase 2: where each robot's move ends, then the contacts'
    std::vector<std::uint8_t> wall_touch_, began_wall_;
    NeighborGrid grid_;
    ContactSolver contacts_;
    std::vector<ContactPair> contacts_begun_;
    std::optional<RadioLink> link_;
    std::vector<ManualCommand> heard_;  // with a link model: what each robot hears this tick
    std::vector<std::uint8_t> arrived_, missed_, link_flags_;
    // This tick's command for each group, and the part of it that a robot out of touch obeys.
    std::vector<ManualCommand> sent_, unheard_;
    std::vector<std::uint8_t> given_;  // whether sent_[g] holds a command this tick
    bool fixed_grids_ = false;         // the neighbour grids over the world (with groups)
    double max_turn_ = 0;
    double cos_half_fov_ = -1;
};

}  // namespace sim
