#include "cli/lab_comms.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <sstream>
#include <thread>

#include "cli/run_output.hpp"
#include "cli/svg_plot.hpp"
#include "sim/experiments.hpp"

namespace server {
namespace {

namespace fs = std::filesystem;

// One radio to fly a manoeuvre through. `x` is where it sits on its curve: the mean loss, the
// latency in s, or 0 for the reach conditions.
struct Condition {
    std::string family;  // "loss", "latency" or "reach"
    std::string series;  // the curve it belongs to
    double x = 0;
    sim::LinkDef link;
};

// Bursts lose every packet and last 10 commands on average (2/3 s at the pilot's 15 Hz); the
// chance of entering one is what gives the same mean loss as Bernoulli loss `mean`.
sim::PacketLoss bursts_of_mean(double mean) {
    const double leave = 0.1;
    return {0.0, 1.0, leave * mean / (1.0 - mean), leave};
}

// The base stands in the middle of the spawn box, where the operator set the swarm down.
std::vector<Condition> conditions(const sim::Scenario& scenario) {
    const sim::Box& spawn = scenario.swarm.spawn;
    sim::LinkDef perfect;
    perfect.base = {(spawn.x0 + spawn.x1) / 2, (spawn.y0 + spawn.y1) / 2};
    perfect.wall_loss = 0;
    std::vector<Condition> out;
    for (double p : {0.0, 0.3, 0.6, 0.9}) {
        sim::LinkDef link = perfect;
        link.loss.loss_good = p;
        out.push_back({"loss", "bernoulli", p, link});
    }
    for (double p : {0.3, 0.6, 0.9}) {
        sim::LinkDef link = perfect;
        link.loss = bursts_of_mean(p);
        out.push_back({"loss", "bursty", p, link});
    }
    for (double seconds : {0.5, 1.0, 2.0}) {
        sim::LinkDef link = perfect;
        link.uplink.latency_ms = link.downlink.latency_ms = seconds * 1000;
        out.push_back({"latency", "latency each way", seconds, link});
    }
    // 20 m of range, shadowed by every wall: the far end of each route is out of the base's
    // sight, so only the robots can carry commands there.
    sim::LinkDef reach = perfect;
    reach.range_m = 20;
    reach.wall_loss = 1;
    out.push_back({"reach", "20 m no relay", 0, reach});
    reach.relay = sim::RelayDef{6, 50};
    out.push_back({"reach", "20 m relay 6 m", 0, reach});
    return out;
}

struct Outcome {
    int successes = 0;
    double time_sum_s = 0;  // over the successes
    double deviation_sum_m = 0;
    int runs = 0;
    double success_rate() const { return runs ? static_cast<double>(successes) / runs : 0; }
    double mean_deviation() const { return runs ? deviation_sum_m / runs : 0; }
};

struct Job {
    std::size_t scenario, condition;
    int seed;
};

// Every run on every core: they are independent, so the order they finish in changes nothing.
std::vector<std::vector<Outcome>> run_all(const LabArgs& args,
                                          const std::vector<sim::Scenario>& scenarios,
                                          const std::vector<std::vector<Condition>>& conds,
                                          std::ostringstream& csv) {
    std::vector<Job> jobs;
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
        for (std::size_t c = 0; c < conds[s].size(); ++c) {
            for (int seed = args.first_seed; seed < args.first_seed + args.seeds; ++seed)
                jobs.push_back({s, c, seed});
        }
    }
    std::vector<sim::ManoeuvreRun> runs(jobs.size());
    std::atomic<std::size_t> next{0};
    std::atomic<int> done{0};
    std::mutex print;
    auto work = [&] {
        for (std::size_t k = next++; k < jobs.size(); k = next++) {
            sim::Scenario scenario = scenarios[jobs[k].scenario];
            scenario.control.link = conds[jobs[k].scenario][jobs[k].condition].link;
            runs[k] = sim::run_manoeuvre(scenario, static_cast<std::uint64_t>(jobs[k].seed), 0,
                                         kMaxTicks, 1000000);
            const std::lock_guard lock(print);
            progress("comms run", ++done, static_cast<int>(jobs.size()));
        }
    };
    std::vector<std::jthread> workers(std::max(1u, std::thread::hardware_concurrency()));
    for (auto& w : workers)
        w = std::jthread(work);
    workers.clear();  // joins

    std::vector<std::vector<Outcome>> outcomes(scenarios.size());
    for (std::size_t s = 0; s < scenarios.size(); ++s)
        outcomes[s].resize(conds[s].size());
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const Job& j = jobs[k];
        const Condition& c = conds[j.scenario][j.condition];
        const sim::RunReport& r = runs[k].report;
        Outcome& o = outcomes[j.scenario][j.condition];
        ++o.runs;
        o.successes += r.goal_reached;
        o.time_sum_s += r.goal_reached ? runs[k].time_to_goal_s : 0;
        o.deviation_sum_m += r.path_deviation_m;
        csv << scenarios[j.scenario].name << "," << c.family << "," << c.series << ","
            << fmt(c.x, 2) << "," << j.seed << "," << r.goal_reached << ","
            << fmt(runs[k].time_to_goal_s, 1) << "," << fmt(r.path_deviation_m, 3) << "\n";
    }
    return outcomes;
}

