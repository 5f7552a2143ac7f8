"""ASGI middleware of the server: security headers, the Host allow-list, the body limit, the session cookie.

Example:
    >>> async def app(scope, receive, send):
    ...     pass
    >>> BodyLimit(app, limit=10).limit
    10
    >>> host_name("[::1]:8000"), host_name("LocalHost.:80"), host_name("a:b:c")
    ('::1', 'localhost', None)
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import ipaddress
import re
import secrets
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from typing import Any

from fastapi.responses import JSONResponse

__all__ = [
    "COOKIE",
    "COOKIE_MAX_AGE",
    "DEFAULT_HOSTS",
    "DOCS_CSP",
    "MAX_BODY",
    "PAGE_CSP",
    "SECURITY_HEADERS",
    "BodyLimit",
    "HostAllowList",
    "SecurityHeaders",
    "SessionCookie",
    "cookie_name",
    "csp_with_inline_scripts",
    "host_name",
]

#: Largest request body accepted (bytes); larger ones get 413.
MAX_BODY = 1 << 20
#: The session cookie's name, before ``_<port>`` (see :func:`cookie_name`).
COOKIE = "fuzzypass_session"
#: How long a browser keeps its session cookie (seconds; sessions themselves live in memory).
COOKIE_MAX_AGE = 30 * 24 * 3600
#: Host names every server answers to, whatever else is allowed (loopback only).
DEFAULT_HOSTS = ("localhost", "127.0.0.1", "::1")

#: The Content-Security-Policy of every answer: the page's scripts and styles come from
#: ``/static`` only; images may also be ``data:`` URLs (the heatmap is a canvas's PNG).
PAGE_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'"
)
#: The policy of ``/docs`` (Swagger UI): its own start-up script by hash, and inline styles.
DOCS_CSP = (
    "default-src 'self'; script-src 'self' {hashes}; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; connect-src 'self'; object-src 'none'; base-uri 'none'; "
    "form-action 'self'; frame-ancestors 'none'"
)
#: Headers added to every answer that does not set them itself.
SECURITY_HEADERS = (
    ("content-security-policy", PAGE_CSP),
    ("x-frame-options", "DENY"),
    ("x-content-type-options", "nosniff"),
    ("referrer-policy", "no-referrer"),
    ("cross-origin-opener-policy", "same-origin"),
    ("cross-origin-resource-policy", "same-origin"),
)

_TOKEN = 32  # hex digits of a session id (128 random bits)
_SIG = 32  # hex digits of its signature (128 bits of HMAC-SHA256)
_HEX = frozenset("0123456789abcdef")
_PORT = re.compile(r"[0-9]*")
_INLINE_SCRIPT = re.compile(r"<script>(.*?)</script>", re.DOTALL)

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


def host_name(value: str) -> str | None:
    """The host of a ``Host`` header, lower-case, with no port, brackets or final dot (``None``: malformed).

    Example:
        >>> host_name("127.0.0.1:8000"), host_name("[::1]"), host_name("evil.example"), host_name(":80")
        ('127.0.0.1', '::1', 'evil.example', None)
    """
    value = value.strip().lower()
    if value.startswith("["):
        name, bracket, port = value[1:].partition("]")
        if not bracket or (port and not port.startswith(":")):
            return None
        port = port[1:]
    elif value.count(":") > 1:
        return None  # an IPv6 address must be in brackets
    else:
        name, _, port = value.partition(":")
    if not _PORT.fullmatch(port):
        return None
    if name.endswith("."):
        name = name[:-1]
    return name or None


def _plain_host(name: str) -> str:
    """An allowed name as :func:`host_name` gives it (``[::1]`` -> ``::1``)."""
    name = name.strip().lower()
    if name.startswith("[") and name.endswith("]"):
        name = name[1:-1]
    return name[:-1] if name.endswith(".") else name


def cookie_name(scope: Scope) -> str:
    """The session cookie's name for the server that received ``scope``: ``fuzzypass_session_<port>``.

    Example:
        >>> cookie_name({"server": ("127.0.0.1", 8000)}), cookie_name({"server": None})
        ('fuzzypass_session_8000', 'fuzzypass_session')
    """
    server = scope.get("server")
    if server and len(server) > 1 and server[1] is not None:
        return f"{COOKIE}_{int(server[1])}"
    return COOKIE


def csp_with_inline_scripts(html: str) -> str:
    """:data:`DOCS_CSP` allowing exactly the inline ``<script>`` blocks of ``html`` (by SHA-256).

    Example:
        >>> csp_with_inline_scripts("<script>go()</script>").split("; ")[1]
        "script-src 'self' 'sha256-5KYv+PUboo5h+0+YAtGRPbwv5d/QxzHslP4YGnUaxRw='"
    """
    hashes = sorted(
        {
            "'sha256-" + base64.b64encode(hashlib.sha256(s.encode("utf-8")).digest()).decode() + "'"
            for s in _INLINE_SCRIPT.findall(html)
        }
    )
    return DOCS_CSP.format(hashes=" ".join(hashes)).replace("'self' ;", "'self';")


class SecurityHeaders:
    """ASGI middleware: add :data:`SECURITY_HEADERS` to every answer (a route may set its own CSP)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass the request on, adding the headers the answer does not set."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", []))
                have = {bytes(k).lower() for k, _ in headers}
                headers += [(k.encode(), v.encode()) for k, v in SECURITY_HEADERS if k.encode() not in have]
                message["headers"] = headers
            await send(message)

        await self.app(scope, receive, send_with_headers)


