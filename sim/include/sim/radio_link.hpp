#pragma once
// The operator's radio as it really fails (scenario key control.link, sim/scenarios/README.md):
// a base station with a range, walls that shadow it, packets lost alone or in bursts, late and
// jittered, and robots that relay for each other. Without control.link every robot with a
// working link hears every command at once, as in the paper.
//
// Everything is drawn from the scenario's seed, keyed by tick and robot (sim/random.hpp), so a
// replay loses and delays exactly the packets the run did.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/json_fields.hpp"
#include "sim/manual_command.hpp"
#include "sim/neighbor_grid.hpp"
#include "sim/world.hpp"

namespace sim {

// Packet loss as a Gilbert-Elliott channel per robot: a good and a bad state, each with its own
// loss probability, the state moving once per command sent. Bernoulli loss p is the channel that
// never leaves the good state, with loss_good = p.
struct PacketLoss {
    double loss_good = 0;    // probability a packet is lost in the good state, [0, 1]
    double loss_bad = 1;     // ... in the bad state, [0, 1]
    double good_to_bad = 0;  // probability of entering the bad state per command, [0, 1]
    double bad_to_good = 1;  // probability of leaving it per command, [0, 1]
    // The long-run fraction of packets lost: the chain's stationary mix of the two states.
    double mean() const;
};

// A one-way delay: each packet takes latency_ms plus a uniform draw in [-jitter_ms, jitter_ms],
// never less than nothing, rounded to whole ticks.
struct LinkDelay {
    double latency_ms = 0;  // [0, 60000]
    double jitter_ms = 0;   // [0, 60000]
};

// What a pilot may change while a mission runs (the link panel), and what a recording replays.
struct LinkConditions {
    PacketLoss loss;
    LinkDelay uplink, downlink;
};

// The JSON forms of the scenario's control.link and of the protocol's set_link_conditions:
// loss {"model": "bernoulli", "p"} or {"model": "gilbert_elliott", "loss_good", "loss_bad",
// "good_to_bad", "bad_to_good"}; a delay {"latency_ms", "jitter_ms"} (each [0, 60000], default 0).
// Throw JsonFieldError naming the field.
PacketLoss read_packet_loss(JsonFields loss);
LinkDelay read_link_delay(JsonFields delay);
// {"loss": ..., "uplink": ..., "downlink": ...} in those forms (Bernoulli when the channel never
// turns bad), as JSON text that the readers read back exactly.
std::string link_conditions_json(const LinkConditions& conditions);

// Robots out of the base's reach hear commands through robots within radio range of them.
struct RelayDef {
    double range_m = 0;         // robot-to-robot radio range, > 0
    double hop_latency_ms = 0;  // added per robot a packet passes through, [0, 60000]
};

struct LinkDef {
    Vec2 base = Vec2::Zero();       // m: the operator's base station (inside the world)
    std::optional<double> range_m;  // the base's radio range; nullopt: the whole world
    // A wall on the line between two radios: 1 cuts the link (the default), less than 1 adds
    // that loss probability to every packet that crosses it.
    double wall_loss = 1;
    PacketLoss loss;
    LinkDelay uplink;    // operator -> robots: when commands act
    LinkDelay downlink;  // robots -> operator: how old the operator's picture of the swarm is
    std::optional<RelayDef> relay;
};

// A command on its way to one robot.
struct Packet {
    std::uint64_t arrives = 0;  // the tick on which it acts
    std::uint32_t robot = 0;
    ManualCommand command;
};

// What the link carries from tick to tick: part of the simulation's state (keyframes, hash).
// Empty vectors when the scenario has no link model.
struct LinkState {
    std::vector<Packet> in_flight;            // in the order they were sent
    std::vector<std::uint8_t> bursting;       // per robot: its channel is in the bad state
    std::vector<std::uint8_t> recent_losses;  // per robot: bit k set = the k-th last command lost
    std::uint64_t commands_sent = 0;
};

// A robot's place in the radio network, recomputed from positions after every tick.
inline constexpr int kUnreachable = -1;

class RadioLink {
public:
    RadioLink(LinkDef def, double dt, std::uint64_t seed);

    const LinkDef& def() const { return def_; }
    LinkConditions conditions() const { return {def_.loss, def_.uplink, def_.downlink}; }
    // Changes loss and delays from the next command on (what the pilot's link panel does).
    void set_conditions(const LinkConditions& conditions);

    // Hop counts for the robots at `positions`: 0 in the base's reach, k through k robots,
    // kUnreachable out of reach or with the link cut (`link_up` false: that radio is dead).
    void update_reach(const World& world, std::span<const Vec2> positions,
                      std::span<const std::uint8_t> link_up);
    std::span<const int> hops() const { return hops_; }

    // Broadcasts `tick`'s commands, `by_group[g]` for the robots of group g (`group_of(i)`), as
    // one packet that every robot may hear: draws each one's loss and delay, queues what survives
    // for a robot whose group was sent something; `missed[i]` is set for a robot that will never
    // get it. Nothing is sent (and nothing drawn) on a tick without a command. Then deliver()
    // takes from the queue every packet that acts on `tick`: `arrived[i]` set, `heard[i]` their
    // merge.
    void transmit(std::uint64_t tick, std::span<const ManualCommand> by_group,
                  const std::function<std::size_t(std::uint32_t)>& group_of, LinkState& state,
                  std::vector<std::uint8_t>& missed) const;
    void deliver(std::uint64_t tick, LinkState& state, std::vector<ManualCommand>& heard,
                 std::vector<std::uint8_t>& arrived) const;

    // Ticks the operator's picture of `tick` takes to reach the console.
    std::uint64_t downlink_delay_ticks(std::uint64_t tick) const;
    // The latest tick <= `now` whose picture has reached the operator by `now` (0 at worst).
    std::uint64_t seen_tick(std::uint64_t now) const;

    // Fresh link state for `robots` robots.
    static LinkState initial_state(std::size_t robots);

private:
    std::uint64_t delay_ticks(const LinkDelay& delay, double extra_ms, double unit) const;

    LinkDef def_;
    double dt_;
    std::uint64_t seed_;
    std::vector<int> hops_;
    std::vector<std::uint8_t> shadowed_;  // the robot's last hop crosses a wall (wall_loss < 1)
    NeighborGrid grid_;
    std::vector<std::uint32_t> frontier_, next_;
};

}  // namespace sim
