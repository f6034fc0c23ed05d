#include "live/cluster/cluster_node.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <charconv>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "live/api/api_routes.hpp"
#include "live/cluster/cluster_subjects.hpp"
#include "live/cluster/liveness.hpp"
#include "live/cluster/nats_link.hpp"
#include "live/cluster/relayed_api.hpp"
#include "live/cluster/relayed_foxglove.hpp"
#include "live/foxglove/foxglove_mission.hpp"
#include "live/native/native_session.hpp"
#include "live/wall_clock.hpp"
#include "proto/frame.hpp"
#include "proto/view_frame.hpp"

namespace server {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

namespace {

constexpr auto kAnnounceEvery = std::chrono::seconds(1);
constexpr auto kEdgeSilence = std::chrono::seconds(5);  // then its clients leave
constexpr std::size_t kMaxRemoteClients = 100000;
// The address the token throttle counts a relayed Foxglove client's tokens by: the edge does not
// tell the node its clients' IPs, so guesses through any edge count together.
constexpr const char* kRelayedAddress = "an edge";

}  // namespace

struct ClusterNode::Impl : std::enable_shared_from_this<Impl> {
    // One client of an edge: what the mission and the replay viewer send it goes to its own
    // subjects on the edge.
    class RemoteClient : public MissionClient {
    public:
        RemoteClient(asio::io_context& io, std::weak_ptr<Impl> node, std::string_view edge,
                     std::int64_t client)
            : strand(asio::make_strand(io)),
              node_(std::move(node)),
              ctl_(subjects::to_edge_client(edge, client, "ctl")),
              frame_(subjects::to_edge_client(edge, client, "frame")),
              joined_(subjects::to_edge_client(edge, client, "joined")) {}

        void send_control(SharedBytes message) override { publish(ctl_, *message); }
        // Replays only: a live mission sends a relayed member no frames.
        void send_frame(const LiveFrame& frame) override { publish(frame_, *frame.bytes); }
        void send_view_frame(const LiveFrame& frame, const proto::ViewRequest& view) override {
            publish(frame_, *view_bytes(frame, view));
        }
        // The role the node accepted the client's hello with.
        void say_joined(proto::Role role) { publish(joined_, proto::role_name(role)); }

        // Where the client's messages are handled, one at a time and in order.
        asio::strand<asio::io_context::executor_type> strand;
        // A native client has a session; a Foxglove client (verb "fox") its mission instead.
        std::unique_ptr<NativeSession> session;
        std::shared_ptr<FoxgloveMission> foxglove;
        std::int64_t foxglove_id = 0;
        bool foxglove_operator = false;

        ~RemoteClient() override {
            if (foxglove)
                foxglove->leave(foxglove_id);
        }

    private:
        void publish(const std::string& subject, std::string_view data) {
            if (auto node = node_.lock())
                node->link.publish(subject, data);
        }

        std::weak_ptr<Impl> node_;
        const std::string ctl_, frame_, joined_;  // swarmpilot.edge.EDGE.CLIENT.WHAT
    };

    // A mission's frames and broadcasts, once for every edge.
    class Relay : public MissionRelay {
    public:
        Relay(std::weak_ptr<Impl> node, std::int64_t mission)
            : node_(std::move(node)),
              frame_(subjects::mission(node_.lock()->name, mission, "frame")),
              ctl_(subjects::mission(node_.lock()->name, mission, "ctl")),
              fox_(subjects::mission(node_.lock()->name, mission, "fox")) {}

        // The Foxglove extras go too while the mission makes them (a Foxglove member, here or
        // on an edge).
        void relay_frame(const LiveFrame& frame) override {
            auto node = node_.lock();
            if (!node)
                return;
            node->link.publish_latest(frame_, *frame.bytes);
            if (frame.foxglove)
                node->link.publish_latest(fox_, encode_foxglove_tick(*frame.foxglove));
        }
        void relay_broadcast(const SharedBytes& message) override {
            if (auto node = node_.lock())
                node->link.publish(ctl_, *message);
        }

