"""Pictures of planned scenes and fuzzy systems (matplotlib, the ``plot`` extra).

matplotlib is imported only when a function here is called. A plan asked for shots or
chips (``plan(..., shots=True, chips=True)``) is drawn as the page draws it: the shot
as a line from the ball to its aim with the open interval of the goal mouth and a cross
at the aim, each chip dashed in the air up to its first landing (a ring there) and solid
after, and the best action, whichever kind it is, drawn thickest and last. Their artists
carry a ``gid`` (``"shot-line"``, ``"shot-aim"``, ``"shot-open"``, ``"chip-air-R"``,
``"chip-ground-R"``, ``"chip-landing-R"`` for receiver ``R``) so they can be found.

Example:
    >>> import fuzzypass, io
    >>> scene = fuzzypass.random_scenario(2)
    >>> fig = plot_plan(scene, fuzzypass.plan(scene))
    >>> fig.savefig(io.BytesIO(), format="png")
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzypass.chips import ChipOption
from fuzzypass.planner import Plan
from fuzzypass.plans import ShotOption
from fuzzypass.util import atomic_open
from fuzzypass.world import Scenario

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot_plan", "pyplot", "save_figure"]


def pyplot() -> Any:
    """The ``pyplot`` module of matplotlib, on the Agg backend unless one was chosen (imported on first call).

    Raises:
        ImportError: matplotlib is not installed (the message names the ``plot`` extra).

    Example:
        >>> pyplot().__name__
        'matplotlib.pyplot'
    """
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        from matplotlib import pyplot
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("plotting needs matplotlib: pip install 'fuzzypass[plot]'") from None
    return pyplot


def plot_plan(scenario: Scenario, plan: Plan, *, title: str | None = None) -> Figure:
    """Draw the field, both teams, the ball, pass lines coloured by grade, disks and the best action.

    A plan with shots or chips draws them too and marks its best action (the module docstring
    says how); a plan without them is drawn as it always was.

    Args:
        scenario: The scene.
        plan: Its plan (from :func:`fuzzypass.plan`).
        title: Figure title (default: the best pass, or the best action when it is a shot or a chip).

    Returns:
        A matplotlib figure.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.random_scenario(3)
        >>> p = fuzzypass.plan(s, shots=True)
        >>> fig = plot_plan(s, p)
        >>> any(line.get_gid() == "shot-line" for line in fig.axes[0].lines) == (p.shot is not None)
        True
        >>> pyplot().close(fig)
    """
    plt = pyplot()
    from matplotlib.colors import Normalize

    f = scenario.field
    fig, ax = plt.subplots(figsize=(9, 9 * f.width / f.length + 0.8), dpi=110)
    _draw_field(ax, scenario)
    cmap = plt.get_cmap("RdYlGn")
    norm = Normalize(*plan.grade_range)

    def colour(grade: float) -> Any:
        return cmap(norm(grade))

    _draw_options(ax, scenario, plan, colour)
    _draw_shot(ax, scenario, plan, colour)
    _draw_chips(ax, scenario, plan, colour)
    _draw_robots(ax, scenario)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, fraction=0.03, pad=0.02, label=f"pass {plan.model.grade_label}")
    ax.set_title(title or _title(plan))
    _frame(ax, scenario)
    fig.tight_layout()
    figure: Figure = fig
    return figure


def _title(plan: Plan) -> str:
    """The default title: the best pass, or the best action when a shot or a chip grades better."""
    top = plan.best_action
    if isinstance(top, ShotOption):
        x, y = top.pass_point
        return f"possessor {plan.possessor} -> shot at ({x:.2f}, {y:.2f}): grade {top.grade:.2f}"
    if isinstance(top, ChipOption):
        return (
            f"possessor {plan.possessor} -> chip to {top.receiver}: grade {top.grade:.2f}, "
            f"lands at {top.landing:.2f} m"
        )
    return (
        f"possessor {plan.possessor} -> {top.receiver}: grade {top.grade:.2f} "
        f"(static {top.static_grade:.2f}), move {top.move:.2f} m"
    )


def _draw_field(ax: Any, scenario: Scenario) -> None:
    """The pitch, its halfway line and centre circle, and both goals (the attacked one in yellow)."""
    from matplotlib.patches import Circle, Rectangle

    f = scenario.field
    ax.add_patch(
        Rectangle((-f.half_length, -f.half_width), f.length, f.width, fc="#35503a", ec="white", lw=2)
    )
    ax.plot([0, 0], [-f.half_width, f.half_width], color="white", lw=1)
    ax.add_patch(Circle((0, 0), min(f.width, f.length) * 0.1, fill=False, ec="white", lw=1))
    for side in (-1, 1):
        gx = side * f.half_length
        ax.plot(
            [gx, gx],
            [-f.goal_width / 2, f.goal_width / 2],
            color="#ffd54f" if side > 0 else "white",
            lw=5,
        )


def _draw_options(ax: Any, scenario: Scenario, plan: Plan, color_of: Callable[[float], Any]) -> None:
    """Each receiver's option, worst first: its region (disk or reach region), candidates, pass and grade."""
    from matplotlib.patches import Circle, Polygon

    a = scenario.possessor_xy
    ids = list(plan.receivers)
    for opt in plan.options[::-1]:
        i = ids.index(opt.receiver)
        if plan.regions is not None and plan.regions.shape[1] > 2:  # realistic physics: the reach region
            ax.add_patch(
                Polygon(plan.regions[i], closed=True, fill=False, ec="white", lw=0.8, ls="--", alpha=0.6)
            )
        else:
            cx, cy, r = plan.disks[i]
            ax.add_patch(Circle((cx, cy), r, fill=False, ec="white", lw=0.8, ls="--", alpha=0.6))
        pts = plan.candidates[i][plan.valid[i]]
        ax.scatter(pts[:, 0], pts[:, 1], s=4, c="white", alpha=0.35, zorder=2)
        best = opt is plan.best_action
        ax.annotate(
            "",
            xy=opt.pass_point,
            xytext=tuple(a),
            arrowprops={"arrowstyle": "-|>", "color": color_of(opt.grade), "lw": 3.5 if best else 1.8},
            zorder=3,
        )
        b = scenario.team_xy[list(scenario.team_ids).index(opt.receiver)]
        if opt.move > 0:
            ax.plot(
                [b[0], opt.pass_point[0]],
                [b[1], opt.pass_point[1]],
                color="#90caf9",
                lw=1.2,
                ls=":",
            )
        ax.text(
            opt.pass_point[0],
            opt.pass_point[1] + 0.25,
            f"{opt.grade:.1f}",
            color="white",
            fontsize=8,
            ha="center",
            zorder=6,
        )


