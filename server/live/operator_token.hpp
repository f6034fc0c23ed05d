#pragma once
// The operator token: the one secret that separates who may steer from who may only watch.
#include <optional>
#include <string>
#include <string_view>

namespace server {

// 32 hexadecimal digits (128 bits) from the operating system's random source.
std::string generate_operator_token();

// Why `token` cannot be the operator token, or nullopt when it can: 16 to 128 characters, each a
// letter, digit or one of - . _ ~ (so that it travels in a URL unescaped).
std::optional<std::string> operator_token_problem(std::string_view token);

// Compares in time that depends only on the lengths, never on where the texts first differ.
bool tokens_equal(std::string_view presented, std::string_view expected);

}  // namespace server
