// swarm_load: K WebSocket observers on one swarmpilot server for T seconds. Prints one JSON
// object: frames per second per client, the share of ticks each client received, frame latency
// (the frame's sent_at to its arrival, both on this machine's clock), drops, and the server's tick
// duration p99 over the same window from /metrics. A refused observer retries as the server tells
// it (see Observer); the report counts those retries and the observers that never got a frame.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

namespace {

struct Options {
    std::string host = "127.0.0.1";
    std::uint16_t port = 8080;
    int observers = 10;
    double seconds = 10;
    double warmup = 2;  // s after all have joined before counting starts
    int threads = 1;
    std::int64_t mission = 0;  // 0: the default mission
    std::vector<double> view;  // x0, y0, x1, y1 (m): each observer asks for this view; empty: none
};

double unix_now() {
    using namespace std::chrono;
    return duration<double>(system_clock::now().time_since_epoch()).count();
}

struct ClientStats {
    std::uint64_t frames = 0, bytes = 0;
    std::uint64_t first_tick = 0, last_tick = 0;
    std::vector<float> latency_ms;
    int retries = 0;  // refusals it was told to retry after (503 Retry-After, close 1013)
    bool failed = false;
    std::string error;
};

// The seconds a full server's close 1013 asks the client to wait ("... retry after 5 s"); 1 when
// its reason does not say.
double retry_after_close(const std::string& reason) {
    const auto at = reason.rfind("retry after ");
    return at == std::string::npos ? 1.0 : std::atof(reason.c_str() + at + 12);
}

// One observer: connect, handshake, hello, then read frames; counts only while `counting`. A
// refusal that says when to retry (503 with Retry-After, close 1013) is retried after that long
// plus up to a second at random, so that a refused burst does not come back at once.
class Observer : public std::enable_shared_from_this<Observer> {
public:
    Observer(asio::io_context& io, const Options& o, const std::atomic<bool>& counting,
             ClientStats& stats, unsigned seed)
        : strand_(asio::make_strand(io)),
          retry_timer_(strand_),
          options_(o),
          counting_(counting),
          stats_(stats),
          jitter_(seed) {}

    void start(const tcp::endpoint& endpoint) {
        endpoint_ = endpoint;
        asio::dispatch(strand_, [self = shared_from_this()] { self->connect(); });
    }

    void stop() {
        asio::post(strand_, [self = shared_from_this()] {
            self->stopping_ = true;
            self->retry_timer_.cancel();
            beast::error_code ignored;
            beast::get_lowest_layer(*self->ws_).socket().close(ignored);
        });
    }

    bool joined() const { return joined_.load(); }

private:
    using Stream = websocket::stream<beast::tcp_stream>;

    void connect() {
        ws_ = std::make_unique<Stream>(strand_);
        beast::get_lowest_layer(*ws_).expires_after(std::chrono::seconds(20));
        beast::get_lowest_layer(*ws_).async_connect(
            endpoint_, [self = shared_from_this()](beast::error_code ec) { self->on_connect(ec); });
    }

    void fail(const char* what, beast::error_code ec) {
        if (!stopping_) {
            stats_.failed = true;
            stats_.error = std::string(what) + ": " + ec.message();
        }
    }