def _draw_shot(ax: Any, scenario: Scenario, plan: Plan, color_of: Callable[[float], Any]) -> None:
    """The shot, if the plan has one: ball to aim, the open interval on the goal line, a cross at the aim."""
    sh = plan.shot
    if sh is None:
        return
    a, (cx, cy) = scenario.possessor_xy, sh.pass_point
    best = sh is plan.best_action
    colour = color_of(sh.grade)
    z = 3.5 if best else 3
    ax.plot([a[0], cx], [a[1], cy], color=colour, lw=3.5 if best else 1.8, zorder=z, gid="shot-line")
    dx = cx - a[0]
    if sh.open_angle > 0 and abs(dx) > 1e-9:  # the open interval, met with the goal line
        bearing, half = np.arctan2(cy - a[1], dx), np.radians(sh.open_angle) / 2
        ys = a[1] + dx * np.tan(np.array([bearing - half, bearing + half]))
        ax.plot([cx, cx], ys, color=colour, lw=6, solid_capstyle="butt", zorder=z, gid="shot-open")
    ax.plot([cx], [cy], marker="x", ms=11, mew=2.5, color=colour, ls="none", zorder=z + 0.1, gid="shot-aim")
    words = f"shot {sh.grade:.1f}" if math.isfinite(sh.grade) else "shot refused"
    ax.text(cx - 0.3, cy + 0.3, words, color="white", fontsize=8, ha="right", zorder=6)


