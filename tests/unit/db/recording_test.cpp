// Recording a run and replaying it with the cursor: every hash matches, seeking anywhere gives
// the state that playing through gives, and a tampered recording is caught at its tick.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "db/keyframe.hpp"
#include "db/recorder.hpp"
#include "db/replay_cursor.hpp"
#include "db/schema.hpp"
#include "db/session_store.hpp"
#include "db/statement.hpp"
#include "scratch.hpp"
#include "sim/simulation.hpp"

namespace {

std::filesystem::path fresh_db(const std::string& name) {
    auto path = testing_support::scratch_dir() / (name + ".db");
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path.string() + suffix);
    db::Database database(path.string());
    db::migrate(database);
    return path;
}

// A run recorded the way a mission records it: commands keyed by the tick they act on, link
// changes as events at the tick they happen, a hash every tick, a keyframe every 50.
struct RecordedRun {
    std::int64_t session = 0;
    std::vector<std::uint64_t> hashes;  // by tick
};

RecordedRun record_run(db::Recorder& recorder, int ticks) {
    sim::Scenario scenario = sim::load_scenario("open_field");
    scenario.seed = 11;
    sim::Simulation simulation(scenario);
    RecordedRun run;
    run.session = recorder.begin_session(
        {"drill", scenario.source_json, scenario.seed, "test", 30.0, scenario.swarm.count});
    auto record_state = [&] {
        run.hashes.push_back(simulation.state_hash());
        recorder.hash(run.session, simulation.tick(), run.hashes.back());
        if (simulation.tick() % 50 == 0) {
            EXPECT_TRUE(recorder.keyframe(run.session, simulation.tick(),
                                          db::encode_keyframe(simulation.state())));
        }
    };
    record_state();
    for (int t = 0; t < ticks; ++t) {
        if (t == 120 || t == 260) {
            const bool up = t == 260;
            for (int robot : {2, 5, 7})
                simulation.set_link(robot, up);
            recorder.link_change(run.session, simulation.tick(), {{2, 5, 7}, up, 1});
        }
        sim::ManualCommand merged;
        if (t % 7 == 0) {
            // Two commands in one tick merge, in the order they came.
            const sim::ManualCommand a{0.01, -0.005, 6.0}, b{0.0, 0.002, -2.5};
            merged = sim::merge_commands(a, b);
            recorder.command(run.session, simulation.tick() + 1, t, "1 pilot", a);
            recorder.command(run.session, simulation.tick() + 1, t + 1, "1 pilot", b);
        }
        simulation.step(merged);
        record_state();
    }
    recorder.end_session(run.session, "shutdown");
    recorder.flush();
    return run;
}

// A fresh store named `name` holding one recorded run of `ticks` ticks.
std::pair<std::filesystem::path, RecordedRun> recorded_store(const std::string& name, int ticks) {
    const auto path = fresh_db(name);
    db::Recorder recorder(path.string());
    RecordedRun run = record_run(recorder, ticks);
    return {path, run};
}

db::ReplayCursor cursor_for(db::SessionStore& store, std::int64_t id) {
    return db::ReplayCursor(*store.load(id),
                            [&store, id](std::uint64_t tick) { return store.keyframe(id, tick); });
}

}  // namespace

TEST(Recording, LinkChangesAndMissionActionsAreStoredAsTheirEvents) {
    const auto path = fresh_db("typed_rows");
    {
        db::Recorder recorder(path.string());
        const auto id = recorder.begin_session({"drill", "{}", 1, "test", 30.0, 30});
        recorder.link_change(id, 12, {{4, 9}, false, 3});
        recorder.mission_action(id, 15, db::MissionAction::pause, 3);
        recorder.mission_action(id, 15, db::MissionAction::resume, 3);
        recorder.event(id, 16, "leave", R"({"client":3})");
        recorder.flush();
    }
    db::SessionStore store(path.string());
    const auto log = store.load(1);
    ASSERT_TRUE(log);
    ASSERT_EQ(log->events.size(), 4u);
    EXPECT_EQ(log->events[0].kind, "links");
    EXPECT_EQ(log->events[0].payload, R"({"by":3,"robots":[4,9],"up":false})");
    EXPECT_EQ(log->events[1].kind, "pause");
    EXPECT_EQ(log->events[1].payload, R"({"by":3})");
    EXPECT_EQ(log->events[2].kind, "resume");
    EXPECT_EQ(log->events[3].kind, "leave");
    ASSERT_EQ(log->link_changes.size(), 1u);
    EXPECT_EQ(log->link_changes[0].tick, 12u);
    EXPECT_EQ(log->link_changes[0].change.robots, (std::vector<std::int64_t>{4, 9}));
    EXPECT_FALSE(log->link_changes[0].change.up);
    EXPECT_EQ(log->link_changes[0].change.by, 3);
}

