#include "live/foxglove/foxglove_connection.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>

#include "live/build_id.hpp"
#include "live/foxglove/foxglove_control.hpp"
#include "live/transport/websocket_session.hpp"
#include "proto/foxglove_protocol.hpp"
#include "proto/foxglove_topics.hpp"

namespace server {

namespace fg = proto::foxglove;
using json = nlohmann::json;

namespace {

class FoxgloveConnection : public WebSocketSession, public MissionClient {
public:
    FoxgloveConnection(Transport&& transport, std::shared_ptr<Hub> hub, FoxgloveSetup setup)
        : WebSocketSession(std::move(transport), std::move(hub), WireProtocol::foxglove),
          setup_(std::move(setup)),
          dt_(setup_.mission->scenario().dt) {}

    // MissionClient: any thread.
    void send_control(SharedBytes message) override {
        post_to_strand([self = self(), m = std::move(message)] { self->translate(m); });
    }
    void send_frame(const LiveFrame& frame) override {
        post_to_strand([self = self(), frame] { self->on_frame(frame); });
    }
    void send_view_frame(const LiveFrame& frame, const proto::ViewRequest&) override {
        send_frame(frame);  // a Foxglove client never asks for a view
    }

private:
    std::shared_ptr<FoxgloveConnection> self() {
        return std::static_pointer_cast<FoxgloveConnection>(shared_from_this());
    }

    // --- the session -----------------------------------------------------------------------

    void on_open() override {
        const auto& info = setup_.mission->info();
        fg::ServerInfo server;
        server.name = "swarmpilot " + std::string(build_id());
        server.capabilities = {"time"};
        if (setup_.operator_role)
            server.capabilities.push_back("clientPublish");
        server.supported_encodings = {"json"};
        server.metadata = {{"mission_id", std::to_string(info.id)},
                           {"mission", info.name},
                           {"scenario", info.scenario},
                           {"tick_hz", json(info.tick_hz).dump()},
                           {"role", setup_.operator_role ? "operator" : "observer"}};
        server.session_id = "mission-" + std::to_string(info.id);
        status_text(fg::make_server_info(server));
        status_text(fg::make_advertise(fg::live_channels()));
        const auto role = setup_.operator_role ? proto::Role::operator_ : proto::Role::observer;
        count_as(setup_.operator_role ? &wire().operators : &wire().observers);
        setup_.mission->join(
            {id(),
             std::string("foxglove ") + (setup_.operator_role ? "operator " : "observer ") +
                 std::to_string(id()),
             role, std::weak_ptr<MissionClient>(self()), std::nullopt, std::nullopt, true},
            gone_callback());
    }

    // The mission's node has gone (on an edge): the client is told why and let go.
    std::function<void(const std::string&)> gone_callback() {
        return [weak = std::weak_ptr(self())](const std::string& why) {
            if (auto self = weak.lock()) {
                self->post_to_strand([self, why] {
                    self->status_text(
                        fg::make_status(fg::StatusLevel::error, why + "; reconnect to continue"));
                    self->close_with(CloseCode::going_away);
                });
            }
        };
    }

    bool accepts_binary() const override { return true; }
    bool needs_greeting() const override { return false; }  // the URL said who it is

    void on_finish() override { setup_.mission->leave(id()); }

    void refuse(proto::ErrorCode code, const std::string& message) override {
        hub().metrics().count_rejection(code);
        status_text(fg::make_status(foxglove_level_of(proto::error_code_name(code)), message));
    }

    void status_text(std::string text) { queue_control(make_shared_bytes(std::move(text))); }

    // --- from the mission --------------------------------------------------------------------

    void on_frame(const LiveFrame& frame) {
        if (!frame.foxglove)
            return;
        last_ = frame;
        send_tick(true, {fg::robots, fg::metrics});
        if (world_waiting_) {
            const auto sub = *std::exchange(world_waiting_, std::nullopt);
            if (subscriptions_.contains(sub))
                send_world(sub);
        }
    }

    // The latest tick on those of `channels` that this client subscribed to, after the time.
    void send_tick(bool with_time, std::initializer_list<std::uint32_t> channels) {
        const auto& tick = *last_.foxglove;
        const auto ns = tick.sample.time_ns;
        const auto wanted = [&](std::uint32_t channel) {
            return std::find(channels.begin(), channels.end(), channel) != channels.end()
                       ? subscription_of(channel)
                       : std::nullopt;
        };
        std::vector<SharedBytes> parts;
        if (with_time)
            parts.push_back(make_shared_bytes(fg::make_time(ns)));
        if (auto sub = wanted(fg::robots))
            parts.push_back(make_shared_bytes(fg::make_message_data(*sub, ns, tick.robots_json())));
        if (auto sub = wanted(fg::metrics)) {
            parts.push_back(make_shared_bytes(
                fg::make_message_data(*sub, ns, fg::metrics_message(tick.sample))));
        }
        if (!parts.empty())
            queue_frame(std::move(parts));
    }

    // The mission speaks the native protocol to its members (foxglove_control.hpp).
    void translate(const SharedBytes& message) {
        const auto control = foxglove_control_of(message);
        if (control->kind == FoxgloveControl::Kind::status) {
            status_text(fg::make_status(control->level, control->status));
        } else if (control->kind == FoxgloveControl::Kind::event) {
            if (auto sub = subscription_of(fg::events)) {
                queue_control(make_shared_bytes(fg::make_message_data(
                                  *sub, fg::time_ns(control->tick, dt_), control->event_json)),
                              true);
            }
        }
    }

    // --- from the client ---------------------------------------------------------------------

