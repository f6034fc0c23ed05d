#include "proto/frame.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "proto/little_endian.hpp"

namespace proto {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

template <class T>
void put(std::string& out, std::size_t at, T value) {
    store_le<T>(out.data() + at, value);
}

template <class T>
T get(std::string_view in, std::size_t at) {
    return load_le<T>(in.data() + at);
}

// Nearest step, clamped to [0, 65535]; truncating x + 0.5 rounds half up for x >= 0 without a
// libm call (this runs for every robot of every frame).
std::uint16_t quantise(double v, double lo, double hi) {
    if (!(hi > lo))
        return 0;
    const double q = std::clamp((v - lo) / (hi - lo) * 65535.0, 0.0, 65535.0);
    return static_cast<std::uint16_t>(q + 0.5);
}

std::uint8_t link_flags(int hops) {
    if (hops == sim::kUnreachable)
        return robot_flags::out_of_reach;
    return static_cast<std::uint8_t>(std::min(hops, robot_flags::kMaxFlaggedHops)
                                     << robot_flags::kHopsShift);
}

}  // namespace

double StateFrame::x(std::size_t i) const {
    return bounds[0] + robots[i].x / 65535.0 * (bounds[2] - bounds[0]);
}
double StateFrame::y(std::size_t i) const {
    return bounds[1] + robots[i].y / 65535.0 * (bounds[3] - bounds[1]);
}
double StateFrame::heading(std::size_t i) const {
    return robots[i].heading / 65536.0 * kTwoPi - std::numbers::pi;
}
double StateFrame::mu(std::size_t i) const {
    return robots[i].mu / 255.0 * mu_max;
}

RobotTelemetry robot_telemetry(const sim::Simulation& simulation, std::size_t robot) {
    const sim::RobotState& r = simulation.robots()[robot];
    const sim::RobotDecision& d = simulation.decisions()[robot];
    const sim::ZoneRadii zones = sim::scaled(simulation.scenario().swarm.zones, r.zone_scale);
    RobotTelemetry t;
    t.tick = simulation.tick();
    t.robot = static_cast<std::int64_t>(robot);
    t.decided = simulation.tick() > 0;
    t.mu = d.mu;
    t.obstacle_distance = d.obstacle_distance;
    t.separation = d.separation;
    t.speed = r.speed;
    t.zone_scale = r.zone_scale;
    t.zor = zones.zor;
    t.zoo = zones.zoo;
    t.zoa = zones.zoa;
    t.link_up = r.link_up;
    if (const sim::RadioLink* radio = simulation.radio()) {
        const int hops = radio->hops()[robot];
        if (hops != sim::kUnreachable)
            t.hops = hops;
        const sim::LinkState& link = simulation.state().link;
        const std::uint64_t window = std::min<std::uint64_t>(8, link.commands_sent);
        if (window > 0) {
            const unsigned bits = link.recent_losses[robot] & ((1u << window) - 1u);
            t.recent_loss = static_cast<double>(std::popcount(bits)) / static_cast<double>(window);
        }
        t.has_link_model = true;
    }
    return t;
}

StateFrame frame_from_simulation(const sim::Simulation& simulation, FrameKind kind, bool paused) {
    const auto robots = simulation.robots();
    const auto decisions = simulation.decisions();
    const sim::RadioLink* radio = simulation.radio();
    const sim::Box& b = simulation.scenario().world.bounds;
    StateFrame f;
    f.kind = kind;
    f.flags = paused ? frame_flags::paused : 0;
    f.tick = simulation.tick();
    f.time = simulation.time();
    f.bounds[0] = static_cast<float>(b.x0);
    f.bounds[1] = static_cast<float>(b.y0);
    f.bounds[2] = static_cast<float>(b.x1);
    f.bounds[3] = static_cast<float>(b.y1);
    const double mu_max = std::max(simulation.scenario().fuzzy.mu_max, 1e-9);
    f.mu_max = static_cast<float>(simulation.scenario().fuzzy.mu_max);
    f.robots.resize(robots.size());
    double mu_sum = 0, mu_min = robots.empty() ? 0 : decisions[0].mu, speed = 0, scale = 0;
    sim::Vec2 centroid = sim::Vec2::Zero(), direction = sim::Vec2::Zero();
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const sim::RobotState& r = robots[i];
        const double mu = decisions[i].mu;
        RobotRecord& out = f.robots[i];
        out.x = quantise(r.position.x(), f.bounds[0], f.bounds[2]);
        out.y = quantise(r.position.y(), f.bounds[1], f.bounds[3]);
        const double turn = (r.heading + std::numbers::pi) / kTwoPi * 65536.0;  // >= 0
        out.heading = static_cast<std::uint16_t>(static_cast<std::uint32_t>(turn + 0.5) & 0xffff);
        out.mu = static_cast<std::uint8_t>(std::clamp(mu / mu_max * 255.0, 0.0, 255.0) + 0.5);
        out.flags = static_cast<std::uint8_t>(
            (r.link_up ? 0 : robot_flags::link_down) |
            (decisions[i].rule == sim::SteeringRule::obstacle ? robot_flags::obstacle_in_zor : 0) |
            (r.touching_wall || r.touching_robot ? robot_flags::in_contact : 0) |
            (radio ? link_flags(radio->hops()[i]) : 0));
        mu_sum += mu;
        mu_min = std::min(mu_min, mu);
        speed += r.speed;
        scale += r.zone_scale;
        centroid += r.position;
        direction += simulation.directions()[i];
    }
    const double n = std::max<double>(1, static_cast<double>(robots.size()));
    f.summary = {static_cast<float>(centroid.x() / n),
                 static_cast<float>(centroid.y() / n),
                 static_cast<float>(std::atan2(direction.y(), direction.x())),
                 static_cast<float>(mu_sum / n),
                 static_cast<float>(mu_min),
                 static_cast<float>(speed / n),
                 static_cast<float>(scale / n),
                 static_cast<float>(direction.norm() / n)};
    return f;
}

