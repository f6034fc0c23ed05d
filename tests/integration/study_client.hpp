#pragma once
// A study's participant and experimenter through the server's real interfaces, for the study
// tests: a shortened shipped protocol created by the CLI, the participant's POST routes, and the
// participant's console on a trial's mission.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "server_process.hpp"
#include "ws_client.hpp"

namespace testing_support {

using namespace std::chrono_literals;
using json = nlohmann::json;

// A shipped study protocol (studies/NAME.json) as JSON.
inline json shipped_study(const std::string& name) {
    return json::parse(read_file(std::string(SWARM_SOURCE_DIR) + "/studies/" + name + ".json"));
}

// `protocol` stored as a study in `db` by `swarmpilot study create`; returns its invitation token.
inline std::string create_study(const std::string& db, const json& protocol) {
    const std::string file = fresh_temp_dir("study-flow") + "/short.json";
    std::ofstream(file) << protocol.dump(2);
    const auto created = run_swarmpilot("study --db " + db + " create " + file);
    if (created.exit_code != 0)
        throw std::runtime_error(created.output);
    const auto at = created.output.find("invitation token: ");
    return created.output.substr(at + 18, 32);
}

// The shipped Fig. 6 study with trials of `seconds`, in a fresh store; returns the invitation
// token of study 1.
inline std::string create_short_study(const std::string& db, int seconds = 2) {
    auto protocol = shipped_study("fig6_links_down");
    protocol["end"]["time_limit_s"] = seconds;
    protocol["conditions"]["training"]["end"]["time_limit_s"] = seconds;
    return create_study(db, protocol);
}

inline HttpReply request(std::uint16_t port, const std::string& method, const std::string& target,
                         const std::string& body, const std::string& auth = "") {
    return http_raw(port, method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" +
                              (auth.empty() ? "" : "Authorization: Bearer " + auth + "\r\n") +
                              "Content-Length: " + std::to_string(body.size()) +
                              "\r\nConnection: close\r\n\r\n" + body);
}

inline std::string trial_end(WsClient& pilot) {
    json end;
    const auto got = pilot.read_until(
        [&](const WsMessage& m) {
            if (m.binary)
                return false;
            const json j = json::parse(m.data);
            if (j["type"] == "event" && j["kind"] == "trial_end")
                end = j;
            return !end.is_null();
        },
        10s);
    return got ? end.value("reason", std::string("?")) : "none";
}

struct Participant {
    std::uint16_t port;
    std::string token, pid, key;

    json post(const std::string& action, json body = json::object(), int expected = 200) const {
        body["token"] = token;
        body["pid"] = pid;
        body["key"] = key;
        const auto reply = request(port, "POST", "/api/studies/1/" + action, body.dump());
        EXPECT_EQ(reply.status, expected) << action << ": " << reply.body;
        return json::parse(reply.body, nullptr, false);
    }

    // Starts the trial at `position`, takes the pilot's seat with its key, turns the swarm
    // twice and reads until the trial ends; returns the trial_end event's reason.
    std::string fly(int position, json* started = nullptr) const {
        const json trial = post("start", {{"position", position}}, 201);
        if (started)
            *started = trial;
        WsClient pilot(port);
        board(pilot, trial);
        return trial_end(pilot);
    }

    // The participant's console on the trial's mission: the pilot, with two turns sent.
    void board(WsClient& pilot, const json& trial) const {
        const json hello = {{"type", "hello"},
                            {"role", "operator"},
                            {"token", trial["pilot_key"]},
                            {"mission", trial["mission"]},
                            {"name", "participant"}};
        pilot.send_text(hello.dump());
        pilot.send_text(R"({"type":"take_control"})");
        pilot.send_text(R"({"type":"command","seq":1,"d_angle_deg":20})");
        pilot.send_text(R"({"type":"command","seq":2,"d_angle_deg":-10})");
    }
};

}  // namespace testing_support
