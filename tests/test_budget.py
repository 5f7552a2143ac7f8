"""The work budget: cost estimates, refusals, worker time limits, SIGTERM, and upload memory."""

from __future__ import annotations

import dataclasses
import http.client
import http.cookiejar
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.budget import (
    BudgetError,
    Limits,
    evaluation_cost,
    grade_map_cost,
    parse_cost,
    plan_cost,
    row_cost,
    system_bytes,
)
from fuzzypass.cli import main
from fuzzypass.cli.serve import is_loopback_host as _loopback
from fuzzypass.fuzzy import builtin_path, loads
from fuzzypass.web import create_app
from fuzzypass.web.sessions import Sessions


def hostile_fis(rules: int = 10_000, agg: str = "sum") -> str:
    """The paper's system with its 42 rules repeated to ``rules`` rules, aggregated with ``agg``."""
    text = Path(builtin_path("paper")).read_text(encoding="utf-8")
    head, _, body = text.partition("[Rules]\n")
    lines = [line for line in body.splitlines() if line.strip()]
    head = head.replace("NumRules=42", f"NumRules={rules}").replace("AggMethod='max'", f"AggMethod='{agg}'")
    return head + "[Rules]\n" + "\n".join(lines[i % len(lines)] for i in range(rules)) + "\n"


def scene(players: int = 11) -> dict[str, Any]:
    return fuzzypass.random_scenario(3, players=players).to_dict()


#: What the tests of time limits ask for: the hostile system's grade map at 240 x 160 on an 11 v 11
#: scene, 4.2e10 units, about 110 s of one core (at the default 120 x 80: 28 s on an idle machine).
#: They raise ``max_cost`` to LONG_COST so that it runs in a worker until the time limit stops it,
#: instead of being refused up front: the work they stop is far longer than any of their bounds.
LONG_COST = 10**11


def long_grade_map() -> dict[str, Any]:
    return {"scenario": scene(), "nx": 240, "ny": 160}


def test_paper_system_on_an_11v11_scene_stays_in_process() -> None:
    paper, s = fuzzypass.load_system("paper"), fuzzypass.random_scenario(3, players=11)
    limits = Limits()
    assert limits.where(plan_cost(s, paper)) == "in-process"
    assert limits.where(grade_map_cost(s, 120, 80, paper)) == "in-process"
    assert limits.where(plan_cost(s, paper, radii=12, angles=64)) == "in-process"


def test_cost_grows_with_rules_samples_and_rows() -> None:
    paper = fuzzypass.load_system("paper")
    summed = paper.with_(agg_method="sum")
    assert row_cost(summed) >= len(paper.rules) * 101
    assert row_cost(summed, points=202) > row_cost(summed)
    assert row_cost(summed.with_(rules=summed.rules * 10)) > 9 * row_cost(summed)
    assert evaluation_cost(paper, 0) == 0 and evaluation_cost(paper, 10) == 10 * row_cost(paper)
    assert parse_cost(2_000_000) > parse_cost(1_000)


def test_sugeno_cost_is_linear_in_rules_except_for_octaves_merge() -> None:
    """A MATLAB grid Sugeno system (2,401 rules and outputs) runs at about 0.2-0.3 ms a row in
    MATLAB and fuzzylite modes and about 50 ms in
    Octave's, which compares every pair of rules; the estimate follows both."""
    from test_fis_gaps import _grid_sugeno

    grid = loads(_grid_sugeno())
    rules = len(grid.rules)
    for compat in ("matlab", "fuzzylite"):
        assert 10 * rules <= row_cost(grid, compat) <= 30 * rules
    assert row_cost(grid, "octave") >= rules * rules
    small = loads(_grid_sugeno(2, 7))
    assert row_cost(grid) > 40 * row_cost(small)  # 49 times the rules


def test_hostile_system_grade_map_is_over_the_limit_before_it_runs() -> None:
    hostile = loads(hostile_fis())
    cost = grade_map_cost(fuzzypass.random_scenario(3), 120, 80, hostile)
    assert Limits().where(cost) == "refused"
    with pytest.raises(BudgetError, match=r"over the limit of 2e\+09 units per request") as info:
        Limits().check("grade_map", cost)
    assert info.value.cost == cost and f"{cost:.3g}" in str(info.value)


@pytest.mark.parametrize(
    "changes",
    [
        {"workers": 0},
        {"time_limit": 0.0},
        {"time_limit": float("nan")},
        {"upload_memory": 10},
        {"max_cost": 0},
    ],
)
def test_limits_out_of_range_are_refused(changes: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="is not in"):
        Limits(**changes)  # type: ignore[arg-type]


