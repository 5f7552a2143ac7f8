"""Regenerate the golden CLI outputs in ``tests/data/golden`` (``python scripts/golden.py``).

The golden files pin the byte-exact output of ``fuzzypass plan``, ``random`` and
``evaluate`` on fixed scenes and seeds, so that refactors are checked against it.
Regenerate only when an output is meant to change, and say why in the commit.
"""

from __future__ import annotations

import contextlib
import io
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "data" / "golden"

#: name -> argv; scene files are made first by the ``random`` entries.
CASES: dict[str, list[str]] = {
    "random-paper-7.json": ["random", "--seed", "7"],
    "random-ssl-a-3.json": ["random", "--preset", "ssl-a", "--seed", "3"],
    "random-ssl-b-11.json": ["random", "--preset", "ssl-b", "--seed", "11", "--players", "4"],
    "plan-example.jsonl": ["plan", "--json", "{docs}/example-scene.json"],
    "plan-example.txt": ["plan", "{docs}/example-scene.json"],
    "plan-random.jsonl": [
        "plan",
        "--json",
        "{golden}/random-paper-7.json",
        "{golden}/random-ssl-a-3.json",
        "{golden}/random-ssl-b-11.json",
    ],
    "plan-random-static.jsonl": ["plan", "--json", "--static", "{golden}/random-ssl-a-3.json"],
    "plan-random-tuned.jsonl": [
        "plan",
        "--json",
        "--fis",
        "tuned",
        "--radii",
        "3",
        "--angles",
        "8",
        "{golden}/random-paper-7.json",
    ],
    "evaluate-paper-5.json": ["evaluate", "--json", "--scenarios", "60", "--kicks", "6", "--seed", "5"],
    "evaluate-ssl-b-tuned.json": [
        "evaluate",
        "--json",
        "--scenarios",
        "40",
        "--kicks",
        "4",
        "--seed",
        "9",
        "--preset",
        "ssl-b",
        "--fis",
        "tuned",
        "--policies",
        "fuzzy-dynamic,nearest,oracle",
    ],
    "evaluate-paper-5.txt": ["evaluate", "--scenarios", "30", "--kicks", "3", "--seed", "5"],
}


def argv(name: str) -> list[str]:
    """The arguments of case ``name`` with the folders filled in (relative to the repository)."""
    return [a.format(docs="docs", golden="tests/data/golden") for a in CASES[name]]


def run(name: str) -> tuple[int, str]:
    """Exit status and standard output of case ``name``, run from the repository's root."""
    from fuzzypass.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.chdir(ROOT):  # file names in the output do not depend on the checkout
        status = main(argv(name), stdout=out, stderr=err)
    return status, out.getvalue()


#: name -> (route, body) of API cases; ``"scene"`` in a body is the example scene.
API_CASES: dict[str, tuple[str, dict[str, object]]] = {
    "api-plan-example.json": ("/api/plan", {"scenario": "scene"}),
    "api-plan-static.json": ("/api/plan", {"scenario": "scene", "dynamic": False}),
    "api-pass-example.json": ("/api/pass", {"scenario": "scene", "receiver": 4, "pass_point": [5.9, -2.5]}),
    "api-simulate-example.json": ("/api/simulate", {"scenario": "scene", "receiver": 5, "seed": 3}),
    "api-random-4.json": ("/api/random", {"seed": 4, "preset": "ssl-b"}),
}


def run_api(name: str) -> str:
    """The JSON answer of API case ``name``, as canonical text."""
    import json

    from fastapi.testclient import TestClient

    from fuzzypass.web.app import create_app

    route, body = API_CASES[name]
    scene = json.loads((ROOT / "docs" / "example-scene.json").read_text(encoding="utf-8"))
    filled = {k: (scene if v == "scene" else v) for k, v in body.items()}
    with TestClient(create_app()) as client:
        response = client.post(route, json=filled)
    response.raise_for_status()
    return json.dumps(response.json(), indent=1, sort_keys=True) + "\n"


def main() -> int:
    """Write every golden file."""
    GOLDEN.mkdir(parents=True, exist_ok=True)
    for name in CASES:
        status, text = run(name)
        if status != 0:
            print(f"{name}: exit status {status}", file=sys.stderr)
            return 1
        (GOLDEN / name).write_text(text, encoding="utf-8")
        print(f"wrote {GOLDEN / name} ({len(text)} bytes)")
    for name in API_CASES:
        text = run_api(name)
        (GOLDEN / name).write_text(text, encoding="utf-8")
        print(f"wrote {GOLDEN / name} ({len(text)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
