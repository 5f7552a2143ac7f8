r"""``fuzzypass fis eval``, ``fis show`` and ``fis explain``: fuzzy systems on their own.

``fis eval`` streams its input: it reads, evaluates and writes pieces of about
:data:`EVAL_CHUNK_CHARS` characters (on worker processes when there are enough
of them), so its memory does not grow with the input. None of these commands
imports the planner or the simulator.

Example:
    >>> import io, sys
    >>> from fuzzypass.cli.options import CommandParser, Streams
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_fis_parser(sub)
    >>> args = sub.choices["fis"].parse_args(["eval", "paper", "-"])
    >>> args.handler(args, Streams(sys.stdout, sys.stderr, io.StringIO("11 3 2 3\n")))
    14.637362637362637
    0
"""

from __future__ import annotations

import argparse
import contextlib
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzypass.cli.options import CommandParser, Streams, UsageError, add_jobs, int_in
from fuzzypass.cli.pass_systems import read_system
from fuzzypass.fuzzy import BUILTIN_SYSTEMS, COMPAT_MODES, FisFormatError, FuzzySystem, explain, infer
from fuzzypass.fuzzy.compat import FL_EPS
from fuzzypass.fuzzy.file_format import MAX_BYTES, FisFormatWarning
from fuzzypass.fuzzy.fll_network import FllNetwork
from fuzzypass.fuzzy.text import printable
from fuzzypass.fuzzy.type2 import Type2System, evaluate_interval, firing_interval, input_degrees
from fuzzypass.fuzzy.type2 import evaluate as evaluate_type2
from fuzzypass.matrix_text import MatrixError, format_matrix, matrix_chunks
from fuzzypass.matrix_text import read_matrix as parse_matrix
from fuzzypass.parallel import WorkerError, ordered_map

__all__ = ["add_fis_parser", "read_matrix"]

EVAL_CHUNK_CHARS = 1 << 20
"""``fis eval`` reads, evaluates and writes its input in pieces of about this many characters."""
EVAL_PARALLEL_PIECES = 4
"""Fewest pieces of ``fis eval`` input worth the worker processes (about 50,000 rows of 4 values)."""
MAX_POINTS = 100_000
"""Most output samples of ``fis eval`` / ``fis explain``."""
MAX_RULE_SAMPLES = 10_000_000
"""Most rules x output samples (the size of the curves ``fis`` computes)."""


def read_matrix(text: str, columns: int, source: str = "<input>", first_line: int = 1) -> NDArray[np.float64]:
    r""":func:`fuzzypass.matrix_text.read_matrix`, its errors as a :class:`UsageError` (exit status 2).

    Example:
        >>> read_matrix("1 2\n% note\n3,4\n", 2)
        array([[1., 2.],
               [3., 4.]])
    """
    try:
        return parse_matrix(text, columns, source, first_line)
    except MatrixError as exc:
        raise UsageError(str(exc)) from None


