"""Write docs/ssl.proto: fuzzypass's schema of the SSL messages as .proto text.

Run: ``.venv/bin/python scripts/ssl_proto.py`` (needs the ``ssl`` extra); ``--check`` only
compares and exits 1 when docs/ssl.proto is out of date.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fuzzypass.util import atomic_write
from fuzzypass.world.sources.ssl_schema import proto_text

TARGET = Path(__file__).resolve().parent.parent / "docs" / "ssl.proto"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only check that the file is up to date")
    parser.add_argument("--out", type=Path, default=TARGET, help=f"where to write (default {TARGET})")
    args = parser.parse_args(argv)
    text = proto_text()
    if args.check:
        current = args.out.read_text(encoding="utf-8") if args.out.exists() else ""
        if current != text:
            print(f"{args.out} is out of date: run scripts/ssl_proto.py", file=sys.stderr)
            return 1
        return 0
    atomic_write(args.out, text)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