TEST(Recording, AStateChangingRowThatDoesNotReadBackStopsTheReplayNamingIt) {
    const auto [path, run] = recorded_store("unreadable", 300);
    auto set_payload = [&, path = path](const std::string& payload) {
        db::Database database(path.string());
        db::Statement update(database,
                             "UPDATE events SET payload = ? WHERE kind = 'links' AND tick = 120");
        update.bind(1, payload).run();
    };
    auto load_error = [&, path = path]() -> std::string {
        db::SessionStore store(path.string());
        try {
            const auto log = store.load(run.session);
            db::ReplayCursor cursor(
                *log, [&](std::uint64_t tick) { return store.keyframe(run.session, tick); });
        } catch (const db::RecordingError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(load_error(), "");
    set_payload(R"({"by":1,"robots":[2,5,7]})");  // no "up": once taken as a restore, silently
    EXPECT_EQ(load_error(), "session 1, event at tick 120: links.up: missing or not a boolean");
    set_payload(R"({"by":1,"robots":[2,"5"],"up":false})");
    EXPECT_EQ(load_error(), "session 1, event at tick 120: links.robots[1]: not a robot index");
    set_payload("not json");
    EXPECT_EQ(load_error(),
              "session 1, event at tick 120: links: the payload is not a JSON object");
    set_payload(R"({"by":1,"robots":[2,30],"up":false})");
    EXPECT_EQ(load_error(),
              "session 1, event at tick 120: links: no robot 30 (the session has 30)");
}

TEST(Keyframe, RoundTripsTheWholeState) {
    sim::Simulation simulation(sim::load_scenario("zigzag"));
    for (int t = 0; t < 40; ++t)
        simulation.step({0, 0, 3});
    simulation.set_link(4, false);
    const std::string bytes = db::encode_keyframe(simulation.state());
    EXPECT_EQ(bytes.size(), 33u + 41u * 10u);
    const auto state = db::decode_keyframe(bytes, 10);
    ASSERT_TRUE(state);
    sim::Simulation other(sim::load_scenario("zigzag"));
    ASSERT_TRUE(other.restore(*state));
    EXPECT_EQ(other.state_hash(), simulation.state_hash());
    EXPECT_FALSE(db::decode_keyframe(bytes, 11));
    EXPECT_FALSE(db::decode_keyframe(bytes.substr(1), 10));
}

TEST(Keyframe, CarriesTheLinkModelsPacketsInFlightAndBursts) {
    sim::Scenario scenario = sim::load_scenario("zigzag");
    scenario.control.link = sim::LinkDef{};
    scenario.control.link->wall_loss = 0;  // the base at the origin sees through the walls
    scenario.control.link->loss = {0.1, 0.9, 0.2, 0.3};
    scenario.control.link->uplink = {600, 300};
    sim::Simulation simulation(scenario);
    for (int t = 0; t < 40; ++t)
        simulation.step({0.01, 0, 3});
    ASSERT_FALSE(simulation.state().link.in_flight.empty());
    const std::string bytes = db::encode_keyframe(simulation.state());
    EXPECT_EQ(bytes[0], 2);
    EXPECT_EQ(bytes.size(), 33u + 41u * 10u + 8u + 2u * 10u + 8u +
                                36u * simulation.state().link.in_flight.size());
    const auto state = db::decode_keyframe(bytes, 10);
    ASSERT_TRUE(state);
    sim::Simulation other(scenario);
    ASSERT_TRUE(other.restore(*state));
    EXPECT_EQ(other.state_hash(), simulation.state_hash());
    for (int t = 0; t < 30; ++t) {  // the packets in flight land alike
        simulation.step();
        other.step();
    }
    EXPECT_EQ(other.state_hash(), simulation.state_hash());
    EXPECT_FALSE(db::decode_keyframe(bytes.substr(0, bytes.size() - 1), 10));
    std::string far = bytes;
    far[33 + 41 * 10 + 8 + 20 + 8 + 8] = 10;  // the first packet's robot: beyond the swarm
    EXPECT_FALSE(db::decode_keyframe(far, 10));
    // A simulation without the link model takes no keyframe with one, nor the reverse.
    sim::Simulation plain(sim::load_scenario("zigzag"));
    EXPECT_FALSE(plain.restore(*state));
}

TEST(Recording, ReplaysWithEveryHashMatchingAndSeeksAnywhere) {
    const auto [path, run] = recorded_store("replay", 400);
    db::SessionStore store(path.string());
    const auto session = store.find(run.session);
    ASSERT_TRUE(session);
    EXPECT_EQ(session->end_reason, "shutdown");
    EXPECT_EQ(session->last_tick, 400u);
    EXPECT_EQ(session->robots, 30);

    auto cursor = cursor_for(store, run.session);
    while (cursor.step()) {
    }
    EXPECT_EQ(cursor.tick(), 400u);
    EXPECT_EQ(cursor.hashes_checked(), 401u);
    EXPECT_FALSE(cursor.divergence()) << "diverged at tick " << cursor.divergence()->tick;

    std::mt19937 random(3);
    for (int k = 0; k < 25; ++k) {
        const auto tick = std::uniform_int_distribution<std::uint64_t>(0, 400)(random);
        cursor.seek(tick);
        ASSERT_EQ(cursor.tick(), tick);
        EXPECT_EQ(cursor.simulation().state_hash(), run.hashes[tick]) << "after a seek to " << tick;
    }
    EXPECT_FALSE(cursor.divergence());
    cursor.seek(100000);
    EXPECT_EQ(cursor.tick(), 400u);  // clamped to the recording
}

// The link panel's changes replay exactly: played through, and after seeks that restore a
// keyframe taken under other conditions than those of the tick sought.
TEST(Recording, LinkConditionsChangedLiveReplayWithEveryHashMatching) {
    const auto path = fresh_db("link-conditions");
    db::Recorder recorder(path.string());
    sim::Scenario scenario = sim::load_scenario("open_field");
    nlohmann::json source = nlohmann::json::parse(scenario.source_json);
    source["control"]["link"] = nlohmann::json::parse(R"({"base": [30, 30],
        "loss": {"model": "gilbert_elliott", "loss_good": 0.1, "loss_bad": 0.9,
                 "good_to_bad": 0.1, "bad_to_good": 0.3},
        "uplink": {"latency_ms": 300, "jitter_ms": 100}})");
    scenario = sim::parse_scenario(source.dump());
    sim::Simulation simulation(scenario);
    const auto session = recorder.begin_session(
        {"radio", scenario.source_json, scenario.seed, "test", 30.0, scenario.swarm.count});
    std::vector<std::uint64_t> hashes;
    auto record_state = [&] {
        hashes.push_back(simulation.state_hash());
        recorder.hash(session, simulation.tick(), hashes.back());
        if (simulation.tick() % 50 == 0) {
            EXPECT_TRUE(recorder.keyframe(session, simulation.tick(),
                                          db::encode_keyframe(simulation.state())));
        }
    };
    const sim::LinkConditions original = simulation.radio()->conditions();
    const sim::LinkConditions harsh{{0.5, 1, 0, 1}, {900, 200}, {0, 0}};
    record_state();
    for (int t = 0; t < 300; ++t) {
        if (t == 100 || t == 230) {
            const auto& c = t == 100 ? harsh : original;
            simulation.set_link_conditions(c);
            auto payload = nlohmann::json::parse(sim::link_conditions_json(c));
            payload["by"] = 1;
            recorder.event(session, simulation.tick(), "link_conditions", payload.dump());
        }
        const sim::ManualCommand c{0.0, 0.0, t % 3 == 0 ? 4.0 : 0.0};
        if (c.d_angle_deg != 0.0)
            recorder.command(session, simulation.tick() + 1, t, "1 pilot", c);
        simulation.step(c);
        record_state();
    }
    recorder.end_session(session, "shutdown");
    recorder.flush();

    db::SessionStore store(path.string());
    const auto log = store.load(session);
    ASSERT_TRUE(log);
    ASSERT_EQ(log->link_conditions.size(), 2u);
    EXPECT_EQ(log->link_conditions[0].tick, 100u);
    EXPECT_EQ(log->link_conditions[0].conditions.uplink.latency_ms, 900);
    auto cursor = cursor_for(store, session);
    while (cursor.step()) {
    }
    EXPECT_FALSE(cursor.divergence()) << "diverged at tick " << cursor.divergence()->tick;
    for (std::uint64_t tick : {180u, 120u, 260u, 101u, 240u, 30u, 299u}) {
        cursor.seek(tick);
        EXPECT_EQ(cursor.simulation().state_hash(), hashes[tick]) << "after a seek to " << tick;
    }
    EXPECT_FALSE(cursor.divergence());

    store.database().execute(
        "UPDATE events SET payload = '{\"by\":1,\"loss\":{\"model\":\"x\"}}' "
        "WHERE kind = 'link_conditions' AND tick = 230");
    try {
        store.load(session);
        ADD_FAILURE() << "a broken link_conditions row was read";
    } catch (const db::RecordingError& e) {
        EXPECT_NE(std::string(e.what()).find("event at tick 230: link_conditions.loss.model"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Recording, ATamperedCommandIsCaughtAtTheTickItActsOn) {
    const auto [path, run] = recorded_store("tamper", 200);
    db::SessionStore store(path.string());
    store.database().execute("UPDATE commands SET d_angle_deg = 7 WHERE tick = 71 AND seq = 70");
    auto cursor = cursor_for(store, run.session);
    while (cursor.step()) {
    }
    ASSERT_TRUE(cursor.divergence());
    EXPECT_EQ(cursor.divergence()->tick, 71u);
}

TEST(Recording, ASessionOfAnotherSimulationModelIsRefusedWithTheReason) {
    const auto [path, run] = recorded_store("model", 30);
    db::SessionStore store(path.string());
    EXPECT_EQ(store.find(run.session)->model, sim::kModelVersion);
    EXPECT_NO_THROW(cursor_for(store, run.session));
    // What schema migration 2 -> 3 makes of every session recorded before it.
    store.database().execute("UPDATE sessions SET model = 1");
    try {
        cursor_for(store, run.session);
        FAIL() << "a model-1 session was replayed";
    } catch (const sim::ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find("simulation model 1"), std::string::npos) << e.what();
    }
}

TEST(Recording, ASessionACrashLeftOpenIsMarkedCrashedAtTheNextOpen) {
    const auto path = fresh_db("crashed");
    {
        db::Database database(path.string());
        database.execute(
            "INSERT INTO sessions (id, mission_name, scenario_json, seed, build_id, tick_hz, "
            "started_at, last_tick) VALUES (1, 'm', '{}', 1, 'b', 30, 'then', 99)");
    }
    db::Recorder recorder(path.string());
    EXPECT_EQ(recorder.stats().sessions_marked_crashed, 1);
    db::SessionStore store(path.string());
    EXPECT_EQ(store.find(1)->end_reason, "crashed");
    EXPECT_EQ(store.find(1)->last_tick, 99u);
    // The next session gets the next id.
    EXPECT_EQ(recorder.begin_session({"m", "{}", 1, "b", 30, 1}), 2);
}

TEST(Recording, KeyframesAreDeferredWhileTheBacklogIsFull) {
    const auto path = fresh_db("backlog");
    db::RecorderOptions options;
    options.batch_interval = std::chrono::milliseconds(60000);  // the writer never gets to it
    options.keyframe_backlog_bytes = 1000;
    db::Recorder recorder(path.string(), options);
    const auto id = recorder.begin_session({"m", "{}", 1, "b", 30, 1});
    EXPECT_TRUE(recorder.keyframe(id, 0, std::string(600, 'k')));
    EXPECT_FALSE(recorder.keyframe(id, 1, std::string(600, 'k')));
    recorder.hash(id, 1, 42);  // hashes and commands are never refused
    EXPECT_EQ(recorder.stats().keyframes_deferred, 1u);
    recorder.flush();
    EXPECT_TRUE(recorder.keyframe(id, 2, std::string(600, 'k')));
}