def test_upload_answer_is_a_small_summary() -> None:
    client = TestClient(create_app())
    r = client.post("/api/system/upload?name=big.fis", content=hostile_fis(2_000).encode())
    assert r.status_code == 200
    body = r.json()
    assert len(r.content) < 1000
    assert body["rules"] == 2_000 and body["inputs"][0] == "distance" and body["outputs"] == ["pass_grade"]
    assert body["source"] == "uploaded: big.fis" and body["warnings"] == []
    assert client.get("/api/system").json()["source"] == "uploaded: big.fis"


def test_hostile_upload_then_default_grade_map_is_refused_up_front() -> None:
    client = TestClient(create_app())
    assert client.post("/api/system/upload?name=h.fis", content=hostile_fis().encode()).status_code == 200
    start = time.perf_counter()
    r = client.post("/api/grade_map", json={"scenario": scene()})
    took = time.perf_counter() - start
    assert r.status_code == 422
    assert "over the limit" in r.json()["detail"] and r.json()["cost"] > r.json()["limit"]
    # nothing ran: measured 18 ms on an idle machine; bound 5 s; the grade map itself takes 28 s
    print(f"hostile grade map refused in {took * 1e3:.1f} ms")
    assert took < 5.0


def test_cheap_plan_stays_in_process() -> None:
    app = create_app()
    client = TestClient(app)
    assert client.post("/api/plan", json={"scenario": scene()}).status_code == 200
    assert client.post("/api/grade_map", json={"scenario": scene()}).status_code == 200
    assert app.state.workers.pids == []  # no worker was ever started


def test_expensive_work_is_stopped_at_the_time_limit_and_its_worker_replaced() -> None:
    app = create_app(limits=Limits(time_limit=1.0, workers=1, max_cost=LONG_COST))
    with TestClient(app) as client:
        r = client.post("/api/system/upload?name=h.fis", content=hostile_fis().encode())
        assert r.status_code == 200
        app.state.workers.start()  # begun by the lifespan: wait until the worker is there
        before = app.state.workers.pids
        start = time.perf_counter()
        r = client.post("/api/grade_map", json=long_grade_map())  # about 110 s of work
        took = time.perf_counter() - start
        assert r.status_code == 503 and "time limit of 1 s" in r.json()["detail"]
        # measured 1.03 s on an idle machine (the time limit, then the kill); bound 15 s; the whole
        # grade map would take about 110 s
        print(f"stopped at the time limit of 1 s: answered in {took:.2f} s")
        assert took < 15.0
        after = app.state.workers.pids
        assert len(after) == 1 and after != before and app.state.workers.killed == 1
        with pytest.raises(ProcessLookupError):
            os.kill(before[0], 0)
        start = time.perf_counter()
        assert client.get("/api/health").json() == {"status": "ok"}
        print(f"health after a kill: {(time.perf_counter() - start) * 1e3:.1f} ms")
        # the next request of the same session is served (with the session's system)
        r = client.post("/api/plan", json={"scenario": scene(3), "radii": 0, "angles": 0, "dynamic": False})
        assert r.status_code == 200


def test_many_expensive_requests_at_once_all_end_in_bounded_time() -> None:
    app = create_app(limits=Limits(time_limit=1.0, workers=1, max_cost=LONG_COST))
    with TestClient(app) as client:
        assert client.post("/api/system/upload?name=h.fis", content=hostile_fis().encode()).status_code == 200
        app.state.workers.start()
        answers: list[int] = []
        answered: list[float] = []  # when each answer came, on the clock of `start`

        def one() -> None:
            answers.append(client.post("/api/grade_map", json=long_grade_map()).status_code)
            answered.append(time.perf_counter())

        threads = [threading.Thread(target=one) for _ in range(4)]
        start = time.perf_counter()
        for t in threads:
            t.start()
        time.sleep(0.3)
        # the server answers while all four wait or run (health: a few ms on an idle machine)
        assert client.get("/api/health").status_code == 200
        for t in threads:
            t.join(120)  # bounded; a request that is still running fails the next line
        took = time.perf_counter() - start
        # none answers before its time limit of 1 s (timed by each answer, not by when health came
        # back: on a busy machine health itself can take longer than the rest of that second)
        assert len(answered) == 4 and min(answered) - start >= 1.0, [t - start for t in answered]
        # each one either waits at most a time limit for the worker or runs at most one: measured
        # 2.1 s on an idle machine; bound 30 s; one grade map alone would take about 110 s
        print(f"four requests over the limit with one worker: all answered in {took:.2f} s")
        assert answers == [503] * 4 and took < 30.0
        assert len(app.state.workers.pids) == 1


