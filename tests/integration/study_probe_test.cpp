// Situation-awareness probes and demographic items through the server's real interfaces: a trial
// of the shipped radio study freezes at its probe (no tick until it is answered), the announced
// event does not give the answer away, bad answers are named and change nothing, and the stored
// score is checked against the frame the participant's console received at the probe's tick
// (its robots' mean position and, by brute force, the robots outside the largest linked group).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <thread>

#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"
#include "study_client.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

// Robots outside the largest group, two being linked within `link` m (chains included), by
// repeated merging: independent of the server's union-find.
int cut_off_in(const proto::StateFrame& f, double link) {
    const std::size_t n = f.robots.size();
    std::vector<std::size_t> group(n);
    std::iota(group.begin(), group.end(), 0);
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j)
                if (group[i] != group[j] && std::hypot(f.x(i) - f.x(j), f.y(i) - f.y(j)) < link) {
                    const auto low = std::min(group[i], group[j]);
                    group[i] = group[j] = low;
                    merged = true;
                }
    }
    std::size_t largest = 0;
    for (std::size_t g = 0; g < n; ++g)
        largest = std::max<std::size_t>(largest, std::count(group.begin(), group.end(), g));
    return static_cast<int>(n - largest);
}

// The cells of `csv` rows whose first cells are `participant,scope,questionnaire`: item -> value.
std::map<std::string, double> probe_items(const std::string& csv, const std::string& prefix) {
    std::map<std::string, double> items;
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);) {
        if (!line.starts_with(prefix))
            continue;
        std::istringstream cells(line.substr(prefix.size()));
        std::string item, value;
        std::getline(cells, item, ',');
        std::getline(cells, value, ',');
        items[item] = std::stod(value);
    }
    return items;
}

std::uint64_t mission_tick(std::uint16_t port, const json& trial) {
    const auto reply =
        request(port, "GET", "/api/missions/" + trial["mission"].dump(), "", kTestToken);
    return json::parse(reply.body).value("tick", std::uint64_t{0});
}

// The shipped radio study with trials of 3 s and `probes`, as study 1 of a fresh store at `db`;
// returns its invitation token.
std::string create_radio_study(const std::filesystem::path& db, const json& probes) {
    std::filesystem::remove(db);
    json protocol = shipped_study("radio_latency");
    protocol["end"]["time_limit_s"] = 3;
    protocol["conditions"]["training"]["end"]["time_limit_s"] = 3;
    protocol["probes"] = probes;
    return create_study(db.string(), protocol);
}

}  // namespace

