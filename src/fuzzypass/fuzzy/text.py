"""How pieces of a fuzzy system are written in messages and ``.fis`` files.

Example:
    >>> show_text("trimf"), number_text(3.0), number_text(1 / 3)
    ("'trimf'", '3', '0.3333333333333333')
"""

from __future__ import annotations

__all__ = ["number_text", "show_text"]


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
