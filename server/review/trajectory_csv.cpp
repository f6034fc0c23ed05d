#include "review/trajectory_csv.hpp"

#include <charconv>

#include "sim/simulation.hpp"

namespace server {
namespace {

void append_number(std::string& line, double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    line.append(buffer, result.ptr);
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path) : file_(path) {}

void TrajectoryWriter::write(const sim::Simulation& simulation) {
    const sim::RadioLink* radio = simulation.radio();
    const sim::SwarmDef& swarm = simulation.scenario().swarm;
    const bool grouped = !swarm.groups.empty();
    if (!header_written_) {
        file_.write(std::string("tick,robot,x,y,heading,speed,mu,link") + (radio ? ",hops" : "") +
                    (grouped ? ",group" : "") + "\n");
        header_written_ = true;
    }
    const auto robots = simulation.robots();
    const auto decisions = simulation.decisions();
    std::string line;
    const std::string tick = std::to_string(simulation.tick()) + ",";
    for (std::size_t i = 0; i < robots.size(); ++i) {
        line = tick;
        line += std::to_string(i);
        for (double v : {robots[i].position.x(), robots[i].position.y(), robots[i].heading,
                         robots[i].speed, decisions[i].mu}) {
            line += ',';
            append_number(line, v);
        }
        line += robots[i].link_up ? ",1" : ",0";
        if (radio)
            line += "," + std::to_string(radio->hops()[i]);
        if (grouped)
            line += "," + sim::group_name(swarm, robots[i].group);
        line += '\n';
        file_.write(line);
    }
}

}  // namespace server
