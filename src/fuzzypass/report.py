"""Markdown reports with PNG plots for ``fuzzypass evaluate --report DIR``.

Example:
    >>> import tempfile, pathlib
    >>> from fuzzypass.evaluation import evaluate_policies
    >>> r = evaluate_policies(scenes=20, seed=0, kicks=4)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     sorted(p.name for p in write_report(r, d, command="fuzzypass evaluate ..."))
    ['calibration.png', 'policies.png', 'report.json', 'report.md']
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from fuzzypass.evaluation import EvaluationReport
from fuzzypass.plot import pyplot, save_figure
from fuzzypass.tallies import PolicyStats
from fuzzypass.util import atomic_write

__all__ = ["holdout_table", "policy_table", "write_report"]


def _pct(v: float) -> str:
    return "n/a" if math.isnan(v) else f"{100 * v:.1f}%"


def policy_table(report: EvaluationReport) -> str:
    """The policy comparison as a Markdown table.

    ``blocked`` is the share a standing teammate stopped, ``illegal`` the share received in a
    defense area (:mod:`fuzzypass.judge_rules`); both are failed passes. A run with shots
    (``evaluate --shots``) adds each policy's shots, goals, shot share and goal rate (goals per
    shot); a missed shot counts in intercepted, out, blocked (or stopped) as a pass would.
    """
    shots = report.settings.get("shots", False)
    chips = report.settings.get("chips", False)
    more = " shots | goals | shot share | goal rate |" if shots else ""
    more += " chips | chip share | chip completion |" if chips else ""
    lines = [
        "| policy | completed (95% CI) | intercepted | out | blocked | illegal | mean progress (m) "
        "| expected gain (m) |" + more,
        "|---|---|---|---|---|---|---|---|" + ("---|" * 4 if shots else "") + ("---|" * 3 if chips else ""),
    ]
    for name, s in report.policies.items():
        cells = ""
        if shots and s.shots is not None and s.shot_share is not None and s.goal_rate is not None:
            cells = f" {s.shots} | {s.goals} | {_pct(s.shot_share)} | {_pct(s.goal_rate)} |"
        if chips and s.chips is not None and s.chip_share is not None and s.chip_completion_rate is not None:
            cells += f" {s.chips} | {_pct(s.chip_share)} | {_pct(s.chip_completion_rate)} |"
        lines.append(
            f"| {name} | {_pct(s.completion_rate)} ({_pct(s.ci95[0])} - {_pct(s.ci95[1])}) | "
            f"{_pct(s.interception_rate)} | {_pct(s.out_rate)} | {_pct(s.blocked_rate)} | "
            f"{_pct(s.illegal_rate)} | {s.mean_progress:.2f} | {s.expected_gain:.2f} |" + cells
        )
    return "\n".join(lines)


def _calibration_table(report: EvaluationReport) -> str:
    lines = ["| grade | candidates | mean grade | completion |", "|---|---|---|---|"]
    for b in report.calibration:
        if b.count:
            lines.append(f"| {b.low:g}-{b.high:g} | {b.count} | {b.mean_grade:.2f} | {_pct(b.completion)} |")
    return "\n".join(lines)


def holdout_table(rows: dict[str, PolicyStats]) -> str:
    """Systems compared on held-out scenes (``fuzzypass tune``) as a Markdown table.

    Example:
        >>> from fuzzypass.evaluation import evaluate_policies
        >>> r = evaluate_policies(scenes=5, seed=0, kicks=2, policies=["fuzzy-dynamic"], calibration=False)
        >>> print(holdout_table({"start": r.policies["fuzzy-dynamic"]}).splitlines()[0])
        | system | completed | intercepted | out | blocked | illegal | mean progress (m) | expected gain (m) |
    """
    stopped = any(r.stopped_rate is not None for r in rows.values())  # realistic physics only
    lines = [
        "| system | completed | intercepted | out | blocked | illegal |"
        + (" stopped |" if stopped else "")
        + " mean progress (m) | expected gain (m) |",
        "|---|---|---|---|---|---|" + ("---|" if stopped else "") + "---|---|",
    ]
    for label, r in rows.items():
        lines.append(
            f"| {label} | {100 * r.completion_rate:.1f}% | {100 * r.interception_rate:.1f}% | "
            f"{100 * r.out_rate:.1f}% | {100 * r.blocked_rate:.1f}% | {100 * r.illegal_rate:.1f}% | "
            + (f"{100 * (r.stopped_rate or 0.0):.1f}% | " if stopped else "")
            + f"{r.mean_progress:.3f} | {r.expected_gain:.3f} |"
        )
    return "\n".join(lines)


def plot_policies(report: EvaluationReport):  # type: ignore[no-untyped-def]
    """Stacked outcome shares and expected gain per policy."""
    plt = pyplot()
    names = list(report.policies)
    stats = [report.policies[n] for n in names]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    comp = [s.completion_rate for s in stats]
    shares = [
        ("completed", comp, "#2e7d32"),
        ("intercepted", [s.interception_rate for s in stats], "#c62828"),
        ("out", [s.out_rate for s in stats], "#9e9e9e"),
        ("blocked", [s.blocked_rate for s in stats], "#6a1b9a"),
        ("illegal", [s.illegal_rate for s in stats], "#f9a825"),
    ]
    if any(s.stopped_rate is not None for s in stats):  # realistic physics
        shares.append(("stopped", [s.stopped_rate or 0.0 for s in stats], "#8d6e63"))
    left = [0.0] * len(stats)
    for label, share, color in shares:  # the stacked bars, one outcome at a time
        ax1.barh(names, share, left=left, color=color, label=label)
        left = [a + b for a, b in zip(left, share, strict=True)]
    err = [[s.completion_rate - s.ci95[0] for s in stats], [s.ci95[1] - s.completion_rate for s in stats]]
    ax1.errorbar(comp, names, xerr=err, fmt="none", ecolor="black", capsize=3, lw=1)
    ax1.set_xlim(0, 1)
    ax1.invert_yaxis()
    ax1.set_xlabel("share of passes")
    ax1.legend(loc="lower right", fontsize=8)
    ax1.set_title("pass outcomes")
    gains = [s.expected_gain for s in stats]
    ax2.barh(names, gains, color=["#1565c0" if g >= 0 else "#ef6c00" for g in gains])
    ax2.axvline(0, color="black", lw=0.8)
    ax2.invert_yaxis()
    ax2.set_xlabel("expected gain per pass (m)")
    ax2.set_title(f"progress if completed, -{report.settings.get('penalty', 3):g} m otherwise")
    fig.tight_layout()
    return fig


def plot_calibration(report: EvaluationReport):  # type: ignore[no-untyped-def]
    """Completion rate against pass grade, in bins, with bin sizes."""
    plt = pyplot()
    bins = [b for b in report.calibration if b.count]
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=110)
    ax.plot([b.mean_grade for b in bins], [b.completion for b in bins], "o-", color="#1565c0")
    for b in bins:
        ax.annotate(
            f"{b.count}",
            (b.mean_grade, b.completion),
            textcoords="offset points",
            xytext=(0, 6),
            ha="center",
            fontsize=7,
            color="#555555",
        )
    ax.set_xlim(*report.grade_range)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("pass grade (bin mean)")
    ax.set_ylabel("completion rate (Monte Carlo)")
    ax.set_title("calibration: is a higher grade a safer pass?")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def write_report(report: EvaluationReport, folder: str | os.PathLike[str], *, command: str) -> list[Path]:
    """Write ``report.md``, ``report.json``, ``policies.png`` and ``calibration.png`` into ``folder``.

    Each file is written atomically (:func:`fuzzypass.util.atomic_write`).

    Returns:
        The paths written.
    """
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    save_figure(plot_policies(report), out / "policies.png")
    written.append(out / "policies.png")
    if report.calibration:
        save_figure(plot_calibration(report), out / "calibration.png")
        written.append(out / "calibration.png")
    st = report.settings
    md = [
        "# fuzzypass pass evaluation",
        "",
        f"`{command}`",
        "",
        f"{st.get('scenarios')} random scenes ({st.get('preset')}, {st.get('players')} per side), "
        f"{st.get('kicks')} kicks per pass with a {st.get('kick_sigma_deg')} degree direction error, "
        f"ball {st.get('ball_speed')} m/s, robots {st.get('robot_speed')} m/s, system `{st.get('system')}`, "
        f"seed {st.get('seed')}."
        + (f" With shots: a goal is worth {st.get('goal_gain'):g} m." if st.get("shots") else "")
        + (" With chips (judged over their flight)." if st.get("chips") else ""),
        "",
        "## Policies",
        "",
        policy_table(report),
        "",
        "![policies](policies.png)",
        "",
    ]
    if report.calibration:
        md += ["## Calibration", "", _calibration_table(report), "", "![calibration](calibration.png)", ""]
    atomic_write(out / "report.md", "\n".join(md))
    atomic_write(out / "report.json", json.dumps(report.to_dict(), indent=2, allow_nan=False) + "\n")
    written += [out / "report.md", out / "report.json"]
    return written
