"""The ``.fis`` writer: MATLAB's layout, numbers in ``repr`` precision.

GNU Octave's fuzzy-logic-toolkit (``readfis``) and the fuzzylite CLI read it
too. ``loads(dumps(s)) == s`` holds exactly (see :mod:`fuzzypass.fuzzy.fis`,
which exports :func:`dumps` and :func:`dump`).

Example:
    >>> from fuzzypass.fuzzy import load_system
    >>> dumps(load_system("paper")).splitlines()[:3]
    ['[System]', "Name='pass'", "Type='mamdani'"]
"""

from __future__ import annotations

import os
import re
import warnings

from fuzzypass.fuzzy.file_format import FisFormatError
from fuzzypass.fuzzy.system import FuzzyliteNameWarning, FuzzySystem, Variable, fuzzylite_name_warnings
from fuzzypass.fuzzy.text import number_text as _fmt
from fuzzypass.fuzzy.tsukamoto import ramp_ends
from fuzzypass.util import atomic_write

__all__ = ["dump", "dumps"]

_BARE_VERSION = re.compile(r"[A-Za-z0-9._+-]+", re.ASCII)


def _quoted(text: str, what: str) -> str:
    if "'" in text or "\n" in text or "\r" in text:
        raise FisFormatError(f"{what} {text!r} cannot be written to a .fis file (quote or line end)")
    return f"'{text}'"


def dumps(system: FuzzySystem) -> str:
    r"""The ``.fis`` text of a system, in MATLAB's layout.

    ``loads(dumps(s)) == s`` holds exactly, except that a ``version`` of
    ``None`` is written as ``Version=2.0``.

    Args:
        system: The system (hedged rule indices are allowed).

    Returns:
        The text, with ``\n`` line ends.

    Raises:
        SystemError_: The system is inconsistent.
        FisFormatError: A name cannot be written (it holds a quote or a line end).

    Warns:
        FuzzyliteNameWarning: Two names would be one to fuzzylite's importer
            (``A1`` and ``!A1``): the file is written, but fuzzylite would send
            the second's rules to the first (see
            :func:`~fuzzypass.fuzzy.system.fuzzylite_name_warnings`).

    Example:
        >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
        >>> x = Variable("pass grade", (0.0, 1.0), (Term("low", "trimf", (0.0, 0.0, 1 / 3)),))
        >>> y = Variable("y", (0.0, 1.0), (Term("c", "constant", (0.1,)),))
        >>> s = FuzzySystem("demo", "sugeno", (x,), (y,), (Rule((-1,), (1,), 0.5),),
        ...                 defuzz_method="wtaver")
        >>> print(dumps(s))  # doctest: +ELLIPSIS
        [System]
        Name='demo'
        Type='sugeno'
        Version=2.0
        ...
        [Input1]
        Name='pass grade'
        Range=[0 1]
        NumMFs=1
        MF1='low':'trimf',[0 0 0.3333333333333333]
        <BLANKLINE>
        [Output1]
        Name='y'
        Range=[0 1]
        NumMFs=1
        MF1='c':'constant',[0.1]
        <BLANKLINE>
        [Rules]
        -1, 1 (0.5) : 1
        <BLANKLINE>
    """
    system.validate(allow_hedges=True)
    for warning in fuzzylite_name_warnings(system):
        warnings.warn(warning, FuzzyliteNameWarning, stacklevel=2)
    out = _system_lines(system)
    for role, variables in (("Input", system.inputs), ("Output", system.outputs)):
        for i, v in enumerate(variables, start=1):
            out += _variable_lines(system, role, i, v)
    out += ["", "[Rules]"]
    for r in system.rules:
        ant = " ".join(_fmt(i) for i in r.antecedent)
        cons = " ".join(_fmt(i) for i in r.consequent)
        out.append(f"{ant}, {cons} ({_fmt(r.weight)}) : {r.connection}")
    return "\n".join(out) + "\n"


def _system_lines(system: FuzzySystem) -> list[str]:
    """The ``[System]`` section."""
    version = "2.0" if system.version is None else system.version
    if _BARE_VERSION.fullmatch(version) is None:
        version = _quoted(version, "version")
    return [
        "[System]",
        f"Name={_quoted(system.name, 'system name')}",
        f"Type={_quoted(system.type, 'system type')}",
        f"Version={version}",
        f"NumInputs={system.n_inputs}",
        f"NumOutputs={system.n_outputs}",
        f"NumRules={len(system.rules)}",
        f"AndMethod={_quoted(system.and_method, 'AndMethod')}",
        f"OrMethod={_quoted(system.or_method, 'OrMethod')}",
        f"ImpMethod={_quoted(system.imp_method, 'ImpMethod')}",
        f"AggMethod={_quoted(system.agg_method, 'AggMethod')}",
        f"DefuzzMethod={_quoted(system.defuzz_method, 'DefuzzMethod')}",
    ]


def _variable_lines(system: FuzzySystem, role: str, i: int, v: Variable) -> list[str]:
    """A blank line, then the ``[InputI]`` or ``[OutputI]`` section of ``v`` (``role``: Input or Output)."""
    out = [
        "",
        f"[{role}{i}]",
        f"Name={_quoted(v.name, f'{role.lower()} name')}",
        f"Range=[{_fmt(v.range[0])} {_fmt(v.range[1])}]",
        f"NumMFs={len(v.terms)}",
    ]
    for k, t in enumerate(v.terms, start=1):
        kind, values = t.kind, t.params
        ramp = ramp_ends(t.params) if t.kind == "trapmf" else None
        if ramp is not None and role == "Output" and system.type == "tsukamoto":
            kind, values = "rampmf", ramp  # what fuzzylite reads as a monotonic Ramp
        params = " ".join(_fmt(p) for p in values)
        name = _quoted(t.name, f"set name of {role.lower()} {v.name!r}")
        out.append(f"MF{k}={name}:'{kind}',[{params}]")
    return out


def dump(system: FuzzySystem, path: str | os.PathLike[str]) -> None:
    r"""Write a system to a ``.fis`` file, atomically.

    Written with :func:`fuzzypass.util.atomic_write`: readers see the old file
    or the new one, never half of one. A file that already exists keeps its
    permissions; a new one gets the usual ones (0666 less the umask).

    Args:
        system: The system.
        path: The file to write (UTF-8, ``\n`` line ends).

    Raises:
        SystemError_: The system is inconsistent (nothing is written).
        FisFormatError: A name cannot be written (nothing is written).
        OSError: The file cannot be written (nothing is left behind).
    """
    atomic_write(path, dumps(system))
