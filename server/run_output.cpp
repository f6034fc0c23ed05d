#include "run_output.hpp"

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace server {
namespace {

void append_number(std::string& line, double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    line.append(buffer, result.ptr);
}

}  // namespace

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

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_)
        throw std::runtime_error("cannot create " + path.string());
    std::fputs("tick,robot,x,y,heading,speed,mu,link\n", file_);
}

TrajectoryWriter::~TrajectoryWriter() {
    if (file_)
        std::fclose(file_);
}

void TrajectoryWriter::write(const sim::Simulation& simulation) {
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
        line += robots[i].link_up ? ",1\n" : ",0\n";
        std::fwrite(line.data(), 1, line.size(), file_);
    }
}

void TrajectoryWriter::close() {
    const bool failed = std::ferror(file_) != 0;
    const bool close_failed = std::fclose(file_) != 0;
    file_ = nullptr;
    if (failed || close_failed)
        throw std::runtime_error("could not write " + path_.string());
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out)
        throw std::runtime_error("could not write " + path.string());
}

}  // namespace server
