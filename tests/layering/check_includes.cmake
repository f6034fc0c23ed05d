# Fails when a module includes what ARCHITECTURE.md section 1 forbids it:
#   sim:           Boost, SQLite, sockets, NATS, CLI11, proto/db/server headers
#   proto:         Boost, SQLite, sockets, NATS, CLI11, db/server headers
#   db:            Boost, sockets, NATS, CLI11, server headers
#   server/review: Boost, sockets, NATS, CLI11, the live server's and the command line's headers
#   server/live:   CLI11, the command line's headers
#   server/cli:    Beast, Asio and the NATS client (it starts the live server through
#                  live/http_server.hpp only)
# Run as: cmake -DSOURCE_DIR=<repo> -P check_includes.cmake
set(rules
  "sim|boost/|sqlite3|sys/socket|nats/|proto/|db/|CLI/|live/|review/|cli/"
  "proto|boost/|sqlite3|sys/socket|nats/|db/|CLI/|live/|review/|cli/"
  "db|boost/|sys/socket|nats/|CLI/|live/|review/|cli/"
  "server/review|boost/|sys/socket|nats/|CLI/|live/|cli/"
  "server/live|CLI/|cli/"
  "server/cli|boost/beast|boost/asio|nats/")
set(violations "")
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" parts "${rule}")
  list(POP_FRONT parts module)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${module}/*.hpp ${SOURCE_DIR}/${module}/*.cpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS includes)
      foreach(forbidden IN LISTS parts)
        string(FIND "${line}" "${forbidden}" at)
        if(NOT at EQUAL -1)
          string(APPEND violations "\n  ${file}: ${line} (${module} must not use ${forbidden})")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "module boundary violations:${violations}")
endif()
message(STATUS "module boundaries hold")
