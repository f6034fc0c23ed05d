#pragma once
// The inside of a ClusterEdge (cluster_edge.hpp): its directory of nodes and peers, routing and
// fan-out here; the Foxglove clients in cluster_edge_foxglove.cpp, the API relay in
// cluster_edge_api.cpp. Private to those files; Asio stays in them and this header.
#include "live/cluster_edge.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "live/cluster_subjects.hpp"
#include "live/nats_link.hpp"
#include "live/origin_policy.hpp"
#include "live/prometheus_text.hpp"
#include "live/relayed_api.hpp"
#include "live/relayed_foxglove.hpp"
#include "live/request_target.hpp"
#include "proto/frame.hpp"

namespace server {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

inline constexpr auto kAliveEvery = std::chrono::seconds(1);
// Nodes announce themselves and edges say they are alive every second; three seconds without a
// word and a node's missions, or an edge's URL, are gone.
inline constexpr auto kSilence = std::chrono::seconds(3);
inline constexpr std::size_t kMaxPeerOrigins = 1024;

inline std::string error_text(proto::ErrorCode code, const std::string& message) {
    return proto::make_error_message(code, message, std::nullopt);
}

struct ClusterEdge::Impl : std::enable_shared_from_this<Impl> {
    struct Client {
        EdgeRoute route;
        std::weak_ptr<MissionClient> to;
        std::function<void(const std::string&)> gone;
        bool joined = false;    // the node accepted its hello
        bool live = false;      // joined a live mission: gets that mission's frames from here
        bool foxglove = false;  // a Foxglove client: gets the Foxglove extras, not the frames
        std::optional<proto::ViewRequest> view;
    };
    struct Node {
        std::string instance;
        Clock::time_point seen;
        json missions;  // as announced, in the node's order
    };
    struct Peer {
        std::string url;
        Clock::time_point seen;
    };

    Impl(asio::io_context& io, const std::string& url, const std::string& name)
        : id(name + "-" + subjects::random_hex().substr(0, 8)),
          timer(io),
          link(url, "swarmpilot edge " + id, [this] { on_connected(); }) {}

    void start() {
        link.start();
        auto weak = weak_from_this();
        const auto handle = [weak](auto member) {
            return
                [weak, member](std::string_view subject, std::string_view data, std::string_view) {
                    if (auto self = weak.lock())
                        ((*self).*member)(subject, data);
                };
        };
        link.subscribe(std::string(subjects::kEveryAnnounce), handle(&Impl::on_announce));
        link.subscribe(std::string(subjects::kEveryBye), handle(&Impl::on_bye));
        link.subscribe(std::string(subjects::kEveryMission), handle(&Impl::on_mission_message));
        link.subscribe(subjects::for_edge(id), handle(&Impl::on_client_message));
        link.subscribe(std::string(subjects::kEveryAlive), handle(&Impl::on_edge_alive));
        every_second();
    }

    // --- nodes -----------------------------------------------------------------------------------

    void on_connected() {
        std::lock_guard lock(mutex);
        for (auto& [name, node] : nodes)
            node.seen = Clock::now();
        for (auto& [name, peer] : peers)
            peer.seen = Clock::now();
    }

    // --- other edges ----------------------------------------------------------------------------

    // swarmpilot.edge.EDGE.alive: {"url": URL} from an edge that advertises one, else empty.
    void on_edge_alive(std::string_view subject, std::string_view data) {
        const auto from = subjects::alive_edge(subject);
        if (!from || *from == id)
            return;
        const std::string edge(*from);
        const json alive = json::parse(data, nullptr, false);
        const json url = alive.is_object() ? alive.value("url", json()) : json();
        std::lock_guard lock(mutex);
        if (url.is_string() && !advertised_url_problem(url.get<std::string>())) {
            peers[edge] = {url.get<std::string>(), Clock::now()};
            if (peer_origins.size() < kMaxPeerOrigins)
                peer_origins.insert(origin_of(url.get<std::string>()));
        } else {
            peers.erase(edge);
        }
    }

    void advertise(std::string url) {
        std::lock_guard lock(mutex);
        own_url = std::move(url);
    }

    bool peer_origin(std::string_view origin) const {
        std::lock_guard lock(mutex);
        return peer_origins.contains(origin_of(origin));
    }

