#include "review/session_measures.hpp"

#include <nlohmann/json.hpp>

#include "review/run_metrics.hpp"
#include "sim/run_meter.hpp"

namespace server {
namespace {

void count_commands(const db::SessionLog& log, SessionMeasures& m) {
    for (const auto& c : log.commands) {
        m.heading_commands += c.command.d_angle_deg != 0;
        m.speed_commands += c.command.d_speed != 0;
        m.zone_commands += c.command.d_zones != 0;
    }
    for (const auto& e : log.events) {
        if (e.kind != "go_to")
            continue;
        const auto payload = nlohmann::json::parse(e.payload, nullptr, false);
        m.go_to_targets +=
            payload.is_object() && payload.contains("target") && payload["target"].is_array();
    }
}

}  // namespace

std::optional<SessionMeasures> measure_session(db::SessionStore& store, std::int64_t id,
                                               const Progress& progress) {
    auto log = store.load(id);
    if (!log)
        return std::nullopt;
    // Contacts explained by cause, as `swarmpilot run` explains them (it changes no state).
    sim::SimulationOptions options;
    options.explain_contacts = true;
    auto cursor = std::make_unique<db::ReplayCursor>(
        std::move(*log), [&store, id](std::uint64_t tick) { return store.keyframe(id, tick); },
        options);
    const auto& simulation = cursor->simulation();
    sim::RunMeter meter(simulation.scenario(), /*every_tick_groups=*/true);
    meter.observe(simulation);
    while (cursor->step()) {
        meter.observe(simulation);
        if (progress && cursor->tick() % 1000 == 0)
            progress(cursor->tick(), cursor->last_tick());
    }
    SessionMeasures m;
    m.run = meter.report(simulation);
    m.least_group_fraction = meter.least_group_fraction();
    m.mean_group_fraction = meter.mean_group_fraction();
    m.centroid_path_m = meter.centroid_path_m();
    m.links_down_s = meter.links_down_s();
    m.under_loss_s = meter.under_loss_s();
    count_commands(cursor->log(), m);
    m.dt = simulation.scenario().dt;
    m.hashes_checked = cursor->hashes_checked();
    m.divergence = cursor->divergence();
    return m;
}

nlohmann::json measures_json(const SessionMeasures& m) {
    nlohmann::json j = metrics_json(m.run);
    j["least_group_fraction"] = m.least_group_fraction;
    j["mean_group_fraction"] = m.mean_group_fraction;
    j["path_length_m"] = m.centroid_path_m;  // of the centroid
    j["links_down_s"] = m.links_down_s;
    j["under_loss_s"] = m.under_loss_s;
    j["heading_commands"] = m.heading_commands;
    j["speed_commands"] = m.speed_commands;
    j["zone_commands"] = m.zone_commands;
    j["go_to_targets"] = m.go_to_targets;
    j["hashes_checked"] = m.hashes_checked;
    j["verified"] = !m.divergence.has_value();
    return j;
}

}  // namespace server
