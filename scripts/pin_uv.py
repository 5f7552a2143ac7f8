"""Write requirements/uv.txt: the uv that the Makefile installs, one version with every wheel's hash.

The Makefile installs uv with ``pip --require-hashes -r requirements/uv.txt`` into ``.tools``, and
uv then installs everything else from ``uv.lock``. Refresh uv on purpose, like the lock:

    python3 scripts/pin_uv.py 0.13.15      # then `make clean test` and commit both
"""

from __future__ import annotations

import argparse
import json
import sys
import urllib.request
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "requirements" / "uv.txt"
INDEX = "https://pypi.org/simple/uv/"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("version", help="the uv release to pin, e.g. 0.13.15")
    args = ap.parse_args()
    req = urllib.request.Request(INDEX, headers={"Accept": "application/vnd.pypi.simple.v1+json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        files = json.load(r)["files"]
    prefix = f"uv-{args.version}-"
    hashes = sorted(f["hashes"]["sha256"] for f in files if f["filename"].startswith(prefix))
    if not hashes:
        print(f"pin_uv: no files of uv {args.version} on {INDEX}", file=sys.stderr)
        return 2
    lines = [f"# uv for the Makefile (scripts/pin_uv.py {args.version}); every file of the release"]
    lines.append(f"uv=={args.version} \\")
    lines += [f"    --hash=sha256:{h} \\" for h in hashes[:-1]] + [f"    --hash=sha256:{hashes[-1]}"]
    OUT.write_text("\n".join(lines) + "\n")
    print(f"{OUT}: uv {args.version}, {len(hashes)} hashes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
