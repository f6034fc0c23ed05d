#include "review/trajectory_csv.hpp"

#include <charconv>
#include <stdexcept>

#include "sim/simulation.hpp"

namespace server {
namespace {

void append_number(std::string& line, double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    line.append(buffer, result.ptr);
}

}  // namespace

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

}  // namespace server
