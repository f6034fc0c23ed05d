#include "proto/view_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace proto {
namespace {

std::uint16_t grid_cells(int pixels) {
    return static_cast<std::uint16_t>(std::clamp(pixels / kViewCellPixels, 1, kMaxViewGridCells));
}

// The quantised values whose decoded coordinate lo + q / 65535 * (hi - lo) lies in [a, b], as
// [first, last] (first > last when none), found with the decoder's own arithmetic so that the
// test per robot is two integer compares.
struct QuantisedRange {
    std::int32_t first, last;
};

QuantisedRange quantised_within(double a, double b, float lo, float hi) {
    const auto decoded = [&](std::int32_t q) { return lo + q / 65535.0 * (hi - lo); };
    const auto guess = [&](double v) {
        const double q = hi > lo ? (v - lo) / (hi - lo) * 65535.0 : 0.0;
        return static_cast<std::int32_t>(std::clamp(q, 0.0, 65535.0));
    };
    std::int32_t first = guess(a), last = guess(b);
    while (first > 0 && decoded(first - 1) >= a)
        --first;
    while (first <= 65535 && decoded(first) < a)
        ++first;
    while (last < 65535 && decoded(last + 1) <= b)
        ++last;
    while (last >= 0 && decoded(last) > b)
        --last;
    return {first, last};
}

// The density cell along an axis of `cells` cells for a quantised coordinate.
std::size_t cell_of(std::uint16_t q, std::uint16_t cells) {
    return static_cast<std::size_t>(q) * cells / 65536;
}

}  // namespace

StateFrame view_of(const StateFrame& full, const ViewRequest& request) {
    StateFrame out;  // the header's fields, not the robots
    out.kind = full.kind;
    out.flags = static_cast<std::uint16_t>(full.flags | frame_flags::view);
    out.tick = full.tick;
    out.time = full.time;
    std::copy(std::begin(full.bounds), std::end(full.bounds), std::begin(out.bounds));
    out.mu_max = full.mu_max;
    out.summary = full.summary;
    out.sent_at = full.sent_at;
    ViewSection& view = out.view.emplace();
    view.rect[0] = static_cast<float>(request.x0);
    view.rect[1] = static_cast<float>(request.y0);
    view.rect[2] = static_cast<float>(request.x1);
    view.rect[3] = static_cast<float>(request.y1);
    view.swarm_count = static_cast<std::uint32_t>(full.robots.size());
    view.cols = grid_cells(request.width_px);
    view.rows = grid_cells(request.height_px);
    view.density.assign(std::size_t{view.cols} * view.rows, 0);
    const auto xs = quantised_within(request.x0, request.x1, full.bounds[0], full.bounds[2]);
    const auto ys = quantised_within(request.y0, request.y1, full.bounds[1], full.bounds[3]);
    for (std::size_t i = 0; i < full.robots.size(); ++i) {
        const RobotRecord& r = full.robots[i];
        if (r.x >= xs.first && r.x <= xs.last && r.y >= ys.first && r.y <= ys.last) {
            out.robots.push_back(r);
            view.robot_index.push_back(static_cast<std::uint32_t>(i));
            continue;
        }
        const std::size_t cell = cell_of(r.y, view.rows) * view.cols + cell_of(r.x, view.cols);
        if (view.density[cell] < std::numeric_limits<std::uint16_t>::max())
            ++view.density[cell];
    }
    return out;
}

std::optional<std::string> encode_view_of(const StateFrame& full, const ViewRequest& view) {
    std::string bytes;
    encode_frame(view_of(full, view), bytes);
    if (bytes.size() >= kFrameHeaderBytes + kRobotRecordBytes * full.robots.size())
        return std::nullopt;
    return bytes;
}

}  // namespace proto