    json edges_json() const {
        std::lock_guard lock(mutex);
        std::map<std::string, std::pair<std::string, bool>> all;
        for (const auto& [edge, peer] : peers)
            all[edge] = {peer.url, false};
        if (!own_url.empty())
            all[id] = {own_url, true};
        json list = json::array();
        for (const auto& [edge, entry] : all)
            list.push_back({{"edge", edge}, {"url", entry.first}, {"self", entry.second}});
        return list;
    }

    void on_announce(std::string_view subject, std::string_view data) {
        const auto node = subjects::node_saying(subject, "announce");
        if (!node)
            return;
        const std::string name(*node);
        json announced = json::parse(data, nullptr, false);
        if (announced.is_discarded() || !announced.is_object() ||
            !announced.value("instance", json()).is_string() ||
            !announced.value("missions", json()).is_array())
            return;
        std::vector<std::function<void()>> notices;
        {
            std::lock_guard lock(mutex);
            auto& node = nodes[name];
            const std::string instance = announced["instance"];
            if (!node.instance.empty() && node.instance != instance)
                notices = drop_clients_of(name, "node " + name + " restarted");
            node = {instance, Clock::now(), std::move(announced["missions"])};
        }
        for (auto& notice : notices)
            notice();
    }

    void on_bye(std::string_view subject, std::string_view) {
        if (const auto node = subjects::node_saying(subject, "bye"))
            node_gone(std::string(*node), "stopped");
    }

    void node_gone(const std::string& name, const std::string& how) {
        std::vector<std::function<void()>> notices;
        {
            std::lock_guard lock(mutex);
            nodes.erase(name);
            std::erase_if(last_frames, [&](const auto& f) { return f.first.first == name; });
            std::erase_if(last_extras, [&](const auto& f) { return f.first.first == name; });
            notices = drop_clients_of(name, "node " + name + " " + how);
        }
        for (auto& notice : notices)
            notice();
    }

    // Under the lock; the notices run after it.
    std::vector<std::function<void()>> drop_clients_of(const std::string& node,
                                                       const std::string& why) {
        std::vector<std::function<void()>> notices;
        std::erase_if(clients, [&](const auto& entry) {
            if (entry.second.route.node != node)
                return false;
            notices.push_back([gone = entry.second.gone, why] { gone(why); });
            return true;
        });
        return notices;
    }

    void every_second() {
        link.publish(subjects::alive(id), alive_payload());
        if (link.connected()) {
            std::vector<std::string> silent;
            {
                std::lock_guard lock(mutex);
                for (const auto& [name, node] : nodes) {
                    if (Clock::now() - node.seen > kSilence)
                        silent.push_back(name);
                }
                std::erase_if(
                    peers, [](const auto& p) { return Clock::now() - p.second.seen > kSilence; });
            }
            for (const auto& name : silent)
                node_gone(name, "stopped answering");
        }
        timer.expires_after(kAliveEvery);
        timer.async_wait([weak = weak_from_this()](boost::system::error_code ec) {
            if (auto self = weak.lock(); self && !ec)
                self->every_second();
        });
    }

    std::string alive_payload() const {
        std::lock_guard lock(mutex);
        return own_url.empty() ? std::string() : json{{"url", own_url}}.dump();
    }

    // --- what nodes send ------------------------------------------------------------------------

    // swarmpilot.node.NODE.m.ID.frame | .ctl: for every live client of that mission.
    void on_mission_message(std::string_view subject, std::string_view data) {
        const auto parsed = subjects::mission_subject(subject);
        if (!parsed)
            return;
        const auto [node, mission, what] = *parsed;
        std::lock_guard lock(mutex);
        const auto is_member = [&](const Client& c) {
            return c.live && c.route.mission == mission && c.route.node == node;
        };
        if (what == "fox") {
            const LiveFrame extras{nullptr, nullptr, decode_foxglove_tick(data)};
            if (extras.foxglove)
                last_extras[{std::string(node), mission}] = extras;
            for (const auto& [client, c] : clients) {
                if (auto to = c.to.lock(); to && extras.foxglove && c.foxglove && is_member(c))
                    to->send_frame(extras);
            }
            return;
        }
        if (what == "ctl") {
            const SharedBytes message = make_shared_bytes(std::string(data));
            for (const auto& [client, c] : clients) {
                if (auto to = c.to.lock(); to && is_member(c))
                    to->send_control(message);
            }
            return;
        }
        if (what != "frame")
            return;
        LiveFrame& frame = last_frames[{std::string(node), mission}];
        frame = {nullptr, make_shared_bytes(std::string(data)), nullptr};
        for (const auto& [client, c] : clients) {
            if (is_member(c) && !c.foxglove)
                send_frame(c, frame);
        }
    }