// One chart: a value of the outcome against x, a curve per series of `family` (the perfect link,
// x = 0, starts every curve).
void draw_chart(Svg& svg, double left, double top, const std::string& title,
                const std::vector<Condition>& conds, const std::vector<Outcome>& outcomes,
                const std::string& family, const std::string& x_title, double x_max,
                const std::string& y_title, double y_max, double (Outcome::*value)() const) {
    const PlotArea f{0, x_max, 0, y_max, left + 55, top + 28, 300, 170};
    svg.text(left + 205, top + 14, title, 13);
    std::vector<std::pair<std::string, std::string>> legend;
    std::vector<std::string> series;
    for (const Condition& c : conds) {
        if (c.family == family && std::find(series.begin(), series.end(), c.series) == series.end())
            series.push_back(c.series);
    }
    for (std::size_t k = 0; k < series.size(); ++k) {
        std::vector<sim::Vec2> points = {{0, (outcomes[0].*value)()}};  // conds[0]: perfect link
        for (std::size_t c = 1; c < conds.size(); ++c) {
            if (conds[c].series == series[k])
                points.push_back({conds[c].x, (outcomes[c].*value)()});
        }
        svg.polyline(f, points, palette(k), 2);
        legend.push_back({palette(k), series[k]});
    }
    svg.axes(f, x_title, y_title, 5);
    svg.legend(f.left + f.width - 130, f.top + 10, legend);
}

}  // namespace

std::string comms_experiment(const LabArgs& args, const fs::path& out) {
    const std::vector<sim::Scenario> scenarios = {sim::load_scenario("two_obstacles"),
                                                  sim::load_scenario("zigzag")};
    std::vector<std::vector<Condition>> conds;
    for (const auto& s : scenarios)
        conds.push_back(conditions(s));
    std::ostringstream csv;
    csv << "scenario,family,series,x,seed,success,time_to_goal_s,path_deviation_m\n";
    const auto outcomes = run_all(args, scenarios, conds, csv);
    write_text_file(out / "comms.csv", csv.str());

    Svg svg(820, 250 * 2 * scenarios.size() + 10);
    std::string html =
        "<h2>Communication as it fails: loss, bursts, latency, reach</h2>"
        "<img src=\"comms.svg\"><p>The route pilot of Fig. 5 and 6 flies each "
        "manoeuvre through <code>control.link</code>: packet loss alone "
        "(Bernoulli) and in bursts of the same mean (Gilbert-Elliott, bursts of "
        "10 commands), latency both ways (commands act late, the pilot sees the "
        "swarm late), and a 20 m base whose sight the walls block, with and "
        "without relaying. Fig. 6 above is the binary case: links off for the "
        "whole run.</p>";
    const std::vector<std::string> header = {"link", "success", "mean time (s)",
                                             "path deviation (m)"};
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
        const double top = 500.0 * static_cast<double>(s);
        const std::string& name = scenarios[s].name;
        draw_chart(svg, 0, top, name + ": success against loss", conds[s], outcomes[s], "loss",
                   "mean packet loss", 0.9, "success rate", 1.0, &Outcome::success_rate);
        draw_chart(svg, 410, top, name + ": success against latency", conds[s], outcomes[s],
                   "latency", "latency each way (s)", 2.0, "success rate", 1.0,
                   &Outcome::success_rate);
        double deviation_max = 1.0;
        for (const Outcome& o : outcomes[s])
            deviation_max = std::max(deviation_max, std::ceil(o.mean_deviation()));
        draw_chart(svg, 0, top + 250, name + ": path deviation against loss", conds[s], outcomes[s],
                   "loss", "mean packet loss", 0.9, "path deviation (m)", deviation_max,
                   &Outcome::mean_deviation);
        draw_chart(svg, 410, top + 250, name + ": path deviation against latency", conds[s],
                   outcomes[s], "latency", "latency each way (s)", 2.0, "path deviation (m)",
                   deviation_max, &Outcome::mean_deviation);
        std::vector<std::vector<std::string>> rows;
        for (std::size_t c = 0; c < conds[s].size(); ++c) {
            const Condition& cond = conds[s][c];
            const Outcome& o = outcomes[s][c];
            const std::string label =
                c == 0                     ? "perfect link"
                : cond.family == "loss"    ? cond.series + " loss " + fmt(cond.x, 1)
                : cond.family == "latency" ? "latency " + fmt(cond.x, 1) + " s each way"
                                           : cond.series;
            rows.push_back({label, std::to_string(o.successes) + "/" + std::to_string(o.runs),
                            o.successes ? fmt(o.time_sum_s / o.successes, 1) : "-",
                            fmt(o.mean_deviation(), 2)});
        }
        print_table("comms (" + name + ", route pilot, seeds " + seed_range(args) + ")", header,
                    rows);
        html += "<h3>" + name + "</h3>" + html_table(header, rows);
    }
    write_text_file(out / "comms.svg", svg.str());
    return html + "<p>Data: comms.csv</p>";
}

}  // namespace server
