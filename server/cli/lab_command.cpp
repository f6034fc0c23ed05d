#include "cli/lab_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/lab_comms.hpp"
#include "cli/lab_contacts.hpp"
#include "cli/lab_couzin.hpp"
#include "cli/lab_report.hpp"
#include "cli/run_output.hpp"
#include "cli/svg_plot.hpp"
#include "sim/experiments.hpp"

namespace server {
namespace {

namespace fs = std::filesystem;

constexpr double kPx = 9;  // pixels per metre in the maps

// A map panel of `world` with the robots' paths, optionally the route, at (0, top).
void draw_map(Svg& svg, double top, const sim::Scenario& scenario,
              const std::vector<std::vector<sim::Vec2>>& paths, bool route_only,
              const std::string& title) {
    const sim::Box& b = scenario.world.bounds;
    const PlotArea f{b.x0, b.x1, b.y0, b.y1, 60, top + 24, b.width() * kPx, b.height() * kPx};
    svg.text(f.left + f.width / 2, top + 16, title, 13, "middle", "font-weight=\"bold\"");
    svg.world(f, scenario.world);
    if (scenario.goal) {
        const sim::Box& g = *scenario.goal;
        svg.rect(f.px(g.x0), f.py(g.y1), g.width() * kPx, g.height() * kPx, "#2ca02c", "none",
                 0.12);
    }
    std::vector<sim::Vec2> route;
    for (const auto& w : scenario.route)
        route.push_back(w.position);
    if (route_only) {
        svg.polyline(f, route, "#d62728", 2.5);
        svg.arrow_head(f, route, "#d62728");
    } else {
        svg.polyline(f, route, "#999", 1, "5 4");
        for (std::size_t i = 0; i < paths.size(); ++i) {
            svg.polyline(f, paths[i], palette(i), 1.2);
            svg.arrow_head(f, paths[i], palette(i));
        }
    }
    svg.axes(f, "x (m)", "y (m)", 4);
    if (route_only) {
        svg.legend(f.left + f.width + 8 - 150, f.top + 16, {{"#d62728", "desired path"}});
    } else {
        svg.legend(f.left + 8, f.top + 16,
                   {{"#999", "route (dashed)"},
                    {"#2ca02c", "goal (shaded)"},
                    {palette(0), "one colour a robot, arrow: last heading"}});
    }
}

void write_paths_csv(const fs::path& path, const std::vector<sim::ManoeuvreRun>& runs, double dt,
                     int sample_every) {
    std::ostringstream csv;
    csv << "failed_links,seed,robot,t_s,x,y\n";
    for (const auto& run : runs) {
        for (std::size_t i = 0; i < run.paths.size(); ++i) {
            for (std::size_t k = 0; k < run.paths[i].size(); ++k) {
                csv << run.failed_links << "," << run.seed << "," << i << ","
                    << fmt(static_cast<double>(k) * sample_every * dt, 3) << ","
                    << fmt(run.paths[i][k].x(), 3) << "," << fmt(run.paths[i][k].y(), 3) << "\n";
            }
        }
    }
    write_text_file(path, csv.str());
}

// The per-run CSV columns of contacts by cause, and their values for `run`.
std::string contact_cause_columns() {
    std::string columns;
    for (std::size_t c = 0; c < sim::kContactCauses; ++c) {
        std::string name = sim::contact_cause_name(static_cast<sim::ContactCause>(c));
        std::replace(name.begin(), name.end(), '/', '_');
        columns += (c ? ",contacts_" : "contacts_") + name;
    }
    return columns;
}

std::string contact_cause_values(const sim::ManoeuvreRun& run) {
    std::string values;
    for (std::size_t c = 0; c < sim::kContactCauses; ++c)
        values += (c ? "," : "") + std::to_string(run.report.contacts_by_cause[c]);
    return values;
}

// Fig. 5: writes its CSV and SVG into `out`, prints its table, returns its part of index.html.
std::string fig5(const LabArgs& args, const fs::path& out) {
    const sim::Scenario scenario = sim::load_scenario("zigzag");
    const std::vector<sim::Box> rooms = {{0, 0, 40, 20}, {0, 40, 40, 60}};
    ContactTally contacts({{"lower room", rooms[0]}, {"upper room", rooms[1]}}, "corridor");
    std::vector<sim::ManoeuvreRun> runs;
    std::ostringstream csv;
    csv << "seed,success,time_to_goal_s,wall_contacts,robot_contacts,rooms_covered_m2,"
           "robots_lost,"
        << contact_cause_columns() << "\n";
    int successes = 0;
    double time_sum = 0, wall_contacts = 0, robot_contacts = 0, covered = 0, lost = 0;
    for (int seed = args.first_seed; seed < args.first_seed + args.seeds; ++seed) {
        progress("fig5 seed", seed - args.first_seed + 1, args.seeds);
        auto run =
            sim::run_manoeuvre(scenario, static_cast<std::uint64_t>(seed), 0, kMaxTicks, 10, rooms);
        successes += run.report.goal_reached;
        time_sum += run.report.goal_reached ? run.time_to_goal_s : 0;
        wall_contacts += static_cast<double>(run.report.wall_contacts);
        robot_contacts += static_cast<double>(run.report.robot_contacts);
        covered += run.rooms_covered_m2;
        lost += static_cast<double>(run.lost.size());
        csv << seed << "," << run.report.goal_reached << "," << fmt(run.time_to_goal_s, 1) << ","
            << run.report.wall_contacts << "," << run.report.robot_contacts << ","
            << fmt(run.rooms_covered_m2, 1) << "," << run.lost.size() << ","
            << contact_cause_values(run) << "\n";
        contacts.add(run, "0");
        runs.push_back(std::move(run));
    }
    write_text_file(out / "fig5.csv", csv.str());
    write_paths_csv(out / "fig5_trajectories.csv", {runs.front()}, scenario.dt, 10);
    Svg svg(40 * kPx + 100, 60 * kPx + 70);
    draw_map(svg, 0, scenario, runs.front().paths, false,
             "Fig. 5: 10 robots through the zigzag corridor (seed " +
                 std::to_string(args.first_seed) + ")");
    write_text_file(out / "fig5.svg", svg.str());

    contacts.write_csv(out / "fig5_contacts.csv");
    const std::vector<std::string> header = {"seeds",
                                             "success",
                                             "mean time (s)",
                                             "robots lost/run",
                                             "wall contacts/run",
                                             "robot contacts/run (pairs)",
                                             "robot contacts/run by cause",
                                             "rooms covered (m2)"};
    const std::vector<std::vector<std::string>> rows = {
        {seed_range(args), std::to_string(successes) + "/" + std::to_string(args.seeds),
         successes ? fmt(time_sum / successes, 1) : "-", fmt(lost / args.seeds, 2),
         fmt(wall_contacts / args.seeds, 1), fmt(robot_contacts / args.seeds, 1),
         contacts.by_cause_per_run(args.seeds), fmt(covered / args.seeds, 1)}};
    print_table("fig5 (zigzag, route pilot)", header, rows);
    print_table("fig5 robot contacts by place and cause (seeds " + seed_range(args) + ")",
                ContactTally::place_header(), contacts.place_rows());
    return {"<h2>Fig. 5: manoeuvring through a narrow corridor</h2><img src=\"fig5.svg\">" +
            html_table(header, rows) + "<h3>Where and why robots touch</h3>" +
            html_table(ContactTally::place_header(), contacts.place_rows()) +
            minimum_distance_finding(contacts, args.seeds,
                                     "the zigzag runs at the route's zone schedule") +
            "<p>Data: fig5.csv, fig5_trajectories.csv, fig5_contacts.csv</p>"};
}

// Fig. 6: writes its CSV and SVG into `out`, prints its table, returns its part of index.html.
std::string fig6(const LabArgs& args, const fs::path& out) {
    const sim::Scenario scenario = sim::load_scenario("two_obstacles");
    std::ostringstream csv;
    csv << "failed_links,seed,success,time_to_goal_s,path_deviation_m,wall_contacts,"
           "robot_contacts,robots_lost,"
        << contact_cause_columns() << "\n";
    ContactTally all_contacts({}, "room");
    std::vector<std::vector<std::string>> rows;
    std::vector<sim::ManoeuvreRun> first_runs;
    const std::vector<int> failures = {0, 5, 8, 9};
    for (int failed : failures) {
        int successes = 0;
        double deviation = 0, time_sum = 0, wall_contacts = 0, robot_contacts = 0, lost = 0;
        ContactTally contacts({}, "room");
        for (int seed = args.first_seed; seed < args.first_seed + args.seeds; ++seed) {
            progress("fig6 failed links " + std::to_string(failed) + ", seed",
                     seed - args.first_seed + 1, args.seeds);
            auto run = sim::run_manoeuvre(scenario, static_cast<std::uint64_t>(seed), failed,
                                          kMaxTicks, 10);
            successes += run.report.goal_reached;
            deviation += run.report.path_deviation_m / args.seeds;
            time_sum += run.report.goal_reached ? run.time_to_goal_s : 0;
            wall_contacts += static_cast<double>(run.report.wall_contacts) / args.seeds;
            robot_contacts += static_cast<double>(run.report.robot_contacts) / args.seeds;
            lost += static_cast<double>(run.lost.size()) / args.seeds;
            contacts.add(run, std::to_string(failed));
            all_contacts.add(run, std::to_string(failed));
            csv << failed << "," << seed << "," << run.report.goal_reached << ","
                << fmt(run.time_to_goal_s, 1) << "," << fmt(run.report.path_deviation_m, 3) << ","
                << run.report.wall_contacts << "," << run.report.robot_contacts << ","
                << run.lost.size() << "," << contact_cause_values(run) << "\n";
            if (seed == args.first_seed)
                first_runs.push_back(std::move(run));
        }
        rows.push_back({std::to_string(failed) + "/10",
                        std::to_string(successes) + "/" + std::to_string(args.seeds),
                        fmt(deviation, 2), successes ? fmt(time_sum / successes, 1) : "-",
                        fmt(lost, 2), fmt(wall_contacts, 1), fmt(robot_contacts, 1),
                        contacts.by_cause_per_run(args.seeds)});
    }
    write_text_file(out / "fig6.csv", csv.str());
    all_contacts.write_csv(out / "fig6_contacts.csv");
    write_paths_csv(out / "fig6_trajectories.csv", first_runs, scenario.dt, 10);
    const double panel = 40 * kPx + 70;
    Svg svg(40 * kPx + 100, panel * 5);
    draw_map(svg, 0, scenario, {}, true, "Desired manoeuvre");
    for (std::size_t k = 0; k < first_runs.size(); ++k) {
        draw_map(svg, panel * static_cast<double>(k + 1), scenario, first_runs[k].paths, false,
                 std::to_string(failures[k]) + " of 10 links failed (seed " +
                     std::to_string(args.first_seed) + ")");
    }
    write_text_file(out / "fig6.svg", svg.str());
    const std::vector<std::string> header = {"links failed",
                                             "success",
                                             "path deviation (m)",
                                             "mean time (s)",
                                             "robots lost/run",
                                             "wall contacts/run",
                                             "robot contacts/run (pairs)",
                                             "robot contacts/run by cause"};
    print_table("fig6 (two_obstacles, route pilot, seeds " + seed_range(args) + ")", header, rows);
    return {"<h2>Fig. 6: robustness to communication failures</h2><img src=\"fig6.svg\">" +
            html_table(header, rows) +
            minimum_distance_finding(all_contacts, args.seeds * static_cast<int>(failures.size()),
                                     "the two_obstacles runs (all four conditions)") +
            "<p>Data: fig6.csv, fig6_trajectories.csv, fig6_contacts.csv</p>"};
}

// One Fig. 7 panel: mu (left axis) and a distance (right axis) over time, forced times shaded.
void draw_trace(Svg& svg, double top, const sim::Fig7Result& r, bool obstacle,
                const std::string& title) {
    const double t_end = r.trace.back().t;
    double d_max = 0;
    for (const auto& p : r.trace)
        d_max = std::max(d_max, obstacle ? p.d_o : p.d_n);
    const PlotArea f{0, t_end, 0, 1.0, 70, top + 30, 620, 200};
    const PlotArea fd{0, t_end, 0, std::ceil(d_max), 70, top + 30, 620, 200};
    svg.text(f.left + f.width / 2, top + 18, title, 13, "middle", "font-weight=\"bold\"");
    for (std::size_t k = 0; k < r.trace.size(); ++k) {
        if (r.trace[k].forced) {
            const double dt = k + 1 < r.trace.size() ? r.trace[k + 1].t - r.trace[k].t : 0;
            svg.rect(f.px(r.trace[k].t), f.top, dt / t_end * f.width + 0.5, f.height, "#ffd27f",
                     "none", 0.5);
        }
    }
    std::vector<sim::Vec2> mu, d;
    for (const auto& p : r.trace) {
        mu.emplace_back(p.t, p.mu);
        d.emplace_back(p.t, obstacle ? p.d_o : p.d_n);
    }
    svg.polyline(fd, d, "#1f77b4", 1.5);
    svg.polyline(f, mu, "#d62728", 1.8);
    svg.axes(f, "time (s)", "mu", 5);
    svg.right_axis(
        fd, obstacle ? "d_O, distance to obstacle (m)" : "d_N, mean distance to 4 nearest (m)");
    svg.legend(
        f.left + 10, f.top + 14,
        {{"#d62728", "mu (fuzzy weight of the operator's angle)"},
         {"#1f77b4", obstacle ? "d_O (m)" : "d_N (m)"},
         {"#ffd27f", obstacle ? "driven toward the obstacle" : "driven away from the swarm"}});
}

void write_trace_csv(const fs::path& path, const sim::Fig7Result& r) {
    std::ostringstream csv;
    csv << "t_s,mu,d_n_m,d_o_m,forced\n";
    for (const auto& p : r.trace) {
        csv << fmt(p.t, 3) << "," << fmt(p.mu, 5) << "," << fmt(p.d_n, 4) << "," << fmt(p.d_o, 4)
            << "," << p.forced << "\n";
    }
    write_text_file(path, csv.str());
}

// Fig. 7: writes its CSV and SVG into `out`, prints its table, returns its part of index.html.
std::string fig7(const LabArgs&, const fs::path& out) {
    progress("fig7 run", 1, 2);
    const auto a = sim::fig7_separation(1);
    progress("fig7 run", 2, 2);
    const auto b = sim::fig7_obstacle(1);
    write_trace_csv(out / "fig7a.csv", a);
    write_trace_csv(out / "fig7b.csv", b);
    Svg svg(800, 560);
    draw_trace(svg, 0, a, false, "Fig. 7a: a robot separated from the swarm twice");
    draw_trace(svg, 280, b, true, "Fig. 7b: a robot driven toward an obstacle");
    write_text_file(out / "fig7.svg", svg.str());
    const std::vector<std::string> header = {"case", "mean mu before", "mean mu during"};
    const std::vector<std::vector<std::string>> rows = {
        {"(a) separated", fmt(a.mu_before, 3), fmt(a.mu_during, 3)},
        {"(b) near obstacle", fmt(b.mu_before, 3), fmt(b.mu_during, 3)}};
    print_table(
        "fig7 (seed 1; before: 5 s before; during: the farthest half of each separation, "
        "or within 1 m of the obstacle)",
        header, rows);
    return {"<h2>Fig. 7: the fuzzy controller's response</h2><img src=\"fig7.svg\">" +
            html_table(header, rows) + "<p>Data: fig7a.csv, fig7b.csv</p>"};
}

int run_lab(const LabArgs& args) {
    try {
        const fs::path out(args.out);
        fs::create_directories(out);
        std::vector<std::string> sections;
        const bool all = args.experiment == "all";
        if (all || args.experiment == "fig5")
            sections.push_back(fig5(args, out));
        if (all || args.experiment == "fig6")
            sections.push_back(fig6(args, out));
        if (all || args.experiment == "fig7")
            sections.push_back(fig7(args, out));
        if (all || args.experiment == "couzin")
            sections.push_back(couzin_experiment(args, out));
        if (all || args.experiment == "comms")
            sections.push_back(comms_experiment(args, out));
        std::string html =
            "<!doctype html><html><head><meta charset=\"utf-8\"><title>swarmpilot lab</title>"
            "<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto}"
            "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
            "padding:4px 8px}img{max-width:100%}</style></head><body><h1>swarmpilot lab</h1>"
            "<p>Seeds " +
            seed_range(args) + ". Rerun: <code>swarmpilot lab " + args.experiment +
            " --first-seed " + std::to_string(args.first_seed) + " --seeds " +
            std::to_string(args.seeds) + "</code></p>";
        for (const auto& s : sections)
            html += s;
        write_text_file(out / "index.html", html + "</body></html>\n");
        std::cerr << "swarmpilot lab: wrote " << (out / "index.html").string() << "\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot lab: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace

void add_lab_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<LabArgs>();
    auto* cmd =
        app.add_subcommand("lab", "Rerun the paper's experiments into CSV, SVG and index.html");
    cmd->add_option("experiment", args->experiment, "fig5, fig6, fig7, couzin, comms or all")
        ->required()
        ->check(CLI::IsMember({"fig5", "fig6", "fig7", "couzin", "comms", "all"}));
    cmd->add_option("--seeds", args->seeds,
                    "Seeds per condition (couzin uses one seed per 5 of these)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--first-seed", args->first_seed,
                    "The first seed: tune on 1-20, report on held-out seeds such as 101-130")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    cmd->add_option("--couzin-step", args->couzin_step,
                    "Grid step of the Couzin sweep over d_ro and d_ra, 0-15 m")
        ->check(CLI::Range(1.0, 15.0))
        ->capture_default_str();
    cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
    cmd->callback([&run, args] { run = [args] { return run_lab(*args); }; });
}

}  // namespace server
