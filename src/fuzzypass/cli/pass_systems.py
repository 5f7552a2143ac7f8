"""The pass system of ``plan`` and ``evaluate``: type-1, or MATLAB's interval type-2.

``--fis`` of these commands takes what :func:`~fuzzypass.cli.options.pass_system`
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

from typing import TYPE_CHECKING

from fuzzypass.cli.options import Streams, UsageError, pass_system
from fuzzypass.fuzzy import (
    BUILTIN_SYSTEMS,
    FisFormatError,
    FuzzySystem,
    PassSystem,
    SystemError_,
    load_pass_system,
)
from fuzzypass.fuzzy.system import compat_problem
from fuzzypass.fuzzy.text import printable

if TYPE_CHECKING:
    from fuzzypass.model import PassModel

__all__ = ["plan_system"]


def plan_system(arg: str | None, model: PassModel, io: Streams, *, measured: bool = False) -> PassSystem:
    """The system ``--fis`` names (the model's default for ``None``), type-1 or interval type-2, checked.

    Type-1 names and ``.fll`` files go through :func:`~fuzzypass.cli.options.pass_system`;
    a ``.fis`` file is read once as whichever type it describes. What looks wrong but is
    valid (a renamed input, a set out of order) is a warning on ``io.err``.

    Raises:
        UsageError: The system cannot be read (naming the file and the line), or does not fit
            the model.
    """
    from fuzzypass.model import ModelError

    if arg is None or arg in BUILTIN_SYSTEMS or arg.lower().endswith(".fll"):
        return pass_system(arg, model, io, measured=measured)
    try:
        system = load_pass_system(arg)
        problem = compat_problem(system, "matlab") if isinstance(system, FuzzySystem) else None
        if problem is not None:
            raise SystemError_(problem)
    except FisFormatError as exc:
        raise UsageError(str(exc)) from None
    except SystemError_ as exc:
        raise UsageError(f"{arg}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{arg}: cannot read ({exc.strerror or exc})") from None
    try:
        model.check(system)
    except ModelError as exc:
        raise UsageError(f"{arg}: {exc}") from None
    for warning in model.warnings(system):
        io.err.write(printable(f"fuzzypass: warning: {arg}: {warning}", one_line=True) + "\n")
    return system
