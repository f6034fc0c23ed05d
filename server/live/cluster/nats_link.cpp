#include "live/cluster/nats_link.hpp"

#include <nats/nats.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <iostream>
#include <list>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "live/api/prometheus_text.hpp"
#include "live/cluster/outbox.hpp"

namespace server {
namespace {

std::string status_text(natsStatus status) {
    const char* last = nats_GetLastError(nullptr);
    return std::string(natsStatus_GetText(status)) +
           (last && *last ? std::string(": ") + last : "");
}

void check(natsStatus status, const char* what) {
    if (status != NATS_OK)
        throw std::runtime_error(std::string("NATS: ") + what + ": " + status_text(status));
}

const char* env(const char* name) {
    const char* value = std::getenv(name);
    return value && *value ? value : nullptr;
}

// Credentials belong in the environment: a URL is printed, logged and seen in `ps`.
void refuse_credentials_in(const std::string& url) {
    std::size_t start = 0;
    while (start <= url.size()) {
        const std::size_t end = std::min(url.find(',', start), url.size());
        const std::string one = url.substr(start, end - start);
        const std::size_t scheme = one.find("://");
        if (one.empty() || scheme == std::string::npos || scheme == 0)
            throw std::invalid_argument("--nats: '" + one + "' is not nats://HOST:PORT");
        if (one.find('@', scheme) != std::string::npos)
            throw std::invalid_argument(
                "--nats: no credentials in the URL; set SWARMPILOT_NATS_TOKEN, or "
                "SWARMPILOT_NATS_USER and SWARMPILOT_NATS_PASSWORD, or SWARMPILOT_NATS_CREDS");
        start = end + 1;
    }
}

void set_credentials(natsOptions* options) {
    const char* user = env("SWARMPILOT_NATS_USER");
    const char* password = env("SWARMPILOT_NATS_PASSWORD");
    if ((user == nullptr) != (password == nullptr))
        throw std::invalid_argument(
            "SWARMPILOT_NATS_USER and SWARMPILOT_NATS_PASSWORD go together");
    if (user)
        check(natsOptions_SetUserInfo(options, user, password), "user and password");
    if (const char* token = env("SWARMPILOT_NATS_TOKEN"))
        check(natsOptions_SetToken(options, token), "token");
    if (const char* creds = env("SWARMPILOT_NATS_CREDS"))
        check(natsOptions_SetUserCredentialsFromFiles(options, creds, nullptr), "credentials file");
}

}  // namespace

struct NatsLink::Impl {
    struct Subscription {
        Handler handler;
        natsSubscription* sub = nullptr;
        Impl* impl = nullptr;
    };

    // What crossed the link, counted here: the client's own statistics take the lock that its
    // writer holds while a stalled server takes nothing, and /metrics must answer then too.
    struct Traffic {
        std::atomic<std::uint64_t> messages_in{0}, bytes_in{0}, messages_out{0}, bytes_out{0};
        std::atomic<std::uint64_t> connections{0};
        void in(std::size_t bytes) {
            messages_in.fetch_add(1, std::memory_order_relaxed);
            bytes_in.fetch_add(bytes, std::memory_order_relaxed);
        }
        void out(std::size_t bytes) {
            messages_out.fetch_add(1, std::memory_order_relaxed);
            bytes_out.fetch_add(bytes, std::memory_order_relaxed);
        }
    };

