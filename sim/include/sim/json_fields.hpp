#pragma once
// The one strict reader for the JSON objects swarmpilot accepts: scenario files (sim) and the
// protocol's control messages (proto). Every field is read with its type and range check, and
// finish() refuses any field nobody read, so a typo is an error rather than a default. A problem
// throws JsonFieldError naming the field's path ("swarm.zones.zor", "set_links.up"); each caller
// turns it into its own error (a ScenarioError, an `error` reply).
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <set>
#include <string>
#include <vector>

namespace sim {

struct JsonFieldError {
    std::string path;     // "swarm.count"
    std::string problem;  // "must be a number"
    std::string text() const { return path + ": " + problem; }
};

class JsonFields {
public:
    // `object` must outlive the reader. `noun` is what "unknown ..." calls a stray entry: "key"
    // in scenarios, "field" in messages. Throws when `object` is not a JSON object.
    JsonFields(const nlohmann::json& object, std::string path, std::string noun = "key");

    std::string path_of(const std::string& key) const;
    bool has(const std::string& key) const;
    [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

    // Each reads the field (so finish() accepts it) and throws when it is missing or wrong.
    const nlohmann::json& get(const std::string& key);
    JsonFields object(const std::string& key);
    const nlohmann::json& array(const std::string& key);
    double number(const std::string& key);                        // any finite number
    double number(const std::string& key, double lo, double hi);  // within [lo, hi]
    double number_or(const std::string& key, double fallback, double lo, double hi);
    // An integer that a double holds exactly (|x| <= 2^53 - 1), at least `min`.
    std::int64_t integer(const std::string& key, std::int64_t min);
    std::string string(const std::string& key);
    std::string string(const std::string& key, std::size_t max_bytes);

    std::vector<std::string> keys() const;
    // Throws for the first field that was never read.
    void finish() const;

private:
    const nlohmann::json& j_;
    std::string path_;
    std::string noun_;
    std::set<std::string> used_;
};

}  // namespace sim
