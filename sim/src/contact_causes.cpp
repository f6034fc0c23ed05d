#include "sim/contact_causes.hpp"

namespace sim {
namespace {

bool aligns_or_attracts(SteeringRule rule) {
    return rule == SteeringRule::orientation || rule == SteeringRule::attraction ||
           rule == SteeringRule::orientation_attraction;
}

}  // namespace

const char* contact_cause_name(ContactCause cause) {
    switch (cause) {
        case ContactCause::obstacle:
            return "obstacle";
        case ContactCause::command:
            return "command";
        case ContactCause::orientation_attraction:
            return "orientation/attraction";
        case ContactCause::repulsion:
            return "repulsion";
        case ContactCause::none:
            return "none";
    }
    return "";
}

const char* rule_name(SteeringRule rule) {
    if (rule == SteeringRule::obstacle)
        return "obstacle";
    if (rule == SteeringRule::repulsion)
        return "repulsion";
    return aligns_or_attracts(rule) ? "orientation/attraction" : "none";
}

ContactCause contact_cause(const RobotDecision& a, const RobotDecision& b) {
    if (a.rule == SteeringRule::obstacle || b.rule == SteeringRule::obstacle)
        return ContactCause::obstacle;
    if (a.commanded || b.commanded)
        return ContactCause::command;
    if (aligns_or_attracts(a.rule) || aligns_or_attracts(b.rule))
        return ContactCause::orientation_attraction;
    if (a.rule == SteeringRule::repulsion || b.rule == SteeringRule::repulsion)
        return ContactCause::repulsion;
    return ContactCause::none;
}

void ContactLog::observe(const Simulation& simulation) {
    const auto robots = simulation.robots();
    const auto decisions = simulation.decisions();
    for (const ContactPair& pair : simulation.contacts_begun()) {
        const RobotDecision& a = decisions[pair.a];
        const RobotDecision& b = decisions[pair.b];
        ContactRecord record;
        record.tick = simulation.tick();
        record.robots = pair;
        record.where = 0.5 * (robots[pair.a].position + robots[pair.b].position);
        record.rule_a = a.rule;
        record.rule_b = b.rule;
        record.commanded_a = a.commanded;
        record.commanded_b = b.commanded;
        record.zone_scale = 0.5 * (robots[pair.a].zone_scale + robots[pair.b].zone_scale);
        record.cause = contact_cause(a, b);
        ++by_cause_[static_cast<std::size_t>(record.cause)];
        records_.push_back(record);
    }
}

}  // namespace sim
