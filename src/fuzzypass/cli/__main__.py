"""``python -m fuzzypass.cli``: the ``fuzzypass`` command."""

from __future__ import annotations

import sys

from fuzzypass.cli import main

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
