#include "cli/lab_couzin.hpp"

#include <algorithm>
#include <sstream>

#include "cli/run_output.hpp"
#include "cli/svg_plot.hpp"
#include "sim/experiments.hpp"

namespace server {
namespace {

namespace fs = std::filesystem;

// Couzin's phase diagram at four points, under each reading of the combination: which one
// reproduces the states that Couzin et al. (2002) report there.
using sim::CollectiveState;
struct CouzinProbe {
    double d_ro, d_ra;
    const char* expected;             // as Couzin et al. name it there
    CollectiveState state, or_state;  // the states that count as it
};
constexpr CouzinProbe kCouzinProbes[] = {
    {0, 14, "swarm", CollectiveState::swarm, CollectiveState::swarm},
    {2, 14, "torus", CollectiveState::torus, CollectiveState::torus},
    {10, 10, "parallel", CollectiveState::dynamic_parallel, CollectiveState::highly_parallel},
    {15, 3, "highly parallel", CollectiveState::highly_parallel, CollectiveState::highly_parallel}};

bool as_couzin(CollectiveState state, const CouzinProbe& probe) {
    return state == probe.state || state == probe.or_state;
}

// The heat map's label of a cell.
const char* abbreviation(CollectiveState state) {
    switch (state) {
        case CollectiveState::swarm:
            return "S";
        case CollectiveState::torus:
            return "T";
        case CollectiveState::dynamic_parallel:
            return "DP";
        case CollectiveState::highly_parallel:
            return "HP";
    }
    return "";
}

struct CouzinReading {
    sim::Combination combination;
    const char* name;  // the scenario's swarm.combine
};
constexpr CouzinReading kCouzinReadings[] = {
    {sim::Combination::couzin_sums, "couzin_sums"},
    {sim::Combination::couzin_unit_terms, "couzin_unit_terms"},
    {sim::Combination::paper, "paper"}};

std::string couzin_readings(const LabArgs& args, const fs::path& out) {
    const int seeds = std::clamp((args.seeds + 2) / 3, 1, 4);  // 4 from --seeds 10 on
    std::ostringstream csv;
    csv << "reading,d_ro_m,d_ra_m,expected,polarization,angular_momentum,state\n";
    std::vector<std::vector<std::string>> rows;
    int done = 0;
    for (const auto& reading : kCouzinReadings) {
        int matches = 0;
        for (const auto& probe : kCouzinProbes) {
            progress("couzin reading", ++done, 12);
            const auto c =
                sim::couzin_cell(probe.d_ro, probe.d_ra, seeds, 2000, reading.combination,
                                 static_cast<std::uint64_t>(args.first_seed));
            const bool match = as_couzin(c.state, probe);
            matches += match;
            csv << reading.name << "," << probe.d_ro << "," << probe.d_ra << "," << probe.expected
                << "," << fmt(c.polarization, 4) << "," << fmt(c.angular_momentum, 4) << ","
                << sim::collective_state_name(c.state) << "\n";
            rows.push_back(
                {reading.name, fmt(probe.d_ro, 0) + ", " + fmt(probe.d_ra, 0), probe.expected,
                 fmt(c.polarization, 3), fmt(c.angular_momentum, 3),
                 std::string(sim::collective_state_name(c.state)) + (match ? " (as Couzin)" : "")});
        }
        rows.push_back({reading.name, "", "", "", "", std::to_string(matches) + " of 4 as Couzin"});
    }
    write_text_file(out / "couzin_readings.csv", csv.str());
    const std::vector<std::string> header = {"reading", "d_ro, d_ra (m)", "Couzin 2002", "p",
                                             "m",       "state here"};
    const std::string title = "couzin readings (N = 100, seeds " + std::to_string(args.first_seed) +
                              "-" + std::to_string(args.first_seed + seeds - 1) + ")";
    print_table(title, header, rows);
    return "<h3>Which reading of Couzin et al. (2002) reproduces its phases</h3>" +
           html_table(header, rows) + "<p>Data: couzin_readings.csv</p>";
}

// Couzin et al. (2002)'s collective memory: d_ro up from 0 to 15 m and down again at d_ra = 14 m,
// each step from the state the last one left, for both readings of Couzin's combination.
constexpr double kHysteresisDra = 14;
constexpr std::uint64_t kHysteresisTicksPerStep = 1000;  // 100 s at Couzin's dt of 0.1 s

std::string branch_states(const std::vector<sim::HysteresisStep>& steps, bool rising) {
    std::string states;
    for (const auto& h : steps) {
        if (h.rising == rising && h.state == CollectiveState::torus)
            states += (states.empty() ? "" : ", ") + fmt(h.d_ro, 0);
    }
    return states.empty() ? "none" : "at d_ro " + states + " m";
}

std::string couzin_hysteresis(const LabArgs& args, const fs::path& out) {
    const int seeds = (args.seeds + 2) / 3;
    std::ostringstream csv;
    csv << "reading,branch,d_ro_m,d_ra_m,polarization,angular_momentum,state\n";
    const double panel = 300;
    Svg svg(2 * (620 + 40) + 40, panel + 80);
    std::vector<std::vector<std::string>> rows, summary;
    int done = 0;
    for (const auto& reading : {kCouzinReadings[0], kCouzinReadings[1]}) {
        progress("couzin hysteresis reading", ++done, 2);
        const auto steps = sim::couzin_hysteresis(kHysteresisDra, 15, 1, seeds,
                                                  kHysteresisTicksPerStep, reading.combination,
                                                  static_cast<std::uint64_t>(args.first_seed));
        std::vector<sim::Vec2> p_up, p_down, m_up, m_down;
        for (const auto& h : steps) {
            const char* branch = h.rising ? "up" : "down";
            csv << reading.name << "," << branch << "," << h.d_ro << "," << kHysteresisDra << ","
                << fmt(h.polarization, 4) << "," << fmt(h.angular_momentum, 4) << ","
                << sim::collective_state_name(h.state) << "\n";
            rows.push_back({reading.name, branch, fmt(h.d_ro, 0), fmt(h.polarization, 3),
                            fmt(h.angular_momentum, 3), sim::collective_state_name(h.state)});
            (h.rising ? p_up : p_down).emplace_back(h.d_ro, h.polarization);
            (h.rising ? m_up : m_down).emplace_back(h.d_ro, h.angular_momentum);
        }
        summary.push_back({reading.name, branch_states(steps, true), branch_states(steps, false)});
        const double left = 60 + (done - 1) * (620 + 40);
        const PlotArea f{0, 15, 0, 1, left, 40, 580, panel - 20};
        svg.text(left + f.width / 2, 22,
                 std::string(reading.name) + ": d_ra = 14 m, d_ro up (solid) and down (dashed)", 13,
                 "middle", "font-weight=\"bold\"");
        svg.polyline(f, p_up, "#1f77b4", 2);
        svg.polyline(f, p_down, "#1f77b4", 2, "6 4");
        svg.polyline(f, m_up, "#d62728", 2);
        svg.polyline(f, m_down, "#d62728", 2, "6 4");
        svg.axes(f, "delta r_o (m)", "p, m", 5);
        svg.legend(f.left + 10, f.top + 14,
                   {{"#1f77b4", "polarization p"}, {"#d62728", "angular momentum m"}});
    }
    write_text_file(out / "couzin_hysteresis.csv", csv.str());
    write_text_file(out / "couzin_hysteresis.svg", svg.str());
    const std::vector<std::string> header = {"reading", "branch", "d_ro (m)", "p", "m", "state"};
    const std::string seed_text = "seeds " + std::to_string(args.first_seed) + "-" +
                                  std::to_string(args.first_seed + seeds - 1);
    print_table("couzin hysteresis (N = 100, d_ra 14 m, " + seed_text + ")", header, rows);
    const std::vector<std::string> summary_header = {"reading", "torus on the way up",
                                                     "torus on the way down"};
    print_table("couzin hysteresis: where the torus appears", summary_header, summary);
    return "<h3>Collective memory: d_ro raised and lowered again</h3><img "
           "src=\"couzin_hysteresis.svg\"><p>Couzin et al. (2002) find that the group's state "
           "depends on its history: raising the zone of orientation step by step from a swarm and "
           "lowering it back from a parallel group gives different states on the way up and down. "
           "Here d_ra is 14 m, d_ro goes 0, 1, ..., 15 m and back, " +
           std::to_string(kHysteresisTicksPerStep / 10) +
           " s a step, each step continuing from the last one's robots (" + seed_text +
           "; means over the second half of each step).</p>" + html_table(summary_header, summary) +
           html_table(header, rows) + "<p>Data: couzin_hysteresis.csv</p>";
}

}  // namespace

std::string couzin_experiment(const LabArgs& args, const fs::path& out) {
    std::vector<double> steps;
    for (double d = 0; d <= 15.0 + 1e-9; d += args.couzin_step)
        steps.push_back(d);
    const int seeds = std::max(1, (args.seeds + 4) / 5);
    std::vector<sim::CouzinCell> cells;
    std::ostringstream csv;
    csv << "d_ro_m,d_ra_m,polarization,angular_momentum,state\n";
    int done = 0;
    for (double d_ro : steps) {
        for (double d_ra : steps) {
            progress("couzin cell", ++done, static_cast<int>(steps.size() * steps.size()));
            cells.push_back(sim::couzin_cell(d_ro, d_ra, seeds, 2000, sim::Combination::couzin_sums,
                                             static_cast<std::uint64_t>(args.first_seed)));
            const auto& c = cells.back();
            csv << d_ro << "," << d_ra << "," << fmt(c.polarization, 4) << ","
                << fmt(c.angular_momentum, 4) << "," << sim::collective_state_name(c.state) << "\n";
        }
    }
    write_text_file(out / "couzin.csv", csv.str());
    const double cell_px = 52;
    const double side = cell_px * static_cast<double>(steps.size());
    Svg svg(2 * side + 220, side + 110);
    for (int panel = 0; panel < 2; ++panel) {
        const double left = 70 + panel * (side + 90);
        svg.text(left + side / 2, 20, panel == 0 ? "polarization p" : "angular momentum m", 13,
                 "middle", "font-weight=\"bold\"");
        for (std::size_t k = 0; k < cells.size(); ++k) {
            const auto& c = cells[k];
            const double x = left + cell_px * static_cast<double>(k % steps.size());
            const double y = 30 + side - cell_px * static_cast<double>(k / steps.size() + 1);
            const double v = panel == 0 ? c.polarization : c.angular_momentum;
            svg.rect(x, y, cell_px, cell_px, heat(v), "white");
            svg.text(x + cell_px / 2, y + cell_px / 2 - 2, fmt(v, 2), 11);
            svg.text(x + cell_px / 2, y + cell_px / 2 + 12, abbreviation(c.state), 10);
        }
        const double half = args.couzin_step / 2;
        const PlotArea f{-half, 15 + half, -half, 15 + half, left, 30, side, side};
        svg.axes(f, "delta r_a (m)", "delta r_o (m)", 6);
    }
    write_text_file(out / "couzin.svg", svg.str());
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : cells) {
        rows.push_back({fmt(c.d_ro, 0), fmt(c.d_ra, 0), fmt(c.polarization, 3),
                        fmt(c.angular_momentum, 3), sim::collective_state_name(c.state)});
    }
    const std::vector<std::string> header = {"d_ro (m)", "d_ra (m)", "p", "m", "state"};
    print_table(
        "couzin (N = 100, seeds 1-" + std::to_string(seeds) + ", mean over the last 50 s of 200 s)",
        header, rows);
    return {
        "<h2>Couzin et al. (2002): collective states</h2><img src=\"couzin.svg\"><p>S swarm, "
        "T torus, DP dynamic parallel, HP highly parallel (p &lt; 0.5: torus when m &gt; 0.5, "
        "else swarm; p &gt; 0.9: highly parallel; otherwise dynamic parallel). The sweep uses "
        "scenario <code>\"combine\": \"couzin\"</code>, which is Couzin's printed form "
        "(couzin_sums): d_o sums the unit headings in the zone of orientation with the robot's "
        "own, d_a the unit offsets in the zone of attraction, d = (d_o + d_a) / 2 unnormalised, "
        "and neighbours in the zone of repulsion are seen all round. This is a 2-D version of a "
        "3-D model: a disc of perception instead of a sphere, a blind sector of 90 degrees "
        "instead of a cone, turns in the plane, so densities and the torus's shape differ "
        "from the paper's.</p>" +
        html_table(header, rows) + "<p>Data: couzin.csv</p>" + couzin_readings(args, out) +
        couzin_hysteresis(args, out)};
}

}  // namespace server
