"""How pieces of a fuzzy system are written in messages and ``.fis`` files.

Example:
    >>> show_text("trimf"), number_text(3.0), number_text(1 / 3)
    ("'trimf'", '3', '0.3333333333333333')
"""

from __future__ import annotations

import re

__all__ = ["number_text", "printable", "show_text"]

# C0 controls but tab and newline, DEL, C1 controls (CSI 0x9b among them), and the
# Unicode marks that reorder or hide text on a terminal (bidi overrides and isolates).
_MARKS = "\x0b-\x1f\x7f-\x9f\u200e\u200f\u202a-\u202e\u2066-\u2069"
_CONTROL = re.compile(f"[\x00-\x08{_MARKS}]")
_CONTROL_OR_NEWLINE = re.compile(f"[\x00-\x08\n{_MARKS}]")


def _escape(m: re.Match[str]) -> str:
    c = ord(m.group())
    return f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}"


def printable(text: str, *, one_line: bool = False) -> str:
    r"""Text safe for a terminal: control characters (ESC among them) become visible escapes.

    Tabs and newlines stay; every other C0 or C1 control, DEL and the Unicode
    direction marks are written as ``\xNN`` / ``\uNNNN``, so a name in a user's
    file cannot move the cursor, recolour or clear the terminal. With
    ``one_line``, newlines are escaped too (a message stays one line).

    Example:
        >>> print(printable("red\x1b[31m\tok\u202e"))
        red\x1b[31m	ok\u202e
        >>> printable("a\nb", one_line=True)
        'a\\x0ab'
    """
    pattern = _CONTROL_OR_NEWLINE if one_line else _CONTROL
    return pattern.sub(_escape, text) if pattern.search(text) else text


def show_text(text: str) -> str:
    """Quote a piece of a file (or a name) for a message, cut short if long.

    Example:
        >>> show_text("x" * 70)
        "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...'"
    """
    return repr(text if len(text) <= 60 else text[:57] + "...")


def number_text(x: float) -> str:
    """A number as the shortest text that reads back exactly (``3``, not ``3.0``).

    Example:
        >>> number_text(-2.0), number_text(0.1), number_text(1e16), number_text(float("nan"))
        ('-2', '0.1', '1e+16', 'nan')
    """
    f = float(x)
    if f.is_integer() and abs(f) < 1e16:
        return str(int(f))
    return repr(f)
