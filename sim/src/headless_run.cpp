#include "sim/headless_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/metrics.hpp"
#include "sim/run_meter.hpp"

namespace sim {

SwarmView view_of(const Simulation& simulation) {
    const auto robots = simulation.robots();
    SwarmView view;
    view.tick = simulation.tick();
    view.time = simulation.time();
    view.picture_tick = view.tick;
    view.positions.reserve(robots.size());
    view.headings.reserve(robots.size());
    for (const RobotState& r : robots) {
        view.positions.push_back(r.position);
        view.headings.push_back(r.heading);
    }
    return view;
}

int robots_in_box(const Simulation& simulation, const Box& box) {
    int inside = 0;
    for (const RobotState& r : simulation.robots())
        inside += box.contains(r.position);
    return inside;
}

SwarmView OperatorPicture::next(const Simulation& simulation) {
    SwarmView now = view_of(simulation);
    const RadioLink* radio = simulation.radio();
    if (!radio)
        return now;
    recent_.push_back(now);
    const std::uint64_t seen = radio->seen_tick(now.tick);
    while (recent_.front().tick < seen)
        recent_.pop_front();
    SwarmView picture = recent_.front();
    picture.tick = now.tick;
    picture.time = now.time;
    return picture;
}

RunReport run_headless(Simulation& simulation, const RunLimits& limits, Pilot* pilot,
                       const TickObserver& observer) {
    RunMeter meter(simulation.scenario());
    auto measure = [&] {
        meter.observe(simulation);
        if (observer)
            observer(simulation);
    };
    measure();
    const std::uint64_t end =
        limits.until_goal ? std::min(limits.max_ticks, meter.last_goal_tick()) : limits.ticks;
    std::vector<AddressedCommand> commands;
    OperatorPicture picture;
    while (simulation.tick() < end && !(limits.until_goal && meter.goal_tick())) {
        if (pilot)
            commands = pilot->commands(picture.next(simulation));
        simulation.step(commands);
        measure();
    }
    return meter.report(simulation);
}

}  // namespace sim
