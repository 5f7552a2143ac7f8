"""The work budget: what a request or command costs before it runs, and the limits on it.

User data makes work expensive in two ways: the size of the fuzzy system (rules,
output samples) and the number of rows it is evaluated on (cells of a grade
map, candidates of a plan). The cost of evaluating a system on ``N`` rows is
``N`` times the elements the engine touches per row, which is about
``rules x output samples`` for a Mamdani system with a non-``max`` aggregation,
``rules x inputs`` for the firing strengths, and so on (:func:`row_cost`).
One *unit* is one such element: about 10 ns of one core on the development
machine (see :data:`NS_PER_UNIT`).

:class:`Limits` holds the documented limits: work up to ``in_process`` units
runs where it is asked for (the paper's system on an 11 v 11 scene and its
default grade map stay there, ~1.7e6 and ~2.5e7 units), work up to ``max_cost`` units runs in a worker
process with a time limit, and work over ``max_cost`` is refused before it
starts (:class:`BudgetError`, naming the estimate and the limit).

Example:
    >>> from fuzzypass.fuzzy import load_system
    >>> import fuzzypass
    >>> paper, scene = load_system("paper"), fuzzypass.random_scenario(3, players=11)
    >>> limits = Limits()
    >>> plan_cost(scene, paper) <= limits.in_process
    True
    >>> limits.where(grade_map_cost(scene, 120, 80, paper))
    'in-process'
    >>> huge = paper.with_(agg_method="sum", rules=paper.rules * 250)
    >>> limits.where(grade_map_cost(scene, 120, 80, huge))
    'refused'
"""

from __future__ import annotations

import weakref
from collections import Counter
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Literal

from fuzzypass.fuzzy import COMPAT_MODES, FuzzySystem
from fuzzypass.fuzzy.type2 import Type2System
from fuzzypass.model import PassModel, get_model
from fuzzypass.world import Scenario

if TYPE_CHECKING:
    from fuzzypass.physics import Physics

__all__ = [
    "FEATURE_UNITS",
    "NS_PER_UNIT",
    "PARSE_UNITS_PER_BYTE",
    "REALISTIC_COST_FACTOR",
    "RULE_PYTHON_UNITS",
    "BudgetError",
    "Limits",
    "evaluation_cost",
    "grade_map_cost",
    "parse_cost",
    "pass_cost",
    "physics_factor",
    "plan_cost",
    "row_cost",
    "simulate_cost",
    "system_bytes",
]

#: Roughly how long one unit takes on one core (measured on the development machine).
NS_PER_UNIT = 10.0
#: Units per row and robot of the pass model's features (distances to every opponent).
FEATURE_UNITS = 40
#: Units per rule of the work done rule by rule in Python (the rule viewer, rule texts).
RULE_PYTHON_UNITS = 5000
#: Units per byte of parsing a ``.fis`` file.
PARSE_UNITS_PER_BYTE = 170

Where = Literal["in-process", "worker", "refused"]


class BudgetError(ValueError):
    """A request would cost more than the limit: refused before any work starts.

    Attributes:
        what: What was asked for (``"grade_map"``, ``"plan"``, ...).
        cost: The estimate, in units.
        limit: The limit, in units.
    """

    def __init__(self, what: str, cost: int, limit: int) -> None:
        self.what, self.cost, self.limit = what, cost, limit
        seconds = cost * NS_PER_UNIT * 1e-9
        super().__init__(
            f"{what}: this request would cost about {cost:.3g} units (rows x rules x output samples, "
            f"~{seconds:.3g} s), over the limit of {limit:.3g} units per request; "
            "ask for fewer cells or candidates, or use a smaller system"
        )