def _read_system(args: argparse.Namespace, io: Streams) -> FuzzySystem:
    """The system of ``args.system``; what the reader warns about on stderr, or refused with ``--strict``.

    Example:
        >>> import io, sys
        >>> args = argparse.Namespace(system="paper", compat=None, strict=True)
        >>> _read_system(args, Streams(sys.stdout, sys.stderr, io.StringIO())).n_inputs
        4
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FisFormatWarning)
        system = read_system(args.system, _compat_of(args))
    for w in caught:
        if isinstance(w.message, FisFormatWarning):
            if args.strict:
                raise UsageError(f"{w.message.error} (--strict)")
            io.err.write(printable(f"fuzzypass: warning: {w.message}", one_line=True) + "\n")
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return system


def _compat_of(args: argparse.Namespace) -> str:
    """``--compat``, or by the file: fuzzylite's conventions for a ``.fll`` file, MATLAB's otherwise."""
    if args.compat is None:
        from fuzzypass.fuzzy import format_of

        args.compat = "fuzzylite" if format_of(args.system) == "fll" else "matlab"
    return str(args.compat)


def _points(arg: str, points: int | None) -> int | None:
    """``--points``, or else a ``.fll`` file's defuzzifier resolution (``None``: the mode's default)."""
    if points is not None or not arg.lower().endswith(".fll"):
        return points
    from fuzzypass.fuzzy import fll

    try:
        return fll.read(fll.load_text(arg), source=arg).resolution
    except (FisFormatError, OSError) as exc:  # read once already: only a file changed since
        raise UsageError(f"{arg}: {exc}") from None


def _check_samples(name: str, system: FuzzySystem, points: int | None) -> None:
    samples = points if points is not None else 101
    if system.type == "mamdani" and len(system.rules) * samples > MAX_RULE_SAMPLES:
        raise UsageError(
            f"{name}: {len(system.rules)} rules x {samples} output samples is more than {MAX_RULE_SAMPLES}; "
            "use fewer --points"
        )


_EVAL: dict[str, Any] = {}
"""What every piece of a ``fis eval`` run shares (set in each worker by :func:`_eval_setup`)."""


def _eval_setup(settings: dict[str, Any]) -> None:
    _EVAL.clear()
    _EVAL.update(settings)


def _eval_piece(piece: tuple[str, int]) -> str:
    """The output text of one piece of a ``fis eval`` input (its text and its first line number)."""
    text, first_line = piece
    s = _EVAL
    x = parse_matrix(text, s["system"].n_inputs, s["source"], first_line)
    if isinstance(s["system"], Type2System):
        return format_matrix(evaluate_type2(s["system"], x, points=s["points"] or 101))
    return format_matrix(infer(s["system"], x, compat=s["compat"], points=s["points"]).outputs)


def _type2_of(args: argparse.Namespace, io: Streams) -> Type2System | None:
    """The type-2 system of a ``.fis`` file ``args.system`` (``None``: not a type-2 file)."""
    path = Path(args.system)
    if path.suffix.lower() != ".fis" or not path.is_file():
        return None
    from fuzzypass.fuzzy import type2_fis

    try:
        if not type2_fis.is_type2(path.read_text(encoding="utf-8", errors="replace")[:MAX_BYTES]):
            return None
        if args.compat not in (None, "matlab"):
            raise UsageError(f"{args.system}: a type-2 system is evaluated as MATLAB does (--compat matlab)")
        args.compat = "matlab"
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", FisFormatWarning)
            system = type2_fis.load(path, strict=args.strict)
    except FisFormatError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"{args.system}: cannot read ({exc.strerror or exc})") from None
    for w in caught:
        io.err.write(printable(f"fuzzypass: warning: {w.message}", one_line=True) + "\n")
    return system


def _type2_text(system: Type2System, row: NDArray[np.float64] | None, points: int) -> str:
    """``fis show`` (no row) or ``fis explain`` (a row) of a type-2 system: the interval firing."""
    out = [system.upper.describe(), f"  interval type-2: TypeReductionMethod={system.type_reduction}"]
    for role, variables, table in (
        ("input", system.inputs, system.input_lowers),
        ("output", system.outputs, system.output_lowers),
    ):
        for var, lowers in zip(variables, table, strict=False):
            sets = ", ".join(
                f"{t.name} scale {lw.scale:g} lag {' '.join(f'{v:g}' for v in lw.lag)}"
                for t, lw in zip(var.terms, lowers, strict=True)
            )
            out.append(f"  lower MFs of {role} {var.name}: {sets}")
    if row is None:
        return "\n".join(out) + "\n"
    out.append("\nInputs and membership degrees [lower, upper]:")
    for var, value, (lo, up) in zip(system.inputs, row, input_degrees(system, row[None, :]), strict=True):
        sets = "  ".join(f"{t.name}=[{lo[k, 0]:.4f}, {up[k, 0]:.4f}]" for k, t in enumerate(var.terms))
        out.append(f"  {var.name:<18} {value:>10.4g}   {sets}")
    f_lo, f_up = firing_interval(system, row[None, :])
    fired = np.flatnonzero(f_up[:, 0] > 0)
    out.append(f"\nRules that fired, firing interval [lower, upper] ({fired.size} of {len(system.rules)}):")
    for r in fired[np.argsort(-f_up[fired, 0], kind="stable")]:
        rule = system.rules[r].describe(system.upper)
        out.append(f"  {r + 1:>3}. [{f_lo[r, 0]:.4f}, {f_up[r, 0]:.4f}] {_bar(f_up[r, 0])}  {rule}")
    result = evaluate_interval(system, row[None, :], points=points)
    out.append("\nOutputs (the average of the type-reduced interval):")
    for o, var in enumerate(system.outputs):
        y_l, y_r = float(result.y_l[0, o]), float(result.y_r[0, o])
        out.append(f"  {var.name} = {float(result.y[0, o])!r}  [y_l, y_r] = [{y_l!r}, {y_r!r}]")
    return "\n".join(out) + "\n"


def _network_of(arg: str) -> FllNetwork | None:
    """The engine of rule blocks a ``.fll`` file holds, ``None`` for anything else (or a file not read)."""
    if not arg.lower().endswith(".fll"):
        return None
    from fuzzypass.fuzzy import fll

    try:
        return fll.read(fll.load_text(arg), source=arg).network
    except (FisFormatError, OSError, UnicodeDecodeError):
        return None  # read_system says what is wrong


def _eval_network(args: argparse.Namespace, io: Streams, network: FllNetwork) -> int:
    """``fis eval`` of an engine of rule blocks: its pieces in order, each output's last value carried on.

    With ``lock-previous`` a row's outputs depend on the rows before it (as in the fuzzylite CLI,
    which keeps one engine for a table), so the pieces are evaluated one after the other here.
    """
    if args.compat not in (None, "fuzzylite"):
        raise UsageError(
            f"{args.system}: an engine of rule blocks is evaluated as fuzzylite does (--compat fuzzylite)"
        )
    if args.points is not None:
        raise UsageError(
            f"{args.system}: --points does not apply to an engine of rule blocks (each output "
            "keeps its own resolution)"
        )
    name = "<stdin>" if args.inputs == "-" else args.inputs
    previous = None
    with contextlib.ExitStack() as stack, _input_errors(name):
        stream = io.inp if args.inputs == "-" else stack.enter_context(open(args.inputs, encoding="utf-8"))
        for text, first_line in matrix_chunks(stream, name, EVAL_CHUNK_CHARS):
            x = parse_matrix(text, len(network.inputs), name, first_line)
            y, previous = network.evaluate(x, previous)
            if y.size:
                io.out.write(format_matrix(y))
    return 0


@contextlib.contextmanager
def _input_errors(name: str) -> Iterator[None]:
    """``fis eval``'s input problems as a :class:`UsageError` naming the input."""
    try:
        yield
    except MatrixError as exc:
        raise UsageError(str(exc)) from None
    except WorkerError as exc:
        raise UsageError(f"{name}: {exc}") from None
    except UnicodeDecodeError as exc:
        raise UsageError(f"{name}: not a text file ({exc.reason})") from None
    except OSError as exc:
        if isinstance(exc, BrokenPipeError):
            raise
        raise UsageError(f"{name}: cannot read ({exc.strerror or exc})") from None


