#include "sim/radio_link.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "sim/random.hpp"

namespace sim {

double PacketLoss::mean() const {
    const double leave = good_to_bad + bad_to_good;
    const double bad_share = leave > 0.0 ? good_to_bad / leave : 0.0;
    return (1.0 - bad_share) * loss_good + bad_share * loss_bad;
}

RadioLink::RadioLink(LinkDef def, double dt, std::uint64_t seed)
    : def_(std::move(def)), dt_(dt), seed_(seed) {}

void RadioLink::set_conditions(const LinkConditions& conditions) {
    def_.loss = conditions.loss;
    def_.uplink = conditions.uplink;
    def_.downlink = conditions.downlink;
}

PacketLoss read_packet_loss(JsonFields loss) {
    PacketLoss def;
    const std::string model = loss.string("model", 32);
    if (model == "bernoulli") {
        def.loss_good = loss.number("p", 0, 1);
    } else if (model == "gilbert_elliott") {
        def.loss_good = loss.number("loss_good", 0, 1);
        def.loss_bad = loss.number("loss_bad", 0, 1);
        def.good_to_bad = loss.number("good_to_bad", 0, 1);
        def.bad_to_good = loss.number("bad_to_good", 0, 1);
    } else {
        loss.fail("model", "must be \"bernoulli\" or \"gilbert_elliott\", got \"" + model + "\"");
    }
    loss.finish();
    return def;
}

LinkDelay read_link_delay(JsonFields delay) {
    LinkDelay def;
    def.latency_ms = delay.number_or("latency_ms", 0, 0, 60000);
    def.jitter_ms = delay.number_or("jitter_ms", 0, 0, 60000);
    delay.finish();
    return def;
}

std::string link_conditions_json(const LinkConditions& c) {
    using nlohmann::json;
    // Whole numbers as JSON integers, as the protocol writes them (and JavaScript would).
    auto number = [](double v) {
        return v == std::trunc(v) && std::abs(v) <= 9007199254740991.0
                   ? json(static_cast<std::int64_t>(v))
                   : json(v);
    };
    const PacketLoss& l = c.loss;
    const json loss = l.good_to_bad == 0.0 && l.bad_to_good == 1.0 && l.loss_bad == 1.0
                          ? json{{"model", "bernoulli"}, {"p", number(l.loss_good)}}
                          : json{{"model", "gilbert_elliott"},
                                 {"loss_good", number(l.loss_good)},
                                 {"loss_bad", number(l.loss_bad)},
                                 {"good_to_bad", number(l.good_to_bad)},
                                 {"bad_to_good", number(l.bad_to_good)}};
    auto delay = [&](const LinkDelay& d) {
        return json{{"latency_ms", number(d.latency_ms)}, {"jitter_ms", number(d.jitter_ms)}};
    };
    return json{{"loss", loss}, {"uplink", delay(c.uplink)}, {"downlink", delay(c.downlink)}}
        .dump();
}

LinkState RadioLink::initial_state(std::size_t robots) {
    LinkState state;
    state.bursting.assign(robots, 0);
    state.recent_losses.assign(robots, 0);
    return state;
}

void RadioLink::update_reach(const World& world, std::span<const Vec2> positions,
                             std::span<const std::uint8_t> link_up) {
    const std::size_t n = positions.size();
    hops_.assign(n, kUnreachable);
    shadowed_.assign(n, 0);
    frontier_.clear();
    const double range2 = def_.range_m ? *def_.range_m * *def_.range_m : 0.0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!link_up[i] || (def_.range_m && (positions[i] - def_.base).squaredNorm() > range2))
            continue;
        const bool wall = def_.wall_loss > 0.0 && world.blocks_sight(def_.base, positions[i]);
        if (wall && def_.wall_loss >= 1.0)
            continue;
        hops_[i] = 0;
        shadowed_[i] = wall;
        frontier_.push_back(i);
    }
    if (!def_.relay || frontier_.empty())
        return;
    // Breadth first from the robots the base reaches, so each robot takes its fewest hops; a
    // robot reached by several relays of one round takes the lowest-numbered one, whatever the
    // order the grid visits them in.
    const double relay = def_.relay->range_m;
    grid_.rebuild(positions, bounding_box(positions), relay);
    for (int hop = 1; !frontier_.empty(); ++hop) {
        next_.clear();
        for (std::uint32_t from : frontier_) {
            grid_.for_each_candidate(positions[from], [&](std::uint32_t to) {
                if (hops_[to] != kUnreachable || !link_up[to] ||
                    (positions[to] - positions[from]).squaredNorm() > relay * relay)
                    return;
                const bool wall =
                    def_.wall_loss > 0.0 && world.blocks_sight(positions[from], positions[to]);
                if (wall && def_.wall_loss >= 1.0)
                    return;
                hops_[to] = hop;
                shadowed_[to] = wall;
                next_.push_back(to);
            });
        }
        std::sort(next_.begin(), next_.end());
        frontier_.swap(next_);
    }
}

