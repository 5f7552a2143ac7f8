/* The editable scene on screen: its robots, ball, pass lines, disks, trails and heatmap on the
 * field, and its plan in the Best Pass box and the table. While a game's frame is watched
 * (`page.watching`) none of them draws. Each drawing is timed (window.fuzzypassPage.stats).
 */

import { renderBestPass } from "./best-pass.js";
import { renderPlanRows } from "./plan-table.js";
import * as S from "./state.js";
import { timed } from "./stats.js";

/**
 * The scene's drawing.
 * @param {object} page the page (main.js): `els`, `state`, `model`, `ramp`, `stats`, `watching`
 * @param {object} parts the page's parts: `field` (field.js), `stale` (the out-of-date marks)
 * @returns {{scene: () => void, overlays: () => void, plan: () => void, heatmap: () => void}}
 */
export function createSceneView(page, parts) {
  const { stats, els } = page;

  const overlays = timed(stats, "renderOverlays", () => {
    if (page.watching) return;
    const { state } = page;
    parts.field.renderTrails(state.trails);
    parts.field.renderOverlays({
      plan: state.anim ? null : state.plan,
      stale: parts.stale.planShown(),
      possessor: S.possessorRobot(state),
      destination: state.destination,
      robotOf: (id) => S.robot(state, "team", id),
      linesOn: els.overlays.lines.checked,
      disksOn: els.overlays.disks.checked,
      rivalsOn: els.overlays.rivals.checked,
      ramp: page.ramp,
    });
  });

  const scene = timed(stats, "renderScene", () => {
    if (page.watching) return;
    const { state } = page;
    parts.field.renderRobots(state.scene, { anim: state.anim, destination: state.destination, selected: state.selected });
    const opt = S.planCurrent(state) ? S.optionOf(state, state.destination) : null;
    parts.field.renderBall({ anim: state.anim, possessor: S.possessorRobot(state), toward: opt ? opt.pass_point : null });
    overlays();
  });

  const plan = timed(stats, "renderPlan", () => {
    if (page.watching) return;
    const { state, model, ramp } = page;
    const current = !parts.stale.planShown();
    const from = state.plan && state.plan.best ? S.robot(state, "team", state.plan.best.receiver) : null;
    const rivals = els.overlays.rivals.checked;
    // a refused scene's words are the note beside Best Pass (stale-marks.js: what to fix, by the
    // parameter's label), not the server's raw detail on the best player's line
    renderBestPass(els.best, { plan: state.plan, current, error: null, version: state.planVersion, from, rivals });
    renderPlanRows(els.passTable, { plan: state.plan, current, destination: state.destination, model, ramp });
    parts.stale.render();
  });

  const heatmap = timed(stats, "drawHeatmap", () => {
    if (page.watching) return;
    parts.field.renderHeatmap(els.overlays.heatmap.checked ? page.state.gradeMap : null, page.ramp, page.state.version);
  });

  return { scene, overlays, plan, heatmap };
}
