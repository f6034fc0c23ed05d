#!/usr/bin/env bash
# A burst of observers, through the load script as the README shows it: 1,000 observers opening
# their WebSockets at once on a server with the default options all join and receive frames; and
# on a server with room for only 8 HTTP connections at once, 200 observers are refused in part
# (503 with Retry-After), retry as told and all join. Fails with the load report when not.
# Usage: tests/load/check_burst.sh  (SWARMPILOT_BUILD: the build folder, as for run_load.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

# $1: the report; $2: the observers; $3: "retried" when some must have been refused and retried.
check() {
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
report, observers, retried = json.loads(sys.argv[1]), int(sys.argv[2]), sys.argv[3] == "retried"
problems = []
if report["observers"] != observers:
    problems.append(f"{report['observers']} observers instead of {observers}")
if report["clients_failed"] or report["clients_without_frames"]:
    problems.append(f"{report['clients_failed']} failed, {report['clients_without_frames']} "
                    f"without a frame: {report['first_error']}")
if retried and report["retries_as_told"] == 0:
    problems.append("no observer was refused and retried: the limit did not bite")
print(f"{observers} observers: {report['clients_failed']} failed, "
      f"{report['retries_as_told']} retries as told, frames/s per client "
      f"{report['frames_per_second']['min']:.1f}..{report['frames_per_second']['max']:.1f}")
if problems:
    print(json.dumps(report, indent=2))
    sys.exit("burst: " + "; ".join(problems))
PY
}

report=$("$here/run_load.sh" 20 1000 3) || { echo "$report"; exit 1; }
check "$report" 1000 any
report=$("$here/run_load.sh" 20 200 2 --max-http-connections 8) || { echo "$report"; exit 1; }
check "$report" 200 retried
