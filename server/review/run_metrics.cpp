#include "review/run_metrics.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace server {

std::string hash_hex(std::uint64_t hash) {
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
    return buffer;
}

nlohmann::json metrics_json(const sim::RunReport& r) {
    nlohmann::json metrics = {
        {"ticks", r.ticks},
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
    if (r.contacts_explained) {
        nlohmann::json by_cause = nlohmann::json::object();
        for (std::size_t c = 0; c < sim::kContactCauses; ++c)
            by_cause[sim::contact_cause_name(static_cast<sim::ContactCause>(c))] =
                r.contacts_by_cause[c];
        metrics["robot_contacts_by_cause"] = by_cause;
    }
    return metrics;
}

}  // namespace server
