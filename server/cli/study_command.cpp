#include "cli/study_command.hpp"

#include <iostream>
#include <memory>
#include <string>

#include "study/study_protocol.hpp"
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
                  << c.end.time_limit_s << " s\n";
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

}  // namespace

void add_study_command(CLI::App& app, std::function<int()>& run) {
    auto* cmd =
        app.add_subcommand("study", "Operator studies with participants (studies/README.md)");
    cmd->require_subcommand(1);
    auto file = std::make_shared<std::string>();
    auto* check = cmd->add_subcommand(
        "validate", "Read a study protocol as the server will: its first problem, or a summary");
    check->add_option("FILE", *file, "The protocol (JSON)")->required();
    check->callback([&run, file] { run = [file] { return validate(*file); }; });
}

}  // namespace server
