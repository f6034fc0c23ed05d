#pragma once
// The NATS subjects of the cluster (PROTOCOL.md "Cluster"), made and read in one place. Names of
// nodes and edges are single subject tokens (cluster_name_problem in nats_link.hpp).
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <string_view>

namespace server::subjects {

inline std::string node(std::string_view node) {
    return "swarmpilot.node." + std::string(node);
}
// swarmpilot.node.NODE.m.ID.WHAT: a mission's frames ("frame") and broadcasts ("ctl").
inline std::string mission(std::string_view node_name, std::int64_t id, std::string_view what) {
    return node(node_name) + ".m." + std::to_string(id) + "." + std::string(what);
}
inline std::string edge(std::string_view edge) {
    return "swarmpilot.edge." + std::string(edge);
}
// swarmpilot.edge.EDGE.CLIENT: the prefix of what is one edge client's alone.
inline std::string edge_client(std::string_view edge_name, std::int64_t client) {
    return edge(edge_name) + "." + std::to_string(client);
}

// The subject's token `index` (0-based), "" when it has fewer.
inline std::string_view token(std::string_view subject, int index) {
    for (int i = 0; i < index; ++i) {
        const auto dot = subject.find('.');
        if (dot == std::string_view::npos)
            return {};
        subject.remove_prefix(dot + 1);
    }
    return subject.substr(0, subject.find('.'));
}

// The subject's token `index` as an id, nullopt when it is not a decimal integer.
inline std::optional<std::int64_t> id_token(std::string_view subject, int index) {
    const std::string_view text = token(subject, index);
    std::int64_t id = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
    if (text.empty() || error != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    return id;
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