    static void connected_cb(natsConnection* nc, void* closure) {
        char url[256] = "";
        natsConnection_GetConnectedUrl(nc, url, sizeof url);
        auto* impl = static_cast<Impl*>(closure);
        std::cerr << "swarmpilot: NATS connected to " << url << " as " << impl->name << "\n";
        impl->up = true;
        impl->traffic.connections.fetch_add(1);
        impl->on_connected();
    }
    static void disconnected_cb(natsConnection*, void* closure) {
        static_cast<Impl*>(closure)->up = false;
        static_cast<Impl*>(closure)->disconnections.fetch_add(1);
        if (!static_cast<Impl*>(closure)->closing)
            std::cerr << "swarmpilot: NATS connection lost; reconnecting every 250 ms\n";
    }
    // Asynchronous errors (a slow consumer, a permission violation), at most one line a second.
    static void error_cb(natsConnection*, natsSubscription*, natsStatus status, void* closure) {
        auto* impl = static_cast<Impl*>(closure);
        const auto now = std::chrono::steady_clock::now();
        std::lock_guard lock(impl->mutex);
        if (now - impl->last_error_report < std::chrono::seconds(1))
            return;
        impl->last_error_report = now;
        std::cerr << "swarmpilot: NATS: " << natsStatus_GetText(status) << "\n";
    }
    static void message_cb(natsConnection*, natsSubscription*, natsMsg* msg, void* closure) {
        const auto* s = static_cast<Subscription*>(closure);
        s->impl->traffic.in(static_cast<std::size_t>(natsMsg_GetDataLength(msg)));
        const char* reply = natsMsg_GetReply(msg);
        s->handler(natsMsg_GetSubject(msg),
                   std::string_view(natsMsg_GetData(msg),
                                    static_cast<std::size_t>(natsMsg_GetDataLength(msg))),
                   reply ? reply : "");
        natsMsg_Destroy(msg);
    }

    static void complete_cb(void* closure) {
        auto* impl = static_cast<Impl*>(closure);
        std::lock_guard lock(impl->mutex);
        --impl->open_subscriptions;
        impl->completed.notify_all();
    }

    // The outbox's thread: everything queued, in order, through the client (which blocks while
    // a stalled server takes nothing, and fails at once while disconnected).
    void send_queued() {
        for (auto batch = outbox.take(); !batch.empty(); batch = outbox.take()) {
            for (const auto& m : batch) {
                // A frame handed to a disconnected client would wait in its reconnect buffer and
                // come out stale once it is back: it is dropped instead (latest frame wins). The
                // client's own status, not `up`: the callback that clears `up` comes later, from
                // another thread, and frames sent meanwhile were replayed after a restart. This
                // thread may block on the client's lock; it is here for that.
                if (!m.latest || natsConnection_Status(connection) == NATS_CONN_STATUS_CONNECTED)
                    send(m.subject, m.data, m.reply);
            }
        }
    }

    // One message through the client, counted when it took it.
    bool send(const std::string& subject, std::string_view data, const std::string& reply) {
        const auto size = static_cast<int>(data.size());
        const natsStatus status =
            reply.empty() ? natsConnection_Publish(connection, subject.c_str(), data.data(), size)
                          : natsConnection_PublishRequest(connection, subject.c_str(),
                                                          reply.c_str(), data.data(), size);
        if (status != NATS_OK)
            return false;
        traffic.out(data.size());
        return true;
    }

    static void closed_cb(natsConnection*, void* closure) {
        auto* impl = static_cast<Impl*>(closure);
        std::lock_guard lock(impl->mutex);
        impl->closed = true;
        impl->completed.notify_all();
    }

    // A handler may still be running when Unsubscribe returns: the completion callbacks say when
    // the last one has. The connection's callbacks come from a thread of the client's, after
    // Close has returned: the closed callback, its last, says when none can reach this object.
    ~Impl() {
        closing = true;
        outbox.close();
        if (sender.joinable())
            sender.join();
        if (connection) {
            for (auto& s : subscriptions)
                natsSubscription_Unsubscribe(s.sub);
            std::unique_lock lock(mutex);
            completed.wait_for(lock, std::chrono::seconds(5),
                               [this] { return open_subscriptions == 0; });
            lock.unlock();
            natsConnection_Close(connection);
            lock.lock();
            completed.wait_for(lock, std::chrono::seconds(5), [this] { return closed; });
            lock.unlock();
            for (auto& s : subscriptions)
                natsSubscription_Destroy(s.sub);
            natsConnection_Destroy(connection);
        }
        if (options)
            natsOptions_Destroy(options);
    }

