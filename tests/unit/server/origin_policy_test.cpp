// Which pages may open the WebSocket, and the one loopback test behind it.
#include <gtest/gtest.h>

#include "live/transport/origin_policy.hpp"

using namespace server;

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

TEST(OriginPolicy, TheOwnOriginOfAnIpv6HostIsBracketed) {
    const OriginPolicy policy("2001:db8::5", 8080, {});
    EXPECT_TRUE(policy.allows("http://[2001:db8::5]:8080"));
    EXPECT_FALSE(policy.allows("http://2001:db8::5:8080"));
}

TEST(LoopbackHost, OneAnswerForEverySpellingOfLoopback) {
    for (const char* host : {"localhost", "LocalHost", "127.0.0.1", "127.9.9.9", "::1", "[::1]"})
        EXPECT_TRUE(is_loopback_host(host)) << host;
    for (const char* host :
         {"0.0.0.0", "::", "[::]", "192.168.1.20", "127.evil.example", "127.0.0.1.evil.example",
          "localhost.evil.example", "[127.0.0.1]x", ""})
        EXPECT_FALSE(is_loopback_host(host)) << host;
    EXPECT_EQ(host_for_url("::1"), "[::1]");
    EXPECT_EQ(host_for_url("127.0.0.1"), "127.0.0.1");
}

TEST(OriginPolicy, ATlsServersOwnOriginIsHttps) {
    const OriginPolicy policy("192.168.1.20", 8443, {}, "https");
    EXPECT_TRUE(policy.allows("https://192.168.1.20:8443"));
    EXPECT_FALSE(policy.allows("http://192.168.1.20:8443"));
}

TEST(OriginOf, IsWhatABrowserSendsForAUrl) {
    EXPECT_EQ(server::origin_of("https://Edge3.example.org:8443/swarm/"),
              "https://edge3.example.org:8443");
    EXPECT_EQ(server::origin_of("https://edge.example.org:443/"), "https://edge.example.org");
    EXPECT_EQ(server::origin_of("http://edge.example.org:80/"), "http://edge.example.org");
    EXPECT_EQ(server::origin_of("http://edge.example.org:443/"), "http://edge.example.org:443");
    EXPECT_EQ(server::origin_of("http://[::1]:8081/"), "http://[::1]:8081");
    EXPECT_EQ(server::origin_of("http://127.0.0.1:8081"), "http://127.0.0.1:8081");
}
