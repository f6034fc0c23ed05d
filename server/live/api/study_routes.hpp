#pragma once
// The HTTP API of operator studies (studies/README.md, proto/PROTOCOL.md "Studies"): the
// participant's routes, which take the study's invitation token and reach that participant's
// own steps alone, and the experimenter's, which take the operator token. Every route reads or
// writes the store, so each is a job for the work pool. Transport-free (api_exchange.hpp).
#include <optional>

#include "live/api_exchange.hpp"
#include "live/hub.hpp"

namespace server {

// nullopt when the target is not under /api/studies.
std::optional<ApiJob> study_api_job(const ApiRequest& request, Hub& hub);

}  // namespace server
