"""How a recorded game makes its deciders: :data:`DeciderFactory` and :class:`DeciderSpec`.

A seek (:meth:`fuzzypass.games.GameLog.state_at`), the grade strip and each task of
:mod:`fuzzypass.replay_many` rebuild the world in a fresh
:class:`~fuzzypass.decisions.Decider` with its own world model, made by a factory. A
:class:`DeciderSpec` is a factory that is plain data, so that it can be sent to another
process (the strip's, a worker's, a Ray task's).

Example:
    >>> spec = DeciderSpec(team="blue")
    >>> d = spec()
    >>> d.world.team, d.dynamic, d.physics.name, d.hold
    ('blue', True, 'paper', 0.1)
    >>> DeciderSpec(hold=0.0)().hold  # no hold: each line's choice is its plan's best
    0.0
    >>> d = DeciderSpec(shots=True, chips=True)()
    >>> d.shots, d.chips
    (True, True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeAlias

from fuzzypass.hysteresis import HOLD

if TYPE_CHECKING:
    from fuzzypass.decisions import Decider
    from fuzzypass.world.live import WorldModel

__all__ = ["DeciderFactory", "DeciderSpec"]

DeciderFactory: TypeAlias = "Callable[[], Decider]"
"""Makes a fresh :class:`~fuzzypass.decisions.Decider` (its own world model) for one seek or pass."""


@dataclass(frozen=True)
class DeciderSpec:
    """A :data:`DeciderFactory` that can be sent to another process: the settings of a decider.

    Calling it makes a fresh :class:`~fuzzypass.decisions.Decider` with a new
    :class:`~fuzzypass.world.live.WorldModel`. The grade strip is computed in a child
    process from such a spec, so that it never holds the server's interpreter while a
    seek waits.

    Attributes:
        team: Our colour.
        side: The half we defend (``"auto"``: from the referee).
        preset: The field until geometry arrives (``None``: the world model's default).
        system: The fuzzy system (``None``: the model's).
        model: The pass model.
        physics: The physics planned with.
        dynamic: Plan with the dynamic analysis.
        hold: The margin of the decision lines' held ``choice``
            (:mod:`fuzzypass.hysteresis`; 0: none, each line's choice is its plan's best).
        shots: Plan the shot on goal too (the held choice may be a shot).
        chips: Plan chip passes too (realistic physics only; the paper's has none).
    """

    team: str = "yellow"
    side: str = "auto"
    preset: str | None = None
    system: Any = None
    model: Any = None
    physics: Any = None
    dynamic: bool = True
    hold: float = HOLD
    shots: bool = False
    chips: bool = False

    @property
    def measures(self) -> bool:
        """Whether its deciders plan with the physics they measure (``physics="measured"``).

        Example:
            >>> DeciderSpec(physics="measured").measures, DeciderSpec().measures
            (True, False)
        """
        return isinstance(self.physics, str) and self.physics == "measured"

    def __call__(self) -> Decider:
        """A fresh decider with a new world model, of these settings."""
        return self.decider()

    def decider(self, world_type: type[WorldModel] | None = None) -> Decider:
        """A fresh decider of these settings, its world model a ``world_type`` (``WorldModel``: ``None``).

        A subclass of :class:`~fuzzypass.world.live.WorldModel` can watch the frames the world
        takes (the physics timeline's pass reads their times so).
        """
        from fuzzypass.decisions import Decider
        from fuzzypass.world.live import WorldModel

        extra: dict[str, Any] = {} if self.preset is None else {"preset": self.preset}
        kind = WorldModel if world_type is None else world_type
        world = kind(team=self.team, side=self.side, **extra)  # type: ignore[arg-type]
        return Decider(
            world, self.system, dynamic=self.dynamic, physics=self.physics, model=self.model, hold=self.hold,
            shots=self.shots, chips=self.chips,
        )  # fmt: skip
