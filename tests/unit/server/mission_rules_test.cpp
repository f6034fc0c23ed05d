// The live mission's command rules without a mission: each message's outcome from a state and
// the mission's facts (roles, seat, limits, pause/reset, link changes, go_to, focus, view).
#include "live/missions/mission_rules.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

using namespace server;
using nlohmann::json;
using proto::ErrorCode;
using proto::Role;

namespace {

const Sender kPilot{1, "ana", Role::operator_};
const Sender kOtherOperator{2, "ben", Role::operator_};
const Sender kObserver{3, "cy", Role::observer};

MissionFacts facts_at(std::uint64_t tick) {
    MissionFacts f;
    f.tick = tick;
    f.robots = 10;
    f.world = {0, 0, 40, 20};
    return f;
}

// The steering state with kPilot in the seat.
SteeringState piloted() {
    SteeringState state;
    state.seat.take(kPilot.id, kPilot.role);
    return state;
}

json sent(const RuleOutcome& out, std::size_t k) {
    return json::parse(out.messages.at(k).text);
}

// The one message the rules sent, to the sender.
json only_reply(const RuleOutcome& out) {
    EXPECT_EQ(out.messages.size(), 1u);
    EXPECT_EQ(out.messages.at(0).to, Outgoing::To::sender);
    return sent(out, 0);
}

void expect_nothing_happened(const RuleOutcome& out) {
    EXPECT_TRUE(out.rows.empty());
    EXPECT_FALSE(out.links);
    EXPECT_FALSE(out.link_conditions);
    EXPECT_EQ(out.run, RunChange::none);
    EXPECT_FALSE(out.show_now);
    EXPECT_FALSE(out.command_accepted);
}

proto::Command command(std::int64_t seq, double d_angle_deg) {
    proto::Command c;
    c.seq = seq;
    c.command.d_angle_deg = d_angle_deg;
    return c;
}

}  // namespace

TEST(MissionRules, ACommandFromThePilotIsTakenForTheNextTickRecordedAndAcked) {
    auto state = piloted();
    const auto out = apply_rule(state, facts_at(41), kPilot, command(7, 20));
    EXPECT_TRUE(out.command_accepted);
    EXPECT_FALSE(out.refused);
    EXPECT_DOUBLE_EQ(state.pending.for_group(0).d_angle_deg, 20);
    ASSERT_EQ(out.rows.size(), 1u);
    const auto& row = std::get<CommandRow>(out.rows[0]);
    EXPECT_EQ(row.tick, 42u);
    EXPECT_EQ(row.seq, 7);
    EXPECT_EQ(row.client, "1 ana");
    const auto ack = only_reply(out);
    EXPECT_EQ(ack["type"], "ack");
    EXPECT_EQ(ack["seq"], 7);
    EXPECT_EQ(ack["tick"], 42);
}

TEST(MissionRules, CommandsOfOneTickAddUpAndTheirSumIsHeldToTheLimits) {
    auto state = piloted();
    apply_rule(state, facts_at(5), kPilot, command(1, 30));
    const auto out = apply_rule(state, facts_at(5), kPilot, command(2, 30));
    EXPECT_EQ(out.refused, ErrorCode::bad_value);
    EXPECT_DOUBLE_EQ(state.pending.for_group(0).d_angle_deg, 30)
        << "the refused command changed nothing";
    expect_nothing_happened(out);
    const auto error = only_reply(out);
    EXPECT_EQ(error["ref_seq"], 2);
    EXPECT_NE(error["message"].get<std::string>().find("tick 6"), std::string::npos);
    EXPECT_NE(error["message"].get<std::string>().find("d_angle_deg"), std::string::npos);
}

