#include "sim/json_fields.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace sim {

using nlohmann::json;

namespace {

constexpr double kMaxSafeInteger = 9007199254740991.0;  // 2^53 - 1

std::string number_text(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

}  // namespace

JsonFields::JsonFields(const json& object, std::string path, std::string noun)
    : j_(object), path_(std::move(path)), noun_(std::move(noun)) {
    if (!j_.is_object())
        throw JsonFieldError{path_, "must be an object"};
}

std::string JsonFields::path_of(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

bool JsonFields::has(const std::string& key) const {
    return j_.contains(key);
}

void JsonFields::fail(const std::string& key, const std::string& problem) const {
    throw JsonFieldError{path_of(key), problem};
}

const json& JsonFields::get(const std::string& key) {
    if (!j_.contains(key))
        fail(key, "is required");
    used_.insert(key);
    return j_.at(key);
}

JsonFields JsonFields::object(const std::string& key) {
    return JsonFields(get(key), path_of(key), noun_);
}

const json& JsonFields::array(const std::string& key) {
    const json& v = get(key);
    if (!v.is_array())
        fail(key, "must be an array");
    return v;
}

double JsonFields::number(const std::string& key) {
    const json& v = get(key);
    if (!v.is_number())
        fail(key, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x))
        fail(key, "must be finite");
    return x;
}

double JsonFields::number(const std::string& key, double lo, double hi) {
    const json& v = get(key);
    if (!v.is_number())
        fail(key, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
        fail(key, "must be in [" + number_text(lo) + ", " + number_text(hi) + "], got " +
                      number_text(x));
    return x;
}

double JsonFields::number_or(const std::string& key, double fallback, double lo, double hi) {
    return has(key) ? number(key, lo, hi) : fallback;
}

std::int64_t JsonFields::integer(const std::string& key, std::int64_t min) {
    const json& v = get(key);
    if (!v.is_number_integer() || std::abs(v.get<double>()) > kMaxSafeInteger)
        fail(key, "must be an integer");
    const auto x = v.get<std::int64_t>();
    if (x < min)
        fail(key, "must be >= " + std::to_string(min));
    return x;
}

std::string JsonFields::string(const std::string& key) {
    const json& v = get(key);
    if (!v.is_string())
        fail(key, "must be a string");
    return v.get<std::string>();
}

std::string JsonFields::string(const std::string& key, std::size_t max_bytes) {
    std::string s = string(key);
    if (s.size() > max_bytes)
        fail(key, "longer than " + std::to_string(max_bytes) + " bytes");
    return s;
}

std::vector<std::string> JsonFields::keys() const {
    std::vector<std::string> out;
    for (const auto& item : j_.items())
        out.push_back(item.key());
    return out;
}

void JsonFields::finish() const {
    for (const auto& item : j_.items()) {
        if (!used_.count(item.key()))
            fail(item.key(), "unknown " + noun_);
    }
}

}  // namespace sim
