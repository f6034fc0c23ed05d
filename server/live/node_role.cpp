#include "live/node_role.hpp"

#include <nlohmann/json.hpp>

#include "live/api/api_routes.hpp"
#include "live/api/study_routes.hpp"
#include "live/foxglove/foxglove_connection.hpp"
#include "live/native/node_socket.hpp"
#include "live/transport/request_target.hpp"

namespace server {
namespace {

class NodeRole : public ServerRole {
public:
    explicit NodeRole(std::string console_url) : console_url_(std::move(console_url)) {}

    void serve_native(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                      ConnectionLimits::Hold hold) override {
        serve_node_socket(std::move(transport), std::move(request), std::move(hub),
                          std::move(hold));
    }

    void admit_foxglove(std::shared_ptr<Hub> hub, FoxgloveAsk ask,
                        std::function<void(FoxgloveAnswer)> then) override {
        auto admission = server::admit_foxglove(*hub, ask.mission, ask.token, ask.address);
        then(foxglove_answer(std::move(hub), ask.subprotocol, std::move(admission)));
    }

    std::optional<ApiJob> answer_later(const ApiRequest& request, Hub& hub) override {
        if (auto job = study_api_job(request, hub))
            return job;
        return session_api_job(request, hub);
    }

    std::optional<ApiReply> answer(const ApiRequest& request, Hub& hub) override {
        if (path_of(request.target) == "/api/edges") {
            if (!request.is_read())
                return api_method_not_allowed("GET, HEAD");
            const auto& o = hub.options();
            const std::string name = o.nats_url.empty() ? "" : o.cluster_name;
            return api_json(200, nlohmann::json::array(
                                     {{{"edge", name}, {"url", console_url_}, {"self", true}}}));
        }
        return handle_api(request, hub);
    }

    bool allows_peer_origin(std::string_view) const override { return false; }

private:
    const std::string console_url_;
};

}  // namespace

std::shared_ptr<ServerRole> make_node_role(std::string console_url) {
    return std::make_shared<NodeRole>(std::move(console_url));
}

}  // namespace server