class HostAllowList:
    """ASGI middleware: answer 400 to a request whose ``Host`` is not a name of this server.

    That stops DNS rebinding: a page on another site that makes its name point
    to this server still sends its own name. Allowed are :data:`DEFAULT_HOSTS`,
    the address the connection came in on (the bound address), and ``extra``.
    ``"*"`` in ``extra`` allows any name; the wildcard bind addresses ``0.0.0.0``
    and ``::`` in ``extra`` are ignored.

    Example:
        >>> async def app(scope, receive, send):
        ...     pass
        >>> sorted(HostAllowList(app, ["Example.org", "[fe80::1]", "0.0.0.0"]).allowed)
        ['127.0.0.1', '::1', 'example.org', 'fe80::1', 'localhost']
    """

    def __init__(self, app: ASGIApp, extra: Iterable[str] = ()) -> None:
        self.app = app
        names = {_plain_host(n) for n in extra}
        self.any = "*" in names
        # a wildcard bind address is not a name: a page could reach 0.0.0.0 from any site
        self.allowed = frozenset(names - {"*", "", "0.0.0.0", "::"}) | frozenset(DEFAULT_HOSTS)

    def allows(self, scope: Scope) -> tuple[bool, str | None]:
        """Whether the request may go on, and its host name (``None``: missing or malformed)."""
        raw = None
        for key, value in scope.get("headers", []):
            if key == b"host":
                raw = value.decode("latin-1")
                break
        name = host_name(raw) if raw is not None else None
        if self.any:
            return True, name
        if name is None:
            return False, None
        if name in self.allowed:
            return True, name
        server = scope.get("server")
        if server and server[0]:
            bound = _plain_host(str(server[0]))
            if name == bound:
                return True, name
            try:
                mapped = ipaddress.ip_address(bound)
            except ValueError:
                return False, name
            v4 = getattr(mapped, "ipv4_mapped", None)
            if v4 is not None and name == str(v4):
                return True, name
        return False, name

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass the request on, or answer 400 naming the refused host."""
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        ok, name = self.allows(scope)
        if ok:
            await self.app(scope, receive, send)
            return
        if scope["type"] == "websocket":
            await send({"type": "websocket.close", "code": 1008})
            return
        shown = "missing or malformed" if name is None else repr(name[:100])
        detail = f"Host header {shown}: this server answers only to its own names (DNS rebinding guard)"
        await JSONResponse({"detail": detail}, status_code=400)(scope, receive, send)


class BodyLimit:
    """ASGI middleware: refuse request bodies over ``limit`` bytes with 413, streamed or not."""

    def __init__(self, app: ASGIApp, limit: int = MAX_BODY) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass the request on, or answer 413 once its body passes the limit."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for name, value in scope.get("headers", []):
            if name == b"content-length":
                try:
                    too_big = int(value) > self.limit
                except ValueError:
                    too_big = True
                if too_big:
                    await self._refuse(scope, receive, send)
                    return
        seen = 0

        async def limited() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    raise _TooLarge
            return message

        try:
            await self.app(scope, limited, send)
        except _TooLarge:
            await self._refuse(scope, receive, send)

    async def _refuse(self, scope: Scope, receive: Receive, send: Send) -> None:
        resp = JSONResponse({"detail": f"request body is larger than {self.limit} bytes"}, status_code=413)
        await resp(scope, receive, send)


class _TooLarge(Exception):
    pass


class SessionCookie:
    """ASGI middleware: give every browser a server-issued session id in a cookie (``request.state.sid``).

    A session id is a random token signed with the server's secret (HMAC-SHA256,
    made when the app starts): an id the server did not issue, forged or from
    an earlier run, gets a fresh session and a new cookie, so a client cannot
    choose its own (no session fixation). The cookie is ``HttpOnly``,
    ``SameSite=Strict``, ``Path=/``, and its name carries the server's port
    (browsers share cookies across the ports of one host).

    Example:
        >>> mw = SessionCookie(lambda scope, receive, send: None, secret=b"k" * 32)
        >>> value = mw.issue()
        >>> tampered = value[:-1] + ("1" if value[-1] == "0" else "0")
        >>> mw.verify(value) == value[:32], mw.verify(tampered), mw.verify("abc")
        (True, None, None)
    """

    def __init__(self, app: ASGIApp, secret: bytes | None = None) -> None:
        self.app = app
        self._secret = secret if secret is not None else secrets.token_bytes(32)

    def _sign(self, token: str) -> str:
        return hmac.new(self._secret, token.encode("ascii"), hashlib.sha256).hexdigest()[:_SIG]

    def issue(self) -> str:
        """A new cookie value: a random token (the session id) and its signature, in hex."""
        token = secrets.token_hex(_TOKEN // 2)
        return token + self._sign(token)

    def verify(self, value: str) -> str | None:
        """The session id of a cookie value this server issued, else ``None``."""
        if len(value) != _TOKEN + _SIG or not all(c in _HEX for c in value):
            return None
        token, sig = value[:_TOKEN], value[_TOKEN:]
        return token if hmac.compare_digest(sig, self._sign(token)) else None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass the request on with its session id, setting the cookie on a new session."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        name = cookie_name(scope)
        sid = None
        for key, value in scope.get("headers", []):
            if key == b"cookie":
                for part in value.decode("latin-1").split(";"):
                    k, _, v = part.strip().partition("=")
                    if k == name and sid is None:
                        sid = self.verify(v.strip())
        fresh = None
        if sid is None:
            fresh = self.issue()
            sid = fresh[:_TOKEN]
        scope.setdefault("state", {})["sid"] = sid

        async def send_with_cookie(message: Message) -> None:
            if fresh is not None and message["type"] == "http.response.start":
                cookie = f"{name}={fresh}; Path=/; Max-Age={COOKIE_MAX_AGE}; HttpOnly; SameSite=Strict"
                message["headers"] = [*message.get("headers", []), (b"set-cookie", cookie.encode())]
            await send(message)

        await self.app(scope, receive, send_with_cookie)
