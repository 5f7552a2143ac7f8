"""The server's hardening: the Host allow-list, security headers, server-issued sessions,
Unicode download names and ``-0.0`` wherever 0 is accepted (issue 10, findings 8, 9, 10)."""

from __future__ import annotations

import asyncio
import base64
import hashlib
import json
import re
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.fuzzy import builtin_path
from fuzzypass.policies import Situation
from fuzzypass.web import MAX_BODY, create_app
from fuzzypass.web.middleware import HostAllowList, host_name
from fuzzypass.web.routers.systems import attachment
from fuzzypass.world import SceneBatch


@pytest.fixture(scope="module")
def app() -> Any:
    return create_app()


@pytest.fixture()
def client(app: Any) -> TestClient:
    return TestClient(app)


def scene(seed: int = 6) -> dict[str, Any]:
    return fuzzypass.random_scenario(seed).to_dict()


def paper_text(name: str) -> str:
    return Path(builtin_path("paper")).read_text().replace("Name='pass'", f"Name='{name}'")


def session_cookie(response: Any) -> tuple[str, str, list[str]]:
    """The name, value and attributes of the session cookie an answer sets."""
    raw = response.headers["set-cookie"]
    first, *attrs = (p.strip() for p in raw.split(";"))
    name, _, value = first.partition("=")
    return name, value, attrs


# ---------------------------------------------------------------- Host allow-list


@pytest.mark.parametrize(
    "host", ["evil.example", "evil.example:8000", "127.0.0.1.evil.example", "localhost.evil.example", "[::2]"]
)
def test_foreign_host_header_is_refused_against_dns_rebinding(client: TestClient, host: str) -> None:
    for path in ("/", "/api/health", "/static/js/main.js"):
        r = client.get(path, headers={"Host": host})
        assert r.status_code == 400, (host, path)
        assert "Host header" in r.json()["detail"]
        assert "set-cookie" not in r.headers  # refused before any session is made
    r = client.post("/api/system/upload?name=x.fis", content=paper_text("x").encode(), headers={"Host": host})
    assert r.status_code == 400


@pytest.mark.parametrize(
    "host", ["localhost", "LocalHost:8000", "127.0.0.1:8000", "[::1]:8000", "[::1]", "localhost."]
)
def test_loopback_host_names_are_allowed(client: TestClient, host: str) -> None:
    assert client.get("/api/health", headers={"Host": host}).status_code == 200


def test_extra_allowed_hosts_and_wildcard() -> None:
    named = TestClient(create_app(allowed_hosts=["Fuzzy.LAN", "[fe80::1]"]))
    assert named.get("/api/health", headers={"Host": "fuzzy.lan:8000"}).status_code == 200
    assert named.get("/api/health", headers={"Host": "[fe80::1]:8000"}).status_code == 200
    assert named.get("/api/health", headers={"Host": "evil.example"}).status_code == 400
    wildcard = TestClient(create_app(allowed_hosts=["0.0.0.0", "[::]"]))  # bind addresses, not names
    assert wildcard.get("/api/health", headers={"Host": "0.0.0.0:8000"}).status_code == 400
    assert wildcard.get("/api/health", headers={"Host": "[::]:8000"}).status_code == 400
    anything = TestClient(create_app(allowed_hosts=["*"]))
    assert anything.get("/api/health", headers={"Host": "evil.example"}).status_code == 200


def _status(mw: HostAllowList, headers: list[tuple[bytes, bytes]], server: Any) -> int:
    """The status ``mw`` answers a GET with (200: passed on to the app)."""
    sent: list[Any] = []

    async def inner(scope: Any, receive: Any, send: Any) -> None:
        await send({"type": "http.response.start", "status": 200, "headers": []})
        await send({"type": "http.response.body", "body": b""})

    async def receive() -> Any:
        return {"type": "http.request", "body": b"", "more_body": False}

    async def send(message: Any) -> None:
        sent.append(message)

    mw.app = inner
    scope = {"type": "http", "method": "GET", "path": "/", "headers": headers, "server": server}
    asyncio.run(mw(scope, receive, send))
    return int(sent[0]["status"])


