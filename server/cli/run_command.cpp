#include "cli/run_command.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/number_option.hpp"
#include "cli/run_output.hpp"
#include "review/trajectory_csv.hpp"
#include "sim/route_pilot.hpp"
#include "sim/script_pilot.hpp"
#include "sim/worker_pool.hpp"

namespace server {
namespace {

// 10^9 ticks: 385 days of simulated time at 30 Hz.
constexpr std::uint64_t kMaxRunTicks = 1000000000;

struct RunArgs {
    std::string scenario;
    std::optional<std::uint64_t> seed;
    std::uint64_t ticks = 3000;
    bool until_goal = false;
    std::uint64_t max_ticks = 30000;
    std::string pilot = "none";
    int fail_links = 0;
    std::string out = "run-out";
    int threads = 1;
    std::uint64_t min_per_thread = sim::WorkerPool::kMinPerThread;
    std::uint64_t csv_every = 1;
};

// Reports progress on stderr about once a second, so long runs show they are alive.
class ProgressLine {
public:
    explicit ProgressLine(std::uint64_t total) : total_(total) {}
    void update(std::uint64_t tick) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < std::chrono::seconds(1))
            return;
        last_ = now;
        std::cerr << "swarmpilot run: tick " << tick << " / " << total_ << " ("
                  << (100 * tick / std::max<std::uint64_t>(1, total_)) << "%)\n";
    }

private:
    std::uint64_t total_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

std::unique_ptr<sim::Pilot> make_pilot(const std::string& spec, const sim::Scenario& scenario) {
    if (spec == "none")
        return nullptr;
    if (spec == "route") {
        if (scenario.route.empty()) {
            throw std::runtime_error("--pilot route: scenario " + scenario.name + " has no route");
        }
        return std::make_unique<sim::RoutePilot>(scenario);
    }
    const std::string file = spec.substr(std::string("script:").size());
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw std::runtime_error("--pilot script: cannot read " + file);
    std::ostringstream text;
    text << in.rdbuf();
    try {
        return std::make_unique<sim::ScriptPilot>(text.str(), scenario.swarm);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(file + ": " + e.what());
    }
}

int run(const RunArgs& args) {
    try {
        sim::Scenario scenario = sim::load_scenario(args.scenario);
        if (args.seed)
            scenario.seed = *args.seed;
        if (args.fail_links > scenario.swarm.count) {
            throw std::runtime_error("--fail-links " + std::to_string(args.fail_links) +
                                     ": the swarm has only " +
                                     std::to_string(scenario.swarm.count) + " robots");
        }
        sim::fail_links_from_seed(scenario, args.fail_links);
        const auto pilot = make_pilot(args.pilot, scenario);
        sim::WorkerPool pool(args.threads, args.min_per_thread);
        sim::SimulationOptions options;
        options.explain_contacts = true;
        if (args.threads > 1)
            options.parallel_for = pool.parallel_for();
        sim::Simulation simulation(scenario, options);

        const std::filesystem::path out(args.out);
        std::filesystem::create_directories(out);
        TrajectoryWriter trajectories(out / "trajectories.csv");
        const sim::RunLimits limits{args.ticks, args.until_goal, args.max_ticks};
        ProgressLine progress(args.until_goal ? args.max_ticks : args.ticks);
        const auto started = std::chrono::steady_clock::now();
        const sim::RunReport report =
            sim::run_headless(simulation, limits, pilot.get(), [&](const sim::Simulation& s) {
                if (s.tick() % args.csv_every == 0)
                    trajectories.write(s);
                progress.update(s.tick());
            });
        trajectories.close();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

        nlohmann::json metrics = metrics_json(report);
        metrics["scenario"] = scenario.name;
        metrics["seed"] = scenario.seed;
        metrics["pilot"] = args.pilot;
        metrics["failed_links"] = scenario.control.failed_links;
        std::string contacts = contacts_csv_header() + "\n";
        for (const sim::ContactRecord& c : report.contact_records)
            contacts += contacts_csv_row(c) + "\n";
        write_text_file(out / "contacts.csv", contacts);
        const auto* pilot_log = dynamic_cast<const sim::RoutePilot*>(pilot.get());
        if (const auto* route = pilot_log) {
            metrics["robots_lost"] = route->lost();
            write_text_file(out / "pilot.csv", pilot_csv(*route));
        }
        write_text_file(out / "metrics.json", metrics.dump(2) + "\n");
        std::cerr << "swarmpilot run: " << report.ticks << " ticks of " << scenario.name << " in "
                  << seconds << " s; goal " << (report.goal_reached ? "reached" : "not reached")
                  << "; wrote metrics.json, trajectories.csv, contacts.csv"
                  << (pilot_log ? ", pilot.csv" : "") << " in " << out.string() << "\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot run: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace

void add_run_command(CLI::App& app, std::function<int()>& action) {
    auto args = std::make_shared<RunArgs>();
    auto* cmd = app.add_subcommand("run", "Run a scenario headless, faster than real time");
    cmd->add_option("--scenario", args->scenario, "Scenario file, or a shipped scenario's name")
        ->required();
    // The seed's range is the scenario's sim.seed's: what a JSON number holds exactly.
    cmd->add_option("--seed", args->seed, "Override the scenario's seed")
        ->check(whole_number_in(0, 9007199254740991));
    auto* ticks = cmd->add_option("--ticks", args->ticks, "Ticks to run")
                      ->check(whole_number_in(1, kMaxRunTicks))
                      ->capture_default_str();
    auto* until =
        cmd->add_flag("--until-goal", args->until_goal, "Stop when every robot is in the goal box");
    cmd->add_option("--max-ticks", args->max_ticks, "With --until-goal: give up after this many")
        ->check(whole_number_in(1, kMaxRunTicks))
        ->capture_default_str()
        ->needs(until);
    ticks->excludes(until);
    cmd->add_option("--pilot", args->pilot,
                    "Who steers: none, route (follows the scenario's route) or script:FILE "
                    "(JSON lines {tick, d_speed, d_zones, d_angle_deg})")
        ->check([](const std::string& v) {
            return v == "none" || v == "route" || v.rfind("script:", 0) == 0
                       ? std::string()
                       : std::string("must be none, route or script:FILE");
        })
        ->capture_default_str();
    cmd->add_option("--fail-links", args->fail_links,
                    "Cut the links of K robots chosen from the seed")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    cmd->add_option("--out", args->out, "Folder for metrics.json and trajectories.csv")
        ->capture_default_str();
    cmd->add_option("--threads", args->threads,
                    "Threads for the simulation, at most the machine's cores (results are "
                    "identical on any count)")
        ->check(whole_number_in(1, 64))
        ->capture_default_str();
    cmd->add_option("--min-per-thread", args->min_per_thread,
                    "Split a step over the threads only when each gets this many robots (a "
                    "smaller swarm runs on one; 1 splits any swarm)")
        ->check(whole_number_in(1, 1000000))
        ->capture_default_str();
    cmd->add_option("--csv-every", args->csv_every, "Write every Nth tick to trajectories.csv")
        ->check(whole_number_in(1, 1000000))
        ->capture_default_str();
    cmd->callback([&action, args] { action = [args] { return run(*args); }; });
}

}  // namespace server
