#pragma once
// Binary state frames (PROTOCOL.md "State frames"): an 88-byte header with the swarm summary
// and the send time, then 8 bytes a robot, little-endian, positions and headings quantised to 16
// bits.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "proto/messages.hpp"
#include "sim/simulation.hpp"

namespace proto {

inline constexpr std::uint32_t kFrameMagic = 0x46505753;  // "SWPF"
inline constexpr std::uint8_t kFrameVersion = 2;
inline constexpr std::size_t kFrameHeaderBytes = 88;
inline constexpr std::size_t kRobotRecordBytes = 8;
// A view frame (flags bit 1) adds a section after the header and gives each record its index.
inline constexpr std::size_t kViewSectionBytes = 24;
inline constexpr std::size_t kViewRecordBytes = 12;

enum class FrameKind : std::uint8_t { live = 1, replay = 2 };

namespace frame_flags {
inline constexpr std::uint16_t paused = 1;
inline constexpr std::uint16_t view = 2;  // the frame carries a ViewSection
}  // namespace frame_flags

namespace robot_flags {
inline constexpr std::uint8_t link_down = 1;
inline constexpr std::uint8_t obstacle_in_zor = 2;
inline constexpr std::uint8_t in_contact = 4;
// With a link model (control.link): the robot is out of the radio's reach, and in the top four
// bits the robots a command passes through to reach it (15: 15 or more). Both 0 without one.
inline constexpr std::uint8_t out_of_reach = 8;
inline constexpr int kHopsShift = 4;
inline constexpr int kMaxFlaggedHops = 15;
}  // namespace robot_flags

struct SwarmSummary {
    float centroid_x = 0, centroid_y = 0;  // m
    float mean_heading = 0;                // rad
    float mean_mu = 0, min_mu = 0;
    float mean_speed = 0;  // m/s
    float mean_zone_scale = 1;
    float polarization = 0;
};

// A robot as it travels: quantised (see PROTOCOL.md for the steps).
struct RobotRecord {
    std::uint16_t x = 0, y = 0, heading = 0;
    std::uint8_t mu = 0, flags = 0;
};

// What a view frame adds (PROTOCOL.md "Views"): `robots` then holds only the robots inside the
// view's rectangle, robot_index says which each is, and the others are counted on a grid of
// cols x rows equal cells over the world bounds, row by row from (x0, y0).
struct ViewSection {
    float rect[4] = {0, 0, 1, 1};            // x0, y0, x1, y1 (m): the view
    std::uint32_t swarm_count = 0;           // robots in the swarm, detailed or counted
    std::vector<std::uint32_t> robot_index;  // one per record, ascending
    std::uint16_t cols = 0, rows = 0;
    std::vector<std::uint16_t> density;  // cols * rows counts, saturating at 65535
};

struct StateFrame {
    FrameKind kind = FrameKind::live;
    std::uint16_t flags = 0;  // frame_flags
    std::uint64_t tick = 0;
    double time = 0;                 // s
    float bounds[4] = {0, 0, 1, 1};  // x0, y0, x1, y1 (m)
    float mu_max = 1;
    SwarmSummary summary;
    double sent_at =
        0;  // s since the Unix epoch, the server's clock when it made the frame; 0 unset
    std::vector<RobotRecord> robots;
    std::optional<ViewSection> view;  // set exactly when flags has frame_flags::view

    // The dequantised values of robot i.
    double x(std::size_t i) const;
    double y(std::size_t i) const;
    double heading(std::size_t i) const;
    double mu(std::size_t i) const;
};

// Quantises the simulation's current state (sent_at is left 0: the sender stamps it).
StateFrame frame_from_simulation(const sim::Simulation& simulation, FrameKind kind, bool paused);

// One robot's telemetry from the simulation's last tick; `robot` must be a valid index.
RobotTelemetry robot_telemetry(const sim::Simulation& simulation, std::size_t robot);

// The frame's bytes (into `out`, which is cleared first).
void encode_frame(const StateFrame& frame, std::string& out);
std::string encode_frame(const StateFrame& frame);

struct FrameError {
    std::string message;
};

// Never throws; a FrameError says what is wrong (magic, version, kind, length, a view section
// that does not add up).
std::variant<StateFrame, FrameError> decode_frame(std::string_view bytes) noexcept;
// A frame's sent_at (s since the Unix epoch, the sender's clock) read from its header alone, for
// a relay that must not decode every frame; nullopt when `bytes` is shorter than a header.
std::optional<double> frame_sent_at(std::string_view bytes) noexcept;

}  // namespace proto
