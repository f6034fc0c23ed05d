#include "live/http_server.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include "live/cluster/cluster_edge.hpp"
#include "live/cluster/cluster_node.hpp"
#include "live/edge_role.hpp"
#include "live/hub.hpp"
#include "live/node_role.hpp"
#include "live/transport/http_connection.hpp"
#include "live/transport/listener.hpp"
#include "live/transport/origin_policy.hpp"

namespace server {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

std::string console_url(const ServerOptions& options, std::uint16_t port) {
    return std::string(options.tls_cert.empty() ? "http" : "https") + "://" +
           host_for_url(options.host) + ":" + std::to_string(port) + "/";
}

namespace {

// What an edge tells the other edges browsers reach it at: --advertise, else its console URL
// when that names one address (not 0.0.0.0 or ::, which no browser can open).
std::string advertised_url(const ServerOptions& options, std::uint16_t port) {
    if (!options.advertise_url.empty())
        return options.advertise_url;
    if (options.host == "0.0.0.0" || options.host == "::")
        return "";
    return console_url(options, port);
}

}  // namespace

struct HttpServer::Impl {
    // The signals are caught from construction on, before the URL is printed, so that a SIGTERM
    // sent by whoever read the URL always ends in a clean stop.
    explicit Impl(const ServerOptions& options)
        : signals(io, SIGINT, SIGTERM),
          shutdown_timer(io),
          listener(io, options.host, options.port) {
        hub = std::make_shared<Hub>(io, options, listener.port());
        if (options.edge) {
            auto edge = std::make_shared<ClusterEdge>(io, options.nats_url, options.cluster_name);
            edge->advertise(advertised_url(options, listener.port()));
            hub->set_cluster_metrics([edge] { return edge->metrics_text(); });
            hub->set_role(make_edge_role(std::move(edge)));
            return;
        }
        hub->set_role(make_node_role(console_url(options, listener.port())));
        hub->missions().create(sim::load_scenario(options.scenario), "", false);
        if (!options.nats_url.empty()) {
            node = std::make_unique<ClusterNode>(io, hub, options.nats_url, options.cluster_name);
            hub->set_cluster_metrics([n = node.get()] { return n->metrics_text(); });
        }
    }

    void accept() {
        listener.start(
            [this](tcp::socket socket) {
                boost::system::error_code ignored;
                socket.set_option(tcp::no_delay(true), ignored);
                socket.set_option(
                    asio::socket_base::send_buffer_size(hub->options().send_buffer_bytes), ignored);
                const auto peer = socket.remote_endpoint(ignored);
                auto admission = hub->limits().admit(ignored ? "?" : peer.address().to_string());
                if (!admission.hold) {
                    auto& m = hub->metrics();
                    (admission.refusal == ConnectionLimits::Refusal::per_ip ? m.refused_per_ip
                                                                            : m.refused_http_full)
                        .fetch_add(1);
                    if (hub->tls())
                        return socket.close(ignored);  // a 503 in clear text means nothing to it
                    return refuse_http(std::move(socket), admission.refusal);
                }
                serve_http(std::move(socket), hub, std::move(admission.hold));
            },
            hub->metrics().accept_errors);
    }

    void stop() {
        asio::post(io, [this] {
            if (stopping.exchange(true))
                return;
            listener.close();
            boost::system::error_code ignored;
            signals.cancel(ignored);
            if (node)
                node->stop();  // the edges drop this node's missions at once
            hub->begin_shutdown();
            shutdown_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
            wait_for_connections();
        });
    }

    // Every 20 ms until the WebSockets have closed or the deadline has passed; then the rest
    // (idle keep-alive HTTP connections, clients that never answer the close) are dropped.
    void wait_for_connections() {
        if (hub->open_connections() == 0 || std::chrono::steady_clock::now() > shutdown_deadline) {
            io.stop();
            return;
        }
        shutdown_timer.expires_after(std::chrono::milliseconds(20));
        shutdown_timer.async_wait([this](boost::system::error_code) { wait_for_connections(); });
    }

    asio::io_context io;
    asio::signal_set signals;
    asio::steady_timer shutdown_timer;
    Listener listener;         // bound before the hub exists: its Origin policy needs the port
    std::shared_ptr<Hub> hub;  // connections share it, so it outlives the last of them
    std::unique_ptr<ClusterNode> node;  // with --nats
    std::atomic<bool> stopping{false};
    std::chrono::steady_clock::time_point shutdown_deadline;
};

HttpServer::HttpServer(ServerOptions options) : impl_(std::make_unique<Impl>(options)) {}

HttpServer::~HttpServer() = default;

std::uint16_t HttpServer::port() const {
    return impl_->listener.port();
}

void HttpServer::run() {
    impl_->signals.async_wait([this](boost::system::error_code ec, int) {
        if (!ec)
            impl_->stop();
    });
    impl_->accept();
    std::vector<std::thread> helpers;
    for (int i = 1; i < impl_->hub->options().io_threads; ++i)
        helpers.emplace_back([this] { impl_->io.run(); });
    impl_->io.run();
    for (auto& t : helpers)
        t.join();
    impl_->hub->finish_shutdown();
}

int HttpServer::sessions_marked_crashed() const {
    return impl_->hub->recorder_stats().sessions_marked_crashed;
}

void HttpServer::stop() {
    impl_->stop();
}

}  // namespace server
