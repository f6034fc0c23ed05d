#!/usr/bin/env bash
# The cluster benchmark: Debian's nats-server, a release node simulating an open field of ROBOTS
# robots, EDGES edges (0: none, the observers connect to the node itself) and OBSERVERS load
# clients split evenly across the edges, all counting for SECONDS at once. Prints, per server the
# clients used, swarm_load's JSON report (frames kept, latency from the frame's sent_at to its
# arrival, p50/p99) and, per edge, what it took from NATS a second and the CPU time it spent
# (user + system) a second of the window.
# Usage: tests/load/run_cluster_load.sh ROBOTS OBSERVERS SECONDS EDGES
set -euo pipefail
robots=${1:?robots}; observers=${2:?observers}; seconds=${3:?seconds}; edges=${4:?edges}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${SWARMPILOT_BUILD:-$root/build/bench}
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# Waits for "console: http://127.0.0.1:PORT/" in file $1 and prints PORT.
port_of() {
  for _ in $(seq 200); do
    local port
    port=$(grep -o 'console: http://127.0.0.1:[0-9]*' "$1" | grep -o '[0-9]*$' || true)
    [ -n "$port" ] && { echo "$port"; return; }
    sleep 0.1
  done
  cat "$1" >&2
  exit 1
}

node "$root/tests/load/make_field.mjs" "$robots" "$work/scenario.json"
/usr/sbin/nats-server -a 127.0.0.1 -p -1 -l "$work/nats.log" &
pids+=($!)
for _ in $(seq 100); do grep -q 'Server is ready' "$work/nats.log" 2>/dev/null && break; sleep 0.1; done
nats=nats://$(grep -o 'client connections on [0-9.:]*' "$work/nats.log" | awk '{print $4}')

"$bin/server/swarmpilot" serve --port 0 --db "$work/load.db" --scenario "$work/scenario.json" \
  --max-clients $((observers + 16)) --max-http-connections $((observers + 16)) \
  --nats "$nats" --node-name bench > "$work/node.out" 2>&1 &
pids+=($!)
ports=(); served=()  # the servers the clients use, in the order of ports
node_port=$(port_of "$work/node.out")
if [ "$edges" -eq 0 ]; then
  ports=("$node_port")
  served=("${pids[-1]}")
else
  for e in $(seq "$edges"); do
    "$bin/server/swarmpilot" edge --port 0 --nats "$nats" --edge-name "edge$e" \
      --max-clients $((observers + 16)) --max-http-connections $((observers + 16)) \
      > "$work/edge$e.out" 2>&1 &
    pids+=($!)
    served+=($!)
    ports+=("$(port_of "$work/edge$e.out")")
  done
  # Discovery: each edge hears the node's announcement within a second.
  for port in "${ports[@]}"; do
    for _ in $(seq 50); do
      curl -sf "http://127.0.0.1:$port/api/missions" | grep -q '"id"' && break
      sleep 0.1
    done
  done
fi

# The CPU time process $1 has used, in clock ticks (user + system, /proc/PID/stat fields 14-15).
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
nats_bytes() { curl -sf "http://127.0.0.1:$1/metrics" | awk '/^swarmpilot_nats_bytes_in_total/ {print $2}'; }
share=$(( (observers + ${#ports[@]} - 1) / ${#ports[@]} ))
clients=()
for i in "${!ports[@]}"; do
  "$bin/tests/load/swarm_load" --port "${ports[$i]}" --observers "$share" --seconds "$seconds" \
    > "$work/load$i.json" 2> "$work/load$i.err" &
  clients+=($!)
done
# The NATS bytes are counted from the moment every client counts: joining (a presence message a
# tick, naming everyone) is not the steady state.
for i in "${!ports[@]}"; do
  until grep -q 'counting for' "$work/load$i.err" 2>/dev/null; do
    kill -0 "${clients[$i]}" 2>/dev/null || break
    sleep 0.1
  done
done
before=(); for port in "${ports[@]}"; do before+=("$(nats_bytes "$port" || echo 0)"); done
cpu_before=(); for pid in "${served[@]}"; do cpu_before+=("$(cpu_ticks "$pid")"); done
started=$(date +%s.%N)
status=0
sleep "$(awk -v t="$seconds" 'BEGIN {print t * 0.9}')"  # within the clients' counting window
after=(); for port in "${ports[@]}"; do after+=("$(nats_bytes "$port" || echo 0)"); done
cpu_after=(); for pid in "${served[@]}"; do cpu_after+=("$(cpu_ticks "$pid")"); done
elapsed=$(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
for pid in "${clients[@]}"; do wait "$pid" || status=1; done
for i in "${!ports[@]}"; do
  if [ "$edges" -eq 0 ]; then echo "== the node itself (port ${ports[$i]})"; else echo "== edge $((i + 1)) (port ${ports[$i]})"; fi
  cat "$work/load$i.json"
  [ "$status" -eq 0 ] || cat "$work/load$i.err"
  if [ "$edges" -ne 0 ]; then
    awk -v a="${before[$i]}" -v b="${after[$i]:-0}" -v t="$elapsed" \
      'BEGIN {printf "NATS bytes in per second: %.0f\n", (b - a) / t}'
  fi
  awk -v a="${cpu_before[$i]}" -v b="${cpu_after[$i]}" -v t="$elapsed" -v hz="$(getconf CLK_TCK)" \
    'BEGIN {printf "CPU ms per second: %.0f\n", 1000 * (b - a) / hz / t}'
done
exit $status
