#pragma once
// Little-endian numbers in byte buffers: the byte order of every binary format swarmpilot writes
// (the state frame on the wire, the keyframes in the session store), whatever the host's order.
#include <algorithm>
#include <bit>
#include <cstring>
#include <type_traits>

namespace proto {

// Writes `value` (an arithmetic type) into the sizeof(T) bytes at `at`.
template <class T>
void store_le(char* at, T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::memcpy(at, &value, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        std::reverse(at, at + sizeof(T));
}

// Reads the sizeof(T) bytes at `at`; the caller has checked that they are there.
template <class T>
T load_le(const char* at) {
    static_assert(std::is_arithmetic_v<T>);
    char bytes[sizeof(T)];
    std::memcpy(bytes, at, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

}  // namespace proto