@dataclass(frozen=True)
class Limits:
    """The limits of one server (or command), with their documented defaults.

    Attributes:
        in_process: Work up to this many units runs where it is asked for (no
            worker, no time limit: it is bounded by this). The default keeps
            the paper's system on an 11 v 11 scene (a plan: ~1.7e6 units, a
            120 x 80 grade map: ~2.5e7) in-process.
        max_cost: Work over this many units is refused up front (a 4xx).
            About 20 s of one core by default.
        time_limit: Seconds a worker job may run; then the worker is killed
            and replaced, and the request gets a 503.
        workers: Worker processes for the work between the two costs.
        upload_memory: Bytes that uploaded systems may hold, over all
            sessions together (estimated by :func:`system_bytes`); past it the
            least recently used sessions are dropped first.

    Example:
        >>> Limits(time_limit=1.0).time_limit, Limits().workers
        (1.0, 2)
        >>> Limits(workers=0)
        Traceback (most recent call last):
            ...
        ValueError: workers: 0 is not in [1, 64]
    """

    in_process: int = 40_000_000
    max_cost: int = 2_000_000_000
    time_limit: float = 10.0
    workers: int = 2
    upload_memory: int = 256 << 20

    #: The accepted ranges of each limit (also the ranges of ``fuzzypass serve``'s options).
    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "in_process": (0, 10**12),
        "max_cost": (1, 10**13),
        "time_limit": (0.1, 3600.0),
        "workers": (1, 64),
        "upload_memory": (1 << 20, 1 << 40),
    }

    def __post_init__(self) -> None:
        for name, (lo, hi) in self.RANGES.items():
            value = getattr(self, name)
            if not lo <= value <= hi:
                raise ValueError(f"{name}: {value:g} is not in [{lo:g}, {hi:g}]")
        if self.in_process > self.max_cost:
            raise ValueError(f"in_process: {self.in_process:g} is over max_cost ({self.max_cost:g})")

    def describe(self) -> str:
        """The limits in words (what ``/docs`` says).

        Example:
            >>> print(Limits().describe())  # doctest: +ELLIPSIS
            Work budget: requests estimated up to 4e+07 cost units run in the server; up to 2e+09 ...
        """
        return (
            f"Work budget: requests estimated up to {self.in_process:.0e} cost units run in the server; "
            f"up to {self.max_cost:.0e} in one of {self.workers} worker processes, stopped after "
            f"{self.time_limit:g} s with a 503; over that they are refused up front with a 422 naming "
            "the estimate and the limit (one unit: about one element of rows x rules x output samples). "
            f"Uploaded systems share {self.upload_memory / (1 << 20):g} MiB over all sessions; the least "
            "recently used sessions go first."
        )

    def where(self, cost: int) -> Where:
        """Where work of ``cost`` units runs: ``"in-process"``, ``"worker"`` or ``"refused"``.

        Example:
            >>> Limits(in_process=10, max_cost=100).where(50)
            'worker'
        """
        if cost > self.max_cost:
            return "refused"
        return "in-process" if cost <= self.in_process else "worker"

    def check(self, what: str, cost: int) -> None:
        """Raise :class:`BudgetError` when ``cost`` is over ``max_cost``.

        Example:
            >>> Limits(in_process=10, max_cost=100).check("plan", 1000)  # doctest: +ELLIPSIS
            Traceback (most recent call last):
                ...
            fuzzypass.budget.BudgetError: plan: this request would cost about 1e+03 units ...
        """
        if cost > self.max_cost:
            raise BudgetError(what, cost, self.max_cost)


