#!/usr/bin/python3
"""Soak run: a release `swarmpilot serve` for a long while under a changing crowd.

ROBOTS robots in an open field (the load benchmark's density, 0.3 robots/m^2); OBSERVERS
observers that each watch for 10-60 s, leave and come back; one pilot steering at 10 commands a
second, with a mission reset every --reset-every seconds. Every --sample-every seconds the
server's resident memory, open descriptors, queued bytes (/metrics) and the database's size on
disk are sampled. Writes soak.csv and soak.svg (one panel per figure) to --out and prints a
summary; exits 1 if the server died or stopped serving frames.

Usage: tests/load/soak.py [--minutes 60] [--robots 1000] [--observers 50] [--out DIR]
Needs a release build (build/bench, or SWARMPILOT_BIN) and Debian's python3-websockets.
"""
import argparse
import asyncio
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time
import urllib.request

import websockets

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOKEN = "soak-operator-token-0123456789"


def scenario_file(folder, robots):
    with open(os.path.join(ROOT, "sim/scenarios/open_field.json")) as f:
        s = json.load(f)
    side = math.sqrt(robots / 0.3) + 2
    s["name"] = f"soak_{robots}"
    s["world"]["bounds"] = [0, 0, side, side]
    s["swarm"]["count"] = robots
    s["swarm"]["spawn"]["box"] = [1, 1, side - 1, side - 1]
    s.pop("route", None)
    s.pop("goal", None)
    path = os.path.join(folder, "scenario.json")
    with open(path, "w") as f:
        json.dump(s, f)
    return path


def metric(port, name):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=10) as reply:
        for line in reply.read().decode().splitlines():
            if line.startswith(name + " "):
                return float(line.split()[1])
    return float("nan")


def sample(pid, port, db):
    with open(f"/proc/{pid}/status") as f:
        rss_kib = int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))
    fds = len(os.listdir(f"/proc/{pid}/fd"))
    db_bytes = sum(os.path.getsize(db + s) for s in ("", "-wal") if os.path.exists(db + s))
    return {"rss_mib": rss_kib / 1024, "open_files": fds,
            "queued_bytes": metric(port, "swarmpilot_outbound_queued_bytes"),
            "db_mib": db_bytes / 2**20}


class Tally:
    def __init__(self):
        self.frames = 0
        self.joins = 0
        self.commands = 0
        self.resets = 0


async def observer(port, tally, stop):
    url = f"ws://127.0.0.1:{port}/ws"
    while not stop.is_set():
        try:
            async with websockets.connect(url, max_size=2**24) as ws:
                await ws.send(json.dumps({"type": "hello", "role": "observer", "name": "soak"}))
                tally.joins += 1
                leave_at = time.monotonic() + random.uniform(10, 60)
                while time.monotonic() < leave_at and not stop.is_set():
                    if isinstance(await asyncio.wait_for(ws.recv(), 10), bytes):
                        tally.frames += 1
        except (OSError, asyncio.TimeoutError, websockets.WebSocketException):
            await asyncio.sleep(1)
        await asyncio.sleep(random.uniform(0.5, 5))


async def pilot(port, tally, stop, reset_every):
    async with websockets.connect(f"ws://127.0.0.1:{port}/ws", max_size=2**24) as ws:
        await ws.send(json.dumps({"type": "hello", "role": "operator", "name": "soak pilot",
                                  "token": TOKEN}))
        await ws.send(json.dumps({"type": "take_control"}))
        reader = asyncio.create_task(drain(ws))
        seq, next_reset = 0, time.monotonic() + reset_every
        while not stop.is_set():
            seq += 1
            await ws.send(json.dumps({"type": "command", "seq": seq,
                                      "d_angle_deg": 3 * math.sin(seq / 50),
                                      "d_speed": 0.01 * math.sin(seq / 300)}))
            tally.commands += 1
            if time.monotonic() >= next_reset:
                await ws.send(json.dumps({"type": "mission", "action": "reset"}))
                tally.resets += 1
                next_reset += reset_every
            await asyncio.sleep(0.1)
        reader.cancel()


async def drain(ws):
    async for _ in ws:
        pass


