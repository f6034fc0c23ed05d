#include "study/study_records.hpp"

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include "study/trial_order.hpp"

namespace server {

std::string random_hex(int digits) {
    std::random_device entropy;  // /dev/urandom on Linux
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    while (static_cast<int>(out.size()) < digits) {
        std::uint32_t bits = entropy();
        for (int d = 0; d < 8 && static_cast<int>(out.size()) < digits; ++d, bits >>= 4)
            out.push_back(kHex[bits & 0xf]);
    }
    return out;
}

bool valid_pid(const std::string& pid) {
    return !pid.empty() && pid.size() <= 64 && std::all_of(pid.begin(), pid.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-';
    });
}

db::StudyRecord create_study(db::StudyStore& store, const std::string& path) {
    const StudyProtocol protocol = load_study(path);
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const auto id = store.create_study(protocol.name, text.str(), protocol.hash, random_hex(32));
    return *store.study(id);
}

StudyProtocol protocol_of(const db::StudyRecord& study) {
    return parse_study(study.protocol_json, "study " + std::to_string(study.id));
}

db::ParticipantRecord admit_participant(db::StudyStore& store, const db::StudyRecord& study,
                                        const StudyProtocol& protocol, std::string pid) {
    if (pid.empty())
        pid = "p" + random_hex(12);
    if (!valid_pid(pid))
        throw StudyError("pid: must be 1-64 of A-Z, a-z, 0-9, '_' and '-'");
    const int groups = protocol.between ? static_cast<int>(protocol.between->groups.size()) : 1;
    return store.join(study.id, pid, [&](std::int64_t ordinal, const auto& before) {
        std::vector<ParticipantGroup> counted;
        for (const auto& p : before)
            counted.push_back({p.group_index, p.completed_at.has_value()});
        return db::StudyStore::Admission{least_filled_group(groups, counted),
                                         plan_json(protocol, trial_plan(protocol, ordinal))};
    });
}

ParticipantProgress progress_of(db::StudyStore& store, const StudyProtocol& protocol,
                                const db::ParticipantRecord& participant) {
    ParticipantProgress progress;
    progress.plan = parse_plan(protocol, participant.plan_json);
    std::vector<bool> done(progress.plan.size(), false);
    for (const auto& t : store.trials(participant.id)) {
        if (t.state == "done" && t.position >= 0 && t.position < static_cast<int>(done.size()))
            done[static_cast<std::size_t>(t.position)] = true;
        if (t.state == "flying")
            progress.flying = t;
    }
    progress.done = static_cast<int>(std::count(done.begin(), done.end(), true));
    progress.next = static_cast<int>(std::find(done.begin(), done.end(), false) - done.begin());
    return progress;
}

}  // namespace server
