#include "cli/run_output.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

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

std::string contacts_csv_header() {
    return "tick,robot_a,robot_b,x,y,rule_a,rule_b,commanded_a,commanded_b,zone_scale,cause";
}

std::string contacts_csv_row(const sim::ContactRecord& c) {
    std::ostringstream row;
    row << c.tick << "," << c.robots.a << "," << c.robots.b << "," << c.where.x() << ","
        << c.where.y() << "," << sim::rule_name(c.rule_a) << "," << sim::rule_name(c.rule_b) << ","
        << c.commanded_a << "," << c.commanded_b << "," << c.zone_scale << ","
        << sim::contact_cause_name(c.cause);
    return row.str();
}

std::string pilot_csv(const sim::RoutePilot& pilot) {
    std::ostringstream csv;
    csv.precision(10);
    csv << "tick,mode,waypoint,link_m,group_size,group_x,group_y,group_radius,aim_x,aim_y,left_"
           "behind,d_speed,"
           "d_zones,d_angle_deg\n";
    for (const sim::PilotStep& s : pilot.steps()) {
        csv << s.tick << "," << sim::pilot_mode_name(s.mode) << "," << s.waypoint << "," << s.link_m
            << "," << s.group_size << "," << s.group_centroid.x() << "," << s.group_centroid.y()
            << "," << s.group_radius_m << "," << s.aim.x() << "," << s.aim.y() << ","
            << s.left_behind << "," << s.command.d_speed << "," << s.command.d_zones << ","
            << s.command.d_angle_deg << "\n";
    }
    return csv.str();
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
