#include "db/keyframe.hpp"

#include "proto/little_endian.hpp"

namespace db {
namespace {

constexpr std::uint8_t kVersion = 1;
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

}  // namespace

std::string encode_keyframe(const sim::SimulationState& state) {
    std::string out;
    out.reserve(kHeaderBytes + kRobotBytes * state.robots.size());
    put<std::uint8_t>(out, kVersion);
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
    return out;
}

std::optional<sim::SimulationState> decode_keyframe(std::string_view in, std::size_t robots) {
    if (in.size() != kHeaderBytes + kRobotBytes * robots || in[0] != kVersion)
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
    return state;
}

}  // namespace db
