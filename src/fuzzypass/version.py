"""The version of fuzzypass: ``fuzzypass.__version__``, ``fuzzypass --version`` and the API's docs.

Kept in a module of its own, at the base of the layers, so that the command
line and the server read it without importing the public API above them.

Example:
    >>> __version__
    '0.1.0'
"""

from __future__ import annotations

__all__ = ["__version__"]

__version__ = "0.1.0"
