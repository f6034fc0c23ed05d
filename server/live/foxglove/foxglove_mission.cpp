#include "live/foxglove/foxglove_mission.hpp"

#include "live/hub.hpp"
#include "live/operator_access.hpp"
#include "live/transport/request_target.hpp"

namespace server {

namespace {

class LocalFoxgloveMission : public FoxgloveMission {
public:
    explicit LocalFoxgloveMission(std::shared_ptr<Mission> mission)
        : mission_(std::move(mission)) {}

    const proto::MissionInfo& info() const override { return mission_->info(); }
    const sim::Scenario& scenario() const override { return mission_->scenario(); }
    void join(MissionMember member, std::function<void(const std::string&)>) override {
        mission_->join(std::move(member));  // it goes only with this server
    }
    void leave(std::int64_t client) override { mission_->leave(client); }
    void teleop(std::int64_t client, const proto::Command& command) override {
        mission_->receive_teleop(client, command);
    }

private:
    std::shared_ptr<Mission> mission_;
};

}  // namespace

std::shared_ptr<FoxgloveMission> local_foxglove_mission(std::shared_ptr<Mission> mission) {
    return std::make_shared<LocalFoxgloveMission>(std::move(mission));
}

FoxgloveAdmission admit_foxglove(Hub& hub, const std::optional<std::string>& mission_text,
                                 const std::optional<std::string>& token,
                                 const std::string& address) {
    FoxgloveAdmission admission;
    std::shared_ptr<Mission> mission;
    if (!mission_text) {
        mission = mission_asked(hub, std::nullopt);
    } else if (const auto id = parse_id(*mission_text)) {
        mission = mission_asked(hub, id);
    }
    if (!mission) {
        admission.status = 404;
        admission.error = "mission: no mission " + mission_text.value_or("");
        return admission;
    }
    const auto check = token ? check_operator_token(hub, *token, TokenVia::foxglove, address)
                             : TokenCheck::accepted;
    if (check != TokenCheck::accepted) {
        hub.metrics().refused_token.fetch_add(1);  // an upgrade refused, besides the token
        admission.status = check == TokenCheck::throttled ? 429 : 403;
        admission.error = "token: " + token_refusal(hub, check, address);
        return admission;
    }
    admission.mission = local_foxglove_mission(std::move(mission));
    admission.operator_role = token.has_value();
    return admission;
}

}  // namespace server
