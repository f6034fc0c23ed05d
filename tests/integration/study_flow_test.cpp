// An operator study through the server's real interfaces (HTTP and the socket): participants
// join by the invitation token, consent, fly each trial as the pilot of a fresh mission that ends
// by its end rule, answer the questionnaires; the experimenter aborts a trial, which is flown
// again; a reload and a restart resume at the start of the unfinished trial; and what the
// invitation token reaches, and what it does not.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "cluster_harness.hpp"
#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"
#include "study_client.hpp"

using namespace std::chrono_literals;
using namespace testing_support;
using nlohmann::json;

TEST(StudyFlow, TwoParticipantsFlyTheirTrialsAnswerAndAnAbortedTrialIsFlownAgain) {
    const auto db = scratch_dir() / "study-flow.db";
    std::filesystem::remove(db);
    const std::string token = create_short_study(db.string());
    ServerProcess server({"--db", db.string(), "--operator-token", kTestToken});
    Participant ana{server.port(), token, "prolific-ana", ""};
    const json joined_ana = ana.post("join", json::object(), 201);
    EXPECT_EQ(joined_ana["step"], "consent");
    ana.key = joined_ana["key"];
    const json first = ana.post("consent", {{"demographics", {{"age", 31}}}});
    EXPECT_EQ(first["step"], "trial");
    EXPECT_EQ(first["position"], 0);
    EXPECT_EQ(first["training"], true);
    EXPECT_EQ(ana.fly(0), "time_limit");

    // The first trial of the block, then its TLX; a bad answer is refused naming the item.
    json state = ana.post("state");
    ASSERT_EQ(state["step"], "trial") << state;
    EXPECT_EQ(ana.fly(1), "time_limit");
    state = ana.post("state");
    ASSERT_EQ(state["step"], "questionnaire") << state;
    EXPECT_EQ(state["questionnaires"][0]["name"], "nasa_tlx");
    json tlx = {{"mental", 55},      {"physical", 10}, {"temporal", 40},
                {"performance", 25}, {"effort", 60},   {"frustration", 35}};
    const json answers = {{"scope", state["scope"]}, {"questionnaire", "nasa_tlx"}};
    json bad = answers;
    bad["answers"] = tlx;
    bad["answers"]["effort"] = 57;
    EXPECT_NE(ana.post("answers", bad, 400).dump().find("nasa_tlx.effort"), std::string::npos);
    json good = answers;
    good["answers"] = tlx;
    const json after = ana.post("answers", good);
    EXPECT_DOUBLE_EQ(after["score"].get<double>(), 37.5);
    EXPECT_EQ(after["step"], "trial");
    EXPECT_EQ(after["position"], 2);

    // The experimenter aborts trial 3 with a reason: it ends at once, is kept, and is flown again.
    json started;
    const json trial = ana.post("start", {{"position", 2}}, 201);
    const auto aborted = request(
        server.port(), "POST", "/api/studies/1/abort",
        json{{"trial", trial["trial"]}, {"reason", "the pilot sneezed"}}.dump(), kTestToken);
    ASSERT_EQ(aborted.status, 200) << aborted.body;
    EXPECT_EQ(json::parse(aborted.body)["state"], "aborted");
    state = ana.post("state");
    EXPECT_EQ(state["step"], "trial");
    EXPECT_EQ(state["position"], 2);
    EXPECT_EQ(ana.fly(2, &started), "time_limit");
    EXPECT_EQ(started["attempt"], 2);
    EXPECT_NE(ana.post("start", {{"position", 2}}, 409)["error"].get<std::string>().find(
                  "next step is questionnaire"),
              std::string::npos)
        << "a finished trial is not flown again";

    // A second participant, their id generated, flies their own first trial.
    const auto joined =
        request(server.port(), "POST", "/api/studies/1/join", json{{"token", token}}.dump());
    ASSERT_EQ(joined.status, 201) << joined.body;
    const json ben_state = json::parse(joined.body);
    const Participant ben{server.port(), token, ben_state["pid"], ben_state["key"]};
    ben.post("consent");

    // Before ben's first trial the experimenter reverses his block; once he has begun, no more.
    auto plan_of = [&](const std::string& pid) {
        const json detail =
            json::parse(request(server.port(), "GET", "/api/studies/1", "", kTestToken).body);
        for (const auto& p : detail["participant_list"])
            if (p["pid"] == pid)
                return p["plan"];
        return json();
    };
    json plan = plan_of(ben.pid);
    std::reverse(plan.begin() + 1, plan.end());
    const auto override_plan = [&] {
        return request(server.port(), "POST", "/api/studies/1/plan",
                       json{{"pid", ben.pid}, {"plan", plan}}.dump(), kTestToken);
    };
    const auto replaced = override_plan();
    EXPECT_EQ(replaced.status, 200) << replaced.body;
    EXPECT_EQ(plan_of(ben.pid), plan);
    json moved = plan;
    std::swap(moved[0], moved[1]);
    const auto refused = request(server.port(), "POST", "/api/studies/1/plan",
                                 json{{"pid", ben.pid}, {"plan", moved}}.dump(), kTestToken);
    EXPECT_EQ(refused.status, 400) << "training first: " << refused.body;
    EXPECT_EQ(ben.fly(0), "time_limit");
    EXPECT_EQ(override_plan().status, 409) << "his order is fixed once he has begun";

    // The experimenter has ben's done training redone, with a reason: he flies it again next.
    const auto ben_trials = [&] {
        const json detail =
            json::parse(request(server.port(), "GET", "/api/studies/1", "", kTestToken).body);
        return detail["participant_list"][1]["trials"];
    };
    const json first_flight = ben_trials()[0];
    const auto redo = [&](const json& trial) {
        return request(server.port(), "POST", "/api/studies/1/redo",
                       json{{"trial", trial}, {"reason", "he looked away"}}.dump(), kTestToken);
    };
    const auto redone = redo(first_flight["trial"]);
    ASSERT_EQ(redone.status, 200) << redone.body;
    EXPECT_EQ(json::parse(redone.body)["state"], "redone");
    EXPECT_EQ(redo(first_flight["trial"]).status, 409) << "only a done trial is redone";
    EXPECT_EQ(redo(9999).status, 404);
    EXPECT_EQ(ben.post("state")["position"], 0);
    json again;
    EXPECT_EQ(ben.fly(0, &again), "time_limit");
    EXPECT_EQ(again["attempt"], 2);
    EXPECT_EQ(ben_trials()[0]["abort_reason"], "he looked away");

    const auto detail = request(server.port(), "GET", "/api/studies/1", "", kTestToken);
    ASSERT_EQ(detail.status, 200) << detail.body;
    const json study = json::parse(detail.body);
    ASSERT_EQ(study["participant_list"].size(), 2u);
    const json& ana_trials = study["participant_list"][0]["trials"];
    ASSERT_EQ(ana_trials.size(), 4u);
    EXPECT_EQ(ana_trials[2]["state"], "aborted");
    EXPECT_EQ(ana_trials[2]["abort_reason"], "the pilot sneezed");
    EXPECT_EQ(ana_trials[3]["state"], "done");
    EXPECT_EQ(ana_trials[3]["attempt"], 2);
    for (const auto& t : ana_trials)
        EXPECT_TRUE(t["session"].is_number()) << t;
}