    private:
        std::weak_ptr<Impl> node_;
        const std::string frame_, ctl_, fox_;
    };

    Impl(asio::io_context& io, std::shared_ptr<Hub> h, const std::string& url, std::string n)
        : io(io),
          hub(std::move(h)),
          name(std::move(n)),
          instance(subjects::random_hex()),
          timer(io),
          link(url, "swarmpilot node " + name, [this] { on_connected(); }) {}

    void start() {
        link.start();
        auto weak = weak_from_this();
        link.subscribe(subjects::from_edges(name),
                       [weak](std::string_view subject, std::string_view data, std::string_view) {
                           if (auto self = weak.lock())
                               self->on_edge_message(subject, data);
                       });
        link.subscribe(subjects::api(name),
                       [weak](std::string_view, std::string_view data, std::string_view reply) {
                           if (auto self = weak.lock(); self && !reply.empty())
                               self->answer_api_later(std::string(data), std::string(reply));
                       });
        link.subscribe(subjects::foxglove_admission(name),
                       [weak](std::string_view, std::string_view data, std::string_view reply) {
                           if (auto self = weak.lock(); self && !reply.empty())
                               self->answer_foxglove(data, std::string(reply));
                       });
        link.subscribe(subjects::announce(name),
                       [weak](std::string_view, std::string_view, std::string_view) {
                           if (auto self = weak.lock())
                               self->echoed();
                       });
        link.subscribe(std::string(subjects::kEveryAlive),
                       [weak](std::string_view subject, std::string_view, std::string_view) {
                           const auto edge = subjects::alive_edge(subject);
                           if (auto self = weak.lock(); self && edge)
                               self->seen(*edge);
                       });
        every_second();
    }

    // --- edges and their clients ----------------------------------------------------------------

    void on_connected() {
        // Whatever the edges said while this node was cut off is lost: the silence starts now.
        std::lock_guard lock(mutex);
        edges_heard.reconnected(Clock::now());
    }

    // Our own announcement, back over the link: it carries messages (liveness.hpp).
    void echoed() {
        std::lock_guard lock(mutex);
        edges_heard.echoed(Clock::now());
    }

    void seen(std::string_view edge) {
        if (edge.empty())
            return;
        std::lock_guard lock(mutex);
        edges_heard.heard(std::string(edge), Clock::now());
    }

    // swarmpilot.node.NODE.edge.EDGE.VERB, "CLIENT[ TEXT]"
    void on_edge_message(std::string_view subject, std::string_view data) {
        const auto from = subjects::from_edge_subject(subject);
        std::int64_t client = 0;
        const auto [end, error] = std::from_chars(data.data(), data.data() + data.size(), client);
        if (!from || from->node != name || error != std::errc() || client <= 0)
            return;  // not from an edge of ours: nothing to answer to
        const std::string edge(from->edge);
        const std::string_view verb = from->verb;
        const std::string_view text =
            end < data.data() + data.size() ? data.substr(end - data.data() + 1) : "";
        std::shared_ptr<RemoteClient> remote;
        {
            std::lock_guard lock(mutex);
            if (stopped)
                return;
            edges_heard.heard(edge, Clock::now());
            const auto key = std::make_pair(edge, client);
            if (verb == "leave") {
                clients.erase(key);
                return;
            }
            if (verb != "in" && verb != "fox" && verb != "tele")
                return;
            auto& entry = clients[key];
            if (!entry && !(entry = make_client(edge, client))) {
                clients.erase(key);
                return;
            }
            remote = entry;
        }
        // Each client's messages in order on its own strand, outside the lock and off the NATS
        // thread: a replay hello opens a session's store, and a join waits for the mission. Only
        // `clients` owns a client: one that left, or whose edge went silent, is gone, and what it
        // had queued is dropped.
        asio::post(remote->strand,
                   [self = shared_from_this(), weak = std::weak_ptr<RemoteClient>(remote),
                    verb = std::string(verb), text = std::string(text)] {
                       if (auto client = weak.lock())
                           self->on_client_message(client, verb, text);
                   });
    }

