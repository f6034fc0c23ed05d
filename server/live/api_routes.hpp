#pragma once
// The HTTP API beside the static console: /healthz, /metrics and /api/missions. Transport-free:
// http_connection.cpp turns a request into an ApiRequest, http_responses.cpp the ApiReply into a
// response.
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "live/hub.hpp"

namespace server {

struct ApiRequest {
    std::string method;  // "GET", "POST", ...
    std::string target;  // path and query, as sent
    std::string body;
    std::string authorization;  // the Authorization header, "" when absent
    std::string origin;         // the Origin header, "" when absent
};

struct ApiReply {
    int status = 200;
    std::string content_type = "application/json";
    std::string body;
    std::string allow;           // the Allow header of a 405
    std::filesystem::path file;  // when set, the body is this file's contents (deleted once open)
    std::string download_name;   // Content-Disposition: attachment; filename=...
};

// A mission as GET /api/missions lists it (and as a cluster node announces it).
nlohmann::json mission_status_json(const MissionStatus& status);

// nullopt when the target is not an API route (the static files answer it).
std::optional<ApiReply> handle_api(const ApiRequest& request, Hub& hub);

// The recorded-session routes (/api/sessions...) read the store and may re-simulate: they come as
// a job for the work pool. nullopt when the target is not one of them.
using ApiJob = std::function<ApiReply()>;
std::optional<ApiJob> session_api_job(const ApiRequest& request, Hub& hub);

}  // namespace server
