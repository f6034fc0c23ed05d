#include "live/missions/mission_registry.hpp"

#include <boost/asio/io_context.hpp>

namespace server {

MissionRegistry::MissionRegistry(boost::asio::io_context& io, ServerMetrics& metrics,
                                 db::Recorder* recorder, const ServerOptions& options)
    : io_(io), metrics_(metrics), recorder_(recorder), options_(options) {}

std::shared_ptr<Mission> MissionRegistry::create(sim::Scenario scenario, std::string name,
                                                 bool enforce_robot_limit,
                                                 std::optional<TrialConfig> trial) {
    if (enforce_robot_limit && scenario.swarm.count > options_.max_robots) {
        throw MissionRefused(400, "scenario swarm.count: " + std::to_string(scenario.swarm.count) +
                                      " robots, over this server's limit of " +
                                      std::to_string(options_.max_robots) + " (--max-robots)");
    }
    std::lock_guard lock(mutex_);
    if (missions_.size() >= options_.max_missions) {
        throw MissionRefused(409, "this server already runs " + std::to_string(missions_.size()) +
                                      " missions, its limit (--max-missions)");
    }
    MissionConfig config;
    config.id = next_id_;
    config.name = name.empty() ? scenario.name : std::move(name);
    config.scenario = std::move(scenario);
    config.sim_threads = options_.sim_threads;
    config.recorder = recorder_;
    config.keyframe_every_ticks = options_.keyframe_every_ticks;
    config.trial = std::move(trial);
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

void MissionRegistry::remove(std::int64_t id) {
    std::lock_guard lock(mutex_);
    std::erase_if(missions_, [id](const auto& m) { return m->info().id == id; });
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