def test_worker_answers_equal_in_process_answers_and_job_errors_keep_the_worker() -> None:
    app = create_app(limits=Limits(in_process=0, workers=1))  # everything goes to the worker
    here = TestClient(create_app())
    with TestClient(app) as client:
        for path, body in [
            ("/api/plan", {"scenario": scene()}),
            ("/api/grade_map", {"scenario": scene(), "nx": 12, "ny": 8}),
            ("/api/pass", {"scenario": scene(), "receiver": 2}),
        ]:
            r = client.post(path, json=body)
            assert r.status_code == 200 and r.json() == here.post(path, json=body).json()
        pids = app.state.workers.pids
        bad = client.post("/api/pass", json={"scenario": scene(), "receiver": 99})
        assert bad.status_code == 422 and "99 is not a teammate" in bad.json()["detail"]
        assert app.state.workers.pids == pids and app.state.workers.killed == 0


def test_session_byte_budget_drops_the_oldest_sessions() -> None:
    paper = fuzzypass.load_system("paper")
    s = Sessions(("paper", paper), max_bytes=1000)
    for sid in "abc":
        s.set(sid, f"mine {sid}", paper, size=400)
    assert [s.get(sid)[0] for sid in "abc"] == ["paper", "mine b", "mine c"]
    assert s.bytes == 800 and len(s) == 2
    s.get("b")  # b is now the most recent: c goes first
    s.set("d", "mine d", paper, size=400)
    assert [s.get(sid)[0] for sid in "bcd"] == ["mine b", "paper", "mine d"]
    with pytest.raises(ValueError, match="over the server's upload memory budget"):
        s.set("e", "huge", paper, size=2000)
    assert s.bytes == 800 and s.get("e")[0] == "paper"


def test_uploads_share_one_memory_budget_across_sessions() -> None:
    text = hostile_fis(3_000).encode()
    one = system_bytes(loads(text.decode()), len(text))
    app = create_app(limits=Limits(upload_memory=max(1 << 20, int(one * 1.5))))
    first, second = TestClient(app), TestClient(app)
    assert first.post("/api/system/upload?name=1.fis", content=text).status_code == 200
    assert second.post("/api/system/upload?name=2.fis", content=text).status_code == 200
    assert first.get("/api/system").json()["source"] == "paper"  # the oldest went
    assert second.get("/api/system").json()["source"] == "uploaded: 2.fis"
    small = create_app(limits=Limits(upload_memory=1 << 20))
    r = TestClient(small).post("/api/system/upload?name=big.fis", content=hostile_fis(10_000).encode())
    assert r.status_code == 413 and "upload memory budget" in r.json()["detail"]


