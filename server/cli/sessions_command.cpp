#include "cli/sessions_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/number_option.hpp"
#include "cli/open_store.hpp"
#include "db/retention.hpp"
#include "db/schema.hpp"
#include "db/session_store.hpp"
#include "live/build_id.hpp"
#include "review/mcap_export.hpp"
#include "review/session_measures.hpp"
#include "review/session_review.hpp"

namespace server {
namespace {

struct SessionsArgs {
    std::string db_path = "swarmpilot.db";
    std::int64_t id = 0;
    int limit = 20;
    int every = 1;
    std::string format = "csv";
    std::string out;
    std::optional<std::int64_t> keep;  // nullopt: all
    std::string backup_to;
};

int no_session(std::int64_t id) {
    std::cerr << "swarmpilot sessions: no recorded session " << id << "\n";
    return 2;
}

int list(db::SessionStore& store, int limit) {
    std::printf("%6s  %-20s  %-14s  %8s  %6s  %10s  %s\n", "id", "started (UTC)", "mission",
                "duration", "robots", "ended", "build");
    const auto page = store.page(0, limit);
    for (const auto& s : page.sessions) {
        std::printf("%6lld  %-20s  %-14s  %7.1fs  %6d  %10s  %s\n", static_cast<long long>(s.id),
                    s.started_at.c_str(), s.mission_name.c_str(),
                    static_cast<double>(s.last_tick) / s.tick_hz, s.robots,
                    s.end_reason.value_or("recording").c_str(), s.build_id.c_str());
    }
    std::printf("%lld session(s) in all\n", static_cast<long long>(page.total));
    return 0;
}

int show(db::SessionStore& store, std::int64_t id) {
    auto log = store.load(id);
    if (!log)
        return no_session(id);
    auto j = session_json(log->session);
    j["commands"] = log->commands.size();
    j["events"] = log->events.size();
    j["keyframes"] = log->keyframe_ticks.size();
    j["hashes"] = log->hashes.size();
    std::cout << j.dump(2) << "\n";
    return 0;
}

Progress progress_on_stderr(const char* what) {
    return [what](std::uint64_t done, std::uint64_t total) {
        std::fprintf(stderr, "\r%s: tick %llu of %llu", what, static_cast<unsigned long long>(done),
                     static_cast<unsigned long long>(total));
    };
}

int export_session(db::SessionStore& store, const SessionsArgs& a) {
    const std::string out =
        a.out.empty() ? "session-" + std::to_string(a.id) + "." + a.format : a.out;
    try {
        const auto progress = progress_on_stderr("export");
        const bool found =
            a.format == "mcap"
                ? export_session_mcap(store, a.id,
                                      {a.every, "swarmpilot " + std::string(build_id())}, out,
                                      progress)
                : export_session_csv(store, a.id, a.every, out, progress);
        if (!found)
            return no_session(a.id);
    } catch (const std::exception& e) {
        std::cerr << "\nswarmpilot sessions export: " << e.what() << "\n";
        return 1;
    }
    std::cerr << "\n";
    std::cout << "wrote " << out << "\n";
    return 0;
}

int verify(db::SessionStore& store, std::int64_t id) {
    std::optional<VerifyReport> report;
    try {
        report = verify_session(store, id, progress_on_stderr("verify"));
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot sessions verify: " << e.what() << "\n";
        return 1;
    }
    if (!report)
        return no_session(id);
    std::cerr << "\n";
    if (report->divergence) {
        std::printf(
            "session %lld: MISMATCH at tick %llu (stored %016llx, replayed %016llx); "
            "%llu hashes checked up to tick %llu\n",
            static_cast<long long>(id), static_cast<unsigned long long>(report->divergence->tick),
            static_cast<unsigned long long>(report->divergence->expected),
            static_cast<unsigned long long>(report->divergence->actual),
            static_cast<unsigned long long>(report->hashes_checked),
            static_cast<unsigned long long>(report->last_tick));
        return 1;
    }
    std::printf("session %lld: ok, %llu hashes match, ticks 0 to %llu\n",
                static_cast<long long>(id), static_cast<unsigned long long>(report->hashes_checked),
                static_cast<unsigned long long>(report->last_tick));
    return 0;
}

int measures(db::SessionStore& store, std::int64_t id) {
    std::optional<SessionMeasures> m;
    try {
        m = measure_session(store, id, progress_on_stderr("measures"));
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot sessions measures: " << e.what() << "\n";
        return 1;
    }
    if (!m)
        return no_session(id);
    std::cerr << "\n";
    std::cout << measures_json(*m).dump(2) << "\n";
    return m->divergence ? 1 : 0;
}

int prune(db::SessionStore& store, std::optional<std::int64_t> keep) {
    if (!keep) {
        std::printf("nothing to delete: --keep all keeps the %lld session(s)\n",
                    static_cast<long long>(store.count()));
        return 0;
    }
    std::vector<std::int64_t> deleted;
    try {
        deleted = db::prune_to(store.database(), *keep);
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot sessions prune: " << e.what() << "\n";
        return 1;
    }
    if (deleted.empty()) {
        std::printf("nothing to delete: %lld session(s), none finished beyond the newest %lld\n",
                    static_cast<long long>(store.count()), static_cast<long long>(*keep));
        return 0;
    }
    std::printf("deleted %zu finished session(s), ids %lld to %lld; %lld left\n", deleted.size(),
                static_cast<long long>(deleted.front()), static_cast<long long>(deleted.back()),
                static_cast<long long>(store.count()));
    return 0;
}

int backup(const std::string& db_path, const std::string& to) {
    try {
        const auto bytes = db::backup_database(db_path, to);
        std::printf("backed up %s to %s (%.1f MB)\n", db_path.c_str(), to.c_str(),
                    static_cast<double>(bytes) / 1e6);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot sessions backup: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace

void add_sessions_command(CLI::App& app, std::function<int()>& run) {
    auto a = std::make_shared<SessionsArgs>();
    auto* cmd = app.add_subcommand(
        "sessions", "The recorded sessions: list, show, export, verify, measures, prune, backup");
    cmd->add_option("--db", a->db_path, "SQLite session store")->capture_default_str();
    cmd->require_subcommand(1);
    auto* list_cmd = cmd->add_subcommand("list", "Sessions, newest first");
    list_cmd->add_option("--limit", a->limit, "How many")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    auto* show_cmd = cmd->add_subcommand("show", "One session as JSON");
    show_cmd->add_option("id", a->id, "Session id")->required();
    auto* export_cmd = cmd->add_subcommand(
        "export", "A session re-simulated: trajectories (csv) or a Foxglove-ready MCAP file");
    export_cmd->add_option("id", a->id, "Session id")->required();
    export_cmd
        ->add_option("--format", a->format,
                     "csv: tick,robot,x,y,heading,speed,mu,link rows; mcap: the Foxglove topics, "
                     "commands, events and metadata, zstd chunks with a summary index")
        ->check(CLI::IsMember({"csv", "mcap"}))
        ->capture_default_str();
    export_cmd->add_option("--every", a->every, "Write every Nth tick (robots and metrics)")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    export_cmd->add_option("--out", a->out, "Output file (default session-ID.csv or .mcap)");
    auto* verify_cmd = cmd->add_subcommand(
        "verify", "Re-simulate and check every stored hash (exit 1 on a mismatch)");
    verify_cmd->add_option("id", a->id, "Session id")->required();
    auto* measures_cmd = cmd->add_subcommand(
        "measures",
        "Re-simulate and print the session's measures as JSON: metrics.json's (as `swarmpilot run` "
        "of the same scenario, seed and commands reports them) and a trial's (group share, path, "
        "commands by kind, time with links down or lossy); exit 1 on a hash mismatch");
    measures_cmd->add_option("id", a->id, "Session id")->required();

    auto* prune_cmd = cmd->add_subcommand(
        "prune", "Delete the finished sessions older than the newest N (never a live one)");
    add_keep_option(prune_cmd, "--keep", a->keep,
                    "Keep the newest N sessions (0: none that has finished), as `serve "
                    "--keep-sessions N` does; 'all' deletes nothing")
        ->required();
    auto* backup_cmd = cmd->add_subcommand(
        "backup", "Copy the store to a new file with SQLite's online backup (safe while serving)");
    backup_cmd->add_option("file", a->backup_to, "The new file")->required();

    // `sessions list --db X` as well as `sessions --db X list`: a subcommand hands what it does
    // not know (--db) to `sessions`.
    for (auto* sub : cmd->get_subcommands({}))
        sub->fallthrough();

    auto with_store = [a](auto body,
                          db::Database::Access access = db::Database::Access::read_only) {
        return [a, body, access] {
            auto store = open_store(a->db_path, access, "swarmpilot sessions");
            return store ? body(*store) : 2;
        };
    };
    list_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return list(s, a->limit); });
    });
    show_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return show(s, a->id); });
    });
    export_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return export_session(s, *a); });
    });
    verify_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return verify(s, a->id); });
    });
    measures_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return measures(s, a->id); });
    });
    prune_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return prune(s, a->keep); },
                         db::Database::Access::read_write);
    });
    backup_cmd->callback([&run, a] { run = [a] { return backup(a->db_path, a->backup_to); }; });
}

}  // namespace server