namespace {

void encode_header(const StateFrame& f, std::uint32_t robot_count, std::string& out) {
    put<std::uint32_t>(out, 0, kFrameMagic);
    put<std::uint8_t>(out, 4, kFrameVersion);
    put<std::uint8_t>(out, 5, static_cast<std::uint8_t>(f.kind));
    put<std::uint16_t>(out, 6, f.flags);
    put<std::uint64_t>(out, 8, f.tick);
    put<double>(out, 16, f.time);
    put<std::uint32_t>(out, 24, robot_count);
    for (int k = 0; k < 4; ++k)
        put<float>(out, 28 + 4 * k, f.bounds[k]);
    put<float>(out, 44, f.mu_max);
    const float summary[8] = {f.summary.centroid_x,      f.summary.centroid_y,
                              f.summary.mean_heading,    f.summary.mean_mu,
                              f.summary.min_mu,          f.summary.mean_speed,
                              f.summary.mean_zone_scale, f.summary.polarization};
    for (int k = 0; k < 8; ++k)
        put<float>(out, 48 + 4 * k, summary[k]);
    put<double>(out, 80, f.sent_at);
}

void encode_record(const RobotRecord& r, std::string& out, std::size_t at) {
    put<std::uint16_t>(out, at, r.x);
    put<std::uint16_t>(out, at + 2, r.y);
    put<std::uint16_t>(out, at + 4, r.heading);
    put<std::uint8_t>(out, at + 6, r.mu);
    put<std::uint8_t>(out, at + 7, r.flags);
}

RobotRecord decode_record(std::string_view in, std::size_t at) {
    return {get<std::uint16_t>(in, at), get<std::uint16_t>(in, at + 2),
            get<std::uint16_t>(in, at + 4), get<std::uint8_t>(in, at + 6),
            get<std::uint8_t>(in, at + 7)};
}

void encode_view(const StateFrame& f, std::string& out) {
    const ViewSection& v = *f.view;
    const std::size_t cells = std::size_t{v.cols} * v.rows;
    out.assign(
        kFrameHeaderBytes + kViewSectionBytes + kViewRecordBytes * f.robots.size() + 2 * cells,
        '\0');
    encode_header(f, v.swarm_count, out);
    std::size_t at = kFrameHeaderBytes;
    for (int k = 0; k < 4; ++k)
        put<float>(out, at + 4 * k, v.rect[k]);
    put<std::uint32_t>(out, at + 16, static_cast<std::uint32_t>(f.robots.size()));
    put<std::uint16_t>(out, at + 20, v.cols);
    put<std::uint16_t>(out, at + 22, v.rows);
    at += kViewSectionBytes;
    for (std::size_t i = 0; i < f.robots.size(); ++i) {
        put<std::uint32_t>(out, at, v.robot_index[i]);
        encode_record(f.robots[i], out, at + 4);
        at += kViewRecordBytes;
    }
    for (const std::uint16_t count : v.density) {
        put<std::uint16_t>(out, at, count);
        at += 2;
    }
}

// The view section of `in` (flags bit 1) into f; an error message, or "" when it adds up.
std::string decode_view(std::string_view in, std::uint32_t swarm_count, StateFrame& f) {
    std::size_t at = kFrameHeaderBytes;
    if (in.size() < at + kViewSectionBytes)
        return "frame: a view frame shorter than its 112-byte header";
    ViewSection v;
    for (int k = 0; k < 4; ++k)
        v.rect[k] = get<float>(in, at + 4 * k);
    const auto detailed = get<std::uint32_t>(in, at + 16);
    v.cols = get<std::uint16_t>(in, at + 20);
    v.rows = get<std::uint16_t>(in, at + 22);
    v.swarm_count = swarm_count;
    const std::uint64_t cells = std::uint64_t{v.cols} * v.rows;
    if (in.size() !=
        at + kViewSectionBytes + kViewRecordBytes * std::uint64_t{detailed} + 2 * cells) {
        return "frame: " + std::to_string(in.size()) + " bytes do not hold " +
               std::to_string(detailed) + " robots and " + std::to_string(cells) + " cells";
    }
    if (detailed > swarm_count)
        return "frame: more robots in the view than in the swarm";
    at += kViewSectionBytes;
    f.robots.resize(detailed);
    v.robot_index.resize(detailed);
    for (std::uint32_t i = 0; i < detailed; ++i) {
        v.robot_index[i] = get<std::uint32_t>(in, at);
        if (v.robot_index[i] >= swarm_count || (i > 0 && v.robot_index[i] <= v.robot_index[i - 1]))
            return "frame: view robot indices must ascend within the swarm";
        f.robots[i] = decode_record(in, at + 4);
        at += kViewRecordBytes;
    }
    v.density.resize(cells);
    for (std::uint16_t& count : v.density) {
        count = get<std::uint16_t>(in, at);
        at += 2;
    }
    f.view = std::move(v);
    return "";
}

}  // namespace

