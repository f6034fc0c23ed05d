#include "study/study_codebook.hpp"

#include <vector>

#include "study/study_export.hpp"

namespace server {
namespace {

struct Column {
    const char* column;
    const char* meaning;
    const char* unit;
    const char* range;
    const char* source;
    bool required;
};

const std::vector<Column>& trial_key_columns() {
    static const std::vector<Column> columns = {
        {"participant", "pseudonymous participant id", "", "1-64 of A-Za-z0-9_-", "join", true},
        {"group", "between-subject group (empty without a between factor)", "",
         "the protocol's "
         "groups",
         "least-filled assignment", false},
        {"trial_id", "the attempt's id in the store", "", ">= 1", "store", true},
        {"position", "the trial's place in the participant's plan", "", ">= 1", "plan", true},
        {"attempt", "1, then 2.. when the position was flown again after an abort", "", ">= 1",
         "store", true},
        {"block", "the block's name, training for a training trial", "", "the protocol's blocks",
         "plan", true},
        {"repetition", "which repetition of the block", "", "1-10", "plan", true},
        {"condition", "the condition flown", "", "the protocol's conditions", "plan", true},
        {"training", "1 for a training trial (outside the analysis)", "", "0 or 1", "plan", true},
        {"state",
         "done (ended by its end rule), aborted (by the experimenter, kept), interrupted (the "
         "server stopped or the participant left), redone (done, then flown again at the "
         "experimenter's word), flying",
         "", "done, aborted, interrupted, redone, flying", "store", true},
    };
    return columns;
}

const std::vector<Column>& measure_columns() {
    static const std::vector<Column> columns = {
        {"success", "every robot in the goal within the time limit", "", "0 or 1", "replay", true},
        {"completion_time_s", "simulated time when every robot was in the goal (empty: never)", "s",
         ">= 0", "replay", false},
        {"duration_s", "simulated time the trial lasted", "s", ">= 0", "replay", true},
        {"robots", "swarm size", "robots", ">= 1", "scenario", true},
        {"robots_in_goal", "robots in the goal at the end", "robots", "0 .. robots", "replay",
         true},
        {"robot_contacts", "robot-robot contacts that began", "contacts", ">= 0", "replay", true},
        {"wall_contacts", "robot-wall contacts that began", "contacts", ">= 0", "replay", true},
        {"least_group_fraction", "the largest group's share of the swarm, least over the ticks", "",
         "0-1", "replay", true},
        {"mean_group_fraction", "the largest group's share, mean over the ticks", "", "0-1",
         "replay", true},
        {"final_group_fraction", "the largest group's share at the end", "", "0-1", "replay", true},
        {"path_deviation_m",
         "mean distance of the centroid from the scenario's route (0 without "
         "one)",
         "m", ">= 0", "replay", true},
        {"path_length_m", "length of the centroid's path", "m", ">= 0", "replay", true},
        {"heading_commands", "commands that turned the swarm (keys, gamepad, click-to-go)",
         "commands", ">= 0", "recorded commands", true},
        {"go_to_targets", "click-to-go targets the pilot set (it steers by turns, counted above)",
         "targets", ">= 0", "recorded events", true},
        {"speed_commands", "commands that changed the speed", "commands", ">= 0",
         "recorded commands", true},
        {"zone_commands", "commands that scaled the zones", "commands", ">= 0", "recorded commands",
         true},
        {"links_down_s", "time with at least one robot's link down", "s", ">= 0", "replay", true},
        {"under_loss_s", "time with a lossy radio", "s", ">= 0", "replay", true},
        {"mean_mu", "the fuzzy weight mu (eq. 9), mean over robots and ticks", "", "0-1", "replay",
         true},
        {"verified", "1 when the replay matched every stored state hash", "", "0 or 1", "replay",
         true},
    };
    return columns;
}

void add(std::string& out, const char* file, const Column& c) {
    out += std::string(file) + "," + c.column + "," + csv_cell(c.meaning) + "," + csv_cell(c.unit) +
           "," + csv_cell(c.range) + "," + csv_cell(c.source) + "," + (c.required ? "1" : "0") +
           "\n";
}

}  // namespace

std::string study_codebook() {
    std::string out = "file,column,meaning,unit,range,source,required\n";
    const Column tlx = {"nasa_tlx",
                        "raw NASA-TLX after the trial: mean of six subscales (empty: "
                        "not asked or not answered)",
                        "",
                        "0-100",
                        "answers",
                        false};
    for (const auto& c : trial_key_columns())
        add(out, "trials_wide.csv", c);
    const std::vector<Column> wide = {
        {"end_reason", "why it ended: goal, time_limit, aborted, interrupted (empty: flying)", "",
         "goal, time_limit, aborted, interrupted", "store", false},
        {"abort_reason", "the experimenter's reason for an abort or a redo", "", "text", "store",
         false},
        {"started_at", "when the trial began", "UTC", "ISO 8601", "store", true},
        {"ended_at", "when it ended (empty: flying)", "UTC", "ISO 8601", "store", false},
        {"protocol_hash", "the protocol's hash when it was flown", "", "16 hex digits", "store",
         true},
        {"session_id",
         "its recorded session (the review page /#/sessions/ID, the CSV and MCAP "
         "exports); empty when none was recorded",
         "", ">= 1", "store", false}};
    for (const auto& c : wide)
        add(out, "trials_wide.csv", c);
    for (const auto& c : measure_columns()) {
        Column optional = c;
        optional.required = false;  // empty when the trial has no session
        add(out, "trials_wide.csv", optional);
    }
    add(out, "trials_wide.csv", tlx);
    const std::vector<Column> awareness = {
        {"sa_probes", "situation-awareness probes answered during the trial (empty: none)",
         "probes", "1-10", "answers", false},
        {"sa_cut_off_error",
         "mean |answered - true| count of robots cut off from the swarm (outside its largest "
         "group), over the probes that asked it",
         "robots", ">= 0", "answers", false},
        {"sa_centre_error_m",
         "mean distance from the clicked to the true centre of the swarm (its robots' mean "
         "position), over the probes that asked it",
         "m", ">= 0", "answers", false}};
    for (const auto& c : awareness)
        add(out, "trials_wide.csv", c);
    for (const auto& c : trial_key_columns())
        add(out, "trials_long.csv", c);
    add(out, "trials_long.csv",
        {"measure",
         "a measure's name: a measure column of trials_wide.csv, nasa_tlx, or an sa_ column", "",
         "see trials_wide.csv", "replay, answers", true});
    add(out, "trials_long.csv",
        {"value", "the measure's value, in the unit of its trials_wide.csv column", "", "", "",
         true});
    const std::vector<Column> participants = {
        {"participant", "pseudonymous participant id", "", "1-64 of A-Za-z0-9_-", "join", true},
        {"ordinal", "the order in which they joined (their Williams row)", "", ">= 1", "store",
         true},
        {"group", "between-subject group (empty without a between factor)", "", "", "store", false},
        {"consent_at", "when they consented (empty: not yet)", "UTC", "ISO 8601", "consent", false},
        {"completed_at", "when they finished the last trial (empty: not yet)", "UTC", "ISO 8601",
         "store", false},
        {"created_at", "when they joined", "UTC", "ISO 8601", "store", true}};
    for (const auto& c : participants)
        add(out, "participants.csv", c);
    const std::vector<Column> answers = {
        {"participant", "pseudonymous participant id", "", "", "join", true},
        {"scope", "when it was asked: trial:ID (a trial_id), block:NAME, study or demographics", "",
         "", "questionnaire", true},
        {"questionnaire",
         "nasa_tlx, sus, a form of the protocol, demographics, or sa_probe_N (the trial's Nth "
         "situation-awareness probe: its items are tick, cut_off, cut_off_truth, cut_off_error, "
         "centre_x, centre_y, centre_truth_x, centre_truth_y, centre_error_m; m and robots)",
         "", "", "protocol", true},
        {"item", "the item's id (studies/README.md)", "", "", "protocol", true},
        {"value",
         "the answer: TLX 0-100 in steps of 5, SUS and Likert 1..points, a number, or "
         "a choice's index from 0",
         "", "", "participant", true},
        {"answered_at", "when it was answered", "UTC", "ISO 8601", "participant", true}};
    for (const auto& c : answers)
        add(out, "answers.csv", c);
    return out;
}

}  // namespace server