    void on_client_message(const std::shared_ptr<RemoteClient>& remote, std::string_view verb,
                           std::string_view text) {
        if (verb == "fox")
            return join_foxglove(remote, text);
        if (verb == "tele")
            return foxglove_command(*remote, text);
        if (text.size() > hub->options().max_message_bytes) {
            return remote->session->refuse(proto::ErrorCode::too_large,
                                           "message larger than " +
                                               std::to_string(hub->options().max_message_bytes) +
                                               " bytes");
        }
        remote->session->on_text(text);
    }

    // An edge's /api/sessions... or /api/missions/ID request, answered on the work pool: a series
    // or an export may take a while, and the NATS thread must not wait for it.
    void answer_api_later(std::string data, std::string reply_to) {
        hub->jobs().post(
            [weak = weak_from_this(), data = std::move(data), reply_to = std::move(reply_to)] {
                if (auto self = weak.lock())
                    self->answer_api(data, reply_to);
            });
    }

    void answer_api(std::string_view data, const std::string& reply_to) {
        const auto request = decode_relayed_request(data);
        std::optional<ApiJob> job;
        if (request)
            job = session_api_job(*request, *hub);
        std::optional<ApiReply> mission;  // /api/missions/ID
        if (request && !job && request->target.starts_with("/api/missions/"))
            mission = handle_api(*request, *hub);
        ApiReply reply;
        if (job) {
            reply = (*job)();
        } else if (mission) {
            reply = std::move(*mission);
        } else {
            reply.status = 404;
            reply.body = json{{"error", "no such API route on a node"}}.dump() + "\n";
        }
        // After a drop of the link the edge may have missed a part: the rest is not sent.
        const auto link_since = link.disconnections();
        send_relayed_reply(std::move(reply), [&](std::string_view part) {
            return link.disconnections() == link_since && link.publish_now(reply_to, part);
        });
    }

    // An edge asks whether a Foxglove client may join, before it upgrades the client's socket:
    // the rules of this node's own Foxglove upgrade, and the mission's scenario for /world.
    void answer_foxglove(std::string_view data, const std::string& reply_to) {
        const auto request = decode_foxglove_join(data);
        FoxgloveAdmission admission;
        if (request) {
            admission = admit(*request);
        } else {
            admission.status = 400;
            admission.error = "the edge's question does not read";
        }
        link.publish(reply_to, encode_foxglove_admission(admission));
    }

    FoxgloveAdmission admit(const FoxgloveJoinRequest& request) {
        return admit_foxglove(
            *hub, request.mission ? std::optional(std::to_string(*request.mission)) : std::nullopt,
            request.token, kRelayedAddress);
    }

    // On the client's strand. The Foxglove client an edge has upgraded joins as a relayed member
    // whose ticks carry the Foxglove extras; the token is checked again here.
    void join_foxglove(const std::shared_ptr<RemoteClient>& remote, std::string_view text) {
        const auto request = decode_foxglove_join(text);
        if (remote->foxglove || remote->session->greeted() || !request)
            return remote->session->refuse(proto::ErrorCode::bad_value, "fox: not a first join");
        auto admission = admit(*request);
        if (!admission.mission)
            return remote->session->refuse(proto::ErrorCode::forbidden, admission.error);
        remote->foxglove = admission.mission;
        remote->foxglove_id = hub->new_client_id();
        remote->foxglove_operator = admission.operator_role;
        const auto role = admission.operator_role ? proto::Role::operator_ : proto::Role::observer;
        MissionMember member{remote->foxglove_id,
                             std::string("foxglove ") + proto::role_name(role) + " " +
                                 std::to_string(remote->foxglove_id),
                             role,
                             std::weak_ptr<RemoteClient>(remote),
                             std::nullopt,
                             std::nullopt,
                             true};
        member.relayed = true;
        remote->foxglove->join(std::move(member), {});
        remote->say_joined(role);
    }

