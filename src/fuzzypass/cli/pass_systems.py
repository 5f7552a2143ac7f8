"""The pass system of ``plan`` and ``evaluate``: type-1, or MATLAB's interval type-2.

``--fis`` of these commands takes what :func:`pass_system`
takes (a shipped name, a ``.fis`` or ``.fll`` file) and also an interval type-2
system: the shipped ``paper-type2`` (:data:`fuzzypass.fuzzy.TYPE2_SYSTEMS`) or a
``Version=3.0`` ``.fis`` (read as type-1 or type-2, whichever it describes:
:func:`fuzzypass.fuzzy.load_pass_system`). A file that cannot be read is one
line naming it (and its line), exit status 2. ``tune`` takes one too: it searches
the upper sets, each keeping its lower MF, and writes a Version=3.0 ``.fis``.

Example:
    >>> import io, sys
    >>> from fuzzypass.model import PAPER
    >>> streams = Streams(sys.stdout, sys.stderr, io.StringIO())
    >>> plan_system("paper-type2", PAPER, streams).type_reduction
    'karnikmendel'
    >>> plan_system(None, PAPER, streams).name
    'pass'
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, TypeVar

from fuzzypass.cli.options import Streams, UsageError
from fuzzypass.fuzzy import (
    BUILTIN_SYSTEMS,
    FisFormatError,
    FuzzySystem,
    PassSystem,
    SystemError_,
    load_pass_system,
    load_system,
)
from fuzzypass.fuzzy.system import compat_problem
from fuzzypass.fuzzy.text import printable

if TYPE_CHECKING:
    from fuzzypass.model import PassModel

__all__ = ["fitted", "pass_system", "plan_system", "read_system", "reading"]

#: A pass system of either type (what :func:`fitted` hands back as it got it).
S = TypeVar("S", bound=PassSystem)


def read_system(arg: str, compat: str = "matlab") -> FuzzySystem:
    """The fuzzy system ``arg`` names (a shipped one or a file), read in the ``compat`` mode.

    Raises:
        UsageError: A file that cannot be read or parsed, or a system the mode refuses
            (fuzzylite's own kinds or Tsukamoto in another mode), naming the file.

    Example:
        >>> read_system("paper").n_inputs
        4
    """
    with reading(arg):
        system = load_system(arg, compat=compat)
        problem = compat_problem(system, compat)  # fuzzylite's own kinds and Tsukamoto in another mode
        if problem is not None:
            raise SystemError_(problem)
    return system


@contextmanager
def reading(arg: str) -> Iterator[None]:
    """Read a system: a file that cannot be read or parsed, or a system refused, is a :class:`UsageError`.

    The message names the file (and the line, for a parse error).

    Example:
        >>> with reading("missing.fis"):
        ...     raise FileNotFoundError(2, "No such file or directory")
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: missing.fis: cannot read (No such file or directory)
    """
    try:
        yield
    except FisFormatError as exc:
        raise UsageError(str(exc)) from None
    except SystemError_ as exc:
        raise UsageError(f"{arg}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{arg}: cannot read ({exc.strerror or exc})") from None


def pass_system(arg: str | None, model: PassModel, io: Streams, *, measured: bool = False) -> FuzzySystem:
    """A system for the planner (the model's default for ``None``): its inputs in order, a grade output.

    ``measured``: the game plans with measured physics, whose default is the model's
    ``measured_system`` when it has one.

    What looks wrong but is valid (a renamed input, a set out of order) is a warning on ``io.err``.

    Raises:
        UsageError: The system cannot be read, or does not fit the model.

    Example:
        >>> import io as _io, sys
        >>> from fuzzypass.model import PAPER
        >>> pass_system(None, PAPER, Streams(sys.stdout, sys.stderr, _io.StringIO())).name
        'pass'
    """
    if arg is None:
        arg = model.measured_system if measured and model.measured_system else model.default_system
    return fitted(arg, read_system(arg), model, io)


def fitted(arg: str, system: S, model: PassModel, io: Streams) -> S:
    """``system`` (named ``arg``) checked against the model; what looks wrong but is valid is a warning.

    Raises:
        UsageError: The system does not fit the model, naming ``arg``.
    """
    from fuzzypass.model import ModelError

    try:
        model.check(system)
    except ModelError as exc:
        raise UsageError(f"{arg}: {exc}") from None
    for warning in model.warnings(system):
        io.err.write(printable(f"fuzzypass: warning: {arg}: {warning}", one_line=True) + "\n")
    return system


def plan_system(arg: str | None, model: PassModel, io: Streams, *, measured: bool = False) -> PassSystem:
    """The system ``--fis`` names (the model's default for ``None``), type-1 or interval type-2, checked.

    Type-1 names and ``.fll`` files go through :func:`pass_system`;
    a ``.fis`` file is read once as whichever type it describes. What looks wrong but is
    valid (a renamed input, a set out of order) is a warning on ``io.err``.

    Raises:
        UsageError: The system cannot be read (naming the file and the line), or does not fit
            the model.
    """
    if arg is None or arg in BUILTIN_SYSTEMS or arg.lower().endswith(".fll"):
        return pass_system(arg, model, io, measured=measured)
    with reading(arg):
        system = load_pass_system(arg)
        problem = compat_problem(system, "matlab") if isinstance(system, FuzzySystem) else None
        if problem is not None:
            raise SystemError_(problem)
    return fitted(arg, system, model, io)