TEST(StudyProbe, ATrialFreezesAtItsProbeAndTheAnswersAreScoredAgainstTheFrozenState) {
    const auto db = scratch_dir() / "study-probe.db";
    const std::string token =
        create_radio_study(db, {{{"at_s", 1}, {"ask", {"cut_off", "centre"}}}});
    ServerProcess server({"--db", db.string(), "--operator-token", kTestToken});
    Participant ana{server.port(), token, "ana", ""};
    ana.key = ana.post("join", json::object(), 201)["key"];

    // This protocol asks no demographic item: an answer to one is refused, nothing stored.
    const json refused = ana.post("consent", {{"demographics", {{"age", 31}}}}, 400);
    EXPECT_EQ(refused["error"], "demographics.age: is not an item of this questionnaire");
    EXPECT_EQ(ana.post("state")["step"], "consent");
    EXPECT_EQ(ana.post("consent")["step"], "trial");

    const json trial = ana.post("start", {{"position", 0}}, 201);
    EXPECT_EQ(trial["probes"], 1);
    WsClient pilot(server.port());
    ana.board(pilot, trial);
    std::optional<proto::StateFrame> last;
    json probe;
    ASSERT_TRUE(pilot.read_until(
        [&](const WsMessage& m) {
            if (m.binary) {
                last = decode(m.data);
                return false;
            }
            const json j = json::parse(m.data);
            if (j["type"] == "event" && j["kind"] == "probe")
                probe = j;
            return !probe.is_null();
        },
        10s));
    ASSERT_TRUE(last);
    const double dt = trial.value(json::json_pointer("/scenario_json/sim/dt"), 1.0 / 30);
    EXPECT_EQ(probe["tick"], std::llround(1 / dt)) << "at 1 s of simulated time";
    EXPECT_EQ(last->tick, probe["tick"]) << "the frame of the probe's tick came first";
    EXPECT_EQ(probe["index"], 0);
    EXPECT_EQ(probe["ask"], json({"cut_off", "centre"}));
    EXPECT_FALSE(probe.contains("cut_off")) << "the participant is not told the answer";
    EXPECT_FALSE(probe.contains("centre"));

    // Frozen: no tick, no frame.
    const auto frozen_at = mission_tick(server.port(), trial);
    EXPECT_FALSE(pilot.read_until([](const WsMessage& m) { return m.binary; }, 600ms))
        << "a frame came during the probe";
    EXPECT_EQ(mission_tick(server.port(), trial), frozen_at);
    EXPECT_EQ(frozen_at, last->tick);

    const double x = last->summary.centroid_x + 3, y = last->summary.centroid_y - 4;
    const auto answer = [&](json answers, int index, int status) {
        return ana.post("probe", {{"probe", index}, {"answers", answers}}, status)
            .value("error", std::string());
    };
    EXPECT_EQ(answer({{"cut_off", 1.5}, {"centre", {x, y}}}, 0, 400),
              "sa_probe_1.cut_off: must be a whole number of robots from 0 to " +
                  std::to_string(last->robots.size()));
    EXPECT_EQ(answer({{"cut_off", 1}}, 0, 400),
              "sa_probe_1.centre: must be answered (a point in the arena)");
    EXPECT_EQ(answer({{"cut_off", 1}, {"centre", {-3, y}}}, 0, 400),
              "sa_probe_1.centre: must be a point in the arena");
    EXPECT_NE(answer({{"cut_off", 1}, {"centre", "middle"}}, 0, 400).find("answers.centre"),
              std::string::npos);
    answer({{"cut_off", 1}, {"centre", {x, y}}}, 1, 409);
    EXPECT_EQ(mission_tick(server.port(), trial), frozen_at) << "a refused answer changes nothing";

    const json stored =
        ana.post("probe", {{"probe", 0}, {"answers", {{"cut_off", 1}, {"centre", {x, y}}}}});
    EXPECT_EQ(stored, json({{"probe", 0}, {"stored", true}}));
    answer({{"cut_off", 1}, {"centre", {x, y}}}, 0, 409);  // the trial goes on: answered once
    EXPECT_EQ(trial_end(pilot), "time_limit");

    const auto csv =
        request(server.port(), "GET", "/api/studies/1/export/answers.csv", "", kTestToken);
    ASSERT_EQ(csv.status, 200);
    const auto items = probe_items(csv.body, "ana,trial:" + trial["trial"].dump() + ",sa_probe_1,");
    ASSERT_EQ(items.size(), 9u) << csv.body;
    EXPECT_EQ(items.at("tick"), static_cast<double>(last->tick));
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < last->robots.size(); ++i) {
        sx += last->x(i);
        sy += last->y(i);
    }
    const double n = static_cast<double>(last->robots.size());
    EXPECT_NEAR(items.at("centre_truth_x"), sx / n, 2e-3) << "the frame's positions, quantised";
    EXPECT_NEAR(items.at("centre_truth_y"), sy / n, 2e-3);
    EXPECT_NEAR(items.at("centre_error_m"),
                std::hypot(x - items.at("centre_truth_x"), y - items.at("centre_truth_y")), 1e-9);
    const double zoa = trial.value(json::json_pointer("/scenario_json/swarm/zones/zoa"), 4.0);
    EXPECT_EQ(items.at("cut_off_truth"), cut_off_in(*last, zoa));
    EXPECT_EQ(items.at("cut_off_error"), std::abs(1 - items.at("cut_off_truth")));

    const auto wide =
        request(server.port(), "GET", "/api/studies/1/export/trials_wide.csv", "", kTestToken);
    EXPECT_NE(wide.body.find(",sa_probes,sa_cut_off_error,sa_centre_error_m\n"), std::string::npos)
        << wide.body.substr(0, 600);
    const auto detail = request(server.port(), "GET", "/api/studies/1", "", kTestToken);
    const json flown = json::parse(detail.body)["participant_list"][0]["trials"][0];
    const auto verified =
        run_swarmpilot("sessions --db " + db.string() + " verify " + flown["session"].dump());
    EXPECT_EQ(verified.exit_code, 0)
        << "the freeze changes nothing in the replay: " << verified.output;
}

TEST(StudyProbe, ReloadingDuringAProbeInterruptsTheTrialWhichIsFlownAgainFromItsStart) {
    const auto db = scratch_dir() / "study-probe-reload.db";
    const std::string token = create_radio_study(db, {{{"at_s", 0.5}, {"ask", {"centre"}}}});
    ServerProcess server({"--db", db.string(), "--operator-token", kTestToken});
    Participant ben{server.port(), token, "ben", ""};
    ben.key = ben.post("join", json::object(), 201)["key"];
    ben.post("consent");
    const json first = ben.post("start", {{"position", 0}}, 201);
    {
        WsClient pilot(server.port());
        ben.board(pilot, first);
        ASSERT_TRUE(pilot.read_until(
            [](const WsMessage& m) {
                return !m.binary && m.data.find("\"probe\"") != std::string::npos;
            },
            10s));
    }  // the page goes during the probe
    const json again = ben.post("start", {{"position", 0}}, 201);
    EXPECT_EQ(again["attempt"], 2);
    ben.post("probe", {{"probe", 0}, {"answers", {{"centre", {5, 5}}}}}, 409);
}
