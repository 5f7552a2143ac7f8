"""The environment the suite runs in is the lock's: every installed package at its pinned version."""

from __future__ import annotations

import importlib.metadata
import re
import sysconfig
import tomllib
from pathlib import Path

import pytest

LOCK = Path(__file__).resolve().parent.parent / "uv.lock"


def _name(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _pins() -> dict[str, str]:
    lock = tomllib.loads(LOCK.read_text())
    return {_name(p["name"]): p["version"] for p in lock["package"] if "version" in p}


@pytest.mark.skipif(not LOCK.exists(), reason="not run from a checkout (no uv.lock)")
def test_every_installed_package_is_at_its_locked_version() -> None:
    pins = _pins()
    # the environment's own packages (Ray puts copies of its own, vendored, on the path once imported)
    site = sorted({sysconfig.get_path("purelib"), sysconfig.get_path("platlib")})
    dists = importlib.metadata.distributions(path=site)
    installed = {_name(d.metadata["Name"]): d.version for d in dists}
    assert {"numpy", "pytest", "mypy", "ruff", "ray", "fastapi", "protobuf"} <= installed.keys()
    off = {
        name: (version, pins.get(name)) for name, version in installed.items() if pins.get(name) != version
    }
    assert off == {}, "installed (version, locked version) that differ: run `make test` to sync"


@pytest.mark.skipif(not LOCK.exists(), reason="not run from a checkout (no uv.lock)")
def test_the_lock_pins_this_checkout_and_the_build_backend() -> None:
    lock = tomllib.loads(LOCK.read_text())
    ours = [p for p in lock["package"] if p["name"] == "fuzzypass"]
    assert len(ours) == 1 and ours[0]["source"] == {"editable": "."}
    assert ours[0]["version"] == importlib.metadata.version("fuzzypass")
    build = {c["name"]: c["specifier"] for c in lock["manifest"]["build-constraints"]}
    assert build["setuptools"].startswith("==")


@pytest.mark.skipif(not LOCK.exists(), reason="not run from a checkout (no uv.lock)")
def test_the_readme_names_the_locked_ray() -> None:
    readme = (LOCK.parent / "README.md").read_text()
    named = set(re.findall(r"'ray==([0-9.]+)'", readme))
    assert named == {_pins()["ray"]}, "README's cluster set-up names another Ray than uv.lock"
