#pragma once
// Numeric command-line options checked as the user typed them, before any conversion: a value
// that is not a number of the kind asked, or lies outside the option's range, is refused with
// the option, the range and the value named ("--ticks: must be a whole number in [1, 1000000000],
// got -5"), never wrapped into an unsigned type or clamped in silence.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace server {

// A whole number in decimal digits, lo <= value <= hi (lo >= 0).
CLI::Validator whole_number_in(std::uint64_t lo, std::uint64_t hi);

// How many sessions to keep, alike for `serve --keep-sessions` and `sessions prune --keep`: a
// whole number N in [0, 2^40] keeps the newest N (0: none that has finished; a live session is
// never deleted), "all" (nullopt) keeps every session.
CLI::Option* add_keep_option(CLI::App* app, const std::string& name,
                             std::optional<std::int64_t>& keep, const std::string& description);

// A size such as 500MB or 2GiB (CLI::AsSizeValue), never negative.
CLI::Validator non_negative_size();

}  // namespace server
