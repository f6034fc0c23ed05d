# The server's three jobs, one target each (ARCHITECTURE.md section 1):
#   live/    swarm_live:   the real-time server (HTTP, WebSocket, missions); the only one with Beast
#   review/  swarm_review: what a recorded session becomes besides a replay (verify, series, CSV)
#   study/   swarm_study:  operator studies (orders, groups, records, exports); no Boost, no socket
#   cli/     swarm_cli:    the `swarmpilot` command line; the only one with CLI11
# Headers are included by folder ("live/mission.hpp"), so every include says which job it uses.
add_subdirectory(review)
add_subdirectory(study)
add_subdirectory(live)
add_subdirectory(cli)