def row_cost(system: FuzzySystem, compat: str = "matlab", points: int | None = None) -> int:
    """Units of evaluating ``system`` on one input row (the engine's work per row).

    Memberships (one per input set), firing strengths (2 x rules x inputs), and per
    output: a Mamdani output with ``max`` aggregation merges rules with the same
    consequent (groups x largest group, then samples x groups), other
    aggregations build one curve per rule (rules x samples); a Sugeno output
    costs each set's value (inputs + 1 for a linear set) and ten steps per rule
    (rules squared when Octave merges equal outputs).

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> paper = load_system("paper")
        >>> row_cost(paper) < row_cost(paper.with_(agg_method="sum"))
        True
    """
    key = (id(system), compat, points)
    hit = _ROW_COSTS.get(key)
    if hit is not None and hit[0]() is system:
        return hit[1]
    units = _row_cost(system, compat, points)
    if len(_ROW_COSTS) > 256:
        for k in [k for k, v in _ROW_COSTS.items() if v[0]() is None]:
            _ROW_COSTS.pop(k, None)
    _ROW_COSTS[key] = (weakref.ref(system), units)
    return units


# Row costs by system identity (a route estimates on the event loop: once per system).
_ROW_COSTS: dict[tuple[int, str, int | None], tuple[weakref.ref[FuzzySystem], int]] = {}


def _row_cost(system: FuzzySystem, compat: str, points: int | None) -> int:
    c = COMPAT_MODES.get(compat, COMPAT_MODES["matlab"])
    p = c.points if points is None else int(points)
    n_rules = len(system.rules)
    # the firing strengths gather one membership per rule and input (fancy indexing: 2 units each)
    units = sum(len(v.terms) for v in system.inputs) + 2 * n_rules * system.n_inputs
    for o, var in enumerate(system.outputs):
        if system.type == "mamdani":
            if system.agg_method == "max":
                groups = Counter(r.consequent[o] for r in system.rules if r.consequent[o] != 0)
                widest = max(groups.values(), default=1)
                units += len(groups) * widest + p * max(1, len(groups))
            else:
                units += n_rules * p
            units += (p + 1) ** 2 if system.defuzz_method == "bisector" and c.midpoints else p
        else:
            # each output set's value on every row (a linear one reads every input), then about
            # ten elementwise steps per rule; Octave's merge compares every pair of rules
            sets = sum(system.n_inputs + 1 if t.kind == "linear" else 1 for t in var.terms)
            units += n_rules * n_rules if c.sugeno_merge else 10 * n_rules + sets
    return max(1, units)


def evaluation_cost(system: FuzzySystem, rows: int, compat: str = "matlab", points: int | None = None) -> int:
    """Units of evaluating ``system`` on ``rows`` input rows.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> evaluation_cost(load_system("paper"), 1000) == 1000 * row_cost(load_system("paper"))
        True
    """
    return max(0, rows) * row_cost(system, compat, points)


def _feature_cost(scene: Scenario, rows: int) -> int:
    return rows * FEATURE_UNITS * (len(scene.opponent_ids) + 1)


#: How much more a plan, pass or grade map costs under realistic physics (the reach region found
#: along rays, the kick and robot times): measured 1.9x for a plan and 1.3x for a grade map of the
#: paper's system on an 11 v 11 scene; 2 bounds both.
REALISTIC_COST_FACTOR = 2


def physics_factor(scene: Scenario, physics: Physics | str | None = None) -> int:
    """The cost factor of the physics a request plans with (``None``: the scene's own, else the paper's).

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.random_scenario(3)
        >>> physics_factor(s), physics_factor(s, "realistic")
        (1, 2)
    """
    from fuzzypass.physics import RealisticPhysics, get_physics

    chosen = physics if physics is not None else scene.physics
    return REALISTIC_COST_FACTOR if isinstance(get_physics(chosen), RealisticPhysics) else 1


