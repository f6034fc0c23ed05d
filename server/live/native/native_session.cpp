#include "live/native/native_session.hpp"

#include "db/session_store.hpp"
#include "live/missions/replay_viewer.hpp"
#include "live/operator_access.hpp"

namespace server {

NativeSession::NativeSession(Hub& hub, std::int64_t client_id, std::weak_ptr<MissionClient> client,
                             std::function<void(SharedBytes)> reply,
                             std::function<void(proto::Role)> greeted, bool relayed,
                             std::string address)
    : hub_(hub),
      id_(client_id),
      client_(std::move(client)),
      reply_(std::move(reply)),
      greeted_(std::move(greeted)),
      relayed_(relayed),
      address_(std::move(address)),
      front_{[this](proto::ErrorCode code, const std::string& why,
                    std::optional<std::int64_t> seq) { refuse(code, why, seq); },
             [this](SharedBytes message) { reply_(std::move(message)); },
             [this](const proto::Hello& hello, std::string_view) { on_hello(hello); }} {}

NativeSession::~NativeSession() {
    if (mission_)
        mission_->leave(id_);
}

void NativeSession::refuse(proto::ErrorCode code, const std::string& message,
                           std::optional<std::int64_t> ref_seq) {
    hub_.metrics().count_rejection(code);
    reply_(make_shared_bytes(proto::make_error_message(code, message, ref_seq)));
}

void NativeSession::on_text(std::string_view text) {
    auto parsed = pre_dispatch(text, greeted(), front_);
    if (!parsed)
        return;
    auto& message = *parsed;
    if (auto* control = std::get_if<proto::ReplayControl>(&message)) {
        if (!replay_) {
            return refuse(proto::ErrorCode::forbidden,
                          "replay: this connection watches a live mission, not a recording");
        }
        return replay_->control(*control);
    }
    if (auto* focus = std::get_if<proto::Focus>(&message); focus && replay_)
        return replay_->focus(*focus);
    if (auto* view = std::get_if<proto::View>(&message); view && replay_)
        return replay_->view(*view);
    if (replay_) {
        return refuse(
            proto::ErrorCode::forbidden,
            "this connection watches a recording; only replay, focus, view and ping apply");
    }
    mission_->receive(id_, std::move(message));
}

void NativeSession::on_hello(const proto::Hello& hello) {
    if (greeted())
        return refuse(proto::ErrorCode::bad_value, "hello: already sent on this connection");
    const bool in_cluster = !hub_.options().nats_url.empty();
    if (hello.node && (!in_cluster || *hello.node != hub_.options().cluster_name)) {
        return refuse(proto::ErrorCode::not_found,
                      !in_cluster ? "hello.node: this server is not part of a cluster"
                                  : "hello.node: this is node " + hub_.options().cluster_name);
    }
    if (hello.replay)
        return open_replay(*hello.replay, hello);
    auto mission = mission_asked(hub_, hello.mission);
    // A study's trial is its participant's (by the trial's pilot key) and the experimenter's
    // (the operator token: as an observer, to watch it) alone: to anyone else it does not exist.
    const bool participant = mission && hello.role == proto::Role::operator_ &&
                             mission->accepts_pilot_key(hello.token.value_or(""));
    const bool experimenter_watching =
        mission && mission->is_trial() && hello.role == proto::Role::observer && hello.token &&
        check_operator_token(hub_, *hello.token, TokenVia::native, address_) ==
            TokenCheck::accepted;
    if (hello.role == proto::Role::operator_ && !participant) {
        const auto check =
            check_operator_token(hub_, hello.token.value_or(""), TokenVia::native, address_);
        if (check != TokenCheck::accepted) {
            return refuse(check == TokenCheck::throttled ? proto::ErrorCode::rate_limited
                                                         : proto::ErrorCode::forbidden,
                          "hello.token: " + token_refusal(hub_, check, address_));
        }
    }
    if (mission && mission->is_trial() && hello.role == proto::Role::operator_ && !participant) {
        return refuse(proto::ErrorCode::forbidden,
                      "hello.role: a study's trial has one pilot, its participant; watch it as an "
                      "observer with the operator token");
    }
    if (!mission ||
        (mission->is_trial() && hello.role != proto::Role::operator_ && !experimenter_watching)) {
        return refuse(proto::ErrorCode::not_found,
                      "hello.mission: no mission " + std::to_string(hello.mission.value_or(0)));
    }
    const bool operator_role = hello.role == proto::Role::operator_;
    const std::string name = hello.name.value_or(
        std::string(operator_role ? "operator " : "observer ") + std::to_string(id_));
    greeted_(hello.role);
    mission_ = std::move(mission);
    MissionMember member{id_, name, hello.role, client_, std::nullopt, std::nullopt, false};
    member.relayed = relayed_;
    mission_->join(std::move(member));
}

void NativeSession::open_replay(std::int64_t session, const proto::Hello& hello) {
    bool exists = false;
    try {
        db::SessionStore store(hub_.options().db_path);
        // A study's trial is the experimenter's to watch again (the operator token) alone.
        exists = store.find(session).has_value() &&
                 (!store.in_study(session) ||
                  (hello.token && check_operator_token(hub_, *hello.token, TokenVia::native,
                                                       address_) == TokenCheck::accepted));
    } catch (const std::exception&) {
        exists = false;  // an unreadable store has no session to show
    }
    if (!exists) {
        return refuse(proto::ErrorCode::not_found,
                      "hello.replay: no recorded session " + std::to_string(session));
    }
    greeted_(proto::Role::replay);
    replay_ =
        std::make_unique<ReplayViewer>(hub_.jobs(), hub_.options().db_path, session, id_, client_);
}

}  // namespace server
