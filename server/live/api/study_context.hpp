#pragma once
// What the study routes share: a connection to the store for one request, and the participant's
// routes (study_participant_routes.cpp), which study_routes.cpp hands on beside the experimenter's.
#include <cstdint>
#include <string>

#include "db/study_store.hpp"
#include "live/api_exchange.hpp"
#include "live/hub.hpp"

namespace server {

// What every route holds: the hub, a connection to the store, the study's records.
struct StudyContext {
    Hub& hub;
    db::Database database;
    db::StudyStore store;
    explicit StudyContext(Hub& h) : hub(h), database(h.options().db_path), store(database) {}
};

// join, state, consent, start, answers.
bool is_participant_action(const std::string& action);

// POST /api/studies/ID/ACTION, one of is_participant_action()'s.
ApiReply participant_route(StudyContext& c, std::int64_t study_id, const std::string& action,
                           const ApiRequest& request);

}  // namespace server
