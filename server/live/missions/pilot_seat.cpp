#include "live/missions/pilot_seat.hpp"

namespace server {

PilotSeat::TakeResult PilotSeat::take(std::int64_t client, proto::Role role) {
    if (role != proto::Role::operator_)
        return {Take::needs_operator, std::nullopt};
    if (pilot_ == client)
        return {Take::already_pilot, std::nullopt};
    const auto previous = pilot_;
    pilot_ = client;
    return {Take::taken, previous};
}

bool PilotSeat::release(std::int64_t client) {
    if (pilot_ != client)
        return false;
    pilot_.reset();
    return true;
}

bool PilotSeat::leave(std::int64_t client) {
    return release(client);
}

}  // namespace server