def _cmd_fis_eval(args: argparse.Namespace, io: Streams) -> int:
    network = _network_of(args.system)
    if network is not None:
        return _eval_network(args, io, network)
    type2 = _type2_of(args, io)
    system: FuzzySystem | Type2System
    if type2 is not None:
        system, points = type2, args.points
        _check_samples(args.system, type2.upper, points)
    else:
        system = _read_system(args, io)
        points = _points(args.system, args.points)
        _check_samples(args.system, system, points)
    name = "<stdin>" if args.inputs == "-" else args.inputs
    settings = {"system": system, "compat": args.compat, "points": points, "source": name}
    with contextlib.ExitStack() as stack, _input_errors(name):
        stream = io.inp if args.inputs == "-" else stack.enter_context(open(args.inputs, encoding="utf-8"))
        # Pieces of about EVAL_CHUNK_CHARS characters: an input of EVAL_PARALLEL_PIECES or more goes
        # to the workers, which parse, evaluate and print it; the texts come back in order. (Starting
        # the pool costs about 40 ms: multiprocessing's import and the forks.)
        outputs = ordered_map(
            _eval_piece,
            matrix_chunks(stream, name, EVAL_CHUNK_CHARS),
            jobs=args.jobs,
            initializer=_eval_setup,
            initargs=(settings,),
            min_items=EVAL_PARALLEL_PIECES,
        )
        for text in stack.enter_context(contextlib.closing(outputs)):
            if text:
                io.out.write(text)
    return 0


