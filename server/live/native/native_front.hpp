#pragma once
// What every endpoint of the native protocol does alike before a message means anything to it:
// a node's own socket (NativeSession) and an edge's (edge_socket.cpp, which forwards the rest to
// the node). A message that does not parse is refused with its code and `ref_seq`; a hello goes
// to the endpoint's own handling; anything else before an accepted hello is refused; a ping is
// answered here. What is left is the endpoint's.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "live/shared_bytes.hpp"
#include "proto/error.hpp"
#include "proto/messages.hpp"

namespace server {

struct NativeFront {
    std::function<void(proto::ErrorCode, const std::string&, std::optional<std::int64_t>)> refuse;
    std::function<void(SharedBytes)> reply;
    std::function<void(const proto::Hello&, std::string_view text)> hello;  // and its text
};

// The message for the endpoint, or nullopt when `front` has dealt with it already. `greeted`:
// the endpoint has accepted a hello.
std::optional<proto::ClientMessage> pre_dispatch(std::string_view text, bool greeted,
                                                 const NativeFront& front);

}  // namespace server
