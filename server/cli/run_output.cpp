#include "cli/run_output.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace server {

std::string hash_hex(std::uint64_t hash) {
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
    return buffer;
}

nlohmann::json metrics_json(const sim::RunReport& r) {
    return {{"ticks", r.ticks},
            {"sim_time", r.sim_time},
            {"robots", r.robots},
            {"goal_reached", r.goal_reached},
            {"goal_tick", r.goal_tick ? nlohmann::json(*r.goal_tick) : nlohmann::json(nullptr)},
            {"robots_in_goal", r.robots_in_goal},
            {"wall_contacts", r.wall_contacts},
            {"robot_contacts", r.robot_contacts},
            {"polarization", r.polarization},
            {"angular_momentum", r.angular_momentum},
            {"mean_mu", r.mean_mu},
            {"largest_group_fraction", r.largest_group_fraction},
            {"coverage_m2", r.coverage_m2},
            {"path_deviation_m", r.path_deviation_m},
            {"state_hash", hash_hex(r.state_hash)}};
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::path partial = path;
    partial += ".partial";
    std::ofstream out(partial, std::ios::binary);
    out << text;
    out.close();
    std::error_code ec;
    if (out)
        std::filesystem::rename(partial, path, ec);
    if (!out || ec) {
        std::filesystem::remove(partial, ec);
        throw std::runtime_error("could not write " + path.string());
    }
}

}  // namespace server
