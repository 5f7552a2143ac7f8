"""The ``fuzzypass`` command line.

Every user error (a bad file, a bad value) ends with one line on standard
error naming the file, the line where there is one, and the problem, and exit
status 2; never a traceback.

Example:
    >>> import io
    >>> main(["fis", "eval", "paper", "-"], stdin=io.StringIO("11 3 2 3\\n"))
    14.637362637362637
    0
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from typing import TextIO

import numpy as np
from numpy.typing import NDArray

from fuzzypass.fuzzy import (
    BUILTIN_SYSTEMS,
    COMPAT_MODES,
    FisFormatError,
    FuzzySystem,
    SystemError_,
    explain,
    infer,
    load_system,
)

__all__ = ["UsageError", "main", "read_matrix"]

MAX_MATRIX_BYTES = 512 << 20


class UsageError(Exception):
    """A user error: printed as one line, exit status 2."""


def _open_text(path: str, stdin: TextIO) -> str:
    if path == "-":
        return stdin.read()
    try:
        size = os.path.getsize(path)
        if size > MAX_MATRIX_BYTES:
            raise UsageError(f"{path}: file is too large ({size} bytes)")
        with open(path, encoding="utf-8", errors="strict") as fh:
            return fh.read()
    except UnicodeDecodeError as exc:
        raise UsageError(f"{path}: not a text file ({exc.reason})") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read ({exc.strerror or exc})") from None


def read_matrix(text: str, columns: int, source: str = "<input>") -> NDArray[np.float64]:
    """Parse a whitespace-separated matrix the way Octave's ``load`` reads one.

    ``%`` and ``#`` start comments; commas also separate values; blank lines
    are skipped. Every row must have ``columns`` values.

    Args:
        text: The matrix text.
        columns: Expected values per row.
        source: Name for error messages.

    Returns:
        (N, columns) array.

    Raises:
        UsageError: Naming the line and the problem.

    Example:
        >>> read_matrix("1 2\\n% note\\n3,4\\n", 2)
        array([[1., 2.],
               [3., 4.]])
    """
    cleaned = text
    if "%" in cleaned or "#" in cleaned or "," in cleaned:
        out_lines = []
        for line in cleaned.splitlines():
            for mark in "%#":
                cut = line.find(mark)
                if cut >= 0:
                    line = line[:cut]
            out_lines.append(line.replace(",", " "))
        cleaned = "\n".join(out_lines)
    lines = cleaned.split("\n")
    tokens = cleaned.split()
    try:
        flat = np.array(tokens, dtype=float)
    except ValueError:
        flat = None
    if flat is not None and flat.size % columns == 0:
        counts_ok = all(len(line.split()) in (0, columns) for line in lines) if columns > 1 else True
        if counts_ok:
            return flat.reshape(-1, columns)
    # Slow path, only to name the offending line.
    for no, line in enumerate(lines, start=1):
        parts = line.split()
        if not parts:
            continue
        for p in parts:
            try:
                float(p)
            except ValueError:
                raise UsageError(f"{source}, line {no}: {p!r} is not a number") from None
        if len(parts) != columns:
            raise UsageError(
                f"{source}, line {no}: expected {columns} values (one per input), got {len(parts)}"
            )
    raise UsageError(f"{source}: could not read the matrix")


def _system(arg: str, compat: str = "matlab") -> FuzzySystem:
    try:
        return load_system(arg, compat=compat)
    except FisFormatError as exc:
        raise UsageError(str(exc)) from None
    except SystemError_ as exc:
        raise UsageError(f"{arg}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{arg}: cannot read ({exc.strerror or exc})") from None


def _fmt(v: float) -> str:
    return repr(float(v))


def _cmd_fis_eval(args: argparse.Namespace, out: TextIO, stdin: TextIO) -> int:
    system = _system(args.system, args.compat)
    if args.points is not None and args.points < 2:
        raise UsageError(f"--points must be at least 2, got {args.points}")
    name = "<stdin>" if args.inputs == "-" else args.inputs
    x = read_matrix(_open_text(args.inputs, stdin), system.n_inputs, name)
    y = infer(system, x, compat=args.compat, points=args.points).outputs
    if y.size:
        text = "\n".join(" ".join(map(_fmt, row)) for row in y.tolist())
        out.write(text + "\n")
    return 0


def _cmd_fis_show(args: argparse.Namespace, out: TextIO, stdin: TextIO) -> int:
    out.write(_system(args.system, args.compat).describe() + "\n")
    return 0


def _bar(v: float, width: int = 20) -> str:
    n = int(round(max(0.0, min(1.0, v)) * width))
    return "#" * n + "." * (width - n)


def _cmd_fis_explain(args: argparse.Namespace, out: TextIO, stdin: TextIO) -> int:
    system = _system(args.system, args.compat)
    if len(args.values) != system.n_inputs:
        names = ", ".join(v.name for v in system.inputs)
        raise UsageError(
            f"{args.system}: expected {system.n_inputs} input values ({names}), got {len(args.values)}"
        )
    try:
        row = np.array([float(v) for v in args.values])
    except ValueError:
        raise UsageError(f"input values must be numbers, got {' '.join(args.values)}") from None
    e = explain(system, row, compat=args.compat, points=args.points)
    w = out.write
    w(f"System {system.name!r} ({system.type}, {len(system.rules)} rules, compat={args.compat})\n\n")
    w("Inputs and membership degrees:\n")
    for var, value, deg in zip(system.inputs, e.inputs, e.degrees, strict=True):
        sets = "  ".join(f"{t.name}={d:.4f}" for t, d in zip(var.terms, deg, strict=True))
        w(f"  {var.name:<18} {value:>10.4g}   {sets}\n")
    fired = np.flatnonzero(e.firing > 0)
    w(f"\nRules that fired ({fired.size} of {len(system.rules)}):\n")
    for r in fired[np.argsort(-e.firing[fired], kind="stable")]:
        w(f"  {r + 1:>3}. {e.firing[r]:.4f} {_bar(e.firing[r])}  {system.rules[r].describe(system)}\n")
    w("\nOutputs:\n")
    for o, var in enumerate(system.outputs):
        note = "  (no rule fired)" if e.nothing_fired[o] else ""
        w(f"  {var.name} = {_fmt(e.outputs[o])}{note}\n")
        if e.aggregated[o].size:
            w(f"  aggregated set: {_sparkline(e.aggregated[o])}  [{var.range[0]:g} .. {var.range[1]:g}]\n")
    return 0


def _sparkline(curve: NDArray[np.float64], width: int = 50) -> str:
    marks = " .:-=+*#%@"
    idx = np.linspace(0, curve.size - 1, width).round().astype(int)
    vals = np.clip(curve[idx], 0.0, 1.0)
    return "".join(marks[int(round(v * (len(marks) - 1)))] for v in vals)


def _add_compat(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--compat",
        choices=sorted(COMPAT_MODES),
        default="matlab",
        help="whose conventions to follow (default: matlab)",
    )
    p.add_argument("--points", type=int, default=None, help="output samples (default: the mode's)")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{self.prog}: {message}")


Handler = Callable[[argparse.Namespace, TextIO, TextIO], int]
_EXTRA_COMMANDS: list[Callable[[argparse._SubParsersAction[_Parser]], None]] = []


def _build_parser() -> _Parser:
    parser = _Parser(prog="fuzzypass", description="Pass decisions for robot soccer with fuzzy logic.")
    from fuzzypass import __version__

    parser.add_argument("--version", action="version", version=f"fuzzypass {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    fis = sub.add_parser("fis", help="evaluate, show and explain MATLAB .fis systems")
    fis_sub = fis.add_subparsers(dest="fis_command", required=True, parser_class=_Parser)
    system_help = f"a .fis file, or a shipped system: {', '.join(BUILTIN_SYSTEMS)}"

    p = fis_sub.add_parser("eval", help="evaluate a matrix of inputs, one row per line")
    p.add_argument("system", help=system_help)
    p.add_argument("inputs", help="whitespace-separated matrix file, or - for standard input")
    _add_compat(p)
    p.set_defaults(handler=_cmd_fis_eval)

    p = fis_sub.add_parser("show", help="variables, sets and rules in words")
    p.add_argument("system", help=system_help)
    p.add_argument("--compat", choices=sorted(COMPAT_MODES), default="matlab")
    p.set_defaults(handler=_cmd_fis_show)

    p = fis_sub.add_parser("explain", help="which rules fire for one input row, and why")
    p.add_argument("system", help=system_help)
    p.add_argument("values", nargs="+", help="one value per input")
    _add_compat(p)
    p.set_defaults(handler=_cmd_fis_explain)

    for add in _EXTRA_COMMANDS:
        add(sub)
    return parser


def main(
    argv: Sequence[str] | None = None,
    *,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
    stdin: TextIO | None = None,
) -> int:
    """Run the command line; returns the exit status (0 ok, 2 user error).

    Args:
        argv: Arguments without the program name (default: ``sys.argv[1:]``).
        stdout, stderr, stdin: Streams (default: the process's).
    """
    from fuzzypass.memory import keep_freed_memory

    keep_freed_memory()
    out = stdout or sys.stdout
    err = stderr or sys.stderr
    inp = stdin or sys.stdin
    try:
        args = _build_parser().parse_args(list(sys.argv[1:] if argv is None else argv))
        handler: Handler = args.handler
        return handler(args, out, inp)
    except UsageError as exc:
        err.write(f"fuzzypass: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        err.write("fuzzypass: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    except SystemExit as exc:  # --help / --version
        return int(exc.code or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

