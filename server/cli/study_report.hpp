#pragma once
// `swarmpilot study report ID --out DIR`: an HTML page of a study, readable offline (no script,
// the figures inline as SVG): its participants and trials, and per condition the means with 95 %
// confidence intervals of success, completion time, contacts and raw TLX, as a table and as
// interval plots (study/condition_summary.hpp says how the intervals are made).
#include <filesystem>
#include <vector>

#include "db/study_store.hpp"
#include "study/study_export.hpp"

namespace server {

// Writes DIR/index.html; returns its path.
std::filesystem::path write_study_report(const std::filesystem::path& dir,
                                         const db::StudyRecord& study,
                                         const StudyProtocol& protocol,
                                         const std::vector<TrialData>& data);

}  // namespace server
