#include "live/cluster/edge_socket.hpp"

#include "live/cluster/cluster_edge.hpp"
#include "live/native/native_front.hpp"
#include "live/native/native_socket.hpp"

namespace server {
namespace {

// A client of an edge: its messages go to the node that owns its mission, which answers as it
// would its own socket. The edge itself answers only what needs no node: a malformed message, a
// message before the hello, a ping, and a live client's view (applied here, to the frames this
// edge fans out).
class EdgeSocket : public NativeSocket {
public:
    EdgeSocket(Transport&& transport, std::shared_ptr<Hub> hub, std::shared_ptr<ClusterEdge> edge)
        : NativeSocket(std::move(transport), std::move(hub)), edge_(std::move(edge)) {}

private:
    ClusterEdge& edge() { return *edge_; }

    void on_open() override {}
    void on_finish() override { edge().forget(id()); }

    void refuse(proto::ErrorCode code, const std::string& message) override {
        hub().metrics().count_rejection(code);
        queue_control(make_shared_bytes(proto::make_error_message(code, message, std::nullopt)));
    }

    void on_message(std::string text, bool) override {
        auto message = pre_dispatch(text, said_hello_, front_);
        if (!message)
            return;
        if (auto* view = std::get_if<proto::View>(&*message); view && live_)
            edge().set_view(id(), view->view);
        edge().forward(id(), text);
    }

    void on_hello(const proto::Hello& hello, std::string_view text) {
        auto route = edge().joined_route(id());
        std::string problem;
        if (!route)
            route = edge().route(hello, problem);
        if (!route) {
            hub().metrics().count_rejection(proto::ErrorCode::not_found);
            return queue_control(make_shared_bytes(problem));
        }
        if (!said_hello_) {
            count_role(hello.role);
            greeted();
            live_ = !hello.replay;
            said_hello_ = true;
        }
        edge().forward_hello(id(), *route, as_client(), gone_callback(), text);
    }

    // The node has gone: what the client had from it is over.
    std::function<void(const std::string&)> gone_callback() {
        return [weak = weak_from_this()](const std::string& why) {
            auto session = weak.lock();
            if (!session)
                return;
            auto self = std::static_pointer_cast<EdgeSocket>(session);
            self->post_to_strand([self, why] {
                self->refuse(proto::ErrorCode::not_found, why + "; reconnect to continue");
                self->close_with(CloseCode::going_away);
            });
        };
    }

    const std::shared_ptr<ClusterEdge> edge_;
    bool said_hello_ = false;  // to a node; whether it accepted is the node's to say
    bool live_ = false;
    // What comes before forwarding: parse errors, the hello, ping.
    const NativeFront front_{
        [this](proto::ErrorCode code, const std::string& why, std::optional<std::int64_t> seq) {
            hub().metrics().count_rejection(code);
            queue_control(make_shared_bytes(proto::make_error_message(code, why, seq)));
        },
        [this](SharedBytes message) { queue_control(std::move(message)); },
        [this](const proto::Hello& hello, std::string_view text) { on_hello(hello, text); }};
};

}  // namespace

void serve_edge_socket(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                       ConnectionLimits::Hold hold, std::shared_ptr<ClusterEdge> edge) {
    auto socket =
        std::make_shared<EdgeSocket>(std::move(transport), std::move(hub), std::move(edge));
    socket->start(std::move(request), std::nullopt, std::move(hold));
}

}  // namespace server