def _draw_chips(ax: Any, scenario: Scenario, plan: Plan, color_of: Callable[[float], Any]) -> None:
    """Each chip: dashed from the ball to its first landing (a ring there), solid on to its pass point."""
    a = scenario.possessor_xy
    for c in plan.chip_options[::-1]:
        best = c is plan.best_action
        colour, lw, z = color_of(c.grade), 3.5 if best else 1.8, 3.5 if best else 3
        end = np.asarray(c.pass_point, dtype=float)
        d = float(np.hypot(*(end - a)))
        land = end if not (d > 0 and c.landing < d) else a + (end - a) * max(0.0, c.landing) / d
        r = c.receiver
        ax.plot([a[0], land[0]], [a[1], land[1]], color=colour, lw=lw, ls="--", zorder=z, gid=f"chip-air-{r}")
        ax.plot([land[0], end[0]], [land[1], end[1]], color=colour, lw=lw, zorder=z, gid=f"chip-ground-{r}")
        ax.plot(
            [land[0]],
            [land[1]],
            marker="o",
            ms=7,
            mfc="none",
            mec=colour,
            mew=1.5,
            ls="none",
            zorder=z,
            gid=f"chip-landing-{r}",
        )
        words = f"chip {c.grade:.1f}" if math.isfinite(c.grade) else "chip refused"
        ax.text(land[0], land[1] - 0.35, words, color="white", fontsize=8, ha="center", zorder=6)


def _draw_robots(ax: Any, scenario: Scenario) -> None:
    """Both teams with their ids (ours blue, theirs red) and the ball at the possessor's feet."""
    from matplotlib.patches import Circle

    a = scenario.possessor_xy
    rr = max(scenario.robot_radius * 2.2, 0.15)
    for rid, (x, y) in zip(scenario.team_ids, scenario.team_xy, strict=True):
        ax.add_patch(Circle((x, y), rr, fc="#1565c0", ec="white", zorder=4))
        ax.text(x, y, str(rid), color="white", fontsize=8, ha="center", va="center", zorder=5)
    for rid, (x, y) in zip(scenario.opponent_ids, scenario.opponent_xy, strict=True):
        ax.add_patch(Circle((x, y), rr, fc="#c62828", ec="white", zorder=4))
        ax.text(x, y, str(rid), color="white", fontsize=8, ha="center", va="center", zorder=5)
    ax.add_patch(Circle((a[0] + rr, a[1] + rr * 0.3), rr * 0.45, fc="#ff9800", ec="black", zorder=6))


def _frame(ax: Any, scenario: Scenario) -> None:
    """Limits just beyond the field, equal axes, axis labels and the teams' legend."""
    from matplotlib.patches import Circle

    f = scenario.field
    ax.set_xlim(-f.half_length - 0.4, f.half_length + 0.4)
    ax.set_ylim(-f.half_width - 0.4, f.half_width + 0.4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), attacking the right-hand goal")
    ax.set_ylabel("y (m)")
    ax.legend(
        handles=[
            Circle((0, 0), 1, fc="#1565c0", label="me"),
            Circle((0, 0), 1, fc="#c62828", label="rival"),
        ],
        loc="upper left",
        fontsize=8,
        framealpha=0.8,
    )


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> None:
    """Save a figure atomically (:func:`fuzzypass.util.atomic_open`) and close it.

    The format follows the file's extension (PNG when there is none).
    """
    target = os.fspath(path)
    ext = os.path.splitext(target)[1].lstrip(".") or "png"
    try:
        with atomic_open(target) as fh:
            fig.savefig(fh, format=ext)
    finally:
        pyplot().close(fig)
