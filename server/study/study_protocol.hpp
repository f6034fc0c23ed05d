#pragma once
// A study protocol (studies/README.md): the conditions of an operator study (a shipped scenario
// with the protocol's seed and overrides), the training and trial blocks, when each trial ends,
// the questionnaires, and the design (within-subject order, one between-subject factor).
// Reading is strict, as for scenarios: an unknown key or a bad value throws StudyError naming its
// path ("conditions.links_5.fail_links: ..."), and each condition's scenario is built with its
// overrides and checked by the scenario reader itself.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario.hpp"

namespace server {

class StudyError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// When a trial ends: every robot in the scenario's goal (when `goal` and the scenario has one),
// or after `time_limit_s` (s, > 0), or when the experimenter aborts it (always possible).
struct TrialEnd {
    bool goal = true;
    double time_limit_s = 180;
};

// What the participant's console shows beyond the swarm.
struct ConsoleOptions {
    bool ghost = true;  // the ghost display of where the robots are believed to be (radio studies)
};

// A situation-awareness probe (studies/README.md): at `at_s` seconds of simulated time into the
// trial (> 0, before its time limit) the trial freezes, the map is hidden, and the participant
// answers what the probe asks; each answer is scored against the state at that tick.
struct SituationProbe {
    double at_s = 0;      // s
    bool cut_off = true;  // how many robots are cut off from the swarm (outside its largest group)
    bool centre = true;   // where the swarm's centre is: a click on the empty arena
};

struct StudyCondition {
    std::string name;
    std::string scenario;  // a shipped scenario's name
    std::uint64_t seed = 0;
    int fail_links = 0;  // robots whose links are down from the start, chosen from the seed
    TrialEnd end;
    ConsoleOptions console;
    std::vector<SituationProbe> probes;  // in time order, at most 10
    sim::Scenario resolved;  // the scenario with the seed, robot count and link model applied
};

// A block of trials: its conditions (indices into StudyProtocol::conditions), each flown
// `repetitions` times; in a Williams order per participant, or as listed.
struct StudyBlock {
    enum class Order { williams, as_listed };
    std::string name;
    std::vector<int> conditions;
    int repetitions = 1;  // 1 .. 10
    Order order = Order::williams;
};

// A questionnaire item of the protocol's own.
struct FormItem {
    enum class Kind { likert, number, choice };
    std::string id;
    Kind kind = Kind::likert;
    std::string text;
    bool required = true;
    int points = 7;                    // likert: 2 .. 11
    double min = 0, max = 100;         // number: the accepted range
    std::vector<std::string> choices;  // choice: 2 .. 20 of them
};

struct Form {
    std::string name;
    std::vector<FormItem> items;
};

// The questionnaires, by name: "nasa_tlx" (raw TLX), "sus", or one of the protocol's forms.
struct Questionnaires {
    std::vector<std::string> after_trial, after_block, after_study;
};

// A between-subject factor: each participant is in one group, whose console options replace the
// conditions' own.
struct BetweenFactor {
    struct Group {
        std::string name;
        ConsoleOptions console;
    };
    std::string name;
    std::vector<Group> groups;  // 2 .. 8
};

struct StudyProtocol {
    std::string name;  // 1-64 of [a-z0-9_-]
    std::string title, consent, instructions;
    std::uint64_t seed = 0;  // deals the within-subject orders (trial_order.hpp)
    std::vector<StudyCondition> conditions;
    std::vector<int> training;  // conditions flown first, in order, outside the analysis
    std::vector<StudyBlock> blocks;
    Questionnaires questionnaires;
    std::vector<Form> forms;
    std::vector<FormItem> demographics;  // asked with the consent; none unless the protocol asks
    std::optional<BetweenFactor> between;
    std::string hash;  // of the protocol's canonical JSON, 16 hex digits: stored with every trial
};

// `source` names the text in errors (a file name).
StudyProtocol parse_study(std::string_view json_text, std::string_view source = "study");
StudyProtocol load_study(const std::string& path);

}  // namespace server