    void retry_after(double seconds) {
        if (stopping_)
            return;
        ++stats_.retries;
        joined_ = false;
        const double wait = seconds + std::uniform_real_distribution<double>(0, 1)(jitter_);
        retry_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(wait)));
        retry_timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
            if (!ec && !self->stopping_)
                self->connect();
        });
    }

    void on_connect(beast::error_code ec) {
        if (ec)
            return fail("connect", ec);
        beast::get_lowest_layer(*ws_).expires_never();
        ws_->set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
        upgrade_reply_ = {};
        ws_->async_handshake(
            upgrade_reply_, options_.host + ":" + std::to_string(options_.port), "/ws",
            [self = shared_from_this()](beast::error_code ec) { self->on_handshake(ec); });
    }

    void on_handshake(beast::error_code ec) {
        if (ec == websocket::error::upgrade_declined &&
            upgrade_reply_.result() == http::status::service_unavailable) {
            const auto told = upgrade_reply_[http::field::retry_after];
            return retry_after(told.empty() ? 1.0 : std::atof(std::string(told).c_str()));
        }
        if (ec)
            return fail("handshake", ec);
        json hello = {{"type", "hello"}, {"role", "observer"}, {"name", "load"}};
        if (options_.mission > 0)
            hello["mission"] = options_.mission;
        hello_ = hello.dump();
        ws_->text(true);
        ws_->async_write(asio::buffer(hello_),
                         [self = shared_from_this()](beast::error_code ec, std::size_t) {
                             if (ec)
                                 return self->fail("hello", ec);
                             self->send_view();
                         });
    }

    // The view message (PROTOCOL.md "Views") on a 1440 x 900 drawing, when one was asked for.
    void send_view() {
        if (options_.view.empty())
            return read();
        view_ = json{{"type", "view"}, {"rect", options_.view}, {"pixels", {1440, 900}}}.dump();
        ws_->async_write(asio::buffer(view_),
                         [self = shared_from_this()](beast::error_code ec, std::size_t) {
                             if (ec)
                                 return self->fail("view", ec);
                             self->read();
                         });
    }

    void read() {
        ws_->async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
            self->on_read(ec);
        });
    }

    void on_read(beast::error_code ec) {
        if (ec == websocket::error::closed &&
            ws_->reason().code == websocket::close_code::try_again_later)
            return retry_after(retry_after_close(ws_->reason().reason.c_str()));
        if (ec)
            return fail("read", ec);
        if (ws_->got_binary() && buffer_.size() >= 88) {
            joined_ = true;
            if (counting_.load(std::memory_order_relaxed))
                count_frame();
        } else if (!ws_->got_binary()) {
            const auto text = beast::buffers_to_string(buffer_.data());
            if (text.find("\"welcome\"") != std::string::npos)
                joined_ = true;
        }
        buffer_.consume(buffer_.size());
        read();
    }

    void count_frame() {
        const auto* bytes = static_cast<const unsigned char*>(buffer_.data().data());
        std::uint64_t tick = 0;
        double sent_at = 0;
        std::memcpy(&tick, bytes + 8, 8);  // little-endian host assumed (x86-64, arm64)
        std::memcpy(&sent_at, bytes + 80, 8);
        if (stats_.frames == 0)
            stats_.first_tick = tick;
        stats_.last_tick = tick;
        ++stats_.frames;
        stats_.bytes += buffer_.size();
        stats_.latency_ms.push_back(static_cast<float>((unix_now() - sent_at) * 1000));
    }

    asio::strand<asio::io_context::executor_type> strand_;
    asio::steady_timer retry_timer_;
    std::unique_ptr<Stream> ws_;
    tcp::endpoint endpoint_;
    websocket::response_type upgrade_reply_;
    beast::flat_buffer buffer_;
    const Options& options_;
    const std::atomic<bool>& counting_;
    ClientStats& stats_;
    std::minstd_rand jitter_;
    std::string hello_, view_;
    std::atomic<bool> joined_{false};
    bool stopping_ = false;
};

std::string http_get(const Options& o, const std::string& target) {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.expires_after(std::chrono::seconds(10));
    stream.connect(tcp::endpoint(asio::ip::make_address(o.host), o.port));
    http::request<http::empty_body> request{http::verb::get, target, 11};
    request.set(http::field::host, o.host);
    http::write(stream, request);
    beast::flat_buffer buffer;
    http::response<http::string_body> response;
    http::read(stream, buffer, response);
    return response.body();
}

// The tick duration histogram of /metrics, summed over missions: upper bound -> cumulative count.
std::map<double, double> tick_histogram(const std::string& metrics) {
    std::map<double, double> buckets;
    std::istringstream lines(metrics);
    std::string line;
    const std::string name = "swarmpilot_tick_duration_seconds_bucket{";
    while (std::getline(lines, line)) {
        if (line.rfind(name, 0) != 0)
            continue;
        const auto le = line.find("le=\"");
        const auto close = line.find('"', le + 4);
        const std::string bound = line.substr(le + 4, close - le - 4);
        const double upper = bound == "+Inf" ? 1e9 : std::stod(bound);
        buckets[upper] += std::stod(line.substr(line.rfind(' ') + 1));
    }
    return buckets;
}

// The q-quantile of the difference of two cumulative histograms, interpolated within its bucket.
double histogram_quantile(const std::map<double, double>& before,
                          const std::map<double, double>& after, double q) {
    double lower = 0, below = 0;
    const double total = after.empty() ? 0 : after.rbegin()->second - before.rbegin()->second;
    if (total <= 0)
        return 0;
    for (const auto& [upper, cumulative] : after) {
        const auto was = before.count(upper) ? before.at(upper) : 0.0;
        const double count = cumulative - was;
        if (count >= q * total) {
            if (upper >= 1e9)
                return lower;
            const double inside = count - below;
            return inside <= 0 ? upper : lower + (upper - lower) * (q * total - below) / inside;
        }
        lower = upper;
        below = count;
    }
    return lower;
}

