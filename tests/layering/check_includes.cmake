# Fails when a module includes what ARCHITECTURE.md section 1 forbids it:
#   sim:           Boost, SQLite, sockets, NATS, CLI11, proto/db/server headers
#   proto:         Boost, SQLite, sockets, NATS, CLI11, db/server headers
#   db:            Boost, sockets, NATS, CLI11, server headers
#   server/review: Boost, sockets, NATS, CLI11, the live server's and the command line's headers
#   server/study:  Boost, sockets, NATS, SQLite, CLI11, the live server's and the command line's
#                  headers (its records go through db/, its measures through review/)
#   server/live:   CLI11, the command line's headers
#   server/cli:    Beast, Asio, the NATS client and the live server's parts: it reaches the
#                  server through the composition root (http_server, server_options,
#                  option_checks, build_id) alone
# and server/live by job, one folder each (ARCHITECTURE.md section 1); its root holds the
# composition root, the shared context and the roles, and may use every folder:
#   transport/ (HTTP, TLS, listener, limits, origin, static files, the WebSocket session and its
#              queue): no mission, protocol, API or cluster header;
#   missions/  (missions, their rules, registry, pilot seat, replay viewer, live frames): no
#              transport, protocol, cluster or API route header (the metrics they count are theirs);
#   native/, foxglove/ (each protocol adapting a session to the mission interface): not the
#              other protocol, not the cluster;
#   api/       (the HTTP API and the metrics): no protocol, no cluster;
#   cluster/   (NATS, subjects, node, edge and its parts): not the composition root.
# Run as: cmake -DSOURCE_DIR=<repo> -P check_includes.cmake
set(rules
  "sim|boost/|sqlite3|sys/socket|nats/|proto/|db/|CLI/|live/|review/|cli/"
  "proto|boost/|sqlite3|sys/socket|nats/|db/|CLI/|live/|review/|cli/"
  "db|boost/|sys/socket|nats/|CLI/|live/|review/|cli/"
  "server/review|boost/|sys/socket|nats/|CLI/|live/|cli/"
  "server/study|boost/|sys/socket|nats/|sqlite3|CLI/|live/|cli/"
  "server/live|CLI/|cli/"
  "server/cli|boost/beast|boost/asio|nats/|live/transport/|live/missions/|live/native/|live/foxglove/|live/api/|live/cluster/|live/hub|live/operator_|live/node_role|live/edge_role|live/server_role"
  "server/live/transport|live/missions/|live/native/|live/foxglove/|live/api/|live/cluster/"
  "server/live/missions|live/transport/|live/native/|live/foxglove/|live/cluster/|live/api/api_routes"
  "server/live/native|live/foxglove/|live/cluster/"
  "server/live/foxglove|live/native/|live/cluster/"
  "server/live/api|live/native/|live/foxglove/|live/cluster/"
  "server/live/cluster|live/http_server")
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
if(violations)
  message(FATAL_ERROR "module boundary violations:${violations}")
endif()
message(STATUS "module boundaries hold")