TEST(MissionRules, ACommandMayNameAGroupAndEachGroupsSumIsHeldToTheLimits) {
    auto state = piloted();
    auto facts = facts_at(9);
    facts.groups = {"a", "b"};
    auto to = [](std::int64_t seq, double deg, std::optional<std::string> group) {
        proto::Command c = command(seq, deg);
        c.group = std::move(group);
        return c;
    };
    EXPECT_TRUE(apply_rule(state, facts, kPilot, to(1, 30, "a")).command_accepted);
    const auto out = apply_rule(state, facts, kPilot, to(2, 20, std::nullopt));
    EXPECT_EQ(out.refused, ErrorCode::bad_value) << "a's 30 and every group's 20 make 50";
    EXPECT_NE(only_reply(out)["message"].get<std::string>().find("to group a"), std::string::npos);
    const auto b = apply_rule(state, facts, kPilot, to(3, 40, "b"));
    ASSERT_TRUE(b.command_accepted);
    EXPECT_EQ(std::get<CommandRow>(b.rows[0]).group, "b");
    EXPECT_DOUBLE_EQ(state.pending.for_group(0).d_angle_deg, 30);
    EXPECT_DOUBLE_EQ(state.pending.for_group(1).d_angle_deg, 40);
    const auto unknown = apply_rule(state, facts, kPilot, to(4, 5, "c"));
    EXPECT_EQ(unknown.refused, ErrorCode::bad_value);
    EXPECT_EQ(only_reply(unknown)["message"],
              "command.group: names no group of this mission (a, b)");
    expect_nothing_happened(unknown);
}

TEST(MissionRules, OnlyThePilotSteers) {
    auto state = piloted();
    for (const Sender& who : {kOtherOperator, kObserver}) {
        const auto out = apply_rule(state, facts_at(0), who, command(3, 5));
        EXPECT_EQ(out.refused, ErrorCode::forbidden);
        expect_nothing_happened(out);
        EXPECT_EQ(only_reply(out)["ref_seq"], 3);
    }
    const std::vector<proto::ClientMessage> pilots_only = {
        proto::ReleaseControl{}, proto::SetLinks{{1}, false}, proto::SetLinkConditions{},
        proto::GoTo{}, proto::MissionAction{proto::MissionVerb::pause}};
    for (const auto& message : pilots_only) {
        const auto out = apply_rule(state, facts_at(0), kOtherOperator, message);
        EXPECT_EQ(out.refused, ErrorCode::forbidden);
        expect_nothing_happened(out);
    }
    EXPECT_EQ(state.seat.pilot(), kPilot.id);
    EXPECT_FALSE(state.paused);
}

TEST(MissionRules, TakingTheSeatNeedsAnOperatorAndDropsThePreviousPilotsCommands) {
    auto state = piloted();
    state.pending.add({.d_angle_deg = 10}, std::nullopt);
    const auto refused = apply_rule(state, facts_at(0), kObserver, proto::TakeControl{});
    EXPECT_EQ(refused.refused, ErrorCode::forbidden);
    EXPECT_EQ(state.seat.pilot(), kPilot.id);

    const auto out = apply_rule(state, facts_at(9), kOtherOperator, proto::TakeControl{});
    EXPECT_EQ(state.seat.pilot(), kOtherOperator.id);
    EXPECT_DOUBLE_EQ(state.pending.for_group(0).d_angle_deg, 0);
    ASSERT_EQ(out.rows.size(), 1u);
    const auto& row = std::get<EventRow>(out.rows[0]);
    EXPECT_EQ(row.kind, "take_control");
    EXPECT_EQ(json::parse(row.payload_json),
              (json{{"pilot", 2}, {"name", "ben"}, {"previous", 1}}));
    ASSERT_EQ(out.messages.size(), 2u);
    EXPECT_EQ(out.messages[0].to, Outgoing::To::everyone);
    EXPECT_EQ(sent(out, 0)["kind"], "take_control");
    EXPECT_EQ(out.messages[1].to, Outgoing::To::presence);

    const auto again = apply_rule(state, facts_at(9), kOtherOperator, proto::TakeControl{});
    EXPECT_TRUE(again.messages.empty()) << "the pilot taking its own seat changes nothing";
    EXPECT_TRUE(again.rows.empty());
}

TEST(MissionRules, ReleasingFreesTheSeatAndSaysWhy) {
    auto state = piloted();
    const auto out = apply_rule(state, facts_at(3), kPilot, proto::ReleaseControl{});
    EXPECT_FALSE(state.seat.pilot());
    const auto& row = std::get<EventRow>(out.rows.at(0));
    EXPECT_EQ(json::parse(row.payload_json), (json{{"previous", 1}, {"reason", "released"}}));
    EXPECT_EQ(out.messages.back().to, Outgoing::To::presence);
}

