/* A game's frame on the field (live or replay): while it is watched, the editable scene's own
 * drawing and plan panels stand aside, and the field, the Best Pass box and the table show the
 * frame's robots, ball, options and best pass; Random Positioning shows its field, and the panels
 * that work on an editable scene are emptied and disabled (page-mode.js). A frame with a scenario
 * can become the editable scene, its origin named ("pause into a scene").
 */

import { renderBestPass } from "./best-pass.js";
import { clock, framePlan, frameScene, heldPlan, noDecisionReason, sameField, sameRobots } from "./games.js";
import { renderPlanRows } from "./plan-table.js";
import { clone } from "./scene.js";
import * as S from "./state.js";

/** The plan panels follow a game's frames at most this often (ms): a table at 60 Hz is only flicker. */
export const GAME_TABLE_MS = 200;

/**
 * The game's frames on the field.
 * @param {object} page the page (main.js): `els`, `state`, `model`, `ramp`, `game` (the Games bar's
 *   `{mode, name}`), `watching` (set here)
 * @param {object} parts the page's parts: `field`, `editor`, `view`, `stale`, `positions`,
 *   `possessor`, `random`, `mode`
 * @returns {{set: (on: boolean) => void, show: (frame: object) => void, edit: (frame: object) => boolean}}
 */
export function createWatching(page, parts) {
  const w = { page, parts, scene: null, tableAt: 0 }; // the scene of the frame drawn last; when the panels last showed one (ms)
  return {
    set: (on) => setWatching(w, on),
    show: (frame) => showFrame(w, frame),
    /** A game's frame becomes the editable scene, its origin named (false when it has none: no "scenario"). */
    edit(frame) {
      if (!frame.scenario || typeof frame.scenario !== "object") return false;
      page.state.nextOrigin = { text: originText(page.game, frame) }; // the mode is "scene" from here on
      setWatching(w, false, true); // the new scene is drawn next: the old one is not drawn on the way
      parts.editor.setScene(clone(frame.scenario), "game");
      return true;
    },
  };
}

/**
 * Where a paused scene came from, in words.
 * @param {{mode: null|"live"|"replay", name: string|null}|null} game what the Games bar watches
 * @param {{t: number, frame: number}} frame
 * @returns {string} e.g. "replay game.log at 0:05.5", "the live game (frame 1234)"
 */
export function originText(game, frame) {
  if (game && game.mode === "live") return `the live game (frame ${frame.frame})`;
  return `replay ${(game && game.name) || "of a log"} at ${clock(frame.t)}`;
}

/**
 * A game's frame goes on the field (the scene's panels emptied), or the editable scene comes back
 * (redrawn, unless `quiet`: a new scene is installed next).
 */
function setWatching(w, on, quiet = false) {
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
    // the editable scene's own words leave with it: its boxes, its choosers, its pass's outcome
    parts.positions.clear();
    parts.possessor.clear();
    page.els.outcome.textContent = "";
    delete page.els.outcome.dataset.outcome;
    parts.mode.refresh();
    return;
  }
  parts.mode.refresh();
  if (!page.state.scene || quiet) return;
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
  if (!w.scene || !sameRobots(w.scene, scene)) {
    field.rebuildRobots(scene);
    parts.random.showGame(scene); // Random Positioning shows the game's field and players
  }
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
