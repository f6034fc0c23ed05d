#pragma once
// trajectories.csv, the one trajectory format of a headless run and of a recorded session's export.
#include <filesystem>

#include "review/output_file.hpp"

namespace sim {
class Simulation;
}

namespace server {

// Writes `tick,robot,x,y,heading,speed,mu,link` rows: metres, radians, m/s, link 1 = up; a
// scenario with a link model (control.link) adds `hops`: the robots a command passes through to
// reach the robot, -1 out of reach. Numbers are the shortest text that reads back to the same
// double, so equal runs give byte-identical files.
class TrajectoryWriter {
public:
    // Throws std::runtime_error naming the path when it cannot be created.
    explicit TrajectoryWriter(const std::filesystem::path& path);

    void write(const sim::Simulation& simulation);
    // Flushes and closes; throws when the disk refused any of it.
    void close() { file_.close(); }

private:
    OutputFile file_;
    bool header_written_ = false;
};

}  // namespace server