@pytest.mark.parametrize(
    ("option", "message"),
    [
        (["--workers", "0"], "--workers must be in [1, 64], got 0"),
        (["--time-limit", "nan"], "--time-limit must be in"),
        (["--max-cost", "-5"], "--max-cost must be in"),
        (["--upload-memory", "0"], "--upload-memory must be in"),
        (["--in-process-cost", "1e10", "--max-cost", "1e9"], "must not be over --max-cost"),
    ],
)
def test_serve_limit_options_out_of_range_exit_2(
    option: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["serve", *option]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_docs_state_the_limits() -> None:
    client = TestClient(create_app(limits=Limits(time_limit=3.0, workers=4)))
    description = client.get("/openapi.json").json()["info"]["description"]
    assert "one of 4 worker processes, stopped after 3 s with a 503" in description


def test_non_loopback_addresses_are_told_apart() -> None:
    assert all(_loopback(h) for h in ("127.0.0.1", "127.9.9.9", "::1", "[::1]", "localhost"))
    assert not any(_loopback(h) for h in ("0.0.0.0", "::", "192.168.1.2", "example.org"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _post(url: str, data: bytes, timeout: float, content_type: str = "application/json") -> int:
    req = urllib.request.Request(url, data=data, headers={"Content-Type": content_type}, method="POST")
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            status: int = r.status
            return status
    except urllib.error.HTTPError as exc:
        return exc.code


def _cpu_under(root: int) -> dict[int, float]:
    """CPU seconds (user + system) of each process under ``root``, its descendants only (Linux)."""
    parent: dict[int, int] = {}
    cpu: dict[int, float] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                text = (entry / "stat").read_text()
            except OSError:
                continue  # gone meanwhile
            fields = text[text.rindex(")") + 2 :].split()
            parent[int(entry.name)] = int(fields[1])
            cpu[int(entry.name)] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def under(pid: int) -> bool:
        for _ in range(64):
            pid = parent.get(pid, 0)
            if pid == root:
                return True
            if pid <= 1:
                return False
        return False

    return {pid: c for pid, c in cpu.items() if under(pid)}


def _wait_until_a_worker_computes(server: int, seconds: float = 60.0) -> None:
    """Return once a process under ``server`` (a worker) has run 0.3 s of CPU more than before."""
    if not sys.platform.startswith("linux"):
        time.sleep(1.0)  # no /proc to watch: a fixed wait instead
        return
    before = _cpu_under(server)
    deadline = time.monotonic() + seconds
    while not any(c - before.get(pid, 0.0) >= 0.3 for pid, c in _cpu_under(server).items()):
        assert time.monotonic() < deadline, f"no worker of the server computed anything in {seconds:g} s"
        time.sleep(0.05)


def test_health_answers_while_a_worker_is_busy_and_sigterm_stops_the_server() -> None:
    port = _free_port()
    base = f"http://127.0.0.1:{port}"
    cmd = [sys.executable, "-m", "fuzzypass.cli", "serve", "--port", str(port), "--workers", "1"]
    # the long grade map (about 110 s of work) runs in the worker, for up to 60 s
    cmd += ["--time-limit", "60", "--max-cost", str(LONG_COST)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for _ in range(600):  # bounded: up to 60 s for the server to come up (about 2 s idle)
            try:
                with urllib.request.urlopen(base + "/api/health", timeout=1):
                    break
            except OSError:
                assert proc.poll() is None, "the server exited"
                time.sleep(0.1)
        # one client: the cookie of the upload goes with the grade map
        jar = http.cookiejar.CookieJar()
        opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(jar))
        req = urllib.request.Request(base + "/api/system/upload?name=h.fis", data=hostile_fis().encode())
        with opener.open(req, timeout=60) as r:
            assert r.status == 200
        body = json.dumps(long_grade_map()).encode()
        # a client that gives up: its job is stopped, so the one worker is free again at once
        cookie = "; ".join(f"{c.name}={c.value}" for c in jar)
        gone = http.client.HTTPConnection("127.0.0.1", port, timeout=1.0)
        try:
            headers = {"Content-Type": "application/json", "Cookie": cookie}
            gone.request("POST", "/api/grade_map", body=body, headers=headers)
            with pytest.raises(TimeoutError):
                gone.getresponse()
        finally:
            gone.close()
        start = time.perf_counter()
        with opener.open(req, timeout=60) as r:  # a large upload: parsed in the worker
            assert r.status == 200
        took = time.perf_counter() - start
        # measured 0.3-0.8 s on an idle machine; bound 10 s; the abandoned grade map needs about 110 s
        print(f"worker free again after a client gave up: {took:.2f} s")
        assert took < 10.0
        map_req = urllib.request.Request(
            base + "/api/grade_map", data=body, headers={"Content-Type": "application/json"}
        )
        outcome: list[object] = []

        def long_request() -> None:
            try:
                with opener.open(map_req, timeout=60) as r:
                    outcome.append(r.status)
            except urllib.error.HTTPError as exc:  # a 503 when the server stops: its socket is closed
                with exc:
                    outcome.append(exc.code)
            except Exception as exc:
                outcome.append(exc)

        t = threading.Thread(target=long_request, daemon=True)
        t.start()
        _wait_until_a_worker_computes(proc.pid)  # the grade map is in the worker now (for 60 s)
        times = []
        for path in ["/api/health", "/static/style.css", "/"] * 4:
            start = time.perf_counter()
            with urllib.request.urlopen(base + path, timeout=30) as r:
                assert r.status == 200
            times.append(time.perf_counter() - start)
        assert not outcome  # the grade map was still running all along
        print(f"/api/health and static files while a worker is busy: max {max(times) * 1e3:.1f} ms")
        # measured 24-57 ms on an idle machine; bound 5 s; behind the grade map they would wait 60 s
        assert max(times) < 5.0
        start = time.perf_counter()
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=60)
        took = time.perf_counter() - start
        # measured 0.7-0.8 s on an idle machine; bound 10 s; the grade map has more than 55 s to go
        print(f"SIGTERM to exit during a long request: {took:.2f} s")
        assert took < 10.0
        t.join(30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        assert proc.stdout is not None and proc.stderr is not None
        proc.stdout.close()
        proc.stderr.close()


def test_realistic_physics_costs_more_in_the_budget() -> None:
    import fuzzypass
    from fuzzypass.budget import REALISTIC_COST_FACTOR, grade_map_cost, plan_cost
    from fuzzypass.fuzzy import load_system
    from fuzzypass.physics import RealisticPhysics

    scene = fuzzypass.random_scenario(3, players=11)
    paper = load_system("paper")
    assert plan_cost(scene, paper, physics="realistic") == REALISTIC_COST_FACTOR * plan_cost(scene, paper)
    assert grade_map_cost(scene, 120, 80, paper, physics="realistic") > grade_map_cost(scene, 120, 80, paper)
    # the scene's own physics counts when the request names none
    own = dataclasses.replace(scene, physics=RealisticPhysics())
    assert plan_cost(own, paper) == plan_cost(scene, paper, physics="realistic")
