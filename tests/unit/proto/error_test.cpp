#include "proto/error.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

TEST(ErrorMessage, CarriesCodeMessageAndReference) {
    const auto j = nlohmann::json::parse(
        proto::make_error_message(proto::ErrorCode::forbidden, "only the pilot may steer", 17));
    EXPECT_EQ(j.at("type"), "error");
    EXPECT_EQ(j.at("code"), "forbidden");
    EXPECT_EQ(j.at("message"), "only the pilot may steer");
    EXPECT_EQ(j.at("ref_seq"), 17);
}

TEST(ErrorMessage, OmitsReferenceWhenThereIsNone) {
    const auto j =
        nlohmann::json::parse(proto::make_error_message(proto::ErrorCode::bad_json, "x"));
    EXPECT_FALSE(j.contains("ref_seq"));
    EXPECT_EQ(j.at("code"), "bad_json");
}

TEST(ErrorMessage, InvalidUtf8InTheMessageIsReplacedNotThrown) {
    const std::string bad = "bad \xff\xfe bytes";
    std::string text;
    ASSERT_NO_THROW(text = proto::make_error_message(proto::ErrorCode::bad_value, bad));
    EXPECT_TRUE(nlohmann::json::accept(text));
}

TEST(ErrorCodes, EveryCodeHasANameOfItsOwnAsPROTOCOLmdListsIt) {
    std::set<std::string> names;
    for (std::size_t code = 0; code < proto::kErrorCodeCount; ++code)
        names.insert(proto::error_code_name(static_cast<proto::ErrorCode>(code)));
    EXPECT_EQ(names, (std::set<std::string>{"bad_json", "unknown_type", "bad_value", "forbidden",
                                            "rate_limited", "too_large", "not_found"}));
}
