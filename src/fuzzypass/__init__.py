"""fuzzypass: pass decisions for robot soccer with fuzzy logic.

The public API lives here; see the README for a tour.

Example:
    >>> import fuzzypass
    >>> system = fuzzypass.load_system("paper")
    >>> round(float(fuzzypass.evaluate(system, [[11, 3, 2, 3]])[0, 0]), 4)
    14.6374
"""

from __future__ import annotations

from fuzzypass.fuzzy import (
    COMPAT_MODES,
    Explanation,
    FisFormatError,
    FuzzySystem,
    Inference,
    Rule,
    Term,
    Variable,
    builtin_path,
    evaluate,
    explain,
    infer,
    load_system,
)
from fuzzypass.fuzzy import dump as dump_fis
from fuzzypass.fuzzy import dumps as dumps_fis
from fuzzypass.fuzzy import load as load_fis
from fuzzypass.fuzzy import loads as loads_fis
from fuzzypass.planner import (
    GradeMap,
    PassEvaluation,
    PassOption,
    Plan,
    evaluate_pass,
    grade_map,
    plan,
)
from fuzzypass.world import (
    FIELD_PRESETS,
    Field,
    Preset,
    Scenario,
    ScenarioError,
    Speeds,
    random_scenario,
)

__version__ = "0.1.0"

__all__ = [
    "COMPAT_MODES",
    "FIELD_PRESETS",
    "Explanation",
    "Field",
    "FisFormatError",
    "FuzzySystem",
    "GradeMap",
    "Inference",
    "PassEvaluation",
    "PassOption",
    "Plan",
    "Preset",
    "Rule",
    "Scenario",
    "ScenarioError",
    "Speeds",
    "Term",
    "Variable",
    "__version__",
    "builtin_path",
    "dump_fis",
    "dumps_fis",
    "evaluate",
    "evaluate_pass",
    "explain",
    "grade_map",
    "infer",
    "load_fis",
    "load_system",
    "loads_fis",
    "plan",
    "random_scenario",
]
