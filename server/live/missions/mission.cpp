#include "live/missions/mission.hpp"

#include "live/missions/mission_impl.hpp"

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
        std::visit([&](const auto& m) { impl->on(*member, m); }, message);
    });
}

void Mission::receive_teleop(std::int64_t client_id, proto::Command command) {
    asio::post(impl_->strand, [impl = impl_, client_id, command] {
        if (MissionMember* member = impl->find(client_id))
            impl->teleop(*member, command);
    });
}

void Mission::set_relay(std::shared_ptr<MissionRelay> relay) {
    asio::post(impl_->strand, [impl = impl_, relay = std::move(relay)] { impl->relay = relay; });
}

}  // namespace server