def write_svg(path, rows, keys):
    width, panel, pad = 720, 150, 40
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" '
           f'height="{len(keys) * panel + pad}" font-family="sans-serif" font-size="12">']
    t_max = max(r["minute"] for r in rows) or 1
    for k, key in enumerate(keys):
        top = pad / 2 + k * panel
        values = [r[key] for r in rows]
        lo, hi = min(values), max(values)
        hi = hi if hi > lo else lo + 1
        points = " ".join(
            f"{60 + (width - 80) * r['minute'] / t_max:.1f},"
            f"{top + panel - 30 - (panel - 50) * (r[key] - lo) / (hi - lo):.1f}" for r in rows)
        out.append(f'<text x="60" y="{top + 10}">{key} ({lo:.1f} to {hi:.1f})</text>')
        out.append(f'<line x1="60" y1="{top + panel - 30}" x2="{width - 20}" '
                   f'y2="{top + panel - 30}" stroke="#999"/>')
        out.append(f'<polyline fill="none" stroke="#1f77b4" stroke-width="1.5" points="{points}"/>')
    out.append(f'<text x="60" y="{len(keys) * panel + pad / 2}">minutes (0 to {t_max:.0f})</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out))


async def soak(args, port, pid, db):
    tally, stop = Tally(), asyncio.Event()
    tasks = [asyncio.create_task(observer(port, tally, stop)) for _ in range(args.observers)]
    tasks.append(asyncio.create_task(pilot(port, tally, stop, args.reset_every)))
    rows, start = [], time.monotonic()
    frames_before = 0
    while True:
        row = {"minute": (time.monotonic() - start) / 60, **sample(pid, port, db),
               "frames_per_s": (tally.frames - frames_before) / max(args.sample_every, 1)}
        frames_before = tally.frames
        rows.append(row)
        print(f"soak: {row['minute']:5.1f} min  rss {row['rss_mib']:7.1f} MiB  "
              f"fds {row['open_files']:4d}  queued {row['queued_bytes']:9.0f} B  "
              f"db {row['db_mib']:7.1f} MiB  frames/s {row['frames_per_s']:6.0f}", flush=True)
        if row["minute"] >= args.minutes:
            break
        await asyncio.sleep(args.sample_every)
    stop.set()
    await asyncio.gather(*tasks, return_exceptions=True)
    return rows, tally


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--minutes", type=float, default=60)
    p.add_argument("--robots", type=int, default=1000)
    p.add_argument("--observers", type=int, default=50)
    p.add_argument("--reset-every", type=float, default=300, help="seconds between resets")
    p.add_argument("--sample-every", type=float, default=60, help="seconds between samples")
    p.add_argument("--out", default="soak-report")
    args = p.parse_args()
    binary = os.environ.get("SWARMPILOT_BIN", os.path.join(ROOT, "build/bench/server/swarmpilot"))
    if not os.access(binary, os.X_OK):
        sys.exit(f"soak: no server at {binary} (build the bench preset or set SWARMPILOT_BIN)")
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="swarmpilot-soak-") as work:
        db = os.path.join(work, "soak.db")
        server = subprocess.Popen(
            [binary, "serve", "--port", "0", "--db", db, "--operator-token", TOKEN,
             "--scenario", scenario_file(work, args.robots),
             "--max-clients", str(args.observers + 16)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        port = None
        for line in server.stdout:
            found = re.search(r"console: http://127\.0\.0\.1:(\d+)/", line)
            if found:
                port = int(found.group(1))
                break
        if port is None:
            sys.exit("soak: the server did not start")
        try:
            rows, tally = asyncio.run(soak(args, port, server.pid, db))
        finally:
            alive = server.poll() is None
            server.terminate()
            server.wait(timeout=30)
    keys = ["rss_mib", "open_files", "queued_bytes", "db_mib", "frames_per_s"]
    with open(os.path.join(args.out, "soak.csv"), "w") as f:
        f.write("minute," + ",".join(keys) + "\n")
        for r in rows:
            f.write(f"{r['minute']:.2f}," + ",".join(f"{r[k]:.2f}" for k in keys) + "\n")
    write_svg(os.path.join(args.out, "soak.svg"), rows, keys)
    first, last = rows[1] if len(rows) > 1 else rows[0], rows[-1]
    print(json.dumps({
        "minutes": round(last["minute"], 1), "robots": args.robots, "observers": args.observers,
        "joins": tally.joins, "commands": tally.commands, "resets": tally.resets,
        "frames_received": tally.frames,
        "rss_mib": [round(first["rss_mib"], 1), round(max(r["rss_mib"] for r in rows), 1),
                    round(last["rss_mib"], 1)],
        "open_files": [first["open_files"], max(r["open_files"] for r in rows),
                       last["open_files"]],
        "queued_bytes_max": max(r["queued_bytes"] for r in rows),
        "db_mib_end": round(last["db_mib"], 1), "server_alive_at_end": alive,
        "report": os.path.join(args.out, "soak.svg")}, indent=1))
    sys.exit(0 if alive and last["frames_per_s"] > 0 else 1)


if __name__ == "__main__":
    main()
