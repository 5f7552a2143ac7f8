"""fuzzypass: pass decisions for robot soccer with fuzzy logic.

The public API lives here; see the README for a tour.

Example:
    >>> import fuzzypass
    >>> system = fuzzypass.load_system("paper")
    >>> round(float(fuzzypass.evaluate(system, [[11, 3, 2, 3]])[0, 0]), 4)
    14.6374
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the names below, for type checkers; at run time each is imported on first use
    from fuzzypass.chips import ChipOption
    from fuzzypass.evaluation import EvaluationReport, PolicyStats, evaluate_policies
    from fuzzypass.fuzzy import (
        COMPAT_MODES,
        Explanation,
        FisFormatError,
        FuzzySystem,
        Inference,
        PassSystem,
        Rule,
        Term,
        Variable,
        builtin_path,
        evaluate,
        explain,
        infer,
        load_pass_system,
        load_system,
    )
    from fuzzypass.fuzzy import dump as dump_fis
    from fuzzypass.fuzzy import dumps as dumps_fis
    from fuzzypass.fuzzy import load as load_fis
    from fuzzypass.fuzzy import loads as loads_fis
    from fuzzypass.fuzzy.type2 import Type2System
    from fuzzypass.model import PAPER, PASS_MODELS, ModelError, PassInput, PassModel, get_model
    from fuzzypass.physics import (
        PHYSICS,
        BallModel,
        ChipModel,
        PaperPhysics,
        PhysicsRange,
        RealisticPhysics,
        RobotModel,
        get_physics,
    )
    from fuzzypass.planner import (
        Decision,
        GradeMap,
        PassEvaluation,
        PassOption,
        Plan,
        ShotOption,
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

from fuzzypass.version import __version__

#: Where each public name lives: ``import fuzzypass`` stays cheap (the command line starts fast),
#: and a name's module is imported the first time the name is used.
_LAZY: dict[str, tuple[str, str]] = {
    "BallModel": ("fuzzypass.physics", "BallModel"),
    "COMPAT_MODES": ("fuzzypass.fuzzy", "COMPAT_MODES"),
    "Decision": ("fuzzypass.planner", "Decision"),
    "EvaluationReport": ("fuzzypass.evaluation", "EvaluationReport"),
    "Explanation": ("fuzzypass.fuzzy", "Explanation"),
    "FIELD_PRESETS": ("fuzzypass.world", "FIELD_PRESETS"),
    "Field": ("fuzzypass.world", "Field"),
    "FisFormatError": ("fuzzypass.fuzzy", "FisFormatError"),
    "FuzzySystem": ("fuzzypass.fuzzy", "FuzzySystem"),
    "GradeMap": ("fuzzypass.planner", "GradeMap"),
    "Inference": ("fuzzypass.fuzzy", "Inference"),
    "KickOutcomes": ("fuzzypass.simulate", "KickOutcomes"),
    "ModelError": ("fuzzypass.model", "ModelError"),
    "PAPER": ("fuzzypass.model", "PAPER"),
    "PASS_MODELS": ("fuzzypass.model", "PASS_MODELS"),
    "PHYSICS": ("fuzzypass.physics", "PHYSICS"),
    "POLICIES": ("fuzzypass.policies", "POLICIES"),
    "PaperPhysics": ("fuzzypass.physics", "PaperPhysics"),
    "PassEvaluation": ("fuzzypass.planner", "PassEvaluation"),
    "PassInput": ("fuzzypass.model", "PassInput"),
    "PassModel": ("fuzzypass.model", "PassModel"),
    "PassOption": ("fuzzypass.planner", "PassOption"),
    "PassResult": ("fuzzypass.simulate", "PassResult"),
    "PassSystem": ("fuzzypass.fuzzy", "PassSystem"),
    "PhysicsRange": ("fuzzypass.physics", "PhysicsRange"),
    "Plan": ("fuzzypass.planner", "Plan"),
    "ShotOption": ("fuzzypass.planner", "ShotOption"),
    "ChipModel": ("fuzzypass.physics", "ChipModel"),
    "ChipOption": ("fuzzypass.chips", "ChipOption"),
    "Policy": ("fuzzypass.policies", "Policy"),
    "PolicyStats": ("fuzzypass.evaluation", "PolicyStats"),
    "Preset": ("fuzzypass.world", "Preset"),
    "RealisticPhysics": ("fuzzypass.physics", "RealisticPhysics"),
    "RobotModel": ("fuzzypass.physics", "RobotModel"),
    "Rule": ("fuzzypass.fuzzy", "Rule"),
    "Scenario": ("fuzzypass.world", "Scenario"),
    "ScenarioError": ("fuzzypass.world", "ScenarioError"),
    "SceneBatch": ("fuzzypass.world", "SceneBatch"),
    "SceneSource": ("fuzzypass.world", "SceneSource"),
    "Situation": ("fuzzypass.policies", "Situation"),
    "Speeds": ("fuzzypass.world", "Speeds"),
    "Term": ("fuzzypass.fuzzy", "Term"),
    "TuneResult": ("fuzzypass.tune", "TuneResult"),
    "Type2System": ("fuzzypass.fuzzy.type2", "Type2System"),
    "Variable": ("fuzzypass.fuzzy", "Variable"),
    "builtin_path": ("fuzzypass.fuzzy", "builtin_path"),
    "decide": ("fuzzypass.planner", "decide"),
    "dump_fis": ("fuzzypass.fuzzy", "dump"),
    "dumps_fis": ("fuzzypass.fuzzy", "dumps"),
    "evaluate": ("fuzzypass.fuzzy", "evaluate"),
    "evaluate_pass": ("fuzzypass.planner", "evaluate_pass"),
    "evaluate_policies": ("fuzzypass.evaluation", "evaluate_policies"),
    "explain": ("fuzzypass.fuzzy", "explain"),
    "get_model": ("fuzzypass.model", "get_model"),
    "get_physics": ("fuzzypass.physics", "get_physics"),
    "grade_map": ("fuzzypass.planner", "grade_map"),
    "infer": ("fuzzypass.fuzzy", "infer"),
    "load_fis": ("fuzzypass.fuzzy", "load"),
    "load_pass_system": ("fuzzypass.fuzzy", "load_pass_system"),
    "load_system": ("fuzzypass.fuzzy", "load_system"),
    "loads_fis": ("fuzzypass.fuzzy", "loads"),
    "plan": ("fuzzypass.planner", "plan"),
    "plan_many": ("fuzzypass.planner", "plan_many"),
    "random_scenario": ("fuzzypass.world", "random_scenario"),
    "random_scenes": ("fuzzypass.world", "random_scenes"),
    "simulate_kicks": ("fuzzypass.simulate", "simulate_kicks"),
    "simulate_pass": ("fuzzypass.simulate", "simulate_pass"),
    "tune": ("fuzzypass.tune", "tune"),
}


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use (then cached in this module)."""
    try:
        module, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'fuzzypass' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's names, the lazy ones included."""
    return sorted({*globals(), *_LAZY})


class _Package(types.ModuleType):
    """The package module: a submodule named like a public function stays behind the function.

    Importing :mod:`fuzzypass.tune` sets the package attribute ``tune`` to the
    submodule; ``fuzzypass.tune`` is the function :func:`~fuzzypass.tune.tune`,
    as it was when every name was imported up front.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _LAZY and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package

__all__ = [
    "COMPAT_MODES",
    "FIELD_PRESETS",
    "PAPER",
    "PASS_MODELS",
    "PHYSICS",
    "POLICIES",
    "BallModel",
    "ChipModel",
    "ChipOption",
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
    "PassSystem",
    "PhysicsRange",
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
    "ShotOption",
    "Situation",
    "Speeds",
    "Term",
    "TuneResult",
    "Type2System",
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
    "load_pass_system",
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