    // Under the lock: what a client that just joined sees first. The node relays its newest
    // frame (and Foxglove extras) on every join, just before it says "joined", so that a
    // paused mission is seen at once: here it is.
    void send_newest(const Client& c) {
        const std::pair<std::string, std::int64_t> key{c.route.node, c.route.mission};
        if (c.foxglove) {
            const auto extras = last_extras.find(key);
            auto to = c.to.lock();
            if (to && extras != last_extras.end())
                to->send_frame(extras->second);
            return;
        }
        if (const auto frame = last_frames.find(key); frame != last_frames.end())
            send_frame(c, frame->second);
    }

    // Under the lock: the frame as the client wants it, whole or through its view.
    static void send_frame(const Client& c, LiveFrame& frame) {
        auto to = c.to.lock();
        if (!to)
            return;
        if (c.view && !frame.state)
            frame.state = decode(*frame.bytes);
        if (c.view && frame.state)
            to->send_view_frame(frame, *c.view);
        else
            to->send_frame(frame);
    }

    static std::shared_ptr<const proto::StateFrame> decode(std::string_view bytes) {
        auto decoded = proto::decode_frame(bytes);
        if (auto* state = std::get_if<proto::StateFrame>(&decoded))
            return std::make_shared<proto::StateFrame>(std::move(*state));
        return nullptr;
    }

    // swarmpilot.edge.EDGE.CLIENT.joined | .ctl | .frame: what is that client's alone.
    void on_client_message(std::string_view subject, std::string_view data) {
        const auto parsed = subjects::edge_client_subject(subject);
        if (!parsed || parsed->edge != id)
            return;
        const std::string_view what = parsed->what;
        std::lock_guard lock(mutex);
        const auto found = clients.find(parsed->client);
        if (found == clients.end())
            return;
        Client& c = found->second;
        if (what == "joined") {
            c.joined = true;
            c.live = data != proto::role_name(proto::Role::replay);
            if (c.live)
                send_newest(c);
            return;
        }
        auto to = c.to.lock();
        if (!to)
            return;
        if (what == "ctl")
            to->send_control(make_shared_bytes(std::string(data)));
        else if (what == "frame")
            to->send_frame({nullptr, make_shared_bytes(std::string(data)), nullptr});
    }

    // --- what clients send ----------------------------------------------------------------------

    std::optional<EdgeRoute> route(const proto::Hello& hello, std::string& problem) const {
        std::lock_guard lock(mutex);
        if (nodes.empty()) {
            problem = error_text(proto::ErrorCode::not_found,
                                 "hello: no node of the cluster has announced itself yet");
            return std::nullopt;
        }
        if (hello.node && !nodes.contains(*hello.node)) {
            problem = error_text(proto::ErrorCode::not_found,
                                 "hello.node: no node " + *hello.node + " in the cluster");
            return std::nullopt;
        }
        const auto named = [&](const std::string& name) {
            return !hello.node || *hello.node == name;
        };
        if (hello.replay)
            return EdgeRoute{hello.node.value_or(nodes.begin()->first), 0};
        std::vector<EdgeRoute> found;
        for (const auto& [name, node] : nodes) {
            for (const auto& mission : node.missions) {
                const auto id = mission.value("id", std::int64_t{0});
                if (named(name) && (!hello.mission || id == *hello.mission))
                    found.push_back({name, id});
            }
        }
        if (found.size() == 1 || (!found.empty() && !hello.mission))
            return found.front();
        if (found.empty()) {
            const std::string where = hello.node ? " on node " + *hello.node : "";
            problem = error_text(proto::ErrorCode::not_found,
                                 hello.mission ? "hello.mission: no mission " +
                                                     std::to_string(*hello.mission) + where
                                               : "hello: no mission runs" + where);
        } else {
            problem = error_text(proto::ErrorCode::bad_value,
                                 "hello.mission: mission " + std::to_string(*hello.mission) +
                                     " runs on several nodes (" + found[0].node + ", " +
                                     found[1].node + "); name one in hello.node");
        }
        return std::nullopt;
    }

