#include "cli/run_output.hpp"

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace server {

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

}  // namespace server
