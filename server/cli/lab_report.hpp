#pragma once
// What every experiment of `swarmpilot lab` shares: its arguments, number formatting, progress
// lines on stderr and the tables it prints and puts in index.html.
#include <cstdint>
#include <string>
#include <vector>

namespace server {

struct LabArgs {
    std::string experiment;
    int seeds = 10;
    int first_seed = 1;  // the seeds are first_seed .. first_seed + seeds - 1
    double couzin_step = 3.0;
    std::string out = "lab-out";
};

// 400 s at dt 1/30: a manoeuvre that is not in its goal by then gave up.
inline constexpr std::uint64_t kMaxTicks = 12000;

// "101-130": the seeds a run of the lab uses, for its tables.
std::string seed_range(const LabArgs& args);

// `v` with `digits` decimals.
std::string fmt(double v, int digits = 2);

// "swarmpilot lab: WHAT DONE/TOTAL" on stderr.
void progress(const std::string& what, int done, int total);

std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows);

// The table on stdout under `title`, each column as wide as its widest cell.
void print_table(const std::string& title, const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows);

}  // namespace server