    natsOptions* options = nullptr;
    natsConnection* connection = nullptr;
    std::string name;
    std::function<void()> on_connected;
    std::atomic<bool> closing{false};
    // Kept from the callbacks: asking the client takes the lock that its writer holds while a
    // stalled server takes nothing.
    std::atomic<bool> up{false};
    std::atomic<std::uint64_t> disconnections{0};
    std::chrono::steady_clock::time_point last_error_report;
    std::mutex mutex;  // subscriptions, open_subscriptions, closed
    std::condition_variable completed;
    std::list<Subscription> subscriptions;
    int open_subscriptions = 0;
    bool closed = false;  // the closed callback ran
    Traffic traffic;
    Outbox outbox{8 << 20};
    std::thread sender;  // send_queued, from start()
};

NatsLink::NatsLink(const std::string& url, const std::string& name,
                   std::function<void()> on_connected)
    : impl_(std::make_unique<Impl>()) {
    refuse_credentials_in(url);
    impl_->on_connected = std::move(on_connected);
    impl_->name = name;
    check(natsOptions_Create(&impl_->options), "options");
    natsOptions* o = impl_->options;
    check(natsOptions_SetURL(o, url.c_str()), "--nats");
    check(natsOptions_SetName(o, name.c_str()), "name");
    set_credentials(o);
    check(natsOptions_SetMaxReconnect(o, -1), "reconnect");
    check(natsOptions_SetReconnectWait(o, 250), "reconnect wait");
    // A dead server is noticed within 2 s: pings every second, two unanswered.
    check(natsOptions_SetPingInterval(o, 1000), "ping interval");
    check(natsOptions_SetMaxPingsOut(o, 2), "pings out");
    // While disconnected, publishes fail at once rather than pile up stale frames.
    check(natsOptions_SetReconnectBufSize(o, 64 * 1024), "reconnect buffer");
    check(natsOptions_SetReconnectedCB(o, &Impl::connected_cb, impl_.get()), "reconnected");
    check(natsOptions_SetDisconnectedCB(o, &Impl::disconnected_cb, impl_.get()), "disconnected");
    check(natsOptions_SetErrorHandler(o, &Impl::error_cb, impl_.get()), "errors");
    check(natsOptions_SetClosedCB(o, &Impl::closed_cb, impl_.get()), "closed");
}

NatsLink::~NatsLink() = default;

// A server that is not up yet is waited for in the background; any other failure (credentials
// refused, a TLS mismatch) is a mistake in the set-up, and said at once.
void NatsLink::start() {
    natsStatus status = natsConnection_Connect(&impl_->connection, impl_->options);
    if (status == NATS_NO_SERVER) {
        check(natsOptions_SetRetryOnFailedConnect(impl_->options, true, &Impl::connected_cb,
                                                  impl_.get()),
              "connect retry");
        status = natsConnection_Connect(&impl_->connection, impl_->options);
    }
    if (status != NATS_OK && status != NATS_NOT_YET_CONNECTED)
        check(status, "connect");
    impl_->sender = std::thread([impl = impl_.get()] { impl->send_queued(); });
    if (status == NATS_OK)
        return Impl::connected_cb(impl_->connection, impl_.get());
    std::cerr << "swarmpilot: NATS does not answer yet; connecting in the background\n";
}

void NatsLink::subscribe(const std::string& subject, Handler handler) {
    std::lock_guard lock(impl_->mutex);
    auto& s = impl_->subscriptions.emplace_back();
    s.handler = std::move(handler);
    s.impl = impl_.get();
    check(
        natsConnection_Subscribe(&s.sub, impl_->connection, subject.c_str(), &Impl::message_cb, &s),
        subject.c_str());
    check(natsSubscription_SetOnCompleteCB(s.sub, &Impl::complete_cb, impl_.get()),
          subject.c_str());
    ++impl_->open_subscriptions;
}

bool NatsLink::publish(const std::string& subject, std::string_view data,
                       const std::string& reply) {
    return impl_->outbox.put({subject, std::string(data), reply, false});
}

bool NatsLink::publish_latest(const std::string& subject, std::string_view data) {
    return connected() && impl_->outbox.put({subject, std::string(data), "", true});
}

bool NatsLink::publish_now(const std::string& subject, std::string_view data,
                           const std::string& reply) {
    return impl_->send(subject, data, reply);
}

bool NatsLink::request_parts(const std::string& subject, std::string_view data, int timeout_ms,
                             const std::function<bool(std::string_view)>& part) {
    const auto link_since = disconnections();
    natsInbox* inbox = nullptr;
    natsSubscription* inbox_sub = nullptr;
    bool answered = natsInbox_Create(&inbox) == NATS_OK &&
                    natsConnection_SubscribeSync(&inbox_sub, impl_->connection, inbox) == NATS_OK;
    // A long answer arrives faster than it is stored: let the parts wait here, not be dropped.
    answered =
        answered && natsSubscription_SetPendingLimits(inbox_sub, 1 << 16, 1 << 30) == NATS_OK;
    answered = answered && impl_->send(subject, data, inbox);
    for (bool more = answered; more;) {
        natsMsg* message = nullptr;
        if (natsSubscription_NextMsg(&message, inbox_sub, timeout_ms) != NATS_OK) {
            answered = false;
            break;
        }
        if (disconnections() != link_since) {  // a part may be missing in between
            natsMsg_Destroy(message);
            answered = false;
            break;
        }
        const auto size = static_cast<std::size_t>(natsMsg_GetDataLength(message));
        impl_->traffic.in(size);
        more = part(std::string_view(natsMsg_GetData(message), size));
        natsMsg_Destroy(message);
    }
    natsSubscription_Destroy(inbox_sub);
    natsInbox_Destroy(inbox);
    return answered;
}

bool NatsLink::connected() const {
    return impl_->up;
}

std::uint64_t NatsLink::disconnections() const {
    return impl_->disconnections;
}

NatsCounts NatsLink::counts() const {
    const auto& t = impl_->traffic;
    const auto connections = t.connections.load();
    return {t.messages_in, t.bytes_in, t.messages_out, t.bytes_out,
            connections > 0 ? connections - 1 : 0};
}

std::string nats_metrics_text(const NatsLink& link, std::string_view role) {
    const NatsCounts c = link.counts();
    const std::string label = "{role=\"" + std::string(role) + "\"}";
    std::ostringstream text;
    const auto line = [&](const char* name, const char* type, const char* help,
                          std::uint64_t value) {
        prometheus::family(text, name, type, help);
        prometheus::sample(text, name + label, value);
    };
    line("swarmpilot_nats_connected", "gauge", "1 while the NATS connection is up",
         link.connected() ? 1 : 0);
    line("swarmpilot_nats_messages_in_total", "counter", "NATS messages received", c.messages_in);
    line("swarmpilot_nats_bytes_in_total", "counter", "NATS payload bytes received", c.bytes_in);
    line("swarmpilot_nats_messages_out_total", "counter", "NATS messages sent", c.messages_out);
    line("swarmpilot_nats_bytes_out_total", "counter", "NATS payload bytes sent", c.bytes_out);
    line("swarmpilot_nats_reconnects_total", "counter", "NATS reconnections", c.reconnects);
    return text.str();
}

std::optional<std::string> cluster_name_problem(std::string_view name) {
    if (name.empty() || name.size() > 64)
        return "must be 1 to 64 characters";
    for (const char c : name) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '-';
        if (!ok)
            return std::string("'") + c + "' is not one of A-Z a-z 0-9 _ -";
    }
    return std::nullopt;
}

std::optional<std::string> advertised_url_problem(std::string_view url) {
    if (url.size() > 256)
        return "longer than 256 characters";
    const std::size_t scheme = url.starts_with("https://") ? 8 : url.starts_with("http://") ? 7 : 0;
    if (scheme == 0)
        return "must start with http:// or https://";
    if (url.size() == scheme || url[scheme] == '/' || url[scheme] == ':')
        return "has no host";
    for (const char c : url) {
        if (c <= ' ' || c > '~' || std::string_view("?#@\\\"<>").find(c) != std::string_view::npos)
            return std::string("'") + c + "' has no place in it";
    }
    if (!url.ends_with('/'))
        return "must end in /";
    return std::nullopt;
}

}  // namespace server