TEST(MissionRules, PauseResumeAndResetChangeTheRunOnceEachAndAreRecorded) {
    auto state = piloted();
    const auto pause =
        apply_rule(state, facts_at(12), kPilot, proto::MissionAction{proto::MissionVerb::pause});
    EXPECT_TRUE(state.paused);
    EXPECT_EQ(pause.run, RunChange::pause);
    EXPECT_TRUE(pause.show_now);
    EXPECT_EQ(std::get<ActionRow>(pause.rows.at(0)).action, db::MissionAction::pause);
    EXPECT_EQ(sent(pause, 0)["kind"], "pause");

    const auto twice =
        apply_rule(state, facts_at(12), kPilot, proto::MissionAction{proto::MissionVerb::pause});
    expect_nothing_happened(twice);
    EXPECT_TRUE(twice.messages.empty());

    const auto resume =
        apply_rule(state, facts_at(12), kPilot, proto::MissionAction{proto::MissionVerb::resume});
    EXPECT_FALSE(state.paused);
    EXPECT_EQ(resume.run, RunChange::resume);
    EXPECT_EQ(std::get<ActionRow>(resume.rows.at(0)).action, db::MissionAction::resume);
    expect_nothing_happened(
        apply_rule(state, facts_at(12), kPilot, proto::MissionAction{proto::MissionVerb::resume}));

    state.pending.add({.d_speed = 0.1}, std::nullopt);
    const auto reset =
        apply_rule(state, facts_at(30), kPilot, proto::MissionAction{proto::MissionVerb::reset});
    EXPECT_EQ(reset.run, RunChange::reset);
    EXPECT_TRUE(reset.show_now);
    EXPECT_DOUBLE_EQ(state.pending.for_group(0).d_speed, 0);
    const auto& row = std::get<ActionRow>(reset.rows.at(0));
    EXPECT_EQ(row.tick, 30u) << "recorded in the ended session, at its last tick";
    EXPECT_EQ(row.by, 1);
    EXPECT_EQ(sent(reset, 0)["kind"], "reset");
    EXPECT_EQ(sent(reset, 0)["tick"], 30);
    EXPECT_EQ(state.seat.pilot(), kPilot.id) << "the pilot keeps the seat across a reset";
}

TEST(MissionRules, LinkChangesNameTheRobotsAndShowAFrameOnlyWhilePaused) {
    auto state = piloted();
    const auto bad = apply_rule(state, facts_at(0), kPilot, proto::SetLinks{{2, 10}, false});
    EXPECT_EQ(bad.refused, ErrorCode::bad_value);
    expect_nothing_happened(bad);
    EXPECT_NE(sent(bad, 0)["message"].get<std::string>().find("set_links.robots[1]: no robot 10"),
              std::string::npos);

    const auto out = apply_rule(state, facts_at(4), kPilot, proto::SetLinks{{2, 9}, false});
    ASSERT_TRUE(out.links);
    EXPECT_EQ(out.links->robots, (std::vector<std::int64_t>{2, 9}));
    EXPECT_FALSE(out.links->up);
    EXPECT_EQ(std::get<LinkChangeRow>(out.rows.at(0)).change.by, 1);
    EXPECT_EQ(sent(out, 0)["kind"], "links");
    EXPECT_FALSE(out.show_now);

    state.paused = true;
    EXPECT_TRUE(apply_rule(state, facts_at(4), kPilot, proto::SetLinks{{0}, true}).show_now);
}

TEST(MissionRules, LinkConditionsNeedALinkModelAndKeepWhatTheChangeDoesNotName) {
    auto state = piloted();
    proto::SetLinkConditions change;
    change.uplink = sim::LinkDelay{500, 50};
    const auto none = apply_rule(state, facts_at(0), kPilot, change);
    EXPECT_EQ(none.refused, ErrorCode::bad_value);
    expect_nothing_happened(none);

    auto facts = facts_at(8);
    sim::LinkConditions before;
    before.loss.loss_good = 0.2;
    before.downlink = {100, 0};
    facts.link = before;
    const auto out = apply_rule(state, facts, kPilot, change);
    ASSERT_TRUE(out.link_conditions);
    EXPECT_DOUBLE_EQ(out.link_conditions->uplink.latency_ms, 500);
    EXPECT_DOUBLE_EQ(out.link_conditions->downlink.latency_ms, 100);
    EXPECT_DOUBLE_EQ(out.link_conditions->loss.loss_good, 0.2);
    const auto& row = std::get<EventRow>(out.rows.at(0));
    EXPECT_EQ(row.kind, "link_conditions");
    EXPECT_EQ(json::parse(row.payload_json)["by"], 1);
    EXPECT_EQ(json::parse(row.payload_json)["uplink"]["latency_ms"], 500);
}

