/* The Best Pass box (and the best action when a shot or a chip beats every flat pass): who gets the best pass, its pass point, the receiver's run, its grade, the
 * kick under realistic physics, and the rivals' choices beside it (the "rivals" overlay on).
 */

import { actionKind } from "./actions.js";
import { rivalChoices } from "./field-rivals.js";
import { fmt, fmtPoint, gradeText } from "./format.js";

/**
 * The rivals' choices in words: "T me 9 at (x, y) · TM me 9 at (x, y)", or "" when the plan has none.
 * @param {object|null} plan
 * @returns {string}
 */
export function rivalsText(plan) {
  return rivalChoices(plan)
    .map((c) => `${c.label} me ${c.receiver} at ${fmtPoint(c.point)}`)
    .join(" · ");
}

/**
 * Fill the Best Pass box (the kick row only when the plan carries a kick: realistic physics).
 * @param {object} els `{box, player, point, move, grade, kick, kickLabel, rivals, rivalsLabel}`
 * @param {object} view `{plan, current, error, version, from, rivals, held}`: `error` is said on the
 *   player's line when there is no plan (a game's frame without a decision; the editable scene
 *   passes none: its refusal is the note beside the box); `from` is the best receiver's robot; `rivals` whether the rivals' choices are shown; `held` a game's held choice
 *   (the decision's `choice`) when it is kept though another graded higher: said beside the receiver
 */
export function renderBestPass(els, { plan, current, error, version, from, rivals = false, held = null }) {
  els.box.classList.toggle("stale", !current);
  if (els.rivals) {
    const text = rivals ? rivalsText(plan) : "";
    els.rivals.hidden = !text;
    els.rivalsLabel.hidden = !text;
    els.rivals.textContent = text || "—";
  }
  const kick = plan && plan.best && plan.best.kick_speed !== undefined ? plan.best : null;
  if (els.kick) {
    // the kick: only under realistic physics (the paper's ball has one speed)
    els.kick.hidden = !kick;
    els.kickLabel.hidden = !kick;
    els.kick.textContent = kick
      ? `${fmt(kick.kick_speed)} m/s, ball ${fmt(kick.ball_time)} s, arrives at ${fmt(kick.receive_speed)} m/s`
      : "—";
  }
  if (!plan) {
    for (const k of ["player", "point", "move", "grade"]) els[k].textContent = "—";
    delete els.box.dataset.receiver;
    if (error) els.player.textContent = error;
    return;
  }
  const b = plan.best;
  els.player.textContent = held && held.kept
    ? `me ${b.receiver}, held: me ${held.best_receiver} grades ${fmt(held.best_grade)} (this pass ${fmt(held.grade)})`
    : `me ${b.receiver}`;
  const top = plan.bestAction;
  if (top && actionKind(top) !== "pass") {
    // a shot or a chip grades above every flat pass: said beside the best pass
    const who = actionKind(top) === "shot" ? "a shot on goal" : `a chip to me ${top.receiver}`;
    els.player.textContent += ` (best action: ${who}, ${gradeText(top.grade, top.refused)})`;
  }
  els.point.textContent = fmtPoint(b.pass_point);
  els.move.textContent =
    b.move > 1e-6 && from ? `${fmtPoint(b.pass_point)} — ${fmt(b.move)} m from ${fmtPoint([from.x, from.y])}` : `stays at ${fmtPoint(b.pass_point)}`;
  els.grade.textContent = `${gradeText(b.grade, b.refused)} (static ${gradeText(b.static_grade, b.refused)})`;
  Object.assign(els.box.dataset, { receiver: b.receiver, grade: b.grade, x: b.pass_point[0], y: b.pass_point[1], version });
}
