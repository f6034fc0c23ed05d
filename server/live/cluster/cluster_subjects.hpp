#pragma once
// The NATS subjects of the cluster (PROTOCOL.md "Cluster"), made and read here alone: a builder
// for every subject a node or an edge publishes or subscribes to, and a typed reader for every
// subject one receives, which checks the whole shape (prefix, fixed words, token count, ids)
// rather than picking tokens by position. Names of nodes and edges are single subject tokens
// (cluster_name_problem in nats_link.hpp).
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace server::subjects {

// --- builders -------------------------------------------------------------------------------

inline std::string node(std::string_view node) {
    return "swarmpilot.node." + std::string(node);
}
// swarmpilot.node.NODE.announce / .bye: a node's presence, every second, and its leaving.
inline std::string announce(std::string_view node_name) {
    return node(node_name) + ".announce";
}
inline std::string bye(std::string_view node_name) {
    return node(node_name) + ".bye";
}
// swarmpilot.node.NODE.api / .foxglove: requests an edge makes of a node.
inline std::string api(std::string_view node_name) {
    return node(node_name) + ".api";
}
inline std::string foxglove_admission(std::string_view node_name) {
    return node(node_name) + ".foxglove";
}
// swarmpilot.node.NODE.m.ID.WHAT: a mission's frames ("frame"), broadcasts ("ctl") and
// Foxglove figures ("fox").
inline std::string mission(std::string_view node_name, std::int64_t id, std::string_view what) {
    return node(node_name) + ".m." + std::to_string(id) + "." + std::string(what);
}
// swarmpilot.node.NODE.edge.EDGE.VERB: what an edge's clients send a node ("in", "fox",
// "tele", "leave").
inline std::string from_edge(std::string_view node_name, std::string_view edge_name,
                             std::string_view verb) {
    return node(node_name) + ".edge." + std::string(edge_name) + "." + std::string(verb);
}
inline std::string edge(std::string_view edge) {
    return "swarmpilot.edge." + std::string(edge);
}
// swarmpilot.edge.EDGE.alive: an edge's presence, every second.
inline std::string alive(std::string_view edge_name) {
    return edge(edge_name) + ".alive";
}
// swarmpilot.edge.EDGE.CLIENT: the prefix of what is one edge client's alone (".joined",
// ".ctl", ".frame").
inline std::string edge_client(std::string_view edge_name, std::int64_t client) {
    return edge(edge_name) + "." + std::to_string(client);
}

// swarmpilot.edge.EDGE.CLIENT.WHAT: one of them.
inline std::string to_edge_client(std::string_view edge_name, std::int64_t client,
                                  std::string_view what) {
    return edge_client(edge_name, client) + "." + std::string(what);
}

// The subscriptions: every node's announce, bye and missions; every edge's alive; what is for
// one edge; what edges send one node.
inline constexpr std::string_view kEveryAnnounce = "swarmpilot.node.*.announce";
inline constexpr std::string_view kEveryBye = "swarmpilot.node.*.bye";
inline constexpr std::string_view kEveryMission = "swarmpilot.node.*.m.>";
inline constexpr std::string_view kEveryAlive = "swarmpilot.edge.*.alive";
inline std::string for_edge(std::string_view edge_name) {
    return edge(edge_name) + ".>";
}
inline std::string from_edges(std::string_view node_name) {
    return node(node_name) + ".edge.>";
}

// --- readers --------------------------------------------------------------------------------
// What they return views the subject they were given: keep it while the result is used.

// The subject's dot-separated tokens.
inline std::vector<std::string_view> tokens(std::string_view subject) {
    std::vector<std::string_view> parts;
    for (;;) {
        const auto dot = subject.find('.');
        parts.push_back(subject.substr(0, dot));
        if (dot == std::string_view::npos)
            return parts;
        subject.remove_prefix(dot + 1);
    }
}

// A decimal id >= 1, nullopt for anything else.
inline std::optional<std::int64_t> id_of(std::string_view text) {
    std::int64_t id = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || id < 1)
        return std::nullopt;
    return id;
}

// `parts` is swarmpilot.KIND.NAME... with `count` tokens and a non-empty name.
inline bool shaped(const std::vector<std::string_view>& parts, std::string_view kind,
                   std::size_t count) {
    return parts.size() == count && parts[0] == "swarmpilot" && parts[1] == kind &&
           !parts[2].empty();
}

// swarmpilot.node.NODE.WORD (announce, bye): the node.
inline std::optional<std::string_view> node_saying(std::string_view subject,
                                                   std::string_view word) {
    const auto parts = tokens(subject);
    if (!shaped(parts, "node", 4) || parts[3] != word)
        return std::nullopt;
    return parts[2];
}

// swarmpilot.edge.EDGE.alive: the edge.
inline std::optional<std::string_view> alive_edge(std::string_view subject) {
    const auto parts = tokens(subject);
    if (!shaped(parts, "edge", 4) || parts[3] != "alive")
        return std::nullopt;
    return parts[2];
}

struct MissionSubject {
    std::string_view node;
    std::int64_t mission = 0;
    std::string_view what;  // frame, ctl, fox
};
inline std::optional<MissionSubject> mission_subject(std::string_view subject) {
    const auto parts = tokens(subject);
    if (!shaped(parts, "node", 6) || parts[3] != "m" || parts[5].empty())
        return std::nullopt;
    const auto id = id_of(parts[4]);
    if (!id)
        return std::nullopt;
    return MissionSubject{parts[2], *id, parts[5]};
}

struct EdgeClientSubject {
    std::string_view edge;
    std::int64_t client = 0;
    std::string_view what;  // joined, ctl, frame
};
inline std::optional<EdgeClientSubject> edge_client_subject(std::string_view subject) {
    const auto parts = tokens(subject);
    if (!shaped(parts, "edge", 5) || parts[4].empty())
        return std::nullopt;
    const auto client = id_of(parts[3]);
    if (!client)
        return std::nullopt;
    return EdgeClientSubject{parts[2], *client, parts[4]};
}

struct FromEdgeSubject {
    std::string_view node;
    std::string_view edge;
    std::string_view verb;  // in, fox, tele, leave
};
inline std::optional<FromEdgeSubject> from_edge_subject(std::string_view subject) {
    const auto parts = tokens(subject);
    if (!shaped(parts, "node", 6) || parts[3] != "edge" || parts[4].empty() || parts[5].empty())
        return std::nullopt;
    return FromEdgeSubject{parts[2], parts[4], parts[5]};
}

// A random hex string of 16 digits: an instance of a node, the suffix of an edge's id.
inline std::string random_hex() {
    std::random_device device;
    const std::uint64_t value = (std::uint64_t{device()} << 32) | device();
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

}  // namespace server::subjects
