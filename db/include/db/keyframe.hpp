#pragma once
// Keyframes: a simulation's complete state as bytes (little-endian, versioned), enough to resume
// it bit for bit. 33 bytes of header, then 41 bytes a robot; with a link model (version 2) the
// link's state follows: commands sent, 2 bytes a robot, then the packets in flight. When a robot
// is outside the first group (versions 3 and 4), each robot's group (2 bytes) precedes it.
#include <optional>
#include <string>
#include <string_view>

#include "sim/simulation.hpp"

namespace db {

std::string encode_keyframe(const sim::SimulationState& state);

// nullopt when the bytes are not a keyframe of this format with `robots` robots.
std::optional<sim::SimulationState> decode_keyframe(std::string_view bytes, std::size_t robots);

}  // namespace db