def _cmd_fis_show(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.fuzzy.system import fuzzylite_name_warnings

    type2 = _type2_of(args, io)
    if type2 is not None:
        io.out.write(printable(_type2_text(type2, None, 101)))
        return 0
    network = _network_of(args.system)
    if network is not None:  # an engine of rule blocks: its blocks and chained rules in words
        io.out.write(printable(network.describe()) + "\n")
        return 0
    system = _read_system(args, io)
    io.out.write(printable(system.describe()) + "\n")
    for warning in fuzzylite_name_warnings(system):
        io.err.write(printable(f"fuzzypass: warning: {args.system}: {warning}", one_line=True) + "\n")
    return 0


def _bar(v: float, width: int = 20) -> str:
    n = round(max(0.0, min(1.0, v)) * width)
    return "#" * n + "." * (width - n)


def _sparkline(curve: NDArray[np.float64], width: int = 50) -> str:
    marks = " .:-=+*#%@"
    idx = np.linspace(0, curve.size - 1, width).round().astype(int)
    vals = curve[idx]
    level = np.round(np.clip(np.nan_to_num(vals, nan=0.0), 0.0, 1.0) * (len(marks) - 1)).astype(int)
    return "".join("?" if np.isnan(v) else marks[i] for v, i in zip(vals, level, strict=True))


def _explain_row(args: argparse.Namespace, system: FuzzySystem) -> NDArray[np.float64]:
    """The input row of ``fis explain``: one number per input of the system."""
    if len(args.values) != system.n_inputs:
        names = ", ".join(v.name for v in system.inputs)
        raise UsageError(
            f"{args.system}: expected {system.n_inputs} input values ({names}), got {len(args.values)}"
        )
    try:
        return np.array([float(v) for v in args.values])
    except ValueError:
        raise UsageError(f"input values must be numbers, got {' '.join(args.values)}") from None


def _explain_network(args: argparse.Namespace, io: Streams, net: FllNetwork) -> int:
    """``fis explain`` of an engine of rule blocks: degrees, each block's rules that fired, outputs."""
    if args.compat not in (None, "fuzzylite"):
        raise UsageError(
            f"{args.system}: an engine of rule blocks is evaluated as fuzzylite does (--compat fuzzylite)"
        )
    row = _explain_row(args, FuzzySystem(net.name, "mamdani", net.inputs, net.outputs, ()))
    e = net.explain(row)
    lines: list[str] = []
    w = lines.append
    blocks = f"{len(net.blocks)} rule block{'s' * (len(net.blocks) != 1)}"
    w(f"Engine {net.name!r} ({blocks}, compat=fuzzylite)\n\nInputs and membership degrees:\n")
    for var, given, value, deg in zip(net.inputs, row, e.inputs, e.degrees, strict=True):
        sets = "  ".join(f"{t.name}={d:.4f}" for t, d in zip(var.terms, deg, strict=True))
        clipped = f" (read as {value:g}: lock-range)" if value != given else ""
        w(f"  {var.name:<18} {given:>10.4g}   {sets}{clipped}\n")
    for b, block in enumerate(net.blocks):
        fired = [r for r in range(len(block.rules)) if e.firing[(b, r)] >= FL_EPS]
        w(f"\nBlock {b + 1} {block.name!r} ({block.norms()}): rules that fired, in order ")
        w(f"({len(fired)} of {len(block.rules)}):\n")
        for r in fired:
            d = float(e.firing[(b, r)])
            w(f"  {r + 1:>3}. {d:.4f} {_bar(d)}  {net.rule_words(block.rules[r])}\n")
    w("\nOutputs (this row alone, nothing carried from rows before):\n")
    for var, value in zip(net.outputs, e.outputs, strict=True):
        w(f"  {var.name} = {float(value)!r}\n")
    io.out.write(printable("".join(lines)))
    return 0


def _cmd_fis_explain(args: argparse.Namespace, io: Streams) -> int:
    network = _network_of(args.system)
    if network is not None:
        return _explain_network(args, io, network)
    type2 = _type2_of(args, io)
    if type2 is not None:
        _check_samples(args.system, type2.upper, args.points)
        io.out.write(printable(_type2_text(type2, _explain_row(args, type2.upper), args.points or 101)))
        return 0
    system = _read_system(args, io)
    row = _explain_row(args, system)
    points = _points(args.system, args.points)
    _check_samples(args.system, system, points)
    e = explain(system, row, compat=args.compat, points=points)
    lines: list[str] = []
    w = lines.append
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
        w(f"  {var.name} = {float(e.outputs[o])!r}{note}\n")
        if e.aggregated[o].size:
            w(f"  aggregated set: {_sparkline(e.aggregated[o])}  [{var.range[0]:g} .. {var.range[1]:g}]\n")
    io.out.write(printable("".join(lines)))
    return 0


def _add_strict(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--strict",
        action="store_true",
        help="refuse a .fis file that MATLAB, Octave and fuzzylite read with a warning "
        "(a NumRules that disagrees with the rules listed)",
    )


def _add_compat(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--compat",
        choices=sorted(COMPAT_MODES),
        default=None,
        help="whose conventions to follow (default: fuzzylite for a .fll file, else matlab)",
    )
    p.add_argument(
        "--points",
        type=int_in(2, MAX_POINTS),
        default=None,
        help=f"output samples, 2..{MAX_POINTS} (default: a .fll file's resolution, else the mode's)",
    )


def add_fis_parser(sub: Any) -> None:
    """Add ``fis`` and its commands (``eval``, ``show``, ``explain``) to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_fis_parser(sub)
        >>> sub.choices["fis"].parse_args(["show", "paper"]).fis_command
        'show'
    """
    fis = sub.add_parser("fis", help="evaluate, show and explain MATLAB .fis and fuzzylite .fll systems")
    fis_sub = fis.add_subparsers(dest="fis_command", required=True, parser_class=CommandParser)
    system_help = f"a .fis or .fll file (by its extension), or a shipped system: {', '.join(BUILTIN_SYSTEMS)}"

    p = fis_sub.add_parser("eval", help="evaluate a matrix of inputs, one row per line")
    p.add_argument("system", help=system_help)
    p.add_argument("inputs", help="whitespace-separated matrix file, or - for standard input")
    _add_compat(p)
    _add_strict(p)
    add_jobs(p, "inputs over 4 MB")
    p.set_defaults(handler=_cmd_fis_eval)

    p = fis_sub.add_parser("show", help="variables, sets and rules in words")
    p.add_argument("system", help=system_help)
    p.add_argument(
        "--compat",
        choices=sorted(COMPAT_MODES),
        default=None,
        help="the reader's mode (default: fuzzylite for a .fll file, else matlab)",
    )
    _add_strict(p)
    p.set_defaults(handler=_cmd_fis_show)

    p = fis_sub.add_parser("explain", help="which rules fire for one input row, and why")
    p.add_argument("system", help=system_help)
    p.add_argument("values", nargs="+", help="one value per input")
    _add_compat(p)
    _add_strict(p)
    p.set_defaults(handler=_cmd_fis_explain)
