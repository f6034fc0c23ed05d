#pragma once
// Views (PROTOCOL.md "Views"): what a client that watches part of a large swarm gets instead of
// every robot. The robots inside its rectangle come in full, with their indices; the rest are
// counted on a coarse grid over the world, so that an observer zoomed in on 100,000 robots
// receives a few kilobytes a frame rather than 800.
#include <optional>
#include <string>

#include "proto/frame.hpp"
#include "proto/messages.hpp"

namespace proto {

// The density grid has a cell per this many of the client's pixels along each axis (the whole
// world as the client would see it zoomed out), and at most kMaxViewGridCells cells an axis.
inline constexpr int kViewCellPixels = 8;
inline constexpr int kMaxViewGridCells = 128;

// From a whole frame (no view section), the view frame for `view`: the robots whose decoded
// position lies inside view's rectangle (edges included), and for each other robot a count in
// the grid cell of its quantised position (column q_x * cols / 65536, row likewise). Header
// fields are copied.
StateFrame view_of(const StateFrame& full, const ViewRequest& view);

// What a client with `view` receives of `full`: the view frame's bytes, or nothing when they
// would not be fewer than the whole frame's (a view over most of the swarm), which it then gets.
std::optional<std::string> encode_view_of(const StateFrame& full, const ViewRequest& view);

}  // namespace proto
