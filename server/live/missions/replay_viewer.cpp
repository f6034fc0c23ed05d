#include "live/missions/replay_viewer.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "live/missions/drift_free_schedule.hpp"
#include "live/wall_clock.hpp"
#include "proto/frame.hpp"
#include "proto/view_frame.hpp"
#include "review/session_review.hpp"

namespace server {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

struct ReplayViewer::Impl : std::enable_shared_from_this<Impl> {
    Impl(BackgroundJobs& work, std::string path, std::int64_t session, std::int64_t client_id,
         std::weak_ptr<MissionClient> c)
        : strand(asio::make_strand(work.pool())),
          timer(strand),
          db_path(std::move(path)),
          session_id(session),
          id(client_id),
          client(std::move(c)) {}

    void open() {
        try {
            store = std::make_unique<db::SessionStore>(db_path);
            cursor = open_cursor(*store, session_id);
        } catch (const std::exception& e) {
            return error(proto::ErrorCode::bad_value, "hello.replay: session " +
                                                          std::to_string(session_id) +
                                                          " cannot be replayed: " + e.what());
        }
        if (!cursor) {
            return error(proto::ErrorCode::not_found,
                         "hello.replay: no recorded session " + std::to_string(session_id));
        }
        const auto& s = cursor->log().session;
        schedule_times = DriftFreeSchedule(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / s.tick_hz)));
        const proto::MissionInfo info{s.id, s.mission_name, cursor->simulation().scenario().name,
                                      s.tick_hz};
        send_text(proto::make_welcome(id, proto::Role::replay, info, std::nullopt));
        send_frame();
        send_status();
    }

    void control(const proto::ReplayControl& c) {
        if (!cursor) {
            return error(proto::ErrorCode::forbidden,
                         "replay: the session is not loaded (yet, or at all)");
        }
        switch (c.action) {
            case proto::ReplayVerb::play:
                if (cursor->tick() >= cursor->last_tick())
                    cursor->seek(0);  // play again from the start
                if (!playing) {
                    playing = true;
                    schedule_times.restart(Clock::now());
                    schedule();
                }
                break;
            case proto::ReplayVerb::pause:
                stop_playing();
                break;
            case proto::ReplayVerb::seek:
                cursor->seek(static_cast<std::uint64_t>(*c.tick));
                send_frame();
                break;
            case proto::ReplayVerb::speed:
                speed = *c.speed;
                break;
            case proto::ReplayVerb::step: {
                stop_playing();
                const auto target = static_cast<std::int64_t>(cursor->tick()) + *c.ticks;
                cursor->seek(static_cast<std::uint64_t>(std::max<std::int64_t>(0, target)));
                send_frame();
                break;
            }
        }
        send_status();
    }

    void set_focus(const proto::Focus& f) {
        if (!cursor) {
            return error(proto::ErrorCode::forbidden,
                         "focus: the session is not loaded (yet, or at all)");
        }
        const auto count = static_cast<std::int64_t>(cursor->simulation().robots().size());
        if (f.robot && *f.robot >= count) {
            return error(proto::ErrorCode::bad_value,
                         "focus.robot: no robot " + std::to_string(*f.robot) +
                             " (the session has " + std::to_string(count) + ")");
        }
        focus = f.robot;
        send_telemetry();
    }

    void send_telemetry() {
        if (focus) {
            send_text(proto::make_robot_telemetry(
                proto::robot_telemetry(cursor->simulation(), static_cast<std::size_t>(*focus))));
        }
    }

    void stop_playing() {
        playing = false;
        ++generation;
        timer.cancel();
    }

    // One timer fire per recorded tick period; each advances `speed` ticks on average.
    void schedule() {
        timer.expires_at(schedule_times.next());
        timer.async_wait([self = shared_from_this(), generation = generation](auto ec) {
            if (ec || generation != self->generation || !self->playing)
                return;
            self->advance();
        });
    }

    void advance() {
        schedule_times.catch_up(Clock::now());  // far behind: no burst of catch-up frames
        owed += speed;
        const auto before = cursor->tick();
        while (owed >= 1 && cursor->step())
            owed -= 1;
        if (cursor->tick() != before) {
            send_events(before, cursor->tick());
            send_frame();
        }
        if (cursor->tick() >= cursor->last_tick()) {
            playing = false;
            owed = 0;
            send_status();
            return;
        }
        schedule();
    }

    // The recorded events after tick `from` up to `to`, as the live viewers saw them.
    void send_events(std::uint64_t from, std::uint64_t to) {
        for (const auto& e : cursor->log().events) {
            if (e.tick > from && e.tick <= to)
                send_text(proto::make_event(e.kind, e.tick,
                                            nlohmann::json::parse(e.payload, nullptr, false)));
        }
    }

    void send_frame() {
        auto frame =
            proto::frame_from_simulation(cursor->simulation(), proto::FrameKind::replay, !playing);
        frame.sent_at = unix_now();
        std::optional<std::string> bytes;
        if (view)
            bytes = proto::encode_view_of(frame, *view);
        if (auto c = client.lock()) {
            c->send_frame(LiveFrame{
                nullptr, make_shared_bytes(bytes ? std::move(*bytes) : proto::encode_frame(frame)),
                nullptr});
        }
        send_telemetry();
    }

    void set_view(const proto::View& v) {
        view = v.view;
        if (cursor)
            send_frame();
    }

    void send_status() {
        proto::ReplayStatus s;
        s.session = session_id;
        s.tick = cursor->tick();
        s.last_tick = cursor->last_tick();
        s.playing = playing;
        s.speed = speed;
        s.hashes_checked = cursor->hashes_checked();
        if (cursor->divergence())
            s.divergence_tick = cursor->divergence()->tick;
        send_text(proto::make_replay_status(s));
    }

    void send_text(std::string text) {
        if (auto c = client.lock())
            c->send_control(make_shared_bytes(std::move(text)));
    }

    void error(proto::ErrorCode code, const std::string& message) {
        send_text(proto::make_error_message(code, message));
    }

    asio::strand<asio::thread_pool::executor_type> strand;
    asio::steady_timer timer;
    const std::string db_path;
    const std::int64_t session_id, id;
    std::weak_ptr<MissionClient> client;
    std::unique_ptr<db::SessionStore> store;
    std::unique_ptr<db::ReplayCursor> cursor;
    std::optional<std::int64_t> focus;
    std::optional<proto::ViewRequest> view;
    bool playing = false;
    double speed = 1;
    double owed = 0;  // ticks due but not yet stepped (fractions at speeds below 1)
    // At the recorded tick rate, once the session's log has loaded.
    DriftFreeSchedule schedule_times{std::chrono::milliseconds(33)};
    std::uint64_t generation = 0;
};

ReplayViewer::ReplayViewer(BackgroundJobs& work, std::string db_path, std::int64_t session_id,
                           std::int64_t client_id, std::weak_ptr<MissionClient> client)
    : impl_(std::make_shared<Impl>(work, std::move(db_path), session_id, client_id,
                                   std::move(client))) {
    asio::post(impl_->strand, [impl = impl_] { impl->open(); });
}

ReplayViewer::~ReplayViewer() {
    asio::post(impl_->strand, [impl = impl_] { impl->stop_playing(); });
}

void ReplayViewer::control(const proto::ReplayControl& control) {
    asio::post(impl_->strand, [impl = impl_, control] { impl->control(control); });
}

void ReplayViewer::focus(const proto::Focus& focus) {
    asio::post(impl_->strand, [impl = impl_, focus] { impl->set_focus(focus); });
}

void ReplayViewer::view(const proto::View& view) {
    asio::post(impl_->strand, [impl = impl_, view] { impl->set_view(view); });
}

}  // namespace server