TEST(MissionRules, GoToMustLieInsideTheWorld) {
    auto state = piloted();
    const auto outside = apply_rule(state, facts_at(0), kPilot, proto::GoTo{{{41, 5}}, {}});
    EXPECT_EQ(outside.refused, ErrorCode::bad_value);
    expect_nothing_happened(outside);

    const auto out = apply_rule(state, facts_at(6), kPilot, proto::GoTo{{{40, 20}}, {}});
    EXPECT_EQ(json::parse(std::get<EventRow>(out.rows.at(0)).payload_json),
              (json{{"by", 1}, {"target", {40.0, 20.0}}}));
    const auto ended = apply_rule(state, facts_at(7), kPilot, proto::GoTo{std::nullopt, "arrived"});
    EXPECT_EQ(json::parse(std::get<EventRow>(ended.rows.at(0)).payload_json),
              (json{{"by", 1}, {"target", nullptr}, {"reason", "arrived"}}));
    EXPECT_EQ(ended.run, RunChange::none);
    EXPECT_FALSE(ended.links);
}

TEST(MissionRules, AnyoneMayFocusARobotThatExistsOrChooseAView) {
    SteeringState state;  // nobody pilots
    const auto out = apply_rule(state, facts_at(0), kObserver, proto::Focus{9});
    ASSERT_TRUE(out.focus);
    EXPECT_EQ(*out.focus, 9);
    EXPECT_TRUE(out.messages.empty());
    const auto bad = apply_rule(state, facts_at(0), kObserver, proto::Focus{10});
    EXPECT_EQ(bad.refused, ErrorCode::bad_value);
    EXPECT_FALSE(bad.focus);
    const auto stop = apply_rule(state, facts_at(0), kObserver, proto::Focus{});
    ASSERT_TRUE(stop.focus);
    EXPECT_FALSE(*stop.focus);

    proto::ViewRequest view{0, 0, 10, 10, 200, 200};
    const auto viewed = apply_rule(state, facts_at(0), kObserver, proto::View{view});
    ASSERT_TRUE(viewed.view && *viewed.view);
    EXPECT_DOUBLE_EQ((*viewed.view)->x1, 10);
    EXPECT_TRUE(viewed.rows.empty());
}

TEST(MissionRules, ReplayAndSessionMessagesAreNotForALiveMission) {
    auto state = piloted();
    for (const proto::ClientMessage& message :
         {proto::ClientMessage{proto::ReplayControl{}}, proto::ClientMessage{proto::Ping{}},
          proto::ClientMessage{proto::Hello{}}}) {
        const auto out = apply_rule(state, facts_at(0), kPilot, message);
        EXPECT_EQ(out.refused, ErrorCode::forbidden);
        expect_nothing_happened(out);
    }
}

TEST(MissionRules, AFoxgloveOperatorsFirstCommandTakesAFreeSeatButNotAHeldOne) {
    SteeringState state;
    const auto first = apply_teleop(state, facts_at(2), kOtherOperator, command(1, 5));
    EXPECT_EQ(state.seat.pilot(), kOtherOperator.id);
    EXPECT_TRUE(first.command_accepted);
    ASSERT_EQ(first.rows.size(), 2u);
    EXPECT_EQ(std::get<EventRow>(first.rows[0]).kind, "take_control");
    EXPECT_EQ(std::get<CommandRow>(first.rows[1]).tick, 3u);
    EXPECT_EQ(first.messages.back().to, Outgoing::To::sender);  // the ack after the hand-over
    EXPECT_EQ(sent(first, first.messages.size() - 1)["type"], "ack");

    const auto held = apply_teleop(state, facts_at(2), kPilot, command(2, 5));
    EXPECT_EQ(held.refused, ErrorCode::forbidden);
    expect_nothing_happened(held);
    EXPECT_NE(only_reply(held)["message"].get<std::string>().find("client 2 holds the pilot seat"),
              std::string::npos);

    SteeringState free;
    const auto observer = apply_teleop(free, facts_at(2), kObserver, command(3, 5));
    EXPECT_EQ(observer.refused, ErrorCode::forbidden);
    EXPECT_FALSE(free.seat.pilot());
}
