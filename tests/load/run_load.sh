#!/usr/bin/env bash
# The load benchmark of issue 7: a release server with an open field of ROBOTS robots (spawned at
# the benchmark density, 0.3 robots/m^2), OBSERVERS load clients for SECONDS, the JSON report on
# stdout. Usage: tests/load/run_load.sh ROBOTS OBSERVERS SECONDS [serve options...]
# The observers connect at once; those the server refuses retry as it tells them (503 Retry-After,
# close 1013), so a burst beyond --max-http-connections (256) joins with the default options.
# SWARM_LOAD_ARGS adds options of swarm_load, e.g. SWARM_LOAD_ARGS="--view 280 280 310 300".
set -euo pipefail
robots=${1:?robots}; observers=${2:?observers}; seconds=${3:?seconds}; shift 3
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${SWARMPILOT_BUILD:-$root/build/bench}
work=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$work"' EXIT

node "$root/tests/load/make_field.mjs" "$robots" "$work/scenario.json"

# The default options hold 2,048 WebSockets; more observers than that get the room they need.
room=()
[ "$observers" -gt 2032 ] && room=(--max-clients $((observers + 16)))
"$bin/server/swarmpilot" serve --port 0 --db "$work/load.db" --scenario "$work/scenario.json" \
  "${room[@]}" "$@" > "$work/serve.out" 2>&1 &
server=$!
for _ in $(seq 100); do
  port=$(grep -o 'console: http://127.0.0.1:[0-9]*' "$work/serve.out" | grep -o '[0-9]*$' || true)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { cat "$work/serve.out" >&2; exit 1; }
# shellcheck disable=SC2086 # SWARM_LOAD_ARGS is a list of words
"$bin/tests/load/swarm_load" --port "$port" --observers "$observers" --seconds "$seconds" \
  ${SWARM_LOAD_ARGS:-}
