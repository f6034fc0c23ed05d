#include "live/transport/request_target.hpp"

#include <charconv>

#include <boost/url/parse.hpp>
#include <boost/url/parse_query.hpp>

namespace server {

std::optional<RequestTarget> RequestTarget::parse(std::string_view target) {
    const auto url = boost::urls::parse_origin_form(target);
    if (!url)
        return std::nullopt;
    std::string path = url->path();
    if (path.find('\0') != std::string::npos)
        return std::nullopt;
    return RequestTarget(std::move(path), std::string(url->encoded_query()));
}

std::optional<std::string> RequestTarget::query_value(std::string_view key) const {
    const auto params = boost::urls::parse_query(query_);
    if (!params)
        return std::nullopt;
    const auto it = params->find(key);
    if (it == params->end() || !(*it).has_value)
        return std::nullopt;
    return (*it).value.decode();
}

std::string path_of(std::string_view target) {
    const auto parsed = RequestTarget::parse(target);
    return parsed ? parsed->path() : std::string();
}

std::optional<std::int64_t> integer_of(std::string_view text) {
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    return value;
}

std::optional<std::int64_t> parse_id(std::string_view text) {
    const auto id = integer_of(text);
    return id && *id > 0 ? id : std::nullopt;
}

}  // namespace server
