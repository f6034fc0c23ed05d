// Recording and replay costs at 1,000 robots (issue 8): what recording adds to a tick, how much
// an hour of recording takes on disk, and how long a seek to a random point of a one-hour
// session takes. Run in the release preset; the hour-long sessions are recorded once per run
// (about two minutes), into the temporary directory.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "db/keyframe.hpp"
#include "db/recorder.hpp"
#include "db/replay_cursor.hpp"
#include "db/schema.hpp"
#include "db/session_store.hpp"
#include "sim/simulation.hpp"

namespace {

constexpr int kTicksPerHour = 30 * 3600;

// An open field at the benchmark density (0.3 robots/m^2), made as JSON text: a recording keeps
// the scenario's text, and the replay must find the same field in it.
sim::Scenario field_of(int robots) {
    std::ifstream in(sim::scenario_dir() / "open_field.json");
    nlohmann::json j = nlohmann::json::parse(in);
    const double side = std::sqrt(robots / 0.3) + 2.0;
    j["world"]["bounds"] = {0, 0, side, side};
    j["swarm"]["count"] = robots;
    j["swarm"]["spawn"]["box"] = {1, 1, side - 1, side - 1};
    j.erase("route");
    j.erase("goal");
    return sim::parse_scenario(j.dump(), "bench field");
}

std::string fresh_db(const std::string& tag) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("swarmpilot-bench-" + tag + "-" + std::to_string(::getpid()) + ".db");
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path.string() + suffix);
    db::Database database(path.string());
    db::migrate(database);
    return path.string();
}

// What a mission does for the recording each tick: the hash, a keyframe every 150 ticks, and
// a pilot command at 10 Hz.
void record_tick(db::Recorder& recorder, std::int64_t session, const sim::Simulation& simulation) {
    const auto tick = simulation.tick();
    recorder.hash(session, tick, simulation.state_hash());
    if (tick % 150 == 0)
        recorder.keyframe(session, tick, db::encode_keyframe(simulation.state()));
    if (tick % 3 == 0)
        recorder.command(session, tick + 1, static_cast<std::int64_t>(tick), "1 pilot",
                         {0.0, 0.0, 2.0});
}

sim::ManualCommand command_at(std::uint64_t tick) {
    return tick % 3 == 1 ? sim::ManualCommand{0.0, 0.0, 2.0} : sim::ManualCommand{};  // as recorded
}

// Records `ticks` ticks of `robots` robots; returns the database path.
std::string record_session(int robots, int ticks, const std::string& tag) {
    const std::string path = fresh_db(tag);
    db::Recorder recorder(path);
    const sim::Scenario scenario = field_of(robots);
    sim::Simulation simulation(scenario);
    const auto session = recorder.begin_session(
        {"bench", scenario.source_json, scenario.seed, "bench", 30.0, robots});
    record_tick(recorder, session, simulation);
    for (int t = 0; t < ticks; ++t) {
        simulation.step(command_at(simulation.tick() + 1));
        record_tick(recorder, session, simulation);
    }
    recorder.end_session(session, "shutdown");
    return path;
}

std::uint64_t file_bytes(const std::string& path) {
    std::uint64_t total = 0;
    for (const char* suffix : {"", "-wal"}) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(path + suffix, ec);
        total += ec ? 0 : size;
    }
    return total;
}

// The cost recording adds to a tick: measured on the mission's thread (the writer runs beside).
void BM_RecordingPerTick(benchmark::State& state) {
    const int robots = static_cast<int>(state.range(0));
    db::Recorder recorder(fresh_db("overhead"));
    const sim::Scenario scenario = field_of(robots);
    sim::Simulation simulation(scenario);
    simulation.step();
    const auto session = recorder.begin_session({"bench", "{}", 1, "bench", 30.0, robots});
    std::uint64_t tick = 0;
    for (auto _ : state) {
        // The same state each time, only the tick label moves: the cost is the work, not the
        // simulation.
        recorder.hash(session, tick, simulation.state_hash());
        if (tick % 150 == 0)
            recorder.keyframe(session, tick, db::encode_keyframe(simulation.state()));
        if (tick % 3 == 0)
            recorder.command(session, tick + 1, static_cast<std::int64_t>(tick), "1 pilot", {});
        ++tick;
    }
}
BENCHMARK(BM_RecordingPerTick)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Storage: an hour of 10 robots, ten minutes of 1,000 (scaled to the hour: the rows per tick are
// the same all along).
void BM_StoragePerHour(benchmark::State& state) {
    const int robots = static_cast<int>(state.range(0));
    const int ticks = robots <= 10 ? kTicksPerHour : kTicksPerHour / 6;
    std::string path;
    for (auto _ : state)
        path = record_session(robots, ticks, "storage-" + std::to_string(robots));
    const double per_hour = static_cast<double>(file_bytes(path)) * kTicksPerHour / ticks;
    state.counters["MB_per_hour"] = per_hour / 1e6;
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path + suffix);
}
BENCHMARK(BM_StoragePerHour)->Arg(10)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);

// Seek to random points of a one-hour, 1,000-robot session (recorded once).
void BM_SeekOneHourSession(benchmark::State& state) {
    static const std::string path = record_session(1000, kTicksPerHour, "seek");
    db::SessionStore store(path);
    db::ReplayCursor cursor(*store.load(1),
                            [&store](std::uint64_t tick) { return store.keyframe(1, tick); });
    std::mt19937_64 random(9);
    std::uniform_int_distribution<std::uint64_t> anywhere(0, kTicksPerHour);
    for (auto _ : state)
        cursor.seek(anywhere(random));
    if (cursor.divergence())
        state.SkipWithError("the replay diverged");
    state.counters["db_MB"] = static_cast<double>(file_bytes(path)) / 1e6;
}
BENCHMARK(BM_SeekOneHourSession)->Iterations(40)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
