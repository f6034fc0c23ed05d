// The strict JSON reader shared by scenarios and protocol messages.
#include "sim/json_fields.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

using nlohmann::json;
using sim::JsonFieldError;
using sim::JsonFields;

namespace {

// The error text of `read`, "" when it does not throw.
template <class Read>
std::string problem_of(Read read) {
    try {
        read();
    } catch (const JsonFieldError& e) {
        return e.text();
    }
    return "";
}

}  // namespace

TEST(JsonFields, ReadsTypedFieldsAndNamesTheNestedPathOfAProblem) {
    const json j = json::parse(R"({"a": {"b": 2.5, "n": 7, "s": "hi"}, "list": [1]})");
    JsonFields top(j, "");
    JsonFields a = top.object("a");
    EXPECT_EQ(a.number("b", 0, 3), 2.5);
    EXPECT_EQ(a.integer("n", 0), 7);
    EXPECT_EQ(a.string("s", 2), "hi");
    EXPECT_EQ(top.array("list").size(), 1u);
    EXPECT_EQ(a.number_or("missing", 4, 0, 5), 4);
    EXPECT_EQ(problem_of([&] { a.number("b", 0, 1); }), "a.b: must be in [0, 1], got 2.5");
    EXPECT_EQ(problem_of([&] { a.integer("b", 0); }), "a.b: must be an integer");
    EXPECT_EQ(problem_of([&] { a.integer("n", 8); }), "a.n: must be >= 8");
    EXPECT_EQ(problem_of([&] { a.string("s", 1); }), "a.s: longer than 1 bytes");
    EXPECT_EQ(problem_of([&] { a.string("n"); }), "a.n: must be a string");
    EXPECT_EQ(problem_of([&] { a.get("zz"); }), "a.zz: is required");
    EXPECT_EQ(problem_of([&] { top.object("list"); }), "list: must be an object");
}

TEST(JsonFields, AFieldNobodyReadIsAnErrorInTheCallersWords) {
    const json j = json::parse(R"({"type": "ping", "t": 1, "x": 2})");
    JsonFields message(j, "ping", "field");
    message.get("type");
    message.number("t");
    EXPECT_EQ(problem_of([&] { message.finish(); }), "ping.x: unknown field");
    message.get("x");
    EXPECT_EQ(problem_of([&] { message.finish(); }), "");
    JsonFields scenario(j, "");
    EXPECT_EQ(problem_of([&] { scenario.finish(); }), "t: unknown key");
}
