#pragma once
// Helpers for tests against a running `swarmpilot serve`: its arguments, joining, reading
// /metrics and the process's memory.
#include <sys/types.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "proto/frame.hpp"
#include "ws_client.hpp"

namespace testing_support {

// The operator token every test server gets.
extern const std::string kTestToken;

// `serve` arguments with a fresh database, the test token and `extra`.
std::vector<std::string> server_args(std::vector<std::string> extra = {});

// Decodes a state frame; throws std::runtime_error with the decoder's message.
proto::StateFrame decode(const std::string& bytes);

// hello as an observer / as an operator with the test token; returns the welcome.
nlohmann::json hello_observer(WsClient& client, const std::string& name = "watcher");
nlohmann::json hello_operator(WsClient& client, const std::string& name);

// hello as an operator, then take_control; returns the client id once presence names it pilot.
std::int64_t become_pilot(WsClient& client, const std::string& name);

// Reads until a presence whose pilot is `pilot` (null when nullopt); throws after 5 s.
nlohmann::json await_presence(WsClient& client, std::optional<std::int64_t> pilot);

// The value of one sample of /metrics ("name{labels}"), NaN when absent.
double metric(std::uint16_t port, const std::string& sample);

// A copy of open_field with `robots` robots spawned over the whole field, written to a
// temporary file; returns its path.
std::string temp_scenario(const std::string& tag, int robots);

// VmRSS of a process in KiB, 0 when unknown.
std::uint64_t resident_kib(pid_t pid);

// The file descriptors a process has open (sockets included).
std::size_t open_files(pid_t pid);

}  // namespace testing_support
