// The transport-free parts of the real-time server: token, Origin policy, rate limiter, send
// queue and metrics.
#include <gtest/gtest.h>

#include <chrono>

#include "metrics.hpp"
#include "operator_token.hpp"
#include "origin_policy.hpp"
#include "outbound_queue.hpp"
#include "rate_limiter.hpp"

using namespace server;

TEST(OperatorToken, GeneratedTokensAreLongRandomAndValid) {
    const auto a = generate_operator_token(), b = generate_operator_token();
    EXPECT_EQ(a.size(), 32u);
    EXPECT_NE(a, b);
    EXPECT_FALSE(operator_token_problem(a).has_value());
}

TEST(OperatorToken, ShortOrUnsafeTokensAreRefusedWithAReason) {
    EXPECT_NE(operator_token_problem("short")->find("16 to 128"), std::string::npos);
    EXPECT_TRUE(operator_token_problem(std::string(129, 'a')).has_value());
    EXPECT_NE(operator_token_problem("has space in it ....")->find("letters"), std::string::npos);
    EXPECT_TRUE(operator_token_problem("quote\"quote\"quote\"").has_value());
    EXPECT_FALSE(operator_token_problem("Abc-def.ghi_jkl~mno").has_value());
}

TEST(OperatorToken, ComparisonIsExact) {
    EXPECT_TRUE(tokens_equal("abcdefghijklmnop", "abcdefghijklmnop"));
    EXPECT_FALSE(tokens_equal("abcdefghijklmnoq", "abcdefghijklmnop"));
    EXPECT_FALSE(tokens_equal("abcdefghijklmno", "abcdefghijklmnop"));
    EXPECT_FALSE(tokens_equal("abcdefghijklmnopq", "abcdefghijklmnop"));
    EXPECT_FALSE(tokens_equal("", "abcdefghijklmnop"));
    EXPECT_FALSE(tokens_equal(std::string_view("abcdefghijklmnop\0", 17), "abcdefghijklmnop"));
}

TEST(OriginPolicy, LoopbackAndOwnOriginPassOthersDoNot) {
    const OriginPolicy policy("192.168.1.20", 8080, {"https://console.example"});
    EXPECT_TRUE(policy.allows(""));  // not a browser page
    EXPECT_TRUE(policy.allows("http://127.0.0.1:8080"));
    EXPECT_TRUE(policy.allows("http://localhost:3000"));
    EXPECT_TRUE(policy.allows("http://[::1]:8080"));
    EXPECT_TRUE(policy.allows("http://127.9.9.9"));
    EXPECT_TRUE(policy.allows("http://192.168.1.20:8080"));
    EXPECT_TRUE(policy.allows("HTTPS://CONSOLE.EXAMPLE"));
    EXPECT_FALSE(policy.allows("http://192.168.1.20:9999"));
    EXPECT_FALSE(policy.allows("http://evil.example"));
    EXPECT_FALSE(policy.allows("http://127.0.0.1.evil.example"));
    EXPECT_FALSE(policy.allows("http://localhost.evil.example:8080"));
    EXPECT_FALSE(policy.allows("http://evil.example@127.0.0.1"));
    EXPECT_FALSE(policy.allows("null"));
    EXPECT_FALSE(policy.allows("file://"));
    EXPECT_FALSE(policy.allows("https://console.example:444"));
}

TEST(RateLimiter, AllowsTheBurstThenTheRate) {
    RateLimiter limiter(10, 20);
    const auto t0 = RateLimiter::Clock::now();
    int allowed = 0;
    for (int i = 0; i < 50; ++i)
        allowed += limiter.allow(t0);
    EXPECT_EQ(allowed, 20);
    EXPECT_FALSE(limiter.allow(t0 + std::chrono::milliseconds(50)));  // half a token
    EXPECT_TRUE(limiter.allow(t0 + std::chrono::milliseconds(100)));
    // A long pause refills to the burst, not beyond.
    allowed = 0;
    for (int i = 0; i < 50; ++i)
        allowed += limiter.allow(t0 + std::chrono::seconds(60));
    EXPECT_EQ(allowed, 20);
}

TEST(OutboundQueue, KeepsEveryControlMessageAndOnlyTheNewestFrame) {
    OutboundQueue q;
    auto text = [](std::string s) { return std::make_shared<const std::string>(std::move(s)); };
    q.offer_frame(text("frame 1"));
    q.push_control(text("ack 1"));
    q.offer_frame(text("frame 2"));
    q.push_control(text("presence"));
    q.offer_frame(text("frame 3"));
    EXPECT_EQ(q.frames_dropped(), 2u);
    EXPECT_EQ(q.queued_bytes(), std::string("ack 1presenceframe 3").size());
    auto next = q.take();
    EXPECT_EQ(*next->data, "ack 1");
    EXPECT_FALSE(next->binary);
    EXPECT_EQ(*q.take()->data, "presence");
    next = q.take();
    EXPECT_EQ(*next->data, "frame 3");
    EXPECT_TRUE(next->binary);
    EXPECT_FALSE(q.take().has_value());
    EXPECT_EQ(q.queued_bytes(), 0u);
}

TEST(Metrics, HistogramIsCumulativeAndRendered) {
    Histogram h({0.001, 0.005});
    h.observe(0.0005);
    h.observe(0.002);
    h.observe(0.002);
    h.observe(0.5);
    const auto s = h.snapshot();
    EXPECT_EQ(s.cumulative, (std::vector<std::uint64_t>{1, 3, 4}));
    EXPECT_NEAR(s.sum, 0.5045, 1e-9);

    ServerMetrics m;
    m.frames_sent = 12;
    m.count_rejection(proto::ErrorCode::rate_limited);
    MissionMetrics mission;
    mission.id = 3;
    mission.ticks = 4;
    mission.tick_seconds = s;
    const std::string text = render_metrics(m, {mission}, {});
    EXPECT_NE(text.find("swarmpilot_tick_duration_seconds_bucket{mission=\"3\",le=\"0.005\"} 3"),
              std::string::npos);
    EXPECT_NE(text.find("swarmpilot_tick_duration_seconds_bucket{mission=\"3\",le=\"+Inf\"} 4"),
              std::string::npos);
    EXPECT_NE(text.find("swarmpilot_frames_sent_total 12"), std::string::npos);
    EXPECT_NE(text.find("swarmpilot_messages_rejected_total{reason=\"rate_limited\"} 1"),
              std::string::npos);
    EXPECT_NE(text.find("# TYPE swarmpilot_ticks_total counter"), std::string::npos);
    EXPECT_GT(resident_memory_bytes(), 1u << 20);
}
