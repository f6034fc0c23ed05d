#include "live/foxglove/foxglove_control.hpp"

#include <array>
#include <mutex>
#include <nlohmann/json.hpp>

#include "proto/foxglove_topics.hpp"

namespace server {
namespace {

namespace fg = proto::foxglove;
using json = nlohmann::json;

FoxgloveControl translate(const std::string& text) {
    FoxgloveControl control;
    const json j = json::parse(text, nullptr, false);
    const std::string type = j.is_object() ? j.value("type", "") : "";
    if (type == "error") {
        control.kind = FoxgloveControl::Kind::status;
        control.level = foxglove_level_of(j.value("code", ""));
        control.status = j.value("message", "");
    } else if (type == "event") {
        control.kind = FoxgloveControl::Kind::event;
        control.tick = j.value("tick", std::uint64_t{0});
        control.event_json = fg::event_message(control.tick, j.value("kind", ""), text);
    }
    return control;
}

// The newest meanings, each beside the message it was made of (weakly: a message that has gone
// is never matched again, even where a new one takes its address). Enough for the control
// messages a mission sends within one fan-out.
class ControlMemo {
public:
    std::shared_ptr<const FoxgloveControl> of(const SharedBytes& message) {
        {
            std::lock_guard lock(mutex_);
            for (const auto& entry : entries_) {
                if (!entry.source.owner_before(message) && !message.owner_before(entry.source) &&
                    !entry.source.expired())
                    return entry.meaning;
            }
        }
        auto meaning = std::make_shared<const FoxgloveControl>(translate(*message));
        std::lock_guard lock(mutex_);
        entries_[next_++ % entries_.size()] = {message, meaning};
        return meaning;
    }

private:
    struct Entry {
        std::weak_ptr<const std::string> source;
        std::shared_ptr<const FoxgloveControl> meaning;
    };
    std::mutex mutex_;
    std::array<Entry, 16> entries_;
    std::size_t next_ = 0;
};

}  // namespace

fg::StatusLevel foxglove_level_of(std::string_view code) {
    return code == "forbidden" || code == "rate_limited" ? fg::StatusLevel::warning
                                                         : fg::StatusLevel::error;
}

std::shared_ptr<const FoxgloveControl> foxglove_control_of(const SharedBytes& message) {
    static ControlMemo memo;
    return memo.of(message);
}

}  // namespace server
