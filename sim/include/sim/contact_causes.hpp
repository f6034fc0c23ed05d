#pragma once
// Why robots touch. The paper says each robot keeps a minimum distance to the others at all
// times (repulsion), yet solid robots do touch; for each contact that begins, this records what
// each of the two robots was doing in that tick: the rule of eq. 4 it followed and whether the
// operator's angle command turned it (eq. 10). One cause per contact, the first that holds:
//   obstacle                avoiding a wall outranks repulsion (eq. 4), so a robot may turn
//                           into a neighbour to leave a wall;
//   command                 eq. 10 mixed in a turn that the swarm's own steering did not want;
//   orientation/attraction  one robot saw nobody in its zone of repulsion (the other was pushed
//                           into reach by a third, or the two closed in one tick);
//   repulsion               both were turning away, but the turning-rate limit (eq. 5) and an
//                           unchanged speed could not keep them apart;
//   none                    neither perceived anyone: only the contact solver's pushes.
#include <array>
#include <cstdint>
#include <vector>

#include "sim/simulation.hpp"

namespace sim {

enum class ContactCause { obstacle, command, orientation_attraction, repulsion, none };
inline constexpr std::size_t kContactCauses = 5;

// "obstacle", "command", "orientation/attraction", "repulsion", "none".
const char* contact_cause_name(ContactCause cause);

// The rule of eq. 4 as the contact record names it: "obstacle", "repulsion",
// "orientation/attraction" (orientation, attraction or both) or "none".
const char* rule_name(SteeringRule rule);

ContactCause contact_cause(const RobotDecision& a, const RobotDecision& b);

struct ContactRecord {
    std::uint64_t tick = 0;  // the tick the contact began in (the state after the step)
    ContactPair robots;
    Vec2 where;  // m, midway between the two
    SteeringRule rule_a = SteeringRule::none, rule_b = SteeringRule::none;
    bool commanded_a = false, commanded_b = false;
    double zone_scale = 1;  // the mean of the two robots' zone scales
    ContactCause cause = ContactCause::none;
};

// Feed it the simulation after every step; the simulation must have been made with
// SimulationOptions::explain_contacts.
class ContactLog {
public:
    void observe(const Simulation& simulation);
    const std::vector<ContactRecord>& records() const { return records_; }
    // Contacts by ContactCause, in the enum's order; they add up to records().size().
    const std::array<std::uint64_t, kContactCauses>& by_cause() const { return by_cause_; }

private:
    std::vector<ContactRecord> records_;
    std::array<std::uint64_t, kContactCauses> by_cause_{};
};

}  // namespace sim
