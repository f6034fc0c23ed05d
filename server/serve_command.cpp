#include "serve_command.hpp"

#include <iostream>
#include <memory>

#include "db/database.hpp"
#include "db/schema.hpp"
#include "http_server.hpp"

namespace server {
namespace {

struct ServeArgs {
    ServerOptions options;
    std::string db_path = "swarmpilot.db";
};

std::filesystem::path default_web_dir() {
    if (const char* env = std::getenv("SWARMPILOT_WEB"))
        return env;
    return SWARM_DEFAULT_WEB_DIR;
}

int serve(const ServeArgs& args) {
    if (!std::filesystem::is_regular_file(args.options.web_dir / "index.html")) {
        std::cerr << "swarmpilot serve: no index.html in --web " << args.options.web_dir << "\n";
        return 2;
    }
    try {
        db::Database store(args.db_path);
        db::migrate(store);
        HttpServer http(args.options);
        const std::string url =
            "http://" + args.options.host + ":" + std::to_string(http.port()) + "/";
        std::cout << "swarmpilot serving " << args.options.web_dir.string() << ", sessions in "
                  << args.db_path << "\n"
                  << "console: " << url << "\n"
                  << std::flush;
        http.run();
        std::cout << "swarmpilot: stopped\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot serve: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace

void add_serve_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ServeArgs>();
    args->options.web_dir = default_web_dir();
    auto* cmd = app.add_subcommand("serve", "Run the real-time server and the browser console");
    cmd->add_option("--host", args->options.host, "Address to bind (loopback by default)")
        ->capture_default_str();
    cmd->add_option("--port", args->options.port, "TCP port; 0 picks a free one")
        ->capture_default_str();
    cmd->add_option("--db", args->db_path, "SQLite session store")->capture_default_str();
    cmd->add_option("--web", args->options.web_dir, "Folder with the console's files")
        ->capture_default_str();
    cmd->callback([&run, args] { run = [args] { return serve(*args); }; });
}

}  // namespace server
