"""The work budget, measured: nanoseconds per cost unit, and the server under hostile uploads.

Prints figures; asserts nothing. ``python benchmarks/budget.py`` (add ``--no-server``
to skip the part that starts ``fuzzypass serve`` on a free port of 127.0.0.1).
"""

from __future__ import annotations

import argparse
import contextlib
import http.cookiejar
import json
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import fuzzypass
from fuzzypass.budget import NS_PER_UNIT, grade_map_cost, plan_cost
from fuzzypass.fuzzy import builtin_path, loads
from fuzzypass.planner import grade_map, plan


def hostile_fis(rules: int, agg: str = "sum") -> str:
    text = Path(builtin_path("paper")).read_text(encoding="utf-8")
    head, _, body = text.partition("[Rules]\n")
    lines = [line for line in body.splitlines() if line.strip()]
    head = head.replace("NumRules=42", f"NumRules={rules}").replace("AggMethod='max'", f"AggMethod='{agg}'")
    return head + "[Rules]\n" + "\n".join(lines[i % len(lines)] for i in range(rules)) + "\n"


def per_unit() -> None:
    scene = fuzzypass.random_scenario(3, players=11)
    paper = fuzzypass.load_system("paper")
    cases = [
        ("paper plan 11v11", lambda s: plan(scene, s), lambda s: plan_cost(scene, s), paper),
        ("paper grade map 120x80", lambda s: grade_map(scene, 120, 80, s), lambda s: grade_map_cost(scene, 120, 80, s), paper),
        ("10k rules sum, grade map 12x8", lambda s: grade_map(scene, 12, 8, s), lambda s: grade_map_cost(scene, 12, 8, s), loads(hostile_fis(10_000))),
        ("10k rules max, grade map 12x8", lambda s: grade_map(scene, 12, 8, s), lambda s: grade_map_cost(scene, 12, 8, s), loads(hostile_fis(10_000, "max"))),
    ]  # fmt: skip
    print(f"cost units (documented: ~{NS_PER_UNIT:g} ns each at worst)")
    for name, run, cost, system in cases:
        run(system)
        times = []
        for _ in range(3):
            t = time.perf_counter()
            run(system)
            times.append(time.perf_counter() - t)
        t = statistics.median(times)
        print(
            f"  {name:<32} {cost(system):10.3g} units {t * 1e3:9.1f} ms  {t * 1e9 / cost(system):5.1f} ns/unit"
        )


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def server() -> None:
    port = _free_port()
    base = f"http://127.0.0.1:{port}"
    cmd = [sys.executable, "-m", "fuzzypass.cli", "serve", "--port", str(port), "--time-limit", "30"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    try:
        for _ in range(200):
            try:
                with urllib.request.urlopen(base + "/api/health", timeout=1):
                    break
            except OSError:
                time.sleep(0.1)
        time.sleep(1.0)  # the workers start in the background
        jar = http.cookiejar.CookieJar()
        opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(jar))
        big = hostile_fis(50_000).encode()
        health: list[float] = []
        answer: list[tuple[int, int, float]] = []

        def upload() -> None:
            t = time.perf_counter()
            req = urllib.request.Request(base + "/api/system/upload?name=big.fis", data=big)
            with opener.open(req, timeout=60) as r:
                answer.append((r.status, len(r.read()), time.perf_counter() - t))

        th = threading.Thread(target=upload)
        th.start()
        while th.is_alive():
            t = time.perf_counter()
            with urllib.request.urlopen(base + "/api/health", timeout=10):
                health.append(time.perf_counter() - t)
            time.sleep(0.01)
        status, size, took = answer[0]
        print(
            f"upload of {len(big) / 1e6:.2f} MB (50,000 rules): {status} in {took:.2f} s, answer {size} bytes"
        )
        print(f"  /api/health meanwhile: {len(health)} calls, max {max(health) * 1e3:.1f} ms")
        body = json.dumps({"scenario": fuzzypass.random_scenario(3, players=11).to_dict()}).encode()
        req = urllib.request.Request(
            base + "/api/grade_map", data=body, headers={"Content-Type": "application/json"}
        )
        t = time.perf_counter()
        try:
            opener.open(req, timeout=60)
        except urllib.error.HTTPError as exc:
            print(f"default grade map with it: {exc.code} in {(time.perf_counter() - t) * 1e3:.1f} ms")
        small = urllib.request.Request(
            base + "/api/system/upload?name=h.fis", data=hostile_fis(10_000).encode()
        )
        with opener.open(small, timeout=60):
            pass  # 10,000 rules: a plan is ~7e8 units, ~7 s in a worker
        req = urllib.request.Request(
            base + "/api/plan", data=body, headers={"Content-Type": "application/json"}
        )
        busy = threading.Thread(target=_quietly, args=(opener, req), daemon=True)
        busy.start()
        time.sleep(1.0)
        health.clear()
        for _ in range(20):
            t = time.perf_counter()
            with urllib.request.urlopen(base + "/api/health", timeout=10):
                health.append(time.perf_counter() - t)
        print(f"/api/health while a worker plans with 10,000 rules: max {max(health) * 1e3:.1f} ms")
        t = time.perf_counter()
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=30)
        print(f"SIGTERM during that plan: exited in {time.perf_counter() - t:.2f} s")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def _quietly(opener: urllib.request.OpenerDirector, req: urllib.request.Request) -> None:
    with contextlib.suppress(Exception):
        opener.open(req, timeout=60)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--no-server", action="store_true", help="only the cost units")
    args = parser.parse_args()
    per_unit()
    if not args.no_server:
        server()


if __name__ == "__main__":
    main()
