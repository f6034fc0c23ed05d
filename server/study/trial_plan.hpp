#pragma once
// The trials one participant flies, in order: the training conditions as listed, then each block
// in turn, its conditions in the participant's Williams row (trial_order.hpp) or as listed, the
// whole row flown `repetitions` times. Stored with the participant as JSON, so that a change of
// the dealing rule never reorders someone who has begun; the experimenter may replace it before
// the first trial with another order of the same trials.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "study/study_protocol.hpp"

namespace server {

struct PlannedTrial {
    int condition = 0;   // index into StudyProtocol::conditions
    std::string block;   // the block's name, "training" for a training trial
    int repetition = 1;  // 1 .. the block's repetitions
    bool training = false;
};

// The plan of the participant who joined `ordinal`-th (from 0).
std::vector<PlannedTrial> trial_plan(const StudyProtocol& protocol, std::int64_t ordinal);

// [{"condition": NAME, "block": NAME, "repetition": N, "training": BOOL}, ...]
std::string plan_json(const StudyProtocol& protocol, const std::vector<PlannedTrial>& plan);

// Reads a plan back. `expected`: when given, the plan must hold exactly its trials, block by
// block, training first (an override may reorder a block's trials, nothing else). Throws
// StudyError naming the entry.
std::vector<PlannedTrial> parse_plan(const StudyProtocol& protocol, std::string_view json_text,
                                     const std::vector<PlannedTrial>* expected = nullptr);

}  // namespace server
