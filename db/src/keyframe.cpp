#include "db/keyframe.hpp"

#include <algorithm>

#include "proto/little_endian.hpp"

namespace db {
namespace {

// Version 1: the robots. Version 2 follows them with the link model's state (only for scenarios
// with control.link, so that keyframes without one stay byte for byte as they were). Versions 3
// and 4 are 1 and 2 with each robot's group (2 bytes a robot) right after the robots, written
// only when a robot is outside the first group.
constexpr std::uint8_t kVersion = 1;
constexpr std::uint8_t kWithLink = 1;    // added to the version
constexpr std::uint8_t kWithGroups = 2;  // added to the version
constexpr std::size_t kPacketBytes = 8 + 4 + 3 * 8;
constexpr std::size_t kHeaderBytes =
    1 + 8 + 8 + 8 + 8;  // version, tick, wall, robot contacts, count
constexpr std::size_t kRobotBytes = 5 * 8 + 1;

template <class T>
void put(std::string& out, T value) {
    char bytes[sizeof(T)];
    proto::store_le<T>(bytes, value);
    out.append(bytes, sizeof(T));
}

template <class T>
T get(std::string_view in, std::size_t& at) {
    const T value = proto::load_le<T>(in.data() + at);
    at += sizeof(T);
    return value;
}

void encode_link(const sim::LinkState& link, std::string& out) {
    put<std::uint64_t>(out, link.commands_sent);
    for (std::size_t i = 0; i < link.bursting.size(); ++i) {
        put<std::uint8_t>(out, link.bursting[i]);
        put<std::uint8_t>(out, link.recent_losses[i]);
    }
    put<std::uint64_t>(out, link.in_flight.size());
    for (const sim::Packet& p : link.in_flight) {
        put<std::uint64_t>(out, p.arrives);
        put<std::uint32_t>(out, p.robot);
        put<double>(out, p.command.d_speed);
        put<double>(out, p.command.d_zones);
        put<double>(out, p.command.d_angle_deg);
    }
}

// The link section that starts at `at`, nullopt when it is not whole or names a robot beyond
// `robots`.
std::optional<sim::LinkState> decode_link(std::string_view in, std::size_t at, std::size_t robots) {
    if (in.size() < at + 8 + 2 * robots + 8)
        return std::nullopt;
    sim::LinkState link;
    link.commands_sent = get<std::uint64_t>(in, at);
    link.bursting.resize(robots);
    link.recent_losses.resize(robots);
    for (std::size_t i = 0; i < robots; ++i) {
        link.bursting[i] = get<std::uint8_t>(in, at);
        link.recent_losses[i] = get<std::uint8_t>(in, at);
    }
    const auto packets = get<std::uint64_t>(in, at);
    if ((in.size() - at) % kPacketBytes != 0 || (in.size() - at) / kPacketBytes != packets)
        return std::nullopt;
    link.in_flight.resize(packets);
    for (sim::Packet& p : link.in_flight) {
        p.arrives = get<std::uint64_t>(in, at);
        p.robot = get<std::uint32_t>(in, at);
        p.command.d_speed = get<double>(in, at);
        p.command.d_zones = get<double>(in, at);
        p.command.d_angle_deg = get<double>(in, at);
        if (p.robot >= robots)
            return std::nullopt;
    }
    return link;
}

}  // namespace

std::string encode_keyframe(const sim::SimulationState& state) {
    std::string out;
    out.reserve(kHeaderBytes + kRobotBytes * state.robots.size());
    const bool link = !state.link.bursting.empty();
    const bool grouped = std::any_of(state.robots.begin(), state.robots.end(),
                                     [](const sim::RobotState& r) { return r.group != 0; });
    put<std::uint8_t>(out, kVersion + (link ? kWithLink : 0) + (grouped ? kWithGroups : 0));
    put<std::uint64_t>(out, state.tick);
    put<std::uint64_t>(out, state.contacts.wall);
    put<std::uint64_t>(out, state.contacts.robot);
    put<std::uint64_t>(out, state.robots.size());
    for (const auto& r : state.robots) {
        put<double>(out, r.position.x());
        put<double>(out, r.position.y());
        put<double>(out, r.heading);
        put<double>(out, r.speed);
        put<double>(out, r.zone_scale);
        put<std::uint8_t>(out, static_cast<std::uint8_t>(r.link_up | r.touching_wall << 1 |
                                                         r.touching_robot << 2));
    }
    if (grouped) {
        for (const auto& r : state.robots)
            put<std::uint16_t>(out, r.group);
    }
    if (link)
        encode_link(state.link, out);
    return out;
}

std::optional<sim::SimulationState> decode_keyframe(std::string_view in, std::size_t robots) {
    const int version = in.empty() ? 0 : static_cast<std::uint8_t>(in[0]);
    if (version < kVersion || version > kVersion + kWithLink + kWithGroups)
        return std::nullopt;
    const bool link = (version - kVersion) & kWithLink;
    const bool grouped = (version - kVersion) & kWithGroups;
    const std::size_t robot_end = kHeaderBytes + kRobotBytes * robots;
    const std::size_t groups_end = robot_end + (grouped ? 2 * robots : 0);
    if (in.size() < groups_end || (!link && in.size() != groups_end))
        return std::nullopt;
    std::size_t at = 1;
    sim::SimulationState state;
    state.tick = get<std::uint64_t>(in, at);
    state.contacts.wall = get<std::uint64_t>(in, at);
    state.contacts.robot = get<std::uint64_t>(in, at);
    if (get<std::uint64_t>(in, at) != robots)
        return std::nullopt;
    state.robots.resize(robots);
    for (auto& r : state.robots) {
        const double x = get<double>(in, at);
        const double y = get<double>(in, at);
        r.position = {x, y};
        r.heading = get<double>(in, at);
        r.speed = get<double>(in, at);
        r.zone_scale = get<double>(in, at);
        const auto flags = get<std::uint8_t>(in, at);
        r.link_up = flags & 1;
        r.touching_wall = flags & 2;
        r.touching_robot = flags & 4;
    }
    for (std::size_t i = 0; grouped && i < robots; ++i)
        state.robots[i].group = get<std::uint16_t>(in, at);
    if (link) {
        auto link_state = decode_link(in, groups_end, robots);
        if (!link_state)
            return std::nullopt;
        state.link = std::move(*link_state);
    }
    return state;
}

}  // namespace db
