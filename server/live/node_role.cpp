#include "live/node_role.hpp"

#include "live/api/api_routes.hpp"
#include "live/foxglove/foxglove_connection.hpp"
#include "live/native/node_socket.hpp"

namespace server {
namespace {

class NodeRole : public ServerRole {
public:
    void serve_native(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                      ConnectionLimits::Hold hold) override {
        serve_node_socket(std::move(transport), std::move(request), std::move(hub),
                          std::move(hold));
    }

    void admit_foxglove(std::shared_ptr<Hub> hub, FoxgloveAsk ask,
                        std::function<void(FoxgloveAnswer)> then) override {
        auto admission = server::admit_foxglove(*hub, ask.mission, ask.token);
        then(foxglove_answer(std::move(hub), ask.subprotocol, std::move(admission)));
    }

    std::optional<ApiJob> answer_later(const ApiRequest& request, Hub& hub) override {
        return session_api_job(request, hub);
    }

    std::optional<ApiReply> answer(const ApiRequest& request, Hub& hub) override {
        return handle_api(request, hub);
    }

    bool allows_peer_origin(std::string_view) const override { return false; }
};

}  // namespace

std::shared_ptr<ServerRole> make_node_role() {
    return std::make_shared<NodeRole>();
}

}  // namespace server
