#pragma once
// One viewer's replay of a recorded session (hello {replay: ID}): a cursor of its own that plays,
// pauses, seeks, steps and changes speed, sending replay state frames to its client. The cursor
// works on the work pool (a seek re-simulates up to one keyframe interval), never on a socket
// thread. Asio stays in replay_viewer.cpp.
#include <cstdint>
#include <memory>
#include <string>

#include "live/api/metrics.hpp"
#include "live/background_jobs.hpp"
#include "live/missions/mission.hpp"
#include "proto/messages.hpp"

namespace server {

class ReplayViewer {
public:
    // Loads the session on the work pool, then sends `client` its welcome, the first frame and a
    // replay_status. The session must exist (the caller checked).
    ReplayViewer(BackgroundJobs& work, std::string db_path, std::int64_t session_id,
                 std::int64_t client_id, std::weak_ptr<MissionClient> client);
    ~ReplayViewer();  // stops playing
    ReplayViewer(const ReplayViewer&) = delete;
    ReplayViewer& operator=(const ReplayViewer&) = delete;

    // Thread-safe; the answer is a replay_status (or an error) to the client.
    void control(const proto::ReplayControl& control);
    // Thread-safe; a robot's telemetry then follows every frame (or stops, with no robot).
    void focus(const proto::Focus& focus);
    // Thread-safe; the frames then carry that view (or every robot, with no view).
    void view(const proto::View& view);

private:
    struct Impl;
    std::shared_ptr<Impl> impl_;
};

}  // namespace server
