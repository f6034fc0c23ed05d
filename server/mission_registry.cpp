#include "mission_registry.hpp"

#include <boost/asio/io_context.hpp>

namespace server {

MissionRegistry::MissionRegistry(boost::asio::io_context& io, ServerMetrics& metrics,
                                 std::size_t max_missions, int max_robots, int sim_threads)
    : io_(io),
      metrics_(metrics),
      max_missions_(max_missions),
      max_robots_(max_robots),
      sim_threads_(sim_threads) {}

std::shared_ptr<Mission> MissionRegistry::create(sim::Scenario scenario, std::string name,
                                                 bool enforce_robot_limit) {
    if (enforce_robot_limit && scenario.swarm.count > max_robots_) {
        throw MissionRefused(400, "scenario swarm.count: " + std::to_string(scenario.swarm.count) +
                                      " robots, over this server's limit of " +
                                      std::to_string(max_robots_) + " (--max-robots)");
    }
    std::lock_guard lock(mutex_);
    if (missions_.size() >= max_missions_) {
        throw MissionRefused(409, "this server already runs " + std::to_string(missions_.size()) +
                                      " missions, its limit (--max-missions)");
    }
    MissionConfig config;
    config.id = next_id_;
    config.name = name.empty() ? scenario.name : std::move(name);
    config.scenario = std::move(scenario);
    config.sim_threads = sim_threads_;
    std::shared_ptr<Mission> mission;
    try {
        mission = std::make_shared<Mission>(io_, std::move(config), metrics_);
    } catch (const std::exception& e) {
        throw MissionRefused(400, e.what());
    }
    ++next_id_;
    missions_.push_back(mission);
    mission->start();
    return mission;
}

std::shared_ptr<Mission> MissionRegistry::find(std::int64_t id) const {
    std::lock_guard lock(mutex_);
    for (const auto& m : missions_) {
        if (m->info().id == id)
            return m;
    }
    return nullptr;
}

std::shared_ptr<Mission> MissionRegistry::default_mission() const {
    std::lock_guard lock(mutex_);
    return missions_.empty() ? nullptr : missions_.front();
}

std::vector<std::shared_ptr<Mission>> MissionRegistry::all() const {
    std::lock_guard lock(mutex_);
    return missions_;
}

void MissionRegistry::stop_all() {
    for (const auto& m : all())
        m->stop();
}

}  // namespace server