    std::optional<EdgeRoute> joined_route(std::int64_t client) const {
        std::lock_guard lock(mutex);
        const auto found = clients.find(client);
        if (found == clients.end() || !found->second.joined)
            return std::nullopt;
        return found->second.route;
    }

    void forward_hello(std::int64_t client, const EdgeRoute& route, std::weak_ptr<MissionClient> to,
                       std::function<void(const std::string&)> gone, std::string_view hello) {
        std::lock_guard lock(mutex);
        auto& c = clients[client];
        if (!c.route.node.empty() && c.route.node != route.node)
            leave(client, c.route.node);  // a hello refused there, now for another node
        c.route = route;
        c.to = std::move(to);
        c.gone = std::move(gone);
        send(client, route.node, hello);
    }

    void forward(std::int64_t client, std::string_view text, const char* verb = "in") {
        std::lock_guard lock(mutex);
        if (const auto found = clients.find(client); found != clients.end())
            send(client, found->second.route.node, text, verb);
    }

    void send(std::int64_t client, const std::string& node, std::string_view text,
              const char* verb = "in") {
        std::string payload = std::to_string(client);
        payload += ' ';
        payload += text;
        link.publish(subjects::from_edge(node, id, verb), payload);
    }

    // --- Foxglove clients (cluster_edge_foxglove.cpp) -------------------------------------------
    FoxgloveAdmission admit_foxglove(const proto::Hello& hello,
                                     const std::optional<std::string>& token);
    void join_foxglove(std::int64_t client, const EdgeRoute& route, std::weak_ptr<MissionClient> to,
                       std::function<void(const std::string&)> gone, const std::string& join);
    class EdgeFoxgloveMission;

    void leave(std::int64_t client, const std::string& node) {
        link.publish(subjects::from_edge(node, id, "leave"), std::to_string(client));
    }

    void forget(std::int64_t client) {
        std::lock_guard lock(mutex);
        const auto found = clients.find(client);
        if (found == clients.end())
            return;
        leave(client, found->second.route.node);
        clients.erase(found);
    }

    // As on a node, the newest frame goes again at once through the new view, also while paused.
    void set_view(std::int64_t client, std::optional<proto::ViewRequest> view) {
        std::lock_guard lock(mutex);
        const auto found = clients.find(client);
        if (found == clients.end())
            return;
        Client& c = found->second;
        c.view = std::move(view);
        const auto last = last_frames.find({c.route.node, c.route.mission});
        if (c.live && last != last_frames.end())
            send_frame(c, last->second);
    }

    // --- the API relay (cluster_edge_api.cpp)
    // -----------------------------------------------------
    ApiReply relay_api(const ApiRequest& request);
    std::optional<std::string> node_for(const std::string& target) const;

    json missions_json() const {
        std::lock_guard lock(mutex);
        json list = json::array();
        for (const auto& [name, node] : nodes) {
            for (json mission : node.missions) {
                mission["node"] = name;
                list.push_back(std::move(mission));
            }
        }
        return list;
    }

    std::string metrics_text() const {
        std::size_t node_count = 0, client_count = 0;
        {
            std::lock_guard lock(mutex);
            node_count = nodes.size();
            client_count = clients.size();
        }
        std::ostringstream text;
        text << nats_metrics_text(link, "edge");
        prometheus::single(text, "swarmpilot_edge_nodes", "gauge",
                           "Nodes whose announcements this edge hears", node_count);
        prometheus::single(text, "swarmpilot_edge_routed_clients", "gauge",
                           "Clients routed to a node", client_count);
        return text.str();
    }

    void stop() { timer.cancel(); }

    const std::string id;
    asio::steady_timer timer;
    mutable std::mutex mutex;  // what follows, up to the link
    std::map<std::string, Node> nodes;
    std::map<std::int64_t, Client> clients;
    std::string own_url;                // advertised to the other edges; "" for none
    std::map<std::string, Peer> peers;  // the other edges that advertise a URL
    // The origins of every URL an edge advertised in this run, kept after the edge has gone: its
    // pages are still open in browsers, and their consoles reconnect here.
    std::set<std::string> peer_origins;
    // Each mission's newest frame, for a view that changes between frames.
    std::map<std::pair<std::string, std::int64_t>, LiveFrame> last_frames;
    std::map<std::pair<std::string, std::int64_t>, LiveFrame> last_extras;  // Foxglove's
    NatsLink link;  // last: destroyed first, so that no handler outlives the members it uses
};

}  // namespace server