def plan_cost(
    scene: Scenario,
    system: FuzzySystem,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> int:
    """Units of :func:`fuzzypass.planner.plan`: receivers x candidates rows of features and evaluation.

    Under realistic physics (``physics``, or the scene's own) the cost is :data:`REALISTIC_COST_FACTOR` times.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy import load_system
        >>> s = fuzzypass.random_scenario(3, players=11)
        >>> plan_cost(s, load_system("paper"), radii=8) > plan_cost(s, load_system("paper"))
        True
    """
    m = get_model(model)
    candidates = m.candidate_count(radii, angles) if dynamic else 1
    rows = max(0, len(scene.team_ids) - 1) * candidates
    return physics_factor(scene, physics) * (_feature_cost(scene, rows) + evaluation_cost(system, rows))


def grade_map_cost(
    scene: Scenario,
    nx: int,
    ny: int,
    system: FuzzySystem,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> int:
    """Units of :func:`fuzzypass.planner.grade_map`: ``nx x ny`` rows.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy import load_system
        >>> s, paper = fuzzypass.random_scenario(3), load_system("paper")
        >>> grade_map_cost(s, 120, 80, paper) == 4 * grade_map_cost(s, 60, 40, paper)
        True
    """
    del model  # one row per cell whatever the model
    rows = max(0, nx) * max(0, ny)
    return physics_factor(scene, physics) * (_feature_cost(scene, rows) + evaluation_cost(system, rows))


def pass_cost(
    scene: Scenario,
    system: FuzzySystem,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> int:
    """Units of one pass with its rule viewer (:func:`fuzzypass.fuzzy.explain`, rule by rule).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy import load_system
        >>> pass_cost(fuzzypass.random_scenario(3), load_system("paper")) < 10**6
        True
    """
    del model
    p = COMPAT_MODES["matlab"].points
    per_rule = RULE_PYTHON_UNITS + p * system.n_outputs + system.n_inputs
    rules = len(system.rules) * per_rule
    return physics_factor(scene, physics) * (_feature_cost(scene, 1) + evaluation_cost(system, 2)) + rules


def simulate_cost(scene: Scenario, kicks: int = 1) -> int:
    """Units of simulating ``kicks`` kicks of one pass (closed form per robot; no fuzzy system).

    Example:
        >>> import fuzzypass
        >>> simulate_cost(fuzzypass.random_scenario(3)) < 1000
        True
    """
    return max(1, kicks) * FEATURE_UNITS * (len(scene.opponent_ids) + 1)


def parse_cost(n_bytes: int) -> int:
    """Units of parsing (and checking) a ``.fis`` text of ``n_bytes`` bytes.

    Example:
        >>> parse_cost(2_000) < Limits().in_process < parse_cost(1_000_000)
        True
    """
    return max(0, n_bytes) * PARSE_UNITS_PER_BYTE


def system_bytes(system: FuzzySystem | Type2System, text_bytes: int = 0) -> int:
    """Estimated bytes a system holds in memory: its objects and the engine's compiled arrays.

    Per rule: the rule's Python objects (about 100 bytes plus 40 per index)
    and, once evaluated, its compiled indices and (other aggregations than
    ``max``) one curve of output samples per output. ``text_bytes`` (the
    ``.fis`` text's length) is a floor: a system holds at least 4x its text.
    An interval type-2 system holds its upper system twice over (its fast
    form works on two columns per row) and a lower MF per set.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> paper = load_system("paper")
        >>> 10_000 < system_bytes(paper) < system_bytes(paper.with_(rules=paper.rules * 10))
        True
        >>> system_bytes(loads(EXAMPLE)) > 2 * system_bytes(loads(EXAMPLE).upper)
        True
    """
    if isinstance(system, Type2System):
        sets = sum(len(lows) for lows in (*system.input_lowers, *system.output_lowers))
        return max(2 * system_bytes(system.upper) + 200 * sets, 4 * text_bytes)
    p = COMPAT_MODES["matlab"].points
    per_rule = 100 + 40 * (system.n_inputs + system.n_outputs) + 24 * system.n_inputs
    if system.type == "mamdani" and system.agg_method != "max":
        per_rule += 8 * p * system.n_outputs
    terms = sum(len(v.terms) for v in (*system.inputs, *system.outputs))
    estimate = 4096 + 400 * terms + per_rule * len(system.rules)
    return max(estimate, 4 * text_bytes)