def test_the_address_a_connection_came_in_on_is_allowed_and_nothing_else() -> None:
    mw = HostAllowList(None)  # type: ignore[arg-type]
    lan = ("192.168.1.5", 8000)
    assert _status(mw, [(b"host", b"192.168.1.5:8000")], lan) == 200
    assert _status(mw, [(b"host", b"192.168.1.6:8000")], lan) == 400
    assert _status(mw, [(b"host", b"192.168.1.5")], ("::ffff:192.168.1.5", 8000)) == 200  # dual-stack socket
    assert _status(mw, [], lan) == 400  # no Host at all
    assert _status(mw, [(b"host", b"a:b:c")], lan) == 400  # malformed
    assert _status(mw, [(b"host", b"localhost:x")], lan) == 400
    assert _status(mw, [(b"host", b"localhost")], None) == 200  # a Unix socket: the defaults still hold


def test_host_name_parses_ports_brackets_and_case() -> None:
    assert host_name("[::1]:80") == "::1"
    assert host_name("[::1]x") is None
    assert host_name("[::1") is None
    assert host_name("Example.ORG:443") == "example.org"
    assert host_name("localhost:") == "localhost"
    assert host_name("") is None


# ---------------------------------------------------------------- security headers


def _assert_hardened(r: Any) -> None:
    h = r.headers
    assert h["x-frame-options"] == "DENY"
    assert h["x-content-type-options"] == "nosniff"
    assert h["referrer-policy"] == "no-referrer"
    csp = dict(d.strip().split(" ", 1) for d in h["content-security-policy"].split(";"))
    assert csp["default-src"] == "'self'"
    assert csp["frame-ancestors"] == "'none'"
    assert "'unsafe-inline'" not in csp["script-src"] and "'unsafe-eval'" not in csp["script-src"]


@pytest.mark.parametrize(
    ("method", "path", "status"),
    [
        ("GET", "/", 200),
        ("GET", "/api/health", 200),
        ("GET", "/api/model", 200),
        ("GET", "/static/js/main.js", 200),
        ("GET", "/static/style.css", 200),
        ("GET", "/docs-assets/swagger-ui-bundle.js", 200),
        ("GET", "/openapi.json", 200),
        ("GET", "/static/no-such-file.js", 404),
        ("GET", "/no/such/route", 404),
        ("POST", "/api/plan", 422),
    ],
)
def test_security_headers_on_every_answer(client: TestClient, method: str, path: str, status: int) -> None:
    r = client.request(method, path, json={} if method == "POST" else None)
    assert r.status_code == status
    _assert_hardened(r)


def test_security_headers_on_refusals(client: TestClient) -> None:
    _assert_hardened(client.get("/", headers={"Host": "evil.example"}))
    big = client.post("/api/system/upload", content=b"x" * (MAX_BODY + 1))
    assert big.status_code == 413
    _assert_hardened(big)


def test_page_policy_allows_only_own_scripts_and_data_images(client: TestClient) -> None:
    csp = client.get("/").headers["content-security-policy"]
    assert "script-src 'self';" in csp and "style-src 'self';" in csp
    assert "img-src 'self' data:;" in csp  # the heatmap is a canvas's PNG data URL


def test_docs_policy_allows_exactly_its_inline_script(client: TestClient) -> None:
    r = client.get("/docs")
    _assert_hardened(r)
    inline = re.findall(r"<script>(.*?)</script>", r.text, re.DOTALL)
    assert inline  # Swagger UI's start-up script
    want = {"'sha256-" + base64.b64encode(hashlib.sha256(s.encode()).digest()).decode() + "'" for s in inline}
    script_src = next(
        d for d in r.headers["content-security-policy"].split("; ") if d.startswith("script-src")
    )
    assert set(script_src.split()[2:]) == want


# ---------------------------------------------------------------- sessions


