#pragma once
// An HTTP API request and its reply, free of any transport: http_connection.cpp turns a request
// into an ApiRequest, http_responses.cpp an ApiReply into a response, and a server's role
// (server_role.hpp) answers in between.
#include <filesystem>
#include <functional>
#include <string>

namespace server {

struct ApiRequest {
    std::string method;  // "GET", "POST", ...
    std::string target;  // path and query, as sent
    std::string body;
    std::string authorization;  // the Authorization header, "" when absent
    std::string origin;         // the Origin header, "" when absent
    std::string address;        // the client's IP as the server saw it

    // GET or HEAD: a question that changes nothing.
    bool is_read() const { return method == "GET" || method == "HEAD"; }
};

struct ApiReply {
    int status = 200;
    std::string content_type = "application/json";
    std::string body;
    std::string allow;           // the Allow header of a 405
    std::filesystem::path file;  // when set, the body is this file's contents (deleted once open)
    std::string download_name;   // Content-Disposition: attachment; filename=...
};

// An answer that may take long (reads the store, re-simulates, asks a node): run on the work pool.
using ApiJob = std::function<ApiReply()>;

}  // namespace server