    void on_message(std::string data, bool binary) override {
        auto parsed = binary ? fg::parse_binary(data) : fg::parse_text(data);
        if (auto* error = std::get_if<fg::ParseError>(&parsed))
            return refuse(binary ? proto::ErrorCode::bad_value : proto::ErrorCode::bad_json,
                          error->message);
        std::visit([this](auto& m) { on(m); }, std::get<fg::ClientMessage>(parsed));
    }

    std::optional<std::uint32_t> subscription_of(std::uint32_t channel) const {
        for (const auto& [sub, ch] : subscriptions_) {
            if (ch == channel)
                return sub;
        }
        return std::nullopt;
    }

    void on(const fg::Subscribe& s) {
        for (const auto& [sub, channel] : s.subscriptions) {
            if (channel < fg::robots || channel > fg::events) {
                refuse(proto::ErrorCode::not_found,
                       "subscribe: no channel " + std::to_string(channel));
                continue;
            }
            if (subscriptions_.contains(sub) || subscription_of(channel)) {
                refuse(proto::ErrorCode::bad_value,
                       "subscribe: subscription " + std::to_string(sub) + " or channel " +
                           std::to_string(channel) + " already subscribed");
                continue;
            }
            if (subscriptions_.size() >= fg::kMaxSubscriptions) {
                refuse(proto::ErrorCode::too_large, "subscribe: too many subscriptions");
                continue;
            }
            subscriptions_[sub] = channel;
            if (channel == fg::world)
                send_world(sub);
            if ((channel == fg::robots || channel == fg::metrics) && last_.foxglove)
                send_tick(false, {channel});  // at once, also while the mission is paused
        }
    }

    // Stamped with the latest tick's time; before the first tick has come (a client of an edge
    // may subscribe before its mission's first frame arrives), with the first tick's.
    void send_world(std::uint32_t sub) {
        if (!last_.foxglove) {
            world_waiting_ = sub;
            return;
        }
        const auto ns = last_.foxglove->sample.time_ns;
        queue_control(make_shared_bytes(fg::make_message_data(
                          sub, ns, fg::world_message(setup_.mission->scenario(), ns))),
                      true);
    }

    void on(const fg::Unsubscribe& u) {
        for (const auto sub : u.subscriptions) {
            if (subscriptions_.erase(sub) == 0)
                refuse(proto::ErrorCode::not_found,
                       "unsubscribe: no subscription " + std::to_string(sub));
        }
    }

    bool may_publish(const char* what) {
        if (setup_.operator_role)
            return true;
        refuse(proto::ErrorCode::forbidden,
               std::string(what) +
                   ": publishing needs the operator token (connect with ?token=...); nothing "
                   "was changed");
        return false;
    }

    void on(const fg::ClientAdvertise& a) {
        if (!may_publish("advertise"))
            return;
        for (const auto& c : a.channels) {
            if (c.topic != fg::kCommandTopic || c.encoding != "json") {
                refuse(proto::ErrorCode::bad_value, "advertise: channel \"" + c.topic + "\" (" +
                                                        c.encoding + "): the server takes only " +
                                                        std::string(fg::kCommandTopic) +
                                                        " in json");
                continue;
            }
            if (!command_channels_.contains(c.id) &&
                command_channels_.size() >= fg::kMaxClientChannels) {
                refuse(proto::ErrorCode::too_large, "advertise: too many client channels");
                continue;
            }
            command_channels_.insert(c.id);
        }
    }

    void on(const fg::ClientUnadvertise& u) {
        for (const auto channel : u.channels)
            command_channels_.erase(channel);
    }

    void on(const fg::ClientMessageData& m) {
        if (!may_publish("messageData"))
            return;
        if (!command_channels_.contains(m.channel)) {
            return refuse(
                proto::ErrorCode::not_found,
                "messageData: client channel " + std::to_string(m.channel) + " was not advertised");
        }
        auto parsed = fg::parse_command_payload(m.payload);
        if (auto* problem = std::get_if<std::string>(&parsed))
            return refuse(proto::ErrorCode::bad_value, *problem);
        proto::Command command = std::get<proto::Command>(parsed);
        command.seq = ++commands_sent_;
        setup_.mission->teleop(id(), std::move(command));
    }

    void on(const fg::Unsupported& u) {
        refuse(proto::ErrorCode::unknown_type,
               u.op + ": not offered by this server (capabilities: time" +
                   (setup_.operator_role ? ", clientPublish" : "") + ")");
    }

    FoxgloveSetup setup_;
    const double dt_;  // s a tick
    LiveFrame last_;
    std::optional<std::uint32_t> world_waiting_;  // a /world subscription before the first tick
    std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel
    std::set<std::uint32_t> command_channels_;              // advertised by the client
    std::int64_t commands_sent_ = 0;                        // the seq of its commands
};

}  // namespace

void serve_foxglove(Transport transport,
                    boost::beast::http::request<boost::beast::http::string_body> request,
                    std::shared_ptr<Hub> hub, FoxgloveSetup setup, ConnectionLimits::Hold hold) {
    auto subprotocol = setup.subprotocol;
    std::make_shared<FoxgloveConnection>(std::move(transport), std::move(hub), std::move(setup))
        ->start(std::move(request), std::move(subprotocol), std::move(hold));
}

FoxgloveAnswer foxglove_answer(std::shared_ptr<Hub> hub, const std::string& subprotocol,
                               FoxgloveAdmission admission) {
    FoxgloveAnswer answer{admission.status, admission.error, {}};
    if (!admission.mission)
        return answer;
    FoxgloveSetup setup{subprotocol, std::move(admission.mission), admission.operator_role};
    answer.serve = [hub = std::move(hub), setup](Transport transport, UpgradeRequest request,
                                                 ConnectionLimits::Hold hold) {
        serve_foxglove(std::move(transport), std::move(request), hub, setup, std::move(hold));
    };
    return answer;
}

}  // namespace server
