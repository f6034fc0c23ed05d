#include "cli/serve_command.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "cli/number_option.hpp"
#include "db/database.hpp"
#include "db/schema.hpp"
#include "live/http_server.hpp"
#include "live/option_checks.hpp"
#include "sim/scenario.hpp"

namespace server {
namespace {

std::filesystem::path default_web_dir() {
    if (const char* env = std::getenv("SWARMPILOT_WEB"))
        return env;
    return SWARM_DEFAULT_WEB_DIR;
}

struct ChosenToken {
    std::string token;   // "" when the given one is unusable
    std::string source;  // "--operator-token", "SWARMPILOT_OPERATOR_TOKEN", or "" when generated
};

// --operator-token, else $SWARMPILOT_OPERATOR_TOKEN, else a new random one.
ChosenToken choose_token(const std::string& given) {
    ChosenToken chosen{given, "--operator-token"};
    if (chosen.token.empty()) {
        if (const char* env = std::getenv("SWARMPILOT_OPERATOR_TOKEN"); env && *env)
            chosen = {env, "SWARMPILOT_OPERATOR_TOKEN"};
    }
    if (chosen.token.empty())
        return {option_checks::new_operator_token(), ""};
    if (const auto problem = option_checks::operator_token(chosen.token)) {
        std::cerr << "swarmpilot serve: " << chosen.source << ": " << *problem << "\n";
        return {"", chosen.source};
    }
    return chosen;
}

// The operator URL. A token the server made up is printed, once, here: there is no other way to
// learn it. One the operator gave is not, so that it stays out of logs and terminals.
std::string operator_url(const std::string& url, const ChosenToken& chosen) {
    if (chosen.source.empty())
        return url + "?token=" + chosen.token +
               "  (a new token each start; set "
               "SWARMPILOT_OPERATOR_TOKEN to keep one)";
    return url + "?token=<the token from " + chosen.source + ">";
}

// Descriptors: one a connection (HTTP, WebSocket, or one being refused) and a few dozen for the
// server itself. The
// soft limit is raised towards the hard one when it is lower than that; a warning otherwise, since
// connections beyond it wait in the kernel's backlog rather than being answered.
void ensure_descriptors(const ServerOptions& options) {
    const rlim_t wanted =
        options.max_clients + options.max_http_connections + kMaxRefusingAtOnce + 64;
    rlimit limit{};
    if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur >= wanted)
        return;
    const rlimit raised{std::min(wanted, limit.rlim_max), limit.rlim_max};
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0 && raised.rlim_cur >= wanted)
        return;
    std::cout << "note: the descriptor limit (" << std::min(raised.rlim_cur, limit.rlim_max)
              << ") is below --max-clients + --max-http-connections + " << kMaxRefusingAtOnce + 64
              << " (" << wanted << "); connections beyond it wait until others close\n";
}

// The host's name as one NATS subject token: characters other than [A-Za-z0-9_-] become '-'.
std::string default_cluster_name() {
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) != 0 || host[0] == 0)
        return "swarmpilot";
    std::string name(host);
    for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
            c = '-';
    }
    return name.substr(0, 64);
}

CLI::Validator cluster_name_validator() {
    return CLI::Validator(
        [](const std::string& name) { return option_checks::cluster_name(name).value_or(""); },
        "NAME");
}

// --advertise: a URL, given a final "/" when it lacks one.
CLI::Validator advertised_url_validator() {
    return CLI::Validator(
        [](std::string& url) {
            if (!url.empty() && !url.ends_with('/'))
                url += '/';
            return option_checks::advertised_url(url).value_or("");
        },
        "URL");
}

void warn_beyond_loopback(const ServerOptions& options, std::uint16_t port) {
    if (option_checks::is_loopback_host(options.host))
        return;
    if (options.tls_cert.empty()) {
        std::cout << "warning: listening beyond loopback without TLS: the operator token and "
                     "every command cross the network in clear; use --tls-cert/--tls-key or "
                     "a TLS proxy in front (README, Security)\n";
    }
    std::cout << "note: listening beyond loopback; browsers that reach this server by a "
                 "name other than "
              << options.host << " need --allow-origin http://NAME:" << port << "\n";
}

