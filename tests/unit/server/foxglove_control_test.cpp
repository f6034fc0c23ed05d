// A mission's native control messages as its Foxglove clients get them, and that each message is
// translated once however many clients receive it.
#include "live/foxglove/foxglove_control.hpp"

#include <gtest/gtest.h>

#include "proto/foxglove_topics.hpp"

namespace {

using server::foxglove_control_of;
using server::FoxgloveControl;
using server::make_shared_bytes;
namespace fg = proto::foxglove;

TEST(FoxgloveControl, AnErrorIsAStatusWhoseLevelSaysWhetherWaitingHelps) {
    const auto refused = foxglove_control_of(make_shared_bytes(
        R"({"type":"error","code":"forbidden","message":"another pilot has the seat"})"));
    EXPECT_EQ(refused->kind, FoxgloveControl::Kind::status);
    EXPECT_EQ(refused->level, fg::StatusLevel::warning);
    EXPECT_EQ(refused->status, "another pilot has the seat");
    const auto malformed = foxglove_control_of(
        make_shared_bytes(R"({"type":"error","code":"bad_json","message":"not JSON"})"));
    EXPECT_EQ(malformed->level, fg::StatusLevel::error);
}

TEST(FoxgloveControl, AnEventIsItsSwarmEventsPayloadAndTheRestHasNoCounterpart) {
    const std::string text = R"({"type":"event","tick":42,"kind":"paused","by":"pilot 1"})";
    const auto event = foxglove_control_of(make_shared_bytes(text));
    EXPECT_EQ(event->kind, FoxgloveControl::Kind::event);
    EXPECT_EQ(event->tick, 42u);
    EXPECT_EQ(event->event_json, fg::event_message(42, "paused", text));
    for (const char* other : {R"({"type":"welcome"})", R"({"type":"ack","seq":3})", "not json"})
        EXPECT_EQ(foxglove_control_of(make_shared_bytes(other))->kind, FoxgloveControl::Kind::none);
}

TEST(FoxgloveControl, OneMessageIsTranslatedOnceForEveryClientThatGetsIt) {
    const auto message = make_shared_bytes(R"({"type":"event","tick":7,"kind":"reset"})");
    const auto first = foxglove_control_of(message);
    for (int client = 0; client < 200; ++client)
        EXPECT_EQ(foxglove_control_of(message), first);  // the same object: no second parse
    // Another message with the same text is another message.
    const auto again = make_shared_bytes(std::string(*message));
    EXPECT_NE(foxglove_control_of(again), first);
    EXPECT_EQ(foxglove_control_of(again)->event_json, first->event_json);
}

}  // namespace
