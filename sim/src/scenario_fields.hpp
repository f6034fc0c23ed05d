#pragma once
// The scenario reader's shared pieces (scenario.cpp, swarm_reader.cpp): errors that name a key's
// path, and the small readers of numbers and boxes. Private to sim/src.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/json_fields.hpp"
#include "sim/scenario.hpp"

namespace sim::scenario_fields {

using nlohmann::json;

[[noreturn]] inline void fail(const std::string& path, const std::string& problem) {
    throw ScenarioError(path + ": " + problem);
}

inline std::string number_text(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

inline std::string index_path(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
}

inline std::vector<double> numbers(const json& v, const std::string& path, std::size_t count) {
    if (!v.is_array() || v.size() != count) {
        fail(path, "must be an array of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) {
        if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
            fail(index_path(path, i), "must be a finite number");
        }
        out.push_back(v[i].get<double>());
    }
    return out;
}

inline Box read_box(const json& v, const std::string& path) {
    const auto n = numbers(v, path, 4);
    if (!(n[2] > n[0] && n[3] > n[1]))
        fail(path, "must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
    return {n[0], n[1], n[2], n[3]};
}

inline bool box_inside(const Box& inner, const Box& outer) {
    return inner.x0 >= outer.x0 && inner.y0 >= outer.y0 && inner.x1 <= outer.x1 &&
           inner.y1 <= outer.y1;
}

// swarm: count, spawn or groups, heading, speeds, radius, zones and the rest (swarm_reader.cpp).
SwarmDef read_swarm(JsonFields swarm, const Box& bounds);

}  // namespace sim::scenario_fields
