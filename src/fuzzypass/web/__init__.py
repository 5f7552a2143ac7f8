"""The browser simulation page (``fuzzypass serve``; needs the ``web`` extra).

Example:
    >>> from fuzzypass.web import create_app  # doctest: +SKIP
"""

from __future__ import annotations

try:
    from fuzzypass.web.app import MAX_BODY, create_app, serve
except ImportError as exc:  # pragma: no cover - depends on the environment
    raise ImportError(
        f"the simulator page needs the web extra: pip install 'fuzzypass[web]' ({exc})"
    ) from None

__all__ = ["MAX_BODY", "create_app", "serve"]
