#pragma once
// The inputs that change a recorded session's simulation besides the pilot's commands, as typed
// values: the recorder writes them, the replay applies them. In the store they are rows of the
// `events` table (ARCHITECTURE.md section 5) whose payload is a JSON object:
//   kind "links":                     {"by": client id, "robots": [robot index...], "up": bool}
//   kind "link_conditions":           {"by": client id, "loss", "uplink", "downlink"}: the link
//                                     model's complete conditions from then on, in the JSON
//                                     forms of sim/radio_link.hpp
//   kind "pause", "resume", "reset":  {"by": client id}
// Other event kinds (join, leave, take_control, release_control) only tell who did what.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/radio_link.hpp"

namespace db {

// A recorded row that a replay cannot read: the replay stops rather than skip it.
class RecordingError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The pilot cut (up = false) or restored the links of these robots.
struct LinkChange {
    std::vector<std::int64_t> robots;  // robot indices, 0 .. robots - 1
    bool up = false;
    std::int64_t by = 0;  // the pilot's client id
};

struct RecordedLinkChange {
    std::uint64_t tick = 0;  // the mission's tick when it happened (before the next step)
    LinkChange change;
};

// The pilot changed the link model's loss and delays (the link panel).
struct RecordedLinkConditions {
    std::uint64_t tick = 0;  // the mission's tick when it happened (before the next step)
    sim::LinkConditions conditions;
};

// Pause and resume change nothing in the simulation (no ticks pass); a reset ends the session.
enum class MissionAction { pause, resume, reset };

// The event kind and the payload of each, as stored.
std::string event_kind(MissionAction action);
std::string link_change_payload(const LinkChange& change);
std::string mission_action_payload(std::int64_t by);

// Reads a "links" payload back; throws RecordingError saying what is wrong with it.
LinkChange parse_link_change(std::string_view payload);
// Reads a "link_conditions" payload back; throws RecordingError naming the field.
sim::LinkConditions parse_link_conditions(std::string_view payload);

}  // namespace db
