#pragma once
// The inside of a ClusterEdge (cluster_edge.hpp): its directory of nodes and peers, the clients'
// routes and the fan-out here, the choice of a route in cluster_edge.cpp, the Foxglove clients
// in cluster_edge_foxglove.cpp, the API relay and what the API and /metrics show in
// cluster_edge_api.cpp. Private to those files; Asio stays in them and this header.
#include "live/cluster/cluster_edge.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "live/api/prometheus_text.hpp"
#include "live/cluster/cluster_subjects.hpp"
#include "live/cluster/late_frames.hpp"
#include "live/cluster/liveness.hpp"
#include "live/cluster/nats_link.hpp"
#include "live/cluster/relayed_api.hpp"
#include "live/cluster/relayed_foxglove.hpp"
#include "live/transport/origin_policy.hpp"
#include "live/transport/request_target.hpp"
#include "live/wall_clock.hpp"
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
    using MissionKey = std::pair<std::string, std::int64_t>;  // a node's name, a mission's id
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
        json missions;  // as announced, in the node's order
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
        nodes_heard.reconnected(Clock::now());
        peers_heard.reconnected(Clock::now());
        for (auto& [key, frames] : lateness)
            frames.link_up(unix_now());
    }

    // --- other edges ----------------------------------------------------------------------------

    // swarmpilot.edge.EDGE.alive: {"url": URL} from an edge that advertises one, else empty.
    void on_edge_alive(std::string_view subject, std::string_view data) {
        const auto from = subjects::alive_edge(subject);
        if (!from)
            return;
        if (*from == id) {  // our own, back over the link: it carries messages
            std::lock_guard lock(mutex);
            nodes_heard.echoed(Clock::now());
            peers_heard.echoed(Clock::now());
            return;
        }
        const std::string edge(*from);
        const json alive = json::parse(data, nullptr, false);
        const json url = alive.is_object() ? alive.value("url", json()) : json();
        std::lock_guard lock(mutex);
        if (url.is_string() && !advertised_url_problem(url.get<std::string>())) {
            peers[edge] = url.get<std::string>();
            peers_heard.heard(edge, Clock::now());
            if (peer_origins.size() < kMaxPeerOrigins)
                peer_origins.insert(origin_of(url.get<std::string>()));
        } else {
            peers.erase(edge);
            peers_heard.forget(edge);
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

    json edges_json() const;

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
            node = {instance, std::move(announced["missions"])};
            nodes_heard.heard(name, Clock::now());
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
            nodes_heard.forget(name);
            std::erase_if(last_frames, [&](const auto& f) { return f.first.first == name; });
            std::erase_if(last_extras, [&](const auto& f) { return f.first.first == name; });
            std::erase_if(lateness, [&](const auto& f) { return f.first.first == name; });
            notices = drop_clients_of(name, "node " + name + " " + how);
        }
        for (auto& notice : notices)
            notice();
    }

    // Under the lock; the notices run after it.
    std::vector<std::function<void()>> drop_clients_of(const std::string& node,
                                                       const std::string& why) {
        std::vector<std::function<void()>> notices;
        for (auto it = clients.begin(); it != clients.end();) {
            const auto next = std::next(it);
            if (it->second.route.node == node) {
                notices.push_back([gone = it->second.gone, why] { gone(why); });
                erase_client(it);
            }
            it = next;
        }
        return notices;
    }

    void every_second() {
        link.publish(subjects::alive(id), alive_payload());
        if (link.connected()) {
            std::vector<std::string> silent;
            {
                std::lock_guard lock(mutex);
                silent = nodes_heard.take_silent(Clock::now());
                for (const auto& edge : peers_heard.take_silent(Clock::now()))
                    peers.erase(edge);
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

    // swarmpilot.node.NODE.m.ID.frame | .ctl | .fox: for every live client of that mission. The
    // members are looked up under the lock by (node, mission) and sent to after it, so that a
    // mission's fan-out costs its own members only and never holds up routing.
    void on_mission_message(std::string_view subject, std::string_view data) {
        const auto parsed = subjects::mission_subject(subject);
        if (!parsed)
            return;
        const auto [node, mission, what] = *parsed;
        const MissionKey key{std::string(node), mission};
        if (what == "ctl") {
            const SharedBytes message = make_shared_bytes(std::string(data));
            for (const auto& member : members_of(key, Audience::everyone))
                member.to->send_control(message);
        } else if (what == "fox") {
            const LiveFrame extras{nullptr, nullptr, decode_foxglove_tick(data)};
            if (!extras.foxglove)
                return;
            for (const auto& member : members_of(key, Audience::foxglove, &extras))
                member.to->send_frame(extras);
        } else if (what == "frame") {
            if (arrived_late(key, data))
                return;
            LiveFrame frame{nullptr, make_shared_bytes(std::string(data)), nullptr};
            const auto members = members_of(key, Audience::native, &frame);
            for (const auto& member : members)
                send_frame(member.to, member.view, frame);
        }
    }

    // A frame that a stall held back (late_frames.hpp): dropped, and counted.
    bool arrived_late(const MissionKey& key, std::string_view frame) {
        const auto sent_at = proto::frame_sent_at(frame);
        if (!sent_at)
            return false;
        std::lock_guard lock(mutex);
        if (!lateness[key].late(*sent_at, unix_now()))
            return false;
        ++frames_late;
        return true;
    }

    enum class Audience { everyone, native, foxglove };
    struct Member {
        std::shared_ptr<MissionClient> to;
        std::optional<proto::ViewRequest> view;
    };

    // The live members of a mission that `audience` takes in, copied under the lock; `newest`,
    // when given, becomes the mission's newest frame (native) or Foxglove extras there too.
    std::vector<Member> members_of(const MissionKey& key, Audience audience,
                                   const LiveFrame* newest = nullptr) {
        std::vector<Member> members;
        std::lock_guard lock(mutex);
        if (newest)
            (audience == Audience::foxglove ? last_extras : last_frames)[key] = *newest;
        const auto found = live_members.find(key);
        if (found == live_members.end())
            return members;
        members.reserve(found->second.size());
        for (const std::int64_t id : found->second) {
            const Client& c = clients.at(id);
            if ((audience == Audience::native && c.foxglove) ||
                (audience == Audience::foxglove && !c.foxglove))
                continue;
            if (auto to = c.to.lock())
                members.push_back({std::move(to), c.view});
        }
        return members;
    }

    // --- the fan-out index: every live client under its (node, mission), kept by these alone ---

    // Under the lock: the client's route and whether it watches live.
    void place(std::int64_t id, Client& c, EdgeRoute route, bool live) {
        unindex(id, c);
        c.route = std::move(route);
        c.live = live;
        if (c.live)
            live_members[{c.route.node, c.route.mission}].insert(id);
    }

    void unindex(std::int64_t id, const Client& c) {
        if (!c.live)
            return;
        const auto found = live_members.find({c.route.node, c.route.mission});
        if (found == live_members.end())
            return;
        found->second.erase(id);
        if (found->second.empty())
            live_members.erase(found);
    }

    void erase_client(std::map<std::int64_t, Client>::iterator found) {
        unindex(found->first, found->second);
        clients.erase(found);
    }

    // Under the lock: what a client that just joined sees first. The node relays its newest
    // frame (and Foxglove extras) on every join, just before it says "joined", so that a
    // paused mission is seen at once: here it is.
    void send_newest(const Client& c) {
        const MissionKey key{c.route.node, c.route.mission};
        auto to = c.to.lock();
        if (!to)
            return;
        if (c.foxglove) {
            if (const auto extras = last_extras.find(key); extras != last_extras.end())
                to->send_frame(extras->second);
            return;
        }
        if (const auto frame = last_frames.find(key); frame != last_frames.end())
            send_frame(to, c.view, frame->second);
    }

    // The frame as the client wants it, whole or through its view (decoded once per frame, for
    // the first member with a view).
    static void send_frame(const std::shared_ptr<MissionClient>& to,
                           const std::optional<proto::ViewRequest>& view, LiveFrame& frame) {
        if (view && !frame.state)
            frame.state = decode(*frame.bytes);
        if (view && frame.state)
            to->send_view_frame(frame, *view);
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
            place(parsed->client, c, c.route, data != proto::role_name(proto::Role::replay));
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

    std::optional<EdgeRoute> route(const proto::Hello& hello, std::string& problem) const;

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
        place(client, c, route, c.live);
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
        erase_client(found);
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
        auto to = c.to.lock();
        if (to && c.live && last != last_frames.end())
            send_frame(to, c.view, last->second);
    }

    // --- the API relay and what the API shows (cluster_edge_api.cpp) ---------------------------
    ApiReply relay_api(const ApiRequest& request);
    std::optional<std::string> node_for(const std::string& target) const;

    json missions_json() const;

    std::string metrics_text() const;

    void stop() { timer.cancel(); }

    const std::string id;
    asio::steady_timer timer;
    mutable std::mutex mutex;  // what follows, up to the link
    std::map<std::string, Node> nodes;
    std::map<std::int64_t, Client> clients;
    std::string own_url;                       // advertised to the other edges; "" for none
    std::map<std::string, std::string> peers;  // the other edges that advertise a URL: theirs
    Liveness nodes_heard{kSilence}, peers_heard{kSilence};
    // The origins of every URL an edge advertised in this run, kept after the edge has gone: its
    // pages are still open in browsers, and their consoles reconnect here.
    std::set<std::string> peer_origins;
    // Each mission's newest frame, for a view that changes between frames.
    std::map<MissionKey, LiveFrame> last_frames;
    std::map<MissionKey, LiveFrame> last_extras;  // Foxglove's
    std::map<MissionKey, LateFrames> lateness;
    std::uint64_t frames_late = 0;  // dropped by `lateness`
    // The clients that watch each mission live (joined, not a replay): the fan-out's index.
    std::map<MissionKey, std::set<std::int64_t>> live_members;
    NatsLink link;  // last: destroyed first, so that no handler outlives the members it uses
};

}  // namespace server
