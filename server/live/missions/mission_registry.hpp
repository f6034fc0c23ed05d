#pragma once
// The missions that run in this server, by id. The first one is the default mission that clients
// join when their hello names none. Thread-safe.
#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "live/missions/mission.hpp"
#include "live/server_options.hpp"

namespace server {

// Why a mission could not be created, with the HTTP status that says so.
class MissionRefused : public std::runtime_error {
public:
    MissionRefused(int http_status, const std::string& message)
        : std::runtime_error(message), status(http_status) {}
    int status;
};

class MissionRegistry {
public:
    // Every mission records into `recorder` (nullptr: none records).
    MissionRegistry(boost::asio::io_context& io, ServerMetrics& metrics, db::Recorder* recorder,
                    const ServerOptions& options);

    // Creates and starts a mission. `enforce_robot_limit` is false for the server's own default
    // mission (its operator chose the file). Throws MissionRefused.
    std::shared_ptr<Mission> create(sim::Scenario scenario, std::string name,
                                    bool enforce_robot_limit = true,
                                    std::optional<TrialConfig> trial = std::nullopt);
    // Forgets a mission (a study's trial that has ended); its members keep it until they leave.
    void remove(std::int64_t id);
    std::shared_ptr<Mission> find(std::int64_t id) const;
    std::shared_ptr<Mission> default_mission() const;
    std::vector<std::shared_ptr<Mission>> all() const;
    void stop_all();

private:
    boost::asio::io_context& io_;
    ServerMetrics& metrics_;
    db::Recorder* recorder_;
    const ServerOptions& options_;
    mutable std::mutex mutex_;
    std::vector<std::shared_ptr<Mission>> missions_;
    std::int64_t next_id_ = 1;
};

}  // namespace server