std::uint64_t RadioLink::delay_ticks(const LinkDelay& delay, double extra_ms, double unit) const {
    const double jitter = delay.jitter_ms * (2.0 * unit - 1.0);
    const double ms = std::max(0.0, delay.latency_ms + extra_ms + jitter);
    return static_cast<std::uint64_t>(std::llround(ms / 1000.0 / dt_));
}

void RadioLink::transmit(std::uint64_t tick, std::span<const ManualCommand> by_group,
                         const std::function<std::size_t(std::uint32_t)>& group_of,
                         LinkState& state, std::vector<std::uint8_t>& missed) const {
    const std::size_t n = hops_.size();
    missed.assign(n, 0);
    const auto is_sent = [](const ManualCommand& c) {
        return c.d_speed != 0.0 || c.d_zones != 0.0 || c.d_angle_deg != 0.0;
    };
    if (std::none_of(by_group.begin(), by_group.end(), is_sent))
        return;
    ++state.commands_sent;
    const double hop_ms = def_.relay ? def_.relay->hop_latency_ms : 0.0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const PacketLoss& loss = def_.loss;
        // The channel moves first: its state decides this packet.
        const double move = random_uniform({seed_, tick, i, RandomPurpose::link_burst});
        std::uint8_t& bad = state.bursting[i];
        bad = bad ? move >= loss.bad_to_good : move < loss.good_to_bad;
        bool lost = hops_[i] == kUnreachable;
        if (!lost) {
            const double channel = bad ? loss.loss_bad : loss.loss_good;
            const double wall = shadowed_[i] ? def_.wall_loss : 0.0;
            const double p = 1.0 - (1.0 - channel) * (1.0 - wall);
            lost = random_uniform({seed_, tick, i, RandomPurpose::link_loss}) < p;
        }
        state.recent_losses[i] = static_cast<std::uint8_t>(state.recent_losses[i] << 1 | lost);
        missed[i] = lost;
        if (lost)
            continue;
        const double unit = random_uniform({seed_, tick, i, RandomPurpose::link_jitter});
        const std::uint64_t delay = delay_ticks(def_.uplink, hops_[i] * hop_ms, unit);
        const ManualCommand& command = by_group[by_group.size() == 1 ? 0 : group_of(i)];
        if (is_sent(command))
            state.in_flight.push_back({tick + delay, i, command});
    }
}

void RadioLink::deliver(std::uint64_t tick, LinkState& state, std::vector<ManualCommand>& heard,
                        std::vector<std::uint8_t>& arrived) const {
    const std::size_t n = hops_.size();
    heard.assign(n, ManualCommand{});
    arrived.assign(n, 0);
    // Packets stay in the order they were sent, so two that act on one tick merge in that order.
    std::erase_if(state.in_flight, [&](const Packet& p) {
        if (p.arrives > tick)
            return false;
        heard[p.robot] = arrived[p.robot] ? merge_commands(heard[p.robot], p.command) : p.command;
        arrived[p.robot] = 1;
        return true;
    });
}

std::uint64_t RadioLink::downlink_delay_ticks(std::uint64_t tick) const {
    const double unit = random_uniform({seed_, tick, 0, RandomPurpose::downlink_jitter});
    return delay_ticks(def_.downlink, 0.0, unit);
}

std::uint64_t RadioLink::seen_tick(std::uint64_t now) const {
    // The longest delay the downlink can have bounds the search back.
    const std::uint64_t longest =
        static_cast<std::uint64_t>(
            std::ceil((def_.downlink.latency_ms + def_.downlink.jitter_ms) / 1000.0 / dt_)) +
        1;
    for (std::uint64_t back = 0; back <= std::min(longest, now); ++back) {
        const std::uint64_t s = now - back;
        if (s + downlink_delay_ticks(s) <= now)
            return s;
    }
    return 0;
}

}  // namespace sim
