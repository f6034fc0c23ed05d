#pragma once
// A study's data for statistics, written as files (`swarmpilot study export`, and over HTTP for
// the experimenter): every trial's measures computed again from its recorded session
// (review/session_measures.hpp, so equal to `swarmpilot run` of the same scenario, seed and
// commands), in a long table (participant x trial x measure) and a wide one (a row a trial), the
// participants, the questionnaire answers item by item, a codebook of every column, and the
// protocol as created. CSV is RFC 4180 with a header row; an empty cell is a missing value (the
// codebook says which columns may have one).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "db/session_store.hpp"
#include "db/study_store.hpp"
#include "study/study_protocol.hpp"

namespace server {

// One trial with its measures; `measures` empty when it has no recorded session (an attempt that
// was interrupted before its mission started).
struct TrialData {
    db::ParticipantRecord participant;
    db::TrialRecord trial;
    std::string condition, block;
    int repetition = 1;
    bool training = false;
    std::map<std::string, double> measures;
    std::optional<double> tlx;  // the raw TLX answered after it, when the protocol asks for one
    // Its situation-awareness probes, by awareness_names(): how many were answered and the mean
    // errors of those that asked each item; empty without probes.
    std::map<std::string, double> awareness;
};

// "sa_probes", "sa_cut_off_error", "sa_centre_error_m": the wide table's last columns.
const std::vector<std::string>& awareness_names();

// Every trial of `study`, measured. `progress(done, total)` after each trial.
std::vector<TrialData> study_data(
    db::SessionStore& sessions, db::StudyStore& studies, const db::StudyRecord& study,
    const StudyProtocol& protocol,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

// The measures' names, in the order of the wide table's columns.
const std::vector<std::string>& measure_names();

// The export's files as (name, text): those write_study_export() writes.
std::vector<std::pair<std::string, std::string>> study_export_files(
    db::StudyStore& studies, const db::StudyRecord& study, const StudyProtocol& protocol,
    const std::vector<TrialData>& data);

// Writes trials_long.csv, trials_wide.csv, participants.csv, answers.csv, codebook.csv and
// protocol.json into `dir` (created when missing); returns the files' names. Each file goes
// through a temporary and a rename, so a reader never sees a part.
std::vector<std::string> write_study_export(const std::filesystem::path& dir,
                                            db::StudyStore& studies, const db::StudyRecord& study,
                                            const StudyProtocol& protocol,
                                            const std::vector<TrialData>& data);

// RFC 4180: quoted when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& text);

}  // namespace server
