"""fuzzypass: pass decisions for robot soccer with fuzzy logic.

The public API lives here; see the README for a tour.

Example:
    >>> import fuzzypass
    >>> system = fuzzypass.load_system("paper")
    >>> round(float(fuzzypass.evaluate(system, [[11, 3, 2, 3]])[0, 0]), 4)
    14.6374
"""

from __future__ import annotations

from fuzzypass.evaluation import EvaluationReport, PolicyStats, evaluate_policies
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
from fuzzypass.model import PAPER, PASS_MODELS, ModelError, PassInput, PassModel, get_model
from fuzzypass.physics import PHYSICS, BallModel, PaperPhysics, RealisticPhysics, RobotModel, get_physics
from fuzzypass.planner import (
    Decision,
    GradeMap,
    PassEvaluation,
    PassOption,
    Plan,
    decide,
    evaluate_pass,
    grade_map,
    plan,
    plan_many,
)
from fuzzypass.policies import POLICIES, Policy, Situation
from fuzzypass.simulate import KickOutcomes, PassResult, simulate_kicks, simulate_pass
from fuzzypass.tune import TuneResult, tune
from fuzzypass.world import (
    FIELD_PRESETS,
    Field,
    Preset,
    Scenario,
    ScenarioError,
    SceneBatch,
    SceneSource,
    Speeds,
    random_scenario,
    random_scenes,
)

__version__ = "0.1.0"

__all__ = [
    "COMPAT_MODES",
    "FIELD_PRESETS",
    "PAPER",
    "PASS_MODELS",
    "PHYSICS",
    "POLICIES",
    "BallModel",
    "Decision",
    "EvaluationReport",
    "Explanation",
    "Field",
    "FisFormatError",
    "FuzzySystem",
    "GradeMap",
    "Inference",
    "KickOutcomes",
    "ModelError",
    "PaperPhysics",
    "PassEvaluation",
    "PassInput",
    "PassModel",
    "PassOption",
    "PassResult",
    "Plan",
    "Policy",
    "PolicyStats",
    "Preset",
    "RealisticPhysics",
    "RobotModel",
    "Rule",
    "Scenario",
    "ScenarioError",
    "SceneBatch",
    "SceneSource",
    "Situation",
    "Speeds",
    "Term",
    "TuneResult",
    "Variable",
    "__version__",
    "builtin_path",
    "decide",
    "dump_fis",
    "dumps_fis",
    "evaluate",
    "evaluate_pass",
    "evaluate_policies",
    "explain",
    "get_model",
    "get_physics",
    "grade_map",
    "infer",
    "load_fis",
    "load_system",
    "loads_fis",
    "plan",
    "plan_many",
    "random_scenario",
    "random_scenes",
    "simulate_kicks",
    "simulate_pass",
    "tune",
]
