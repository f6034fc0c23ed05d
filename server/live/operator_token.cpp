#include "live/operator_token.hpp"

#include <random>

namespace server {

std::string generate_operator_token() {
    std::random_device entropy;  // /dev/urandom on Linux
    static constexpr char kHex[] = "0123456789abcdef";
    std::string token;
    for (int word = 0; word < 4; ++word) {
        std::uint32_t bits = entropy();
        for (int digit = 0; digit < 8; ++digit, bits >>= 4)
            token.push_back(kHex[bits & 0xf]);
    }
    return token;
}

std::optional<std::string> operator_token_problem(std::string_view token) {
    if (token.size() < 16 || token.size() > 128) {
        return "must be 16 to 128 characters long, got " + std::to_string(token.size());
    }
    for (const char c : token) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                           (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' || c == '~';
        if (!plain)
            return "may hold only letters, digits and - . _ ~";
    }
    return std::nullopt;
}

bool tokens_equal(std::string_view presented, std::string_view expected) {
    // Walk the expected token whatever was presented, folding every difference into one value.
    unsigned difference = presented.size() == expected.size() ? 0u : 1u;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const char p = i < presented.size() ? presented[i] : '\0';
        difference |= static_cast<unsigned char>(p ^ expected[i]);
    }
    return difference == 0;
}

}  // namespace server
