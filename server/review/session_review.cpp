#include "review/session_review.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "review/trajectory_csv.hpp"
#include "sim/metrics.hpp"

namespace server {

using json = nlohmann::json;

std::unique_ptr<db::ReplayCursor> open_cursor(db::SessionStore& store, std::int64_t id) {
    auto log = store.load(id);
    if (!log)
        return nullptr;
    return std::make_unique<db::ReplayCursor>(
        std::move(*log), [&store, id](std::uint64_t tick) { return store.keyframe(id, tick); });
}

std::optional<VerifyReport> verify_session(db::SessionStore& store, std::int64_t id,
                                           const Progress& progress) {
    auto cursor = open_cursor(store, id);
    if (!cursor)
        return std::nullopt;
    while (cursor->step()) {
        if (progress && cursor->tick() % 1000 == 0)
            progress(cursor->tick(), cursor->last_tick());
    }
    return VerifyReport{cursor->last_tick(), cursor->hashes_checked(), cursor->divergence()};
}

std::optional<std::string> session_series(db::SessionStore& store, std::int64_t id) {
    if (auto cached = store.cached_series(id))
        return cached;
    auto cursor = open_cursor(store, id);
    if (!cursor)
        return std::nullopt;
    const auto every = static_cast<int>(std::max<std::uint64_t>(1, cursor->last_tick() / 2000));
    const auto& zones = cursor->simulation().scenario().swarm.zones;
    json ticks = json::array(), mean_mu = json::array(), min_mu = json::array(),
         polarization = json::array(), group = json::array(), walls = json::array(),
         robots = json::array();
    auto sample = [&] {
        const auto& sim = cursor->simulation();
        double sum = 0, least = sim.decisions().empty() ? 0 : sim.decisions()[0].mu;
        for (const auto& d : sim.decisions()) {
            sum += d.mu;
            least = std::min(least, d.mu);
        }
        ticks.push_back(sim.tick());
        mean_mu.push_back(sum / std::max<double>(1, static_cast<double>(sim.decisions().size())));
        min_mu.push_back(least);
        polarization.push_back(sim::polarization(sim.robots()));
        group.push_back(sim::largest_group_fraction(sim.robots(), zones));
        walls.push_back(sim.contacts().wall);
        robots.push_back(sim.contacts().robot);
    };
    sample();
    while (cursor->step()) {
        if (cursor->tick() % static_cast<std::uint64_t>(every) == 0)
            sample();
    }
    const std::string text = json{
        {"every", every},
        {"tick", ticks},
        {"mean_mu", mean_mu},
        {"min_mu", min_mu},
        {"polarization", polarization},
        {"largest_group_fraction", group},
        {"wall_contacts", walls},
        {"robot_contacts", robots},
        {"verified", !cursor->divergence().has_value()},
        {"hashes_checked", cursor->hashes_checked()},
        {"divergence_tick",
         cursor->divergence()
             ? json(cursor->divergence()->tick)
             : json(nullptr)}}.dump();
    // A session still being recorded grows; only a finished one's series can be kept.
    if (cursor->log().session.end_reason)
        store.store_series(id, every, text);
    return text;
}

bool export_session_csv(db::SessionStore& store, std::int64_t id, int every,
                        const std::filesystem::path& out, const Progress& progress) {
    auto cursor = open_cursor(store, id);
    if (!cursor)
        return false;
    TrajectoryWriter writer(out);
    writer.write(cursor->simulation());
    while (cursor->step()) {
        if (cursor->tick() % static_cast<std::uint64_t>(every) == 0)
            writer.write(cursor->simulation());
        if (progress && cursor->tick() % 1000 == 0)
            progress(cursor->tick(), cursor->last_tick());
    }
    writer.close();
    return true;
}

json session_json(const db::SessionRecord& s) {
    const json scenario = json::parse(s.scenario_json, nullptr, false);
    return json{{"id", s.id},
                {"mission_name", s.mission_name},
                {"scenario", scenario.is_object() ? scenario.value("name", "") : ""},
                {"seed", s.seed},
                {"build_id", s.build_id},
                {"tick_hz", s.tick_hz},
                {"robots", s.robots},
                {"model", s.model},
                {"started_at", s.started_at},
                {"ended_at", s.ended_at ? json(*s.ended_at) : json(nullptr)},
                {"end_reason", s.end_reason ? json(*s.end_reason) : json(nullptr)},
                {"last_tick", s.last_tick},
                {"duration_s", static_cast<double>(s.last_tick) / s.tick_hz}};
}

}  // namespace server
