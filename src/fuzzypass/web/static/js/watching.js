/* A game's frame on the field (live or replay): while it is watched, the editable scene's own
 * drawing and plan panels stand aside, and the field, the Best Pass box and the table show the
 * frame's robots, ball, options and best pass. A frame with a scenario can become the editable scene.
 */

import { renderBestPass } from "./best-pass.js";
import { framePlan, frameScene, heldPlan, noDecisionReason, sameField, sameRobots } from "./games.js";
import { renderPlanRows } from "./plan-table.js";
import { clone } from "./scene.js";
import * as S from "./state.js";

/** The plan panels follow a game's frames at most this often (ms): a table at 60 Hz is only flicker. */
export const GAME_TABLE_MS = 200;

/**
 * The game's frames on the field.
 * @param {object} page the page (main.js): `els`, `state`, `model`, `ramp`, `watching` (set here)
 * @param {object} parts the page's parts: `field`, `editor`, `view`, `stale`
 * @returns {{set: (on: boolean) => void, show: (frame: object) => void, edit: (frame: object) => boolean}}
 */
export function createWatching(page, parts) {
  const w = { page, parts, scene: null, tableAt: 0 }; // the scene of the frame drawn last; when the panels last showed one (ms)
  return {
    set: (on) => setWatching(w, on),
    show: (frame) => showFrame(w, frame),
    /** A game's frame becomes the editable scene (false when it has none: no "scenario"). */
    edit(frame) {
      if (!frame.scenario || typeof frame.scenario !== "object") return false;
      setWatching(w, false);
      parts.editor.setScene(clone(frame.scenario), "game");
      return true;
    },
  };
}

/** A game's frame goes on the field, or the editable scene comes back. */
function setWatching(w, on) {
  const { page, parts } = w;
  if (page.watching === on) return;
  page.watching = on;
  w.scene = null;
  w.tableAt = 0;
  document.body.classList.toggle("watching", on);
  if (on) {
    parts.field.renderHeatmap(null, page.ramp, 0);
    parts.field.renderTrails(null);
    for (const note of Object.values(page.els.stale)) note.textContent = "";
    page.els.field.heatmap.classList.remove("stale");
    return;
  }
  if (!page.state.scene) return;
  parts.editor.rebuild();
  parts.view.scene();
  parts.view.plan();
  parts.editor.controls("game");
  parts.view.heatmap();
  parts.stale.render();
}

/**
 * Draw a game's frame: its robots, ball, possessor, every option with its grade, and the pass to
 * make: the decision's held choice (the table lists the plan's options as planned).
 */
function showFrame(w, frame) {
  const { page, parts } = w;
  const { field } = parts;
  const scene = frameScene(frame, w.scene ? w.scene.field : S.fieldOf(page.state));
  const plan = heldPlan(frame);
  if (!w.scene || !sameField(w.scene.field, scene.field)) {
    field.drawPitch(scene.field);
    w.scene = null;
  }
  if (!w.scene || !sameRobots(w.scene, scene)) field.rebuildRobots(scene);
  w.scene = scene;
  const robotOf = (id) => scene.team.find((p) => p.id === id);
  const possessor = scene.possessor === null ? undefined : robotOf(scene.possessor);
  field.renderRobots(scene, { anim: null, destination: null, selected: null });
  const ball = frame.world.ball;
  const hasBall = Array.isArray(ball) && Number.isFinite(ball[0]) && Number.isFinite(ball[1]);
  field.renderBall({ anim: hasBall ? { ball } : null, possessor, toward: plan ? plan.best.pass_point : null });
  const { els, ramp, model } = page;
  field.renderOverlays({ plan, stale: false, possessor, destination: null, robotOf, linesOn: els.overlays.lines.checked, disksOn: els.overlays.disks.checked, ramp });
  const now = performance.now();
  if (now - w.tableAt < GAME_TABLE_MS) return;
  w.tableAt = now;
  const error = plan ? null : `no decision: ${noDecisionReason(frame)}`;
  const held = plan && plan.plannedBest ? frame.decision.choice : null;
  renderBestPass(els.best, { plan, current: true, error, version: frame.frame, from: plan ? robotOf(plan.best.receiver) : null, held });
  renderPlanRows(els.passTable, { plan: framePlan(frame), current: true, destination: null, model, ramp });
}
