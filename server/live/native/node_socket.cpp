#include "live/native/node_socket.hpp"

#include "live/native/native_session.hpp"
#include "live/native/native_socket.hpp"

namespace server {
namespace {

// A client of this server's own missions and recordings.
class NodeSocket : public NativeSocket {
public:
    using NativeSocket::NativeSocket;

private:
    void on_open() override {
        native_ = std::make_unique<NativeSession>(
            hub(), id(), as_client(), [this](SharedBytes message) { queue_control(message); },
            [this](proto::Role role) {
                count_role(role);
                greeted();
            },
            false, peer_address());
    }

    void on_finish() override { native_.reset(); }

    void refuse(proto::ErrorCode code, const std::string& message) override {
        native_->refuse(code, message);
    }

    void on_message(std::string text, bool) override { native_->on_text(text); }

    std::unique_ptr<NativeSession> native_;
};

}  // namespace

void serve_node_socket(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                       ConnectionLimits::Hold hold) {
    auto socket = std::make_shared<NodeSocket>(std::move(transport), std::move(hub));
    socket->start(std::move(request), std::nullopt, std::move(hold));
}

}  // namespace server
