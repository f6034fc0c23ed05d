#include "cli/study_command.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "cli/open_store.hpp"
#include "cli/study_report.hpp"
#include "db/schema.hpp"
#include "db/study_store.hpp"
#include "study/study_export.hpp"
#include "study/study_protocol.hpp"
#include "study/study_records.hpp"
#include "study/trial_order.hpp"

namespace server {

namespace {

std::string names(const StudyProtocol& p, const std::vector<int>& conditions) {
    std::string out;
    for (const int k : conditions)
        out += (out.empty() ? "" : ", ") + p.conditions[static_cast<std::size_t>(k)].name;
    return out;
}

void print_summary(const StudyProtocol& p) {
    std::cout << "study " << p.name << " (" << p.title << "), protocol hash " << p.hash << "\n";
    for (const auto& c : p.conditions) {
        std::cout << "  condition " << c.name << ": " << c.scenario << ", seed " << c.seed << ", "
                  << c.resolved.swarm.count << " robots, " << c.fail_links << " links down, ";
        if (const auto& link = c.resolved.control.link)
            std::cout << "radio uplink " << link->uplink.latency_ms << " ms, downlink "
                      << link->downlink.latency_ms << " ms, ";
        std::cout << (c.console.ghost ? "" : "no ghost display, ") << "ends "
                  << (c.end.goal && c.resolved.goal ? "at the goal or " : "") << "after "
                  << c.end.time_limit_s << " s";
        for (std::size_t k = 0; k < c.probes.size(); ++k)
            std::cout << (k == 0 ? ", probes at " : ", ") << c.probes[k].at_s << " s";
        std::cout << "\n";
    }
    if (!p.demographics.empty()) {
        std::cout << "  demographics:";
        for (const auto& item : p.demographics)
            std::cout << " " << item.id << (item.required ? "" : " (optional)");
        std::cout << "\n";
    }
    if (!p.training.empty())
        std::cout << "  training: " << names(p, p.training) << "\n";
    std::size_t trials = p.training.size();
    for (const auto& b : p.blocks) {
        trials += b.conditions.size() * static_cast<std::size_t>(b.repetitions);
        std::cout << "  block " << b.name << ": " << names(p, b.conditions) << " x" << b.repetitions
                  << ", "
                  << (b.order == StudyBlock::Order::williams ? "Williams order" : "as listed")
                  << "\n";
    }
    if (p.between) {
        std::cout << "  between " << p.between->name << ":";
        for (const auto& g : p.between->groups)
            std::cout << " " << g.name;
        std::cout << " (the least filled by completed participants)\n";
    }
    std::cout << "  " << trials << " trials a participant\n";
    const auto& first = p.blocks.front();
    if (first.order == StudyBlock::Order::williams) {
        for (int participant = 0; participant < 4; ++participant) {
            std::vector<int> order;
            for (const int k :
                 participant_order(static_cast<int>(first.conditions.size()), participant, p.seed))
                order.push_back(first.conditions[static_cast<std::size_t>(k)]);
            std::cout << "  participant " << participant + 1 << ", block " << first.name << ": "
                      << names(p, order) << "\n";
        }
    }
}

int validate(const std::string& path) {
    try {
        print_summary(load_study(path));
        return 0;
    } catch (const StudyError& e) {
        std::cerr << "swarmpilot study: " << e.what() << "\n";
        return 1;
    }
}

struct StudyArgs {
    std::string db_path = "swarmpilot.db";
    std::string file;
    std::int64_t id = 0;
    std::string out;
};

constexpr const char* kWho = "swarmpilot study";

int create(const StudyArgs& a) {
    try {
        {
            db::Database database(a.db_path);  // created when missing, as `serve` would
            db::migrate(database);
        }
        auto store = open_store(a.db_path, db::Database::Access::read_write, kWho);
        if (!store)
            return 2;
        db::StudyStore studies(store->database());
        const auto study = create_study(studies, a.file);
        std::cout << "created study " << study.id << " (" << study.name << "), protocol hash "
                  << study.protocol_hash << ", in " << a.db_path << "\n"
                  << "invitation token: " << study.link_token << "\n"
                  << "participants open: /?study=" << study.id << "&k=" << study.link_token
                  << " on the server (swarmpilot serve --db " << a.db_path << ")\n"
                  << "the experimenter's page: /#/studies/" << study.id
                  << " from the operator URL\n";
        return 0;
    } catch (const StudyError& e) {
        std::cerr << kWho << ": " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << kWho << ": " << e.what() << "\n";
        return 2;
    }
}

int list(db::SessionStore& store) {
    db::StudyStore studies(store.database());
    std::printf("%4s  %-24s  %-20s  %12s  %9s  %6s\n", "id", "study", "created (UTC)",
                "participants", "completed", "trials");
    const auto all = studies.studies();
    for (const auto& s : all) {
        const auto participants = studies.participants(s.id);
        const auto completed = std::count_if(participants.begin(), participants.end(),
                                             [](const auto& p) { return p.completed_at; });
        const auto trials = studies.study_trials(s.id);
        const auto done = std::count_if(trials.begin(), trials.end(),
                                        [](const auto& t) { return t.state == "done"; });
        std::printf("%4lld  %-24s  %-20s  %12zu  %9lld  %6lld\n", static_cast<long long>(s.id),
                    s.name.c_str(), s.created_at.c_str(), participants.size(),
                    static_cast<long long>(completed), static_cast<long long>(done));
    }
    std::printf("%zu stud%s\n", all.size(), all.size() == 1 ? "y" : "ies");
    return 0;
}

int no_study(std::int64_t id) {
    std::cerr << kWho << ": no study " << id << " (see `swarmpilot study list`)\n";
    return 2;
}

int status(db::SessionStore& store, std::int64_t id) {
    db::StudyStore studies(store.database());
    const auto study = studies.study(id);
    if (!study)
        return no_study(id);
    const auto protocol = protocol_of(*study);
    std::cout << "study " << study->id << " (" << study->name << "), protocol hash "
              << study->protocol_hash << ", created " << study->created_at << "\n";
    const auto participants = studies.participants(id);
    std::cout << participants.size() << " participant(s)\n";
    for (const auto& p : participants) {
        const auto progress = progress_of(studies, protocol, p);
        int aborted = 0;
        for (const auto& t : studies.trials(p.id))
            aborted += t.state == "aborted";
        std::cout << "  " << p.pid;
        if (protocol.between)
            std::cout << " ("
                      << protocol.between->groups[static_cast<std::size_t>(p.group_index)].name
                      << ")";
        std::cout << ": " << progress.done << " of " << progress.plan.size() << " trials done";
        if (aborted)
            std::cout << ", " << aborted << " aborted";
        if (progress.flying)
            std::cout << ", trial " << progress.flying->position + 1 << " in flight";
        std::cout << (p.completed_at ? ", completed " + *p.completed_at
                      : p.consent_at ? ""
                                     : ", not consented yet")
                  << "\n";
    }
    return 0;
}

// What `report` and `export` share: the study, every trial measured (with progress), and
// `write` of it; 2 for no such study, 1 for a failure named after `what`.
using WriteMeasured = std::function<void(db::StudyStore&, const db::StudyRecord&,
                                         const StudyProtocol&, const std::vector<TrialData>&)>;
int with_measured(db::SessionStore& store, std::int64_t id, const char* what,
                  const WriteMeasured& write) {
    db::StudyStore studies(store.database());
    const auto study = studies.study(id);
    if (!study)
        return no_study(id);
    try {
        const auto protocol = protocol_of(*study);
        const auto data = study_data(store, studies, *study, protocol, [](auto done, auto total) {
            std::fprintf(stderr, "\rmeasuring trial %zu of %zu", done, total);
        });
        if (!data.empty())
            std::cerr << "\n";
        write(studies, *study, protocol, data);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << kWho << " " << what << ": " << e.what() << "\n";
        return 1;
    }
}

int report(db::SessionStore& store, const StudyArgs& a) {
    const std::string out = a.out.empty() ? "study-" + std::to_string(a.id) + "-report" : a.out;
    return with_measured(store, a.id, "report",
                         [&](auto&, const auto& study, const auto& protocol, const auto& data) {
                             std::cout << "wrote "
                                       << write_study_report(out, study, protocol, data).string()
                                       << "\n";
                         });
}

int export_study(db::SessionStore& store, const StudyArgs& a) {
    const std::string out = a.out.empty() ? "study-" + std::to_string(a.id) : a.out;
    return with_measured(
        store, a.id, "export",
        [&](auto& studies, const auto& study, const auto& protocol, const auto& data) {
            const auto files = write_study_export(out, studies, study, protocol, data);
            std::cout << "wrote " << files.size() << " files to " << out << " (" << data.size()
                      << " trial(s))\n";
        });
}

}  // namespace

void add_study_command(CLI::App& app, std::function<int()>& run) {
    auto* cmd = app.add_subcommand("study",
                                   "Operator studies with participants (studies/README.md): "
                                   "validate, create, list, status, export");
    cmd->require_subcommand(1);
    auto file = std::make_shared<std::string>();
    auto* check = cmd->add_subcommand(
        "validate", "Read a study protocol as the server will: its first problem, or a summary");
    check->add_option("FILE", *file, "The protocol (JSON)")->required();
    check->callback([&run, file] { run = [file] { return validate(*file); }; });

    auto a = std::make_shared<StudyArgs>();
    cmd->add_option("--db", a->db_path, "SQLite session store")->capture_default_str();
    auto* create_cmd = cmd->add_subcommand(
        "create", "Validate a protocol and store it as a new study (prints its invitation token)");
    create_cmd->add_option("FILE", a->file, "The protocol (JSON)")->required();
    auto* list_cmd = cmd->add_subcommand("list", "The studies in the store");
    auto* status_cmd = cmd->add_subcommand("status", "One study's participants and trials");
    status_cmd->add_option("ID", a->id, "Study id")->required();
    auto* export_cmd = cmd->add_subcommand(
        "export",
        "Each trial measured from its recorded session; long and wide CSV, participants, "
        "answers, a codebook and the protocol, in a folder");
    export_cmd->add_option("ID", a->id, "Study id")->required();
    export_cmd->add_option("--out", a->out, "The folder (default study-ID)");
    auto* report_cmd = cmd->add_subcommand(
        "report",
        "An HTML page (readable offline): per condition, means with 95 % confidence "
        "intervals of success, completion time, contacts and raw TLX, with plots");
    report_cmd->add_option("ID", a->id, "Study id")->required();
    report_cmd->add_option("--out", a->out, "The folder (default study-ID-report)");
    for (auto* sub : cmd->get_subcommands({}))
        sub->fallthrough();

    auto with_store = [a](auto body) {
        return [a, body] {
            auto store = open_store(a->db_path, db::Database::Access::read_only, kWho);
            if (!store)
                return 2;
            try {
                return body(*store);
            } catch (const std::exception& e) {
                std::cerr << kWho << ": " << e.what() << "\n";
                return 1;
            }
        };
    };
    create_cmd->callback([&run, a] { run = [a] { return create(*a); }; });
    list_cmd->callback(
        [&run, with_store] { run = with_store([](db::SessionStore& s) { return list(s); }); });
    status_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return status(s, a->id); });
    });
    report_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return report(s, *a); });
    });
    export_cmd->callback([&run, a, with_store] {
        run = with_store([a](db::SessionStore& s) { return export_study(s, *a); });
    });
}

}  // namespace server