    // On the client's strand: a Foxglove operator's /swarm/command, as a native command.
    void foxglove_command(RemoteClient& remote, std::string_view text) {
        auto parsed = proto::parse_client_message(text);
        auto* command = std::get_if<proto::ClientMessage>(&parsed);
        auto* c = command ? std::get_if<proto::Command>(command) : nullptr;
        if (!remote.foxglove || !remote.foxglove_operator || !c) {
            return remote.session->refuse(proto::ErrorCode::forbidden,
                                          "tele: a command of a Foxglove operator only");
        }
        remote.foxglove->teleop(remote.foxglove_id, *c);
    }

    std::shared_ptr<RemoteClient> make_client(const std::string& edge, std::int64_t client) {
        if (clients.size() > kMaxRemoteClients)
            return nullptr;
        auto remote = std::make_shared<RemoteClient>(io, weak_from_this(), edge, client);
        std::weak_ptr<RemoteClient> weak = remote;
        remote->session = std::make_unique<NativeSession>(
            *hub, hub->new_client_id(), weak,
            [weak](SharedBytes message) {
                if (auto r = weak.lock())
                    r->send_control(std::move(message));
            },
            [weak](proto::Role role) {
                if (auto r = weak.lock())
                    r->say_joined(role);
            },
            true, "edge " + edge);
        return remote;
    }

    void drop_silent_edges() {
        if (!link.connected())
            return;  // a cut-off node hears nobody; that says nothing about the edges
        std::lock_guard lock(mutex);
        for (const auto& edge : edges_heard.take_silent(Clock::now())) {
            std::erase_if(clients, [&](const auto& c) { return c.first.first == edge; });
        }
    }

    // --- missions --------------------------------------------------------------------------------

    void every_second() {
        relay_new_missions();
        announce();
        drop_silent_edges();
        timer.expires_after(kAnnounceEvery);
        timer.async_wait([weak = weak_from_this()](boost::system::error_code ec) {
            auto self = weak.lock();
            if (!ec && self && !self->stopping())
                self->every_second();
        });
    }

    void relay_new_missions() {
        for (const auto& mission : hub->missions().all()) {
            if (relayed.insert(mission->info().id).second)
                mission->set_relay(std::make_shared<Relay>(weak_from_this(), mission->info().id));
        }
    }

    void announce() {
        json missions = json::array();
        for (const auto& mission : hub->missions().all()) {
            if (!mission->is_trial())  // a study's trial is flown on the node itself
                missions.push_back(mission_status_json(mission->status()));
        }
        link.publish(subjects::announce(name),
                     json{{"node", name}, {"instance", instance}, {"missions", missions}}.dump());
    }

    bool stopping() {
        std::lock_guard lock(mutex);
        return stopped;
    }

    void stop() {
        {
            std::lock_guard lock(mutex);
            if (stopped)
                return;
            stopped = true;
            clients.clear();
        }
        timer.cancel();
        for (const auto& mission : hub->missions().all())
            mission->set_relay(nullptr);
        link.publish(subjects::bye(name), json{{"node", name}, {"instance", instance}}.dump());
    }

    asio::io_context& io;
    std::shared_ptr<Hub> hub;
    const std::string name, instance;
    asio::steady_timer timer;
    std::set<std::int64_t> relayed;  // missions with a relay (timer only)

    std::mutex mutex;  // what follows, up to the link
    std::map<std::pair<std::string, std::int64_t>, std::shared_ptr<RemoteClient>> clients;
    Liveness edges_heard{kEdgeSilence};
    bool stopped = false;

    NatsLink link;  // last: destroyed first, so that no handler outlives the members it uses
};

ClusterNode::ClusterNode(asio::io_context& io, std::shared_ptr<Hub> hub, const std::string& url,
                         const std::string& name)
    : impl_(std::make_shared<Impl>(io, std::move(hub), url, name)) {
    impl_->start();
}

ClusterNode::~ClusterNode() {
    impl_->stop();
}

void ClusterNode::stop() {
    impl_->stop();
}

std::string ClusterNode::metrics_text() const {
    return nats_metrics_text(impl_->link, "node");
}

}  // namespace server
