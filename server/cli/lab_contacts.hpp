#pragma once
// The lab's account of robot contacts (sim/contact_causes.hpp): every contact that began in a set
// of runs, tallied by cause and by place, as a CSV of the contacts and a table.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/experiments.hpp"

namespace server {

// A named part of the world where contacts are counted apart ("lower room"); a contact in none
// of them is counted under `elsewhere`.
struct Place {
    std::string name;
    sim::Box box;
};

class ContactTally {
public:
    ContactTally(std::vector<Place> places, std::string elsewhere);
    // Adds every contact of `run`, labelled with `condition` (e.g. the failed links) in the CSV.
    void add(const sim::ManoeuvreRun& run, const std::string& condition);

    std::uint64_t total() const { return total_; }
    std::uint64_t of(sim::ContactCause cause) const;
    // Contacts by cause, as "obstacle 21, command 41, ..." for a table cell, per run.
    std::string by_cause_per_run(int runs) const;
    // Rows of (place, contacts, share, then each cause's share): where the model breaks.
    std::vector<std::vector<std::string>> place_rows() const;
    static std::vector<std::string> place_header();
    // condition,seed,tick,t_s,robot_a,robot_b,x,y,place,rule_a,rule_b,commanded_a,commanded_b,
    // zone_scale,cause
    void write_csv(const std::filesystem::path& path) const;

private:
    std::size_t place_of(const sim::Vec2& p) const;

    std::vector<Place> places_;  // the last entry is `elsewhere`, with an empty box
    std::vector<std::array<std::uint64_t, sim::kContactCauses>> counts_;  // by place, by cause
    std::uint64_t total_ = 0;
    std::string csv_;
};

// A paragraph for index.html on the paper's "each robot maintains a minimum distance to others
// at all times" against what `tally` found over `runs` runs of `what`.
std::string minimum_distance_finding(const ContactTally& tally, int runs, const std::string& what);

}  // namespace server