void encode_frame(const StateFrame& f, std::string& out) {
    if (f.view)
        return encode_view(f, out);
    out.assign(kFrameHeaderBytes + kRobotRecordBytes * f.robots.size(), '\0');
    encode_header(f, static_cast<std::uint32_t>(f.robots.size()), out);
    std::size_t at = kFrameHeaderBytes;
    for (const RobotRecord& r : f.robots) {
        encode_record(r, out, at);
        at += kRobotRecordBytes;
    }
}

std::string encode_frame(const StateFrame& frame) {
    std::string out;
    encode_frame(frame, out);
    return out;
}

std::variant<StateFrame, FrameError> decode_frame(std::string_view in) noexcept {
    try {
        if (in.size() < kFrameHeaderBytes) {
            return FrameError{"frame: " + std::to_string(in.size()) +
                              " bytes, shorter than the 88-byte header"};
        }
        if (get<std::uint32_t>(in, 0) != kFrameMagic)
            return FrameError{"frame: wrong magic"};
        if (get<std::uint8_t>(in, 4) != kFrameVersion) {
            return FrameError{"frame: version " + std::to_string(get<std::uint8_t>(in, 4)) +
                              " is not " + std::to_string(kFrameVersion)};
        }
        const auto kind = get<std::uint8_t>(in, 5);
        if (kind != 1 && kind != 2)
            return FrameError{"frame: kind " + std::to_string(kind) + " is not 1 or 2"};
        const auto count = get<std::uint32_t>(in, 24);
        const auto flags = get<std::uint16_t>(in, 6);
        const bool is_view = (flags & frame_flags::view) != 0;
        if (!is_view && in.size() != kFrameHeaderBytes +
                                         kRobotRecordBytes * static_cast<std::uint64_t>(count)) {
            return FrameError{"frame: " + std::to_string(in.size()) + " bytes do not hold " +
                              std::to_string(count) + " robots"};
        }
        StateFrame f;
        f.kind = static_cast<FrameKind>(kind);
        f.flags = flags;
        f.tick = get<std::uint64_t>(in, 8);
        f.time = get<double>(in, 16);
        for (int k = 0; k < 4; ++k)
            f.bounds[k] = get<float>(in, 28 + 4 * k);
        f.mu_max = get<float>(in, 44);
        float s[8];
        for (int k = 0; k < 8; ++k)
            s[k] = get<float>(in, 48 + 4 * k);
        f.summary = {s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]};
        f.sent_at = get<double>(in, 80);
        if (is_view) {
            if (auto problem = decode_view(in, count, f); !problem.empty())
                return FrameError{problem};
            return f;
        }
        f.robots.resize(count);
        std::size_t at = kFrameHeaderBytes;
        for (RobotRecord& r : f.robots) {
            r = decode_record(in, at);
            at += kRobotRecordBytes;
        }
        return f;
    } catch (const std::exception& e) {
        return FrameError{std::string("frame: ") + e.what()};
    }
}

std::optional<double> frame_sent_at(std::string_view bytes) noexcept {
    if (bytes.size() < kFrameHeaderBytes)
        return std::nullopt;
    return get<double>(bytes, 80);
}

}  // namespace proto
