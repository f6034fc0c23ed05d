#include "cli/number_option.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace server {

CLI::Validator whole_number_in(std::uint64_t lo, std::uint64_t hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return CLI::Validator(
        [lo, hi, range](std::string& text) -> std::string {
            const auto problem = "must be a whole number in " + range + ", got " + text;
            const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
                return std::isdigit(static_cast<unsigned char>(c));
            });
            std::uint64_t value = 0;
            if (!digits ||
                std::from_chars(text.data(), text.data() + text.size(), value).ec != std::errc{})
                return problem;
            return value < lo || value > hi ? problem : std::string();
        },
        "INT in " + range);
}

CLI::Option* add_keep_option(CLI::App* app, const std::string& name,
                             std::optional<std::int64_t>& keep, const std::string& description) {
    static constexpr std::uint64_t kMost = std::uint64_t{1} << 40;
    const auto number = whole_number_in(0, kMost);
    return app
        ->add_option_function<std::string>(
            name,
            [&keep](const std::string& text) {
                keep = text == "all" ? std::nullopt : std::optional<std::int64_t>(std::stoll(text));
            },
            description)
        ->check(CLI::Validator(
            [number](std::string& text) {
                if (text == "all" || number(text).empty())
                    return std::string();
                return "must be 'all' or a whole number in [0, " + std::to_string(kMost) +
                       "], got " + text;
            },
            "N|all"));
}

CLI::Validator non_negative_size() {
    return CLI::Validator(
        [](std::string& text) {
            return text.starts_with('-')
                       ? "must be a size of 0 or more, such as 500MB or 2GiB, got " + text
                       : std::string();
        },
        "SIZE");
}

}  // namespace server