double quantile(std::vector<float>& values, double q) {
    if (values.empty())
        return 0;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

int run(const Options& o) {
    asio::io_context io;
    std::atomic<bool> counting{false};
    std::vector<ClientStats> stats(static_cast<std::size_t>(o.observers));
    std::vector<std::shared_ptr<Observer>> observers;
    const tcp::endpoint endpoint(asio::ip::make_address(o.host), o.port);
    for (auto& s : stats) {
        observers.push_back(std::make_shared<Observer>(
            io, o, counting, s, static_cast<unsigned>(observers.size() + 1)));
        observers.back()->start(endpoint);
    }
    auto work = asio::make_work_guard(io);
    std::vector<std::thread> threads;
    for (int i = 0; i < o.threads; ++i)
        threads.emplace_back([&io] { io.run(); });

    std::cerr << "swarm_load: " << o.observers << " observers connecting\n";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline &&
           !std::all_of(observers.begin(), observers.end(), [](auto& ob) { return ob->joined(); }))
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::duration<double>(o.warmup));
    const auto before = tick_histogram(http_get(o, "/metrics"));
    std::cerr << "swarm_load: counting for " << o.seconds << " s\n";
    const auto started = std::chrono::steady_clock::now();
    counting = true;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
    counting = false;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto after = tick_histogram(http_get(o, "/metrics"));
    for (auto& ob : observers)
        ob->stop();
    work.reset();
    io.stop();
    for (auto& t : threads)
        t.join();

    std::vector<float> latencies, fps, share;
    std::uint64_t missed = 0;
    int failed = 0, healthy = 0, retries = 0, without_frames = 0;
    std::uint64_t frames = 0, bytes = 0;
    std::string first_error;
    for (auto& s : stats) {
        if (s.failed) {
            ++failed;
            if (first_error.empty())
                first_error = s.error;
        }
        retries += s.retries;
        without_frames += s.frames == 0 ? 1 : 0;
        const double span = s.frames ? static_cast<double>(s.last_tick - s.first_tick + 1) : 0;
        const double got = span > 0 ? static_cast<double>(s.frames) / span : 0;
        share.push_back(static_cast<float>(got));
        fps.push_back(static_cast<float>(static_cast<double>(s.frames) / elapsed));
        missed += span > 0 ? static_cast<std::uint64_t>(span) - s.frames : 0;
        healthy += (!s.failed && got >= 0.99) ? 1 : 0;
        latencies.insert(latencies.end(), s.latency_ms.begin(), s.latency_ms.end());
        frames += s.frames;
        bytes += s.bytes;
    }
    auto minmax = [](const std::vector<float>& v) {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        double sum = 0;
        for (float x : v)
            sum += x;
        return json{{"min", *lo}, {"mean", sum / static_cast<double>(v.size())}, {"max", *hi}};
    };
    const json report = {
        {"observers", o.observers},
        {"seconds", elapsed},
        {"clients_failed", failed},
        {"first_error", first_error},
        {"clients_without_frames", without_frames},
        {"retries_as_told", retries},
        {"clients_with_99pct_of_frames", healthy},
        {"frames_per_second", minmax(fps)},
        {"share_of_ticks_received", minmax(share)},
        {"frames_missed_total", missed},
        {"bytes_per_frame", frames ? static_cast<double>(bytes) / static_cast<double>(frames) : 0},
        {"latency_ms", {{"p50", quantile(latencies, 0.5)}, {"p99", quantile(latencies, 0.99)}}},
        {"server_tick_ms",
         {{"p50", 1000 * histogram_quantile(before, after, 0.5)},
          {"p99", 1000 * histogram_quantile(before, after, 0.99)}}}};
    std::cout << report.dump(2) << "\n";
    return failed == 0 && without_frames == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    CLI::App app{"swarm_load: K observers on a swarmpilot server, a JSON report on stdout"};
    app.add_option("--host", o.host, "Server address")->capture_default_str();
    app.add_option("--port", o.port, "Server port")->required();
    app.add_option("--observers,-k", o.observers, "Observers")
        ->check(CLI::Range(1, 10000))
        ->capture_default_str();
    app.add_option("--seconds,-t", o.seconds, "Seconds to count")
        ->check(CLI::Range(0.5, 3600.0))
        ->capture_default_str();
    app.add_option("--warmup", o.warmup, "Seconds after joining before counting")
        ->capture_default_str();
    app.add_option("--threads", o.threads, "Client threads")
        ->check(CLI::Range(1, 16))
        ->capture_default_str();
    app.add_option("--mission", o.mission, "Mission id (default: the server's default)");
    app.add_option("--view", o.view,
                   "Every observer asks for this view, x0 y0 x1 y1 in m, on a 1440 x 900 drawing")
        ->expected(4);
    CLI11_PARSE(app, argc, argv);
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::cerr << "swarm_load: " << e.what() << "\n";
        return 2;
    }
}
