#include "live_server.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "scratch.hpp"
#include "server_process.hpp"

namespace testing_support {

using nlohmann::json;
using namespace std::chrono_literals;

const std::string kTestToken = "test-operator-token-0123456789";

std::vector<std::string> server_args(std::vector<std::string> extra) {
    const auto db = testing_support::scratch_path("ws", ".db");
    std::vector<std::string> args = {"--db", db.string(), "--operator-token", kTestToken};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

proto::StateFrame decode(const std::string& bytes) {
    auto result = proto::decode_frame(bytes);
    if (auto* error = std::get_if<proto::FrameError>(&result))
        throw std::runtime_error(error->message);
    return std::get<proto::StateFrame>(result);
}

json hello_observer(WsClient& c, const std::string& name) {
    c.send_text(R"({"type":"hello","role":"observer","name":")" + name + R"("})");
    return c.read_type("welcome");
}

json hello_operator(WsClient& c, const std::string& name) {
    c.send_text(R"({"type":"hello","role":"operator","name":")" + name + R"(","token":")" +
                kTestToken + R"("})");
    return c.read_type("welcome");
}

// Reads until a presence message whose pilot is `pilot` (null when nullopt).
json await_presence(WsClient& c, std::optional<std::int64_t> pilot) {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
        json p = c.read_type("presence");
        if (pilot ? p["pilot"] == *pilot : p["pilot"].is_null())
            return p;
    }
    throw std::runtime_error("no presence with the expected pilot");
}

std::int64_t become_pilot(WsClient& c, const std::string& name) {
    const auto id = hello_operator(c, name)["client_id"].get<std::int64_t>();
    c.send_text(R"({"type":"take_control"})");
    await_presence(c, id);
    return id;
}

// The value of one sample line of /metrics ("name{labels} value"), NaN when absent.
double metric(std::uint16_t port, const std::string& sample) {
    const std::string text = http_get(port, "/metrics").body;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        if (line.rfind(sample + " ", 0) == 0)
            return std::stod(line.substr(sample.size() + 1));
    }
    return std::nan("");
}

std::string temp_scenario(const std::string& tag, int robots) {
    std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/sim/scenarios/open_field.json");
    json scenario = json::parse(in);
    scenario["name"] = tag;
    scenario["swarm"]["count"] = robots;
    scenario["swarm"]["spawn"]["box"] = {2, 2, 58, 58};
    const auto path = testing_support::scratch_dir() / (tag + ".json");
    std::ofstream(path) << scenario.dump();
    return path.string();
}

std::uint64_t resident_kib(pid_t pid) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string key;
    while (status >> key) {
        if (key == "VmRSS:") {
            std::uint64_t kib = 0;
            status >> kib;
            return kib;
        }
    }
    return 0;
}

std::size_t open_files(pid_t pid) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry :
         std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd"))
        ++n;
    return n;
}

}  // namespace testing_support
