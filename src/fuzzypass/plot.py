"""Pictures of planned scenes and fuzzy systems (matplotlib, the ``plot`` extra).

matplotlib is imported only when a function here is called.

Example:
    >>> import fuzzypass, io
    >>> scene = fuzzypass.random_scenario(2)
    >>> fig = plot_plan(scene, fuzzypass.plan(scene))
    >>> fig.savefig(io.BytesIO(), format="png")
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from fuzzypass.planner import Plan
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
    """Draw the field, both teams, the ball, pass lines coloured by grade, disks and the best pass.

    Args:
        scenario: The scene.
        plan: Its plan (from :func:`fuzzypass.plan`).
        title: Figure title (default: the best pass).

    Returns:
        A matplotlib figure.
    """
    plt = pyplot()
    from matplotlib.colors import Normalize

    f = scenario.field
    fig, ax = plt.subplots(figsize=(9, 9 * f.width / f.length + 0.8), dpi=110)
    _draw_field(ax, scenario)
    cmap = plt.get_cmap("RdYlGn")
    norm = Normalize(*plan.grade_range)
    _draw_options(ax, scenario, plan, lambda grade: cmap(norm(grade)))
    _draw_robots(ax, scenario)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, fraction=0.03, pad=0.02, label=f"pass {plan.model.grade_label}")
    top = plan.best
    ax.set_title(
        title
        or f"possessor {plan.possessor} -> {top.receiver}: grade {top.grade:.2f} "
        f"(static {top.static_grade:.2f}), move {top.move:.2f} m"
    )
    _frame(ax, scenario)
    fig.tight_layout()
    figure: Figure = fig
    return figure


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
        best = opt is plan.best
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