// `swarmpilot edge`: the console and /ws for the cluster's missions; no store, no token.
int serve_edge(ServerOptions options) {
    if (!std::filesystem::is_regular_file(options.web_dir / "index.html")) {
        std::cerr << "swarmpilot edge: no index.html in --web " << options.web_dir << "\n";
        return 2;
    }
    try {
        ensure_descriptors(options);
        HttpServer http(options);
        std::cout << "swarmpilot edge serving " << options.web_dir.string()
                  << " for the missions announced on " << options.nats_url << "\n";
        warn_beyond_loopback(options, http.port());
        std::cout << "console: " << console_url(options, http.port()) << "\n"
                  << "operator: " << console_url(options, http.port())
                  << "?token=<the node's operator token> (the node checks it)\n"
                  << std::flush;
        http.run();
        std::cout << "swarmpilot: stopped\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot edge: " << e.what() << "\n";
        return 1;
    }
}

int serve(ServerOptions options) {
    if (!std::filesystem::is_regular_file(options.web_dir / "index.html")) {
        std::cerr << "swarmpilot serve: no index.html in --web " << options.web_dir << "\n";
        return 2;
    }
    const ChosenToken chosen = choose_token(options.operator_token);
    if (chosen.token.empty())
        return 2;
    options.operator_token = chosen.token;
    try {
        {
            db::Database store(options.db_path);
            db::migrate(store);
        }
        ensure_descriptors(options);
        HttpServer http(options);
        const std::string url = console_url(options, http.port());
        std::cout << "swarmpilot serving " << options.web_dir.string() << ", sessions in "
                  << options.db_path << "\n";
        if (options.keep_sessions) {
            std::cout << "retention: the newest " << *options.keep_sessions
                      << " session(s) kept, older finished ones deleted (--keep-sessions)\n";
        }
        if (const int crashed = http.sessions_marked_crashed(); crashed > 0) {
            std::cout << crashed << " session(s) left open by an earlier crash marked crashed\n";
        }
        std::cout << "mission 1: " << options.scenario << "\n";
        if (!options.tls_cert.empty())
            std::cout << "TLS: https:// and wss:// only (TLS 1.2 and newer), " << options.tls_cert
                      << "\n";
        if (!options.nats_url.empty()) {
            std::cout << "cluster: node " << options.cluster_name << ", missions published on "
                      << options.nats_url << "\n";
        }
        warn_beyond_loopback(options, http.port());
        std::cout << "console: " << url << "\n"
                  << "operator: " << operator_url(url, chosen) << "\n"
                  << std::flush;
        http.run();
        std::cout << "swarmpilot: stopped\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot serve: " << e.what() << "\n";
        return 1;
    }
}

// What serves browsers, alike for a node (`serve`) and an edge: address, TLS, the console's
// files, threads, and the limits on connections and messages.
void add_socket_options(CLI::App* cmd, ServerOptions& o) {
    cmd->add_option("--host", o.host,
                    "Address to bind: an IPv4 or IPv6 address or a name such as localhost "
                    "(loopback by default)")
        ->transform(CLI::Validator(
            [](std::string& host) {
                if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
                    host = host.substr(1, host.size() - 2);  // "[::1]" as a URL writes it
                return host.empty() ? std::string("must name an address") : std::string();
            },
            "HOST"))
        ->capture_default_str();
    cmd->add_option("--port", o.port, "TCP port; 0 picks a free one")
        ->check(whole_number_in(0, 65535))
        ->capture_default_str();
    cmd->add_option("--allow-origin", o.allowed_origins,
                    "A further web origin allowed to connect, e.g. http://console.example:8080 "
                    "(loopback and the server's own origin always are)")
        ->check(CLI::Validator(
            [](const std::string& origin) { return option_checks::origin(origin).value_or(""); },
            "ORIGIN"));
    auto* cert = cmd->add_option("--tls-cert", o.tls_cert,
                                 "Serve https:// and wss:// (TLS 1.2+) with this certificate "
                                 "chain (PEM); needs --tls-key");
    auto* key = cmd->add_option("--tls-key", o.tls_key, "The certificate's private key (PEM)");
    cmd->add_option("--web", o.web_dir, "Folder with the console's files")->capture_default_str();
    cmd->add_option("--io-threads", o.io_threads, "Threads for sockets and mission ticks")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    cmd->add_option("--max-clients", o.max_clients, "WebSocket connections; more get close 1013")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--max-http-connections", o.max_http_connections,
                    "Plain HTTP connections at once (keep-alive included); more get 503")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--max-per-ip", o.max_per_ip,
                    "Connections of any kind from one client address; more get 503")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--send-buffer", o.send_buffer_bytes,
                    "Kernel send buffer per connection, bytes")
        ->check(CLI::Range(4096, 64 * 1024 * 1024))
        ->capture_default_str();
    cmd->add_option("--stall-timeout", o.stall_timeout_s,
                    "Seconds a write may stay unfinished before the client is dropped")
        ->check(CLI::Range(0.1, 3600.0))
        ->capture_default_str();
    cmd->add_option("--request-timeout", o.request_timeout_s,
                    "Seconds an HTTP request (headers and body) may take to arrive whole")
        ->check(CLI::Range(1, 300))
        ->capture_default_str();
    cmd->add_option("--idle-timeout", o.idle_timeout_s,
                    "Seconds without any data from a client (pings included) before it is closed")
        ->check(CLI::Range(2, 86400))
        ->capture_default_str();
    cmd->add_option("--handshake-timeout", o.handshake_timeout_s,
                    "Seconds a WebSocket client has after the upgrade to send its hello (and for "
                    "the opening and closing handshakes); then it is closed with 1008")
        ->check(CLI::Range(1, 300))
        ->capture_default_str();
    cmd->add_option("--message-rate", o.message_rate,
                    "Client messages a second allowed per connection (bursts of twice that)")
        ->check(CLI::Range(1.0, 10000.0))
        ->capture_default_str();
    cmd->add_option("--work-threads", o.work_threads,
                    "Threads for replays, session series and exports")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    cert->needs(key);
    key->needs(cert);
}

