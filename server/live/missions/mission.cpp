#include "live/missions/mission.hpp"

#include "live/missions/mission_impl.hpp"
#include "live/operator_token.hpp"

namespace server {

Mission::Mission(asio::io_context& io, MissionConfig config, ServerMetrics& metrics)
    : impl_(std::make_shared<Impl>(io, std::move(config), metrics)) {}

Mission::~Mission() = default;

void Mission::start() {
    asio::post(impl_->strand, [impl = impl_] { impl->restart_schedule(); });
}

void Mission::stop() {
    asio::post(impl_->strand, [impl = impl_] {
        impl->stopped = true;
        impl->timer.cancel();
    });
}

void Mission::end_recording() {
    impl_->end_session("shutdown");
}

const proto::MissionInfo& Mission::info() const {
    return impl_->info;
}

const sim::Scenario& Mission::scenario() const {
    return impl_->config.scenario;
}

MissionStatus Mission::status() const {
    std::lock_guard lock(impl_->status_mutex);
    return impl_->status;
}

MissionMetrics Mission::metrics() const {
    MissionMetrics m;
    m.id = impl_->info.id;
    m.ticks = impl_->ticks.load();
    m.ticks_late = impl_->ticks_late.load();
    m.has_pilot = status().pilot.has_value();
    m.tick_seconds = impl_->tick_seconds.snapshot();
    return m;
}

void Mission::join(MissionMember member) {
    asio::post(impl_->strand, [impl = impl_, member = std::move(member)] { impl->join(member); });
}

void Mission::leave(std::int64_t client_id) {
    asio::post(impl_->strand, [impl = impl_, client_id] { impl->leave(client_id); });
}

void Mission::receive(std::int64_t client_id, proto::ClientMessage message) {
    asio::post(impl_->strand, [impl = impl_, client_id, message = std::move(message)] {
        MissionMember* member = impl->find(client_id);
        if (!member)
            return;  // left in the meantime
        impl->apply(*member, apply_rule(impl->steering, impl->facts(),
                                        {member->id, member->name, member->role}, message));
    });
}

void Mission::receive_teleop(std::int64_t client_id, proto::Command command) {
    asio::post(impl_->strand, [impl = impl_, client_id, command] {
        if (MissionMember* member = impl->find(client_id)) {
            impl->apply(*member, apply_teleop(impl->steering, impl->facts(),
                                              {member->id, member->name, member->role}, command));
        }
    });
}

void Mission::set_relay(std::shared_ptr<MissionRelay> relay) {
    asio::post(impl_->strand, [impl = impl_, relay = std::move(relay)] { impl->relay = relay; });
}

bool Mission::is_trial() const {
    return impl_->config.trial.has_value();
}

bool Mission::accepts_pilot_key(std::string_view key) const {
    return impl_->config.trial && tokens_equal(key, impl_->config.trial->pilot_key);
}

void Mission::abort_trial(const std::string& reason) {
    asio::post(impl_->strand, [impl = impl_, reason] { impl->end_trial(reason); });
}

std::optional<FrozenProbe> Mission::frozen_probe() const {
    std::lock_guard lock(impl_->status_mutex);
    return impl_->frozen;
}

void Mission::resume_after_probe(int index) {
    asio::post(impl_->strand, [impl = impl_, index] { impl->resume_after_probe(index); });
}

// --- applying the rules' outcomes ----------------------------------------------------------

void Mission::Impl::apply(MissionMember& from, const RuleOutcome& outcome) {
    for (const RecordedRow& row : outcome.rows)
        record(row);
    if (outcome.refused)
        metrics.count_rejection(*outcome.refused);
    if (outcome.command_accepted)
        metrics.commands_accepted.fetch_add(1, std::memory_order_relaxed);
    if (outcome.links) {
        for (const auto robot : outcome.links->robots)
            simulation->set_link(static_cast<int>(robot), outcome.links->up);
    }
    if (outcome.link_conditions)
        simulation->set_link_conditions(*outcome.link_conditions);
    change_run(outcome.run);
    for (const Outgoing& message : outcome.messages) {
        switch (message.to) {
            case Outgoing::To::sender:
                reply(from, message.text);
                break;
            case Outgoing::To::everyone:
                broadcast_control(message.text);
                break;
            case Outgoing::To::presence:
                broadcast_presence();
                break;
        }
    }
    if (outcome.focus) {
        from.focus = *outcome.focus;
        if (from.focus)
            send_telemetry(from);
    }
    if (outcome.view) {
        from.view = *outcome.view;
        send_frame(from);
    }
    if (outcome.show_now)
        show_now();
    else
        update_status();
}

void Mission::Impl::record(const RecordedRow& row) {
    db::Recorder* recorder = config.recorder;
    if (!recorder)
        return;
    std::visit(
        [&](const auto& r) {
            using Row = std::decay_t<decltype(r)>;
            if constexpr (std::is_same_v<Row, CommandRow>)
                recorder->command(session, r.tick, r.seq, r.client, r.command, r.group);
            else if constexpr (std::is_same_v<Row, LinkChangeRow>)
                recorder->link_change(session, r.tick, r.change);
            else if constexpr (std::is_same_v<Row, ActionRow>)
                recorder->mission_action(session, r.tick, r.action, r.by);
            else
                recorder->event(session, r.tick, r.kind, r.payload_json);
        },
        row);
}

// What a mission verb does to the run: the rules have already changed `steering`.
void Mission::Impl::change_run(RunChange run) {
    switch (run) {
        case RunChange::none:
            return;
        case RunChange::pause:
            ++generation;  // a wait already due must not tick a paused mission
            timer.cancel();
            return;
        case RunChange::resume:
            restart_schedule();
            return;
        case RunChange::reset:
            end_session("reset");
            make_simulation();
            begin_session();
            // The reset event goes out once the ended session's rows are committed, so that an
            // export asked for on the event has every tick (a commit takes milliseconds). The new
            // session's first rows go in the same batch: retention counts it among those kept.
            if (config.recorder)
                config.recorder->flush();
            return;
    }
}

}  // namespace server
