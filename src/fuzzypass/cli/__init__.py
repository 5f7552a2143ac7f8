r"""The ``fuzzypass`` command line: :func:`main` and the table of its commands.

Every user error (a bad file, a bad value) ends with one line on standard
error naming the file, the line where there is one, and the problem, and exit
status 2; never a traceback.

Each command lives in the module of its group (:mod:`.fis_commands`,
:mod:`.planning`, :mod:`.evaluating`, :mod:`.tuning`, :mod:`.game_commands`,
:mod:`.replay`, :mod:`.physics_command`, :mod:`.serve`); what they share is in :mod:`.options` and
:mod:`.game_options`. Only the named command's parser is built, and each
command imports what it needs when it runs, so ``fis eval`` does not load the
planner and no command but those of games loads the network and protobuf code.

Example:
    >>> import io
    >>> main(["fis", "eval", "paper", "-"], stdin=io.StringIO("11 3 2 3\n"))
    14.637362637362637
    0
"""

from __future__ import annotations

import contextlib
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any, TextIO

from fuzzypass.cli.evaluating import add_evaluate_parser
from fuzzypass.cli.fis_commands import add_fis_parser, read_matrix
from fuzzypass.cli.game_commands import add_live_parser, add_record_parser
from fuzzypass.cli.options import CommandParser, Handler, Streams, UsageError
from fuzzypass.cli.physics_command import add_physics_parser
from fuzzypass.cli.planning import add_plan_parser, add_random_parser
from fuzzypass.cli.replay import add_replay_parser
from fuzzypass.cli.serve import add_serve_parser
from fuzzypass.cli.tuning import add_tune_parser
from fuzzypass.fuzzy.text import printable
from fuzzypass.version import __version__

__all__ = ["Streams", "UsageError", "main", "read_matrix"]

ISSUES_HINT = "please report it, with the command that caused it, to the fuzzypass issue tracker"
"""The end of an internal error's line: where to report it."""

#: The commands, in the order of ``fuzzypass --help``; each adds its own parser.
COMMANDS: dict[str, Callable[[Any], None]] = {
    "fis": add_fis_parser,
    "plan": add_plan_parser,
    "random": add_random_parser,
    "evaluate": add_evaluate_parser,
    "tune": add_tune_parser,
    "live": add_live_parser,
    "replay": add_replay_parser,
    "record": add_record_parser,
    "physics": add_physics_parser,
    "serve": add_serve_parser,
}


def build_parser(words: Sequence[str] | None = None) -> CommandParser:
    """The parser of ``words``: only the named command's options when the first word is one.

    Each command imports what its options need (presets, models, physics), so
    ``fis eval`` does not wait for the planner and the simulator to load.

    Example:
        >>> sorted(build_parser(["random"]).parse_args(["random", "--seed", "2"]).__dict__)
        ['command', 'handler', 'players', 'preset', 'seed']
    """
    parser = CommandParser(prog="fuzzypass", description="Pass decisions for robot soccer with fuzzy logic.")
    parser.add_argument("--version", action="version", version=f"fuzzypass {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=CommandParser)
    first = words[0] if words else None
    if first in COMMANDS:
        COMMANDS[first](sub)
    else:  # help, a mistake, or no command: all of them
        for add in COMMANDS.values():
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
        stdout: Output stream (default: the process's).
        stderr: Error stream (default: the process's).
        stdin: Input stream (default: the process's).
    """
    from fuzzypass.memory import keep_freed_memory

    keep_freed_memory()
    io = Streams(out=stdout or sys.stdout, err=stderr or sys.stderr, inp=stdin or sys.stdin)
    err = io.err
    words = list(sys.argv[1:] if argv is None else argv)
    try:
        with warnings.catch_warnings():
            # Third-party warnings (numpy, cma, ...) are not for the user; ours still show.
            warnings.simplefilter("ignore")
            warnings.filterwarnings("default", module=r"fuzzypass(\.|$)")
            with contextlib.redirect_stdout(io.out):  # --help and --version
                args = build_parser(words).parse_args(words)
            args.argv = words
            handler: Handler = args.handler
            return handler(args, io)
    except UsageError as exc:
        err.write(printable(f"fuzzypass: error: {exc}", one_line=True) + "\n")
        return 2
    except KeyboardInterrupt:
        err.write("fuzzypass: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    except SystemExit as exc:  # --help / --version
        return int(exc.code or 0)
    except MemoryError:
        err.write("fuzzypass: error: out of memory; try a smaller input\n")
        return 1
    except Exception as exc:  # the last resort: a bug, never a user's mistake
        err.write(
            printable(f"fuzzypass: internal error: {_describe(exc)} ({ISSUES_HINT})", one_line=True) + "\n"
        )
        return 70


def _describe(exc: BaseException) -> str:
    try:
        text = str(exc)
    except Exception:  # a message that cannot be written is still an error
        text = ""
    first = text.splitlines()[0] if text else ""
    return f"{type(exc).__name__}: {first}" if first else type(exc).__name__
