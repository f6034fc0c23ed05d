# Fails when a module includes what ARCHITECTURE.md section 1 forbids it:
#   sim:           Boost, SQLite, sockets, NATS, CLI11, proto/db/server headers
#   proto:         Boost, SQLite, sockets, NATS, CLI11, db/server headers
#   db:            Boost, sockets, NATS, CLI11, server headers
#   server/review: Boost, sockets, NATS, CLI11, the live server's and the command line's headers
#   server/live:   CLI11, the command line's headers
#   server/cli:    Beast, Asio and the NATS client (it starts the live server through
#                  live/http_server.hpp only)
# and, inside server/live, two jobs by their files (ARCHITECTURE.md section 1):
#   the transport (HTTP, TLS, listener, limits, origin, request target, static files, the WebSocket
#                  session and its queue): no mission, protocol adapter, API or cluster header;
#   the missions (mission, its rules, registry, pilot seat, replay viewer, live frames, schedule):
#                  no protocol adapter, transport, API, role or cluster header.
# Run as: cmake -DSOURCE_DIR=<repo> -P check_includes.cmake
set(rules
  "sim|boost/|sqlite3|sys/socket|nats/|proto/|db/|CLI/|live/|review/|cli/"
  "proto|boost/|sqlite3|sys/socket|nats/|db/|CLI/|live/|review/|cli/"
  "db|boost/|sys/socket|nats/|CLI/|live/|review/|cli/"
  "server/review|boost/|sys/socket|nats/|CLI/|live/|cli/"
  "server/live|CLI/|cli/"
  "server/cli|boost/beast|boost/asio|nats/")
set(violations "")
# Appends to `violations` every include of `files` that contains one of `forbidden` (a list),
# naming `who` as the one the rule binds.
function(check_files files who forbidden)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS includes)
      foreach(prefix IN LISTS forbidden)
        string(FIND "${line}" "${prefix}" at)
        if(NOT at EQUAL -1)
          string(APPEND violations "\n  ${file}: ${line} (${who} must not use ${prefix})")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" parts "${rule}")
  list(POP_FRONT parts module)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${module}/*.hpp ${SOURCE_DIR}/${module}/*.cpp)
  check_files("${files}" ${module} "${parts}")
endforeach()
# "job|the files' names without extension|forbidden includes", for server/live (a quote before
# each, so that "live/mission" does not also match "cli/live/mission").
set(live_jobs
  "the transport|listener tls_context connection_limits connection_set origin_policy request_target static_files http_responses http_connection websocket_session outbound_queue rate_limiter transport|live/mission live/pilot_seat live/replay_ live/cluster_ live/nats_ live/relayed_ live/foxglove_ live/native_ live/node_ live/edge_ live/api_routes"
  "the missions|mission mission_rules mission_impl mission_registry pilot_seat replay_viewer live_frame drift_free_schedule|live/cluster_ live/nats_ live/relayed_ live/foxglove_ live/native_ live/node_ live/edge_ live/api_routes live/server_role live/websocket_ live/http_")
foreach(job IN LISTS live_jobs)
  string(REPLACE "|" ";" parts "${job}")
  list(GET parts 0 name)
  list(GET parts 1 stems)
  list(GET parts 2 forbidden)
  string(REPLACE " " ";" stems "${stems}")
  string(REPLACE " " ";\"" forbidden "\"${forbidden}")
  set(files "")
  foreach(stem IN LISTS stems)
    file(GLOB found ${SOURCE_DIR}/server/live/${stem}.hpp ${SOURCE_DIR}/server/live/${stem}.cpp)
    list(APPEND files ${found})
  endforeach()
  check_files("${files}" "${name}" "${forbidden}")
endforeach()
if(violations)
  message(FATAL_ERROR "module boundary violations:${violations}")
endif()
message(STATUS "module boundaries hold")