// The options a serving subcommand starts from; `run` runs `serving` with them once parsed.
std::shared_ptr<ServerOptions> serving_options(CLI::App* cmd, std::function<int()>& run,
                                               int (*serving)(ServerOptions)) {
    auto options = std::make_shared<ServerOptions>();
    options->web_dir = default_web_dir();
    options->cluster_name = default_cluster_name();
    cmd->callback([&run, options, serving] {
        options->message_burst = 2 * options->message_rate;
        run = [options, serving] { return serving(*options); };
    });
    return options;
}

}  // namespace

void add_serve_command(CLI::App& app, std::function<int()>& run) {
    auto* cmd = app.add_subcommand("serve", "Run the real-time server and the browser console");
    ServerOptions& o = *serving_options(cmd, run, serve);
    cmd->add_option("--db", o.db_path, "SQLite session store")->capture_default_str();
    add_keep_option(cmd, "--keep-sessions", o.keep_sessions,
                    "Keep the newest N sessions, deleting older finished ones (0: none that has "
                    "finished; a live one never goes), as `sessions prune --keep N` does; 'all' "
                    "keeps every one")
        ->default_str("all");
    cmd->add_option("--max-db-size", o.max_db_bytes,
                    "Delete the oldest finished sessions while the store holds more than this, "
                    "e.g. 500MB or 2GiB (0: no cap)")
        ->check(non_negative_size())
        ->transform(CLI::AsSizeValue(false))
        ->capture_default_str();
    cmd->add_option("--scenario", o.scenario, "The default mission's scenario: a name or a file")
        ->capture_default_str();
    cmd->add_option("--operator-token", o.operator_token,
                    "Operator token, 16-128 of [A-Za-z0-9-._~] (default: "
                    "$SWARMPILOT_OPERATOR_TOKEN, else a new random one)");
    cmd->add_option("--sim-threads", o.sim_threads, "Threads for each mission's simulation step")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    cmd->add_option("--max-missions", o.max_missions, "Missions running at once")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--max-robots", o.max_robots, "Robots in a mission created over the API")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    cmd->add_option("--nats", o.nats_url,
                    "Also publish the missions on this NATS server for edges, e.g. "
                    "nats://127.0.0.1:4222 (credentials: SWARMPILOT_NATS_* variables)");
    cmd->add_option("--node-name", o.cluster_name,
                    "This node's name in the cluster, unique among its nodes")
        ->check(cluster_name_validator())
        ->capture_default_str();
    add_socket_options(cmd, o);
}

void add_edge_command(CLI::App& app, std::function<int()>& run) {
    auto* cmd = app.add_subcommand(
        "edge", "Serve the console and /ws for the missions of a cluster's nodes, over NATS");
    ServerOptions& o = *serving_options(cmd, run, serve_edge);
    o.edge = true;
    cmd->add_option("--nats", o.nats_url,
                    "The cluster's NATS server, e.g. nats://127.0.0.1:4222 (credentials: "
                    "SWARMPILOT_NATS_* variables)")
        ->required();
    cmd->add_option("--edge-name", o.cluster_name,
                    "This edge's name in the nodes' view (a random suffix is added)")
        ->check(cluster_name_validator())
        ->capture_default_str();
    cmd->add_option("--advertise", o.advertise_url,
                    "The URL browsers reach this edge at, e.g. https://edge1.example.org:8443/, "
                    "told to the other edges so that a console whose edge goes away moves to "
                    "another (default: the console URL, none with --host 0.0.0.0 or ::)")
        ->transform(advertised_url_validator());
    add_socket_options(cmd, o);
}

}  // namespace server
