#include "live/cluster_edge.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "live/cluster_subjects.hpp"
#include "live/nats_link.hpp"
#include "live/origin_policy.hpp"
#include "live/relayed_api.hpp"
#include "live/relayed_foxglove.hpp"
#include "live/request_target.hpp"
#include "proto/frame.hpp"

namespace server {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

namespace {

constexpr auto kAliveEvery = std::chrono::seconds(1);
// Nodes announce themselves and edges say they are alive every second; three seconds without a
// word and a node's missions, or an edge's URL, are gone.
constexpr auto kSilence = std::chrono::seconds(3);
constexpr std::size_t kMaxPeerOrigins = 1024;

std::string error_text(proto::ErrorCode code, const std::string& message) {
    return proto::make_error_message(code, message, std::nullopt);
}

}  // namespace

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
        link.subscribe("swarmpilot.node.*.announce", handle(&Impl::on_announce));
        link.subscribe("swarmpilot.node.*.bye", handle(&Impl::on_bye));
        link.subscribe("swarmpilot.node.*.m.>", handle(&Impl::on_mission_message));
        link.subscribe(subjects::edge(id) + ".>", handle(&Impl::on_client_message));
        link.subscribe("swarmpilot.edge.*.alive", handle(&Impl::on_edge_alive));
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
        const std::string edge(subjects::token(subject, 2));
        if (edge == id)
            return;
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
        const std::string name(subjects::token(subject, 2));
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
        node_gone(std::string(subjects::token(subject, 2)), "stopped");
    }

    void node_gone(const std::string& name, const std::string& how) {
        std::vector<std::function<void()>> notices;
        {
            std::lock_guard lock(mutex);
            nodes.erase(name);
            std::erase_if(last_frames, [&](const auto& f) { return f.first.first == name; });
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
        link.publish(subjects::edge(id) + ".alive", alive_payload());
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
        const std::string_view node = subjects::token(subject, 2);
        const std::string_view what = subjects::token(subject, 5);
        const auto id = subjects::id_token(subject, 4);
        if (!id)
            return;
        const std::int64_t mission = *id;
        std::lock_guard lock(mutex);
        const auto is_member = [&](const Client& c) {
            return c.live && c.route.mission == mission && c.route.node == node;
        };
        if (what == "fox") {
            const LiveFrame extras{nullptr, nullptr, decode_foxglove_tick(data)};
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
        const std::string_view what = subjects::token(subject, 4);
        const auto client = subjects::id_token(subject, 3);
        if (!client)
            return;
        std::lock_guard lock(mutex);
        const auto found = clients.find(*client);
        if (found == clients.end())
            return;
        Client& c = found->second;
        if (what == "joined") {
            c.joined = true;
            c.live = data != proto::role_name(proto::Role::replay);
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
        link.publish(subjects::node(node) + ".edge." + id + "." + verb, payload);
    }

    // --- Foxglove clients -----------------------------------------------------------------------

    FoxgloveAdmission admit_foxglove(const proto::Hello& hello,
                                     const std::optional<std::string>& token) {
        FoxgloveAdmission admission;
        std::string problem;
        const auto where = route(hello, problem);
        if (!where) {
            // The route's reasons name the hello's fields; a Foxglove client gave them in the URL.
            std::string message = json::parse(problem, nullptr, false).value("message", problem);
            if (message.starts_with("hello."))
                message.erase(0, 6);
            admission.status = 404;
            admission.error = std::move(message);
            return admission;
        }
        const std::string join = encode_foxglove_join({where->mission, token});
        std::optional<std::string> answer;
        link.request_parts(subjects::node(where->node) + ".foxglove", join, 10000,
                           [&](std::string_view part) {
                               answer = std::string(part);
                               return false;
                           });
        if (!answer) {
            admission.status = 504;
            admission.error = "node " + where->node + " did not answer within 10 s";
            return admission;
        }
        auto relayed = decode_foxglove_admission(*answer);
        admission.status = relayed.status;
        admission.error = relayed.error;
        if (relayed.status != 200)
            return admission;
        try {
            admission.mission = std::make_shared<EdgeFoxgloveMission>(
                weak_from_this(), *where, join, std::move(relayed.info),
                sim::parse_scenario(relayed.scenario_json, "the node's scenario"));
            admission.operator_role = relayed.operator_role;
        } catch (const std::exception& e) {
            admission.status = 502;
            admission.error = std::string("the node's scenario does not load here: ") + e.what();
        }
        return admission;
    }

    void join_foxglove(std::int64_t client, const EdgeRoute& route, std::weak_ptr<MissionClient> to,
                       std::function<void(const std::string&)> gone, const std::string& join) {
        std::lock_guard lock(mutex);
        clients[client] = {route, std::move(to), std::move(gone), false, false, true, std::nullopt};
        send(client, route.node, join, "fox");
    }

    // A mission of a node, for a Foxglove client of this edge.
    class EdgeFoxgloveMission : public FoxgloveMission {
    public:
        EdgeFoxgloveMission(std::weak_ptr<Impl> edge, EdgeRoute route, std::string join,
                            proto::MissionInfo info, sim::Scenario scenario)
            : edge_(std::move(edge)),
              route_(std::move(route)),
              join_(std::move(join)),
              info_(std::move(info)),
              scenario_(std::move(scenario)) {}

        const proto::MissionInfo& info() const override { return info_; }
        const sim::Scenario& scenario() const override { return scenario_; }
        void join(MissionMember member, std::function<void(const std::string&)> gone) override {
            if (auto edge = edge_.lock())
                edge->join_foxglove(member.id, route_, member.client, std::move(gone), join_);
        }
        void leave(std::int64_t client) override {
            if (auto edge = edge_.lock())
                edge->forget(client);
        }
        void teleop(std::int64_t client, const proto::Command& command) override {
            if (auto edge = edge_.lock())
                edge->forward(client, proto::encode_client_message(command), "tele");
        }

    private:
        std::weak_ptr<Impl> edge_;
        const EdgeRoute route_;
        const std::string join_;  // the join the node checks again: the mission and the token
        const proto::MissionInfo info_;
        const sim::Scenario scenario_;
    };

    void leave(std::int64_t client, const std::string& node) {
        link.publish(subjects::node(node) + ".edge." + id + ".leave", std::to_string(client));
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

    ApiReply relay_api(const ApiRequest& request) {
        const auto target = RequestTarget::parse(request.target);
        std::optional<std::string> node = target ? target->query_value("node") : std::nullopt;
        if (!node)
            node = node_for(request.target);
        ApiReply reply;
        reply.status = 503;
        if (!node || cluster_name_problem(*node)) {
            reply.body = json{{"error", "no node of the cluster is known"}}.dump() + "\n";
            return reply;
        }
        RelayedReplyReader reader(std::filesystem::temp_directory_path());
        link.request_parts(subjects::node(*node) + ".api", encode_relayed_request(request), 10000,
                           [&](std::string_view part) { return reader.add(part); });
        if (!reader.started()) {
            reply.status = 504;
            reply.body =
                json{{"error", "node " + *node + " did not answer within 10 s"}}.dump() + "\n";
            return reply;
        }
        return reader.finish();
    }

    // The node that answers a target without ?node=: a mission's own node, else the first node.
    std::optional<std::string> node_for(const std::string& target) const {
        static constexpr std::string_view kMissions = "/api/missions/";
        std::lock_guard lock(mutex);
        if (target.starts_with(kMissions)) {
            const auto id = parse_id(path_of(target).substr(kMissions.size()));
            for (const auto& [name, node] : nodes) {
                for (const auto& mission : node.missions) {
                    if (id && mission.value("id", std::int64_t{0}) == *id)
                        return name;
                }
            }
        }
        if (nodes.empty())
            return std::nullopt;
        return nodes.begin()->first;
    }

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
        return nats_metrics_text(link, "edge") +
               "# HELP swarmpilot_edge_nodes Nodes whose announcements this edge hears\n"
               "# TYPE swarmpilot_edge_nodes gauge\nswarmpilot_edge_nodes " +
               std::to_string(node_count) +
               "\n# HELP swarmpilot_edge_routed_clients Clients routed to a node\n"
               "# TYPE swarmpilot_edge_routed_clients gauge\nswarmpilot_edge_routed_clients " +
               std::to_string(client_count) + "\n";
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
    NatsLink link;  // last: destroyed first, so that no handler outlives the members it uses
};

ClusterEdge::ClusterEdge(asio::io_context& io, const std::string& url, const std::string& name)
    : impl_(std::make_shared<Impl>(io, url, name)) {
    impl_->start();
}

ClusterEdge::~ClusterEdge() {
    impl_->stop();
}

std::optional<EdgeRoute> ClusterEdge::route(const proto::Hello& hello, std::string& problem) const {
    return impl_->route(hello, problem);
}
std::optional<EdgeRoute> ClusterEdge::joined_route(std::int64_t client) const {
    return impl_->joined_route(client);
}
void ClusterEdge::forward_hello(std::int64_t client, const EdgeRoute& route,
                                std::weak_ptr<MissionClient> to,
                                std::function<void(const std::string&)> gone,
                                std::string_view hello) {
    impl_->forward_hello(client, route, std::move(to), std::move(gone), hello);
}
void ClusterEdge::forward(std::int64_t client, std::string_view text) {
    impl_->forward(client, text);
}
void ClusterEdge::forget(std::int64_t client) {
    impl_->forget(client);
}
void ClusterEdge::set_view(std::int64_t client, std::optional<proto::ViewRequest> view) {
    impl_->set_view(client, std::move(view));
}
FoxgloveAdmission ClusterEdge::admit_foxglove(const proto::Hello& hello,
                                              const std::optional<std::string>& token) {
    return impl_->admit_foxglove(hello, token);
}
ApiReply ClusterEdge::relay_api(const ApiRequest& request) {
    return impl_->relay_api(request);
}
nlohmann::json ClusterEdge::missions_json() const {
    return impl_->missions_json();
}
void ClusterEdge::advertise(std::string url) {
    impl_->advertise(std::move(url));
}
nlohmann::json ClusterEdge::edges_json() const {
    return impl_->edges_json();
}
bool ClusterEdge::peer_origin(std::string_view origin) const {
    return impl_->peer_origin(origin);
}
std::string ClusterEdge::metrics_text() const {
    return impl_->metrics_text();
}
const std::string& ClusterEdge::id() const {
    return impl_->id;
}
void ClusterEdge::stop() {
    impl_->stop();
}

}  // namespace server