def test_session_cookie_is_signed_httponly_strict_and_per_port(app: Any) -> None:
    r = TestClient(app, base_url="http://127.0.0.1:8123").get("/api/health")
    name, value, attrs = session_cookie(r)
    assert name == "fuzzypass_session_8123"
    assert re.fullmatch(r"[0-9a-f]{64}", value)
    assert {"HttpOnly", "SameSite=Strict", "Path=/"} <= set(attrs)
    other = TestClient(app, base_url="http://127.0.0.1:8124").get("/api/health")
    assert session_cookie(other)[0] == "fuzzypass_session_8124"


def test_forged_session_id_gets_a_fresh_session(app: Any) -> None:
    victim = TestClient(app, base_url="http://127.0.0.1:8000")
    first = victim.get("/api/health")
    name, value, _ = session_cookie(first)
    assert victim.post("/api/system/upload?name=mine.fis", content=paper_text("mine").encode()).json()[
        "name"
    ] == ("mine")
    assert "set-cookie" not in victim.get("/api/system").headers  # an issued id is kept
    assert victim.get("/api/system").json()["name"] == "mine"
    forgeries = [
        value[:32],  # the session id alone, unsigned
        value[:32] + ("0" if value[-32] != "0" else "1") + value[-31:],  # a wrong signature
        value.upper(),
        "abc123",  # a client-chosen id, as accepted before
        "a" * 64,
        "",
    ]
    for forged in forgeries:
        attacker = TestClient(app, base_url="http://127.0.0.1:8000", cookies={name: forged})
        r = attacker.get("/api/system")
        assert r.json()["name"] == "pass", forged  # not the victim's upload
        new_name, new_value, _ = session_cookie(r)
        assert new_name == name and new_value not in (forged, value)


def test_a_cookie_from_another_server_or_port_is_not_accepted(app: Any) -> None:
    mine = TestClient(app, base_url="http://127.0.0.1:8000")
    name, value, _ = session_cookie(mine.get("/api/health"))
    mine.post("/api/system/upload?name=mine.fis", content=paper_text("mine").encode())
    restarted = TestClient(create_app(), base_url="http://127.0.0.1:8000", cookies={name: value})
    assert "set-cookie" in restarted.get("/api/health").headers  # another secret: a fresh session
    next_port = TestClient(app, base_url="http://127.0.0.1:8001", cookies={name: value})
    r = next_port.get("/api/system")
    assert r.json()["name"] == "pass" and session_cookie(r)[0] == "fuzzypass_session_8001"


# ---------------------------------------------------------------- download names


def test_download_of_a_system_with_a_unicode_name(client: TestClient) -> None:
    name = "日本語système"
    r = client.post("/api/system/upload?name=u.fis", content=paper_text(name).encode("utf-8"))
    assert r.status_code == 200 and r.json()["name"] == name
    d = client.get("/api/system/download")
    assert d.status_code == 200
    assert f"Name='{name}'" in d.content.decode("utf-8")
    disposition = d.headers["content-disposition"]
    assert disposition.isascii()
    fallback = re.search(r'filename="([^"]*)"', disposition)
    star = re.search(r"filename\*=UTF-8''(\S+)", disposition)
    assert fallback and fallback.group(1) == "systeme.fis"
    assert star and unquote(star.group(1), encoding="utf-8") == f"{name}.fis"


@pytest.mark.parametrize(
    ("name", "fallback", "full"),
    [
        ('a"b\\c', "a_b_c.fis", 'a"b_c.fis'),
        ("../../etc/passwd", "etc_passwd.fis", ".._.._etc_passwd.fis"),
        ("x\r\nSet-Cookie: y\x00", "x_Set-Cookie_y.fis", "x__Set-Cookie: y_.fis"),
        ("日本語", "system.fis", "日本語.fis"),
        ("  ", "system.fis", "system.fis"),
        ("Ærø ﬁ", "r_fi.fis", "Ærø ﬁ.fis"),
    ],
)
def test_download_names_are_safe_for_any_system_name(name: str, fallback: str, full: str) -> None:
    header = attachment(name, ".fis")
    assert header.isascii() and "\r" not in header and "\n" not in header
    assert re.fullmatch(
        r'attachment; filename="[A-Za-z0-9._-]+"; filename\*=UTF-8\'\'[A-Za-z0-9%._~-]+', header
    )
    assert re.search(r'filename="([^"]*)"', header).group(1) == fallback  # type: ignore[union-attr]
    star = re.search(r"filename\*=UTF-8''(\S+)", header).group(1)  # type: ignore[union-attr]
    assert unquote(star, encoding="utf-8") == full