// The first error reply a client reads.
json first_error(WsClient& client) {
    json error;
    client.read_until(
        [&](const WsMessage& m) {
            if (!m.binary && json::parse(m.data)["type"] == "error")
                error = json::parse(m.data);
            return !error.is_null();
        },
        5s);
    return error;
}

TEST(StudyFlow, AReloadAndARestartResumeAtTheTrialsStartAndTheInvitationReachesNothingElse) {
    const auto db = scratch_dir() / "study-resume.db";
    std::filesystem::remove(db);
    const std::string token = create_short_study(db.string(), 60);
    auto server = std::make_unique<ServerProcess>(
        std::vector<std::string>{"--db", db.string(), "--operator-token", kTestToken});
    const auto port = [&] { return server->port(); };
    Participant ana{port(), token, "ana", ""};
    ana.key = ana.post("join", json::object(), 201)["key"];
    ana.post("consent");

    // A reload mid-trial: the page starts the same position again, which is flown from its start
    // as a new attempt; the console of the old one is told it ended.
    const json first = ana.post("start", {{"position", 0}}, 201);
    WsClient old_console(port());
    ana.board(old_console, first);
    const json again = ana.post("start", {{"position", 0}}, 201);
    EXPECT_EQ(again["attempt"], 2);
    EXPECT_NE(again["mission"], first["mission"]);
    EXPECT_EQ(trial_end(old_console), "interrupted");

    // While it flies: the participant may not change its links, pause or reset it.
    WsClient pilot(port());
    ana.board(pilot, again);
    pilot.send_text(R"({"type":"set_links","robots":[0],"up":false})");
    json refused = first_error(pilot);
    EXPECT_EQ(refused["code"], "forbidden") << refused;
    pilot.send_text(R"({"type":"mission","action":"reset"})");
    refused = first_error(pilot);
    EXPECT_NE(refused.value("message", "").find("study's trial"), std::string::npos) << refused;

    // What the invitation and a trial reach, and what they do not.
    WsClient observer(port());
    observer.send_text(
        json{{"type", "hello"}, {"role", "observer"}, {"mission", again["mission"]}}.dump());
    EXPECT_EQ(first_error(observer)["code"], "not_found") << "observers do not see trials";
    WsClient guesser(port());
    guesser.send_text(json{{"type", "hello"},
                           {"role", "operator"},
                           {"token", first["pilot_key"]},
                           {"mission", again["mission"]}}
                          .dump());
    EXPECT_EQ(first_error(guesser)["code"], "forbidden") << "an old trial's key opens no other";
    // The experimenter watches it as an observer with the operator token, and cannot steer it.
    WsClient experimenter(port());
    experimenter.send_text(json{
        {"type", "hello"},
        {"role", "operator"},
        {"token", kTestToken},
        {"mission",
         again["mission"]}}.dump());
    EXPECT_EQ(first_error(experimenter)["code"], "forbidden") << "one pilot: the participant";
    experimenter.send_text(json{
        {"type", "hello"},
        {"role", "observer"},
        {"token", kTestToken},
        {"mission",
         again["mission"]}}.dump());
    EXPECT_TRUE(experimenter.read_until([](const WsMessage& m) { return m.binary; }, 5s))
        << "the experimenter sees the trial's frames";
    EXPECT_EQ(
        request(port(), "GET", "/api/missions/" + again["mission"].dump(), "", kTestToken).status,
        200);
    const json missions = json::parse(http_get(port(), "/api/missions").body);
    EXPECT_EQ(missions.size(), 1u) << missions;
    EXPECT_EQ(http_get(port(), "/api/missions/" + again["mission"].dump()).status, 404);
    const json listed = json::parse(http_get(port(), "/api/sessions").body);
    EXPECT_EQ(listed["total"], 1) << "the trials' sessions are not listed to observers";
    const auto trial_session = std::to_string(listed["total"].get<int>() + 1);
    EXPECT_EQ(http_get(port(), "/api/sessions/" + trial_session).status, 404);
    WsClient replayer(port());
    replayer.send_text(json{{"type", "hello"}, {"replay", std::stoi(trial_session)}}.dump());
    EXPECT_EQ(first_error(replayer)["code"], "not_found") << "nor replayed to them";
    replayer.send_text(
        json{{"type", "hello"}, {"replay", std::stoi(trial_session)}, {"token", kTestToken}}
            .dump());
    const auto welcome = replayer.read_until(
        [](const WsMessage& m) { return !m.binary && json::parse(m.data)["type"] == "welcome"; },
        5s);
    EXPECT_TRUE(welcome) << "the experimenter replays it with the operator token";
    const auto operator_total = [&] {
        return json::parse(request(port(), "GET", "/api/sessions", "", kTestToken).body)["total"];
    };
    EXPECT_TRUE(within(3s, [&] { return operator_total() == 3; }))
        << operator_total() << ": the experimenter sees the mission's and both trials'";
    for (const char* target :
         {"/api/studies", "/api/studies/1", "/api/studies/1/export/answers.csv"})
        EXPECT_EQ(request(port(), "GET", target, "", token).status, 401) << target;
    EXPECT_EQ(request(port(), "POST", "/api/studies/1/abort",
                      json{{"trial", again["trial"]}, {"reason", "x"}}.dump(), token)
                  .status,
              401);
    const Participant impostor{port(), token, "ana", "0123456789abcdef0123456789abcdef"};
    EXPECT_NE(impostor.post("state", json::object(), 403)["error"].get<std::string>().find("key"),
              std::string::npos);
    const Participant stranger{port(), "not-the-token", "ana", ana.key};
    stranger.post("state", json::object(), 403);
    Participant rejoin{port(), token, "ana", ""};
    EXPECT_EQ(rejoin.post("join", json::object(), 403)["error"].get<std::string>().find("key"), 0u)
        << "a pid that exists is not joined again without its key";

    // A restart: the trial in flight is over, and flown again from its start.
    EXPECT_EQ(WEXITSTATUS(server->stop(SIGTERM)), 0);
    server = std::make_unique<ServerProcess>(
        std::vector<std::string>{"--db", db.string(), "--operator-token", kTestToken});
    ana.port = port();
    const json resumed = ana.post("state");
    EXPECT_EQ(resumed["step"], "trial");
    EXPECT_EQ(resumed["position"], 0);
    const auto detail = request(port(), "GET", "/api/studies/1", "", kTestToken);
    const json trials = json::parse(detail.body)["participant_list"][0]["trials"];
    ASSERT_EQ(trials.size(), 2u) << detail.body;
    EXPECT_EQ(trials[0]["state"], "interrupted");
    EXPECT_EQ(trials[1]["state"], "interrupted");
    EXPECT_EQ(ana.post("start", {{"position", 0}}, 201)["attempt"], 3);
    const auto verified =
        run_swarmpilot("sessions --db " + db.string() + " verify " + trials[1]["session"].dump());
    EXPECT_EQ(verified.exit_code, 0) << verified.output;
}
