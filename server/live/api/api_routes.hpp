#pragma once
// The HTTP API of a server that runs missions (node_role.cpp answers with it): /healthz,
// /metrics, /api/missions and the recorded sessions; an edge answers its own routes and the rest
// with these (edge_role.cpp). Transport-free (api_exchange.hpp).
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "live/api_exchange.hpp"
#include "live/hub.hpp"

namespace server {

// Replies of every route: a JSON body, a JSON {"error": message}, a 405 naming what is allowed.
ApiReply api_json(int status, const nlohmann::json& body);
ApiReply api_error(int status, const std::string& message);
ApiReply api_method_not_allowed(const std::string& allow);

// A mission as GET /api/missions lists it (and as a cluster node announces it).
nlohmann::json mission_status_json(const MissionStatus& status);

// nullopt when the target is not an API route (the static files answer it).
std::optional<ApiReply> handle_api(const ApiRequest& request, Hub& hub);

// The recorded-session routes (/api/sessions...) read the store and may re-simulate: they come as
// a job for the work pool. nullopt when the target is not one of them.
std::optional<ApiJob> session_api_job(const ApiRequest& request, Hub& hub);

}  // namespace server