# ---------------------------------------------------------------- -0.0


def test_minus_zero_kick_error_is_zero(client: TestClient) -> None:
    sc = scene()
    best = fuzzypass.plan(fuzzypass.Scenario.from_dict(sc)).best
    req = {"scenario": sc, "receiver": best.receiver, "pass_point": list(best.pass_point), "seed": 5}
    minus = client.post("/api/simulate", json={**req, "kick_sigma_deg": -0.0})
    plus = client.post("/api/simulate", json={**req, "kick_sigma_deg": 0.0})
    assert minus.status_code == 200, minus.text
    assert minus.json() == plus.json()
    assert minus.json()["kick_error_deg"] == 0.0
    negative = client.post("/api/simulate", json={**req, "kick_sigma_deg": -1e-300})
    assert negative.status_code == 422 and negative.json()["field"] == "kick_sigma_deg"
    assert "scale" not in negative.json()["detail"]


@pytest.mark.parametrize(
    ("path", "extra"),
    [
        ("/api/simulate", {"pass_point": [-0.0, -0.0]}),
        ("/api/simulate", {"seed": -0.0}),
        ("/api/pass", {"pass_point": [-0.0, -0.0]}),
        ("/api/plan", {"radii": -0.0, "angles": -0.0}),
        ("/api/grade_map", {"nx": 2, "ny": 2}),
    ],
)
def test_minus_zero_is_accepted_wherever_zero_is(
    client: TestClient, path: str, extra: dict[str, Any]
) -> None:
    sc = scene()
    sc["team"][0] = {**sc["team"][0], "x": -0.0, "y": -0.0}
    body: dict[str, Any] = {"scenario": sc, **extra}
    if path in ("/api/simulate", "/api/pass"):
        body["receiver"] = int(sc["team"][1]["id"])
    r = client.post(path, json=body)
    assert r.status_code == 200, r.text


def test_library_kick_error_minus_zero_and_negative() -> None:
    s = fuzzypass.random_scenario(6)
    best = fuzzypass.plan(s).best
    out = fuzzypass.simulate.simulate_pass(s, best.receiver, best.pass_point, 3, kick_sigma_deg=-0.0)
    assert out.to_dict()["kick_error_deg"] == 0.0
    batch = SceneBatch.of([s])
    system = fuzzypass.load_system("paper")
    sit = Situation.draw(batch, system, kicks=4, rng=1, kick_sigma_deg=-0.0)
    assert sit.errors.tolist() == [[0.0] * 4]
    with pytest.raises(ValueError, match="kick_sigma_deg"):
        Situation.draw(batch, system, kicks=4, rng=1, kick_sigma_deg=-1.0)
    with pytest.raises(ValueError, match="kick_sigma_deg"):
        Situation.draw(batch, system, kicks=4, rng=1, kick_sigma_deg=float("nan"))


def test_docs_get_an_openapi_30_description_the_packaged_ui_reads(client: TestClient) -> None:
    ref = client.get("/openapi.json").json()
    doc = client.get("/openapi-3.0.json").json()
    assert ref["openapi"].startswith("3.1") and doc["openapi"] == "3.0.3"
    text = json.dumps(doc)
    assert '"type": "null"' not in text and "prefixItems" not in text
    assert set(doc["paths"]) == set(ref["paths"])
    assert "/openapi-3.0.json" in client.get("/docs").text
