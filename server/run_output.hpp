#pragma once
// The files a headless run writes (ARCHITECTURE.md section 3): metrics.json and trajectories.csv.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sim/headless_run.hpp"

namespace server {

// The report as the JSON object of metrics.json (state_hash as 16 hex digits, goal_tick null
// when the goal was not reached).
nlohmann::json metrics_json(const sim::RunReport& report);

// Hex text of a state hash, 16 digits.
std::string hash_hex(std::uint64_t hash);

// Writes `tick,robot,x,y,heading,speed,mu,link` rows: metres, radians, m/s, link 1 = up.
// Numbers are the shortest text that reads back to the same double, so equal runs give
// byte-identical files.
class TrajectoryWriter {
public:
    // Throws std::runtime_error naming the path when it cannot be created.
    explicit TrajectoryWriter(const std::filesystem::path& path);
    ~TrajectoryWriter();
    TrajectoryWriter(const TrajectoryWriter&) = delete;
    TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

    void write(const sim::Simulation& simulation);
    // Flushes and closes; throws when the disk refused any of it.
    void close();

private:
    std::FILE* file_ = nullptr;
    std::filesystem::path path_;
};

// Writes text to a file atomically enough for a report (throws naming the path on failure).
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace server
