// The operator token: generated, checked and compared in constant time.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "live/operator_token.hpp"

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
