#pragma once
// Which mission flies which trial of a study, while it flies: the experimenter's abort finds the
// mission by the trial. Thread-safe.
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>

namespace server {

class TrialFlights {
public:
    void add(std::int64_t trial, std::int64_t mission) {
        std::lock_guard lock(mutex_);
        missions_[trial] = mission;
    }
    std::optional<std::int64_t> mission_of(std::int64_t trial) const {
        std::lock_guard lock(mutex_);
        const auto it = missions_.find(trial);
        return it == missions_.end() ? std::nullopt : std::optional(it->second);
    }
    void remove(std::int64_t trial) {
        std::lock_guard lock(mutex_);
        missions_.erase(trial);
    }

private:
    mutable std::mutex mutex_;
    std::map<std::int64_t, std::int64_t> missions_;
};

}  // namespace server
