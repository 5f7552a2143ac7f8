/* Calculate, "live", "dynamic analysis", "Shots" and "Chips": the plan of the scene (POST /api/plan, at most one in
 * flight, always the latest scene; with the rivals' choices while the "rivals" overlay is on) with
 * its timing line, and the grade heatmap (POST /api/grade_map).
 */

import { splitActions } from "./actions.js";
import { api, serverTimingMs } from "./api.js";
import { timingText } from "./format.js";
import { requestParts } from "./physics.js";
import { coalesced } from "./schedule.js";
import * as S from "./state.js";

/** Columns of the grade heatmap (its rows follow the field's shape). */
export const HEATMAP_COLUMNS = 120;
/** How many plan round trips (and drag plans' phases) the figures keep. */
const ROUND_TRIPS_KEPT = 200;
const PHASES_KEPT = 2000;

/**
 * The heatmap's grid for a field: HEATMAP_COLUMNS along it, rows in proportion (at least 2).
 * @param {{length: number, width: number}} f
 * @returns {{nx: number, ny: number}}
 */
export function heatmapGrid(f) {
  const nx = HEATMAP_COLUMNS;
  return { nx, ny: Math.max(2, Math.round((nx * f.width) / f.length)) };
}

/**
 * The plan's requests and controls.
 * @param {object} page the page (main.js): `els.calculate` (`{button, live, dynamic, shots, chips, timing}`), `state`, `stats`
 * @param {object} parts the page's parts: `status`, `view`, `rules`, `physics`, `possessor`, `stale`
 * @returns {object} `{plan(), gradeMap(), ensurePlan(), idle()}`: plan() and gradeMap() ask for them
 */
export function createCalculate(page, parts) {
  const onError = (e) => parts.status.report(e);
  const plan = coalesced(() => runPlan(page, parts), { onError });
  const gradeMap = coalesced(() => runGradeMap(page, parts), { minInterval: 120, onError });
  const els = page.els.calculate;
  els.button.addEventListener("click", () => {
    S.invalidatePlan(page.state);
    plan();
  });
  els.live.addEventListener("change", () => {
    if (els.live.checked) plan();
    parts.stale.render();
  });
  for (const box of [els.dynamic, els.shots, els.chips]) {
    box.addEventListener("change", () => {
      S.invalidatePlan(page.state);
      plan();
    });
  }

  /** The plan of the current scene, asked for when it is not there yet (null when none comes). */
  async function ensurePlan() {
    const { state } = page;
    if (S.planCurrent(state)) return state.plan;
    plan();
    await plan.idle();
    if (!S.planCurrent(state)) {
      plan();
      await plan.idle();
    }
    return S.planCurrent(state) ? state.plan : null;
  }

  return { plan, gradeMap, ensurePlan, idlePlan: plan.idle, idleGradeMap: gradeMap.idle };
}

async function runGradeMap(page, parts) {
  const { state, els } = page;
  if (!els.overlays.heatmap.checked || !state.scene) return;
  const key = S.gradeMapKey(state);
  if (key === state.gradeKey) return;
  const m = await api("/api/grade_map", { ...requestParts(state.scene), ...heatmapGrid(S.fieldOf(state)) });
  state.gradeMap = m;
  state.gradeKey = key;
  parts.view.heatmap();
  parts.stale.render();
}

async function runPlan(page, parts) {
  const { state, els } = page;
  if (!state || !state.scene) return;
  const v = state.version;
  const changedAt = state.changedAt;
  const body = requestParts(state.scene);
  const t0 = performance.now();
  let p;
  let serverMs = null;
  const onResponse = (r) => {
    serverMs = serverTimingMs(r.headers.get("Server-Timing"), "plan");
  };
  try {
    const c = els.calculate;
    const ask = { ...body, dynamic: c.dynamic.checked, peers: els.overlays.rivals.checked, shots: c.shots.checked, chips: c.chips.checked };
    p = splitActions(await api("/api/plan", ask, { onResponse }));
  } catch (e) {
    planRefused(page, parts, v, e);
    return;
  }
  const tAnswer = performance.now();
  parts.status.up();
  const wasAuto = state.destinationAuto;
  if (!S.acceptPlan(state, p, v)) return;
  if (S.planCurrent(state)) parts.physics.clearErrors(); // the scene's physics was accepted
  if (wasAuto && !state.destinationAuto) parts.possessor.showDestination();
  parts.view.plan();
  parts.view.scene();
  planTimed(page, v, changedAt, { t0, tAnswer, serverMs });
  parts.status.calculated();
  parts.rules.schedule();
}

/** No plan came: a server that does not answer, or one that refused the scene. */
function planRefused(page, parts, v, e) {
  const { state } = page;
  if (e.network) {
    // the plan shown stays, marked out of date: it is not this scene's
    if (state.planVersion === v) S.invalidatePlan(state);
    parts.status.down();
    parts.view.plan();
    return;
  }
  S.planFailed(state, v, e.message);
  parts.physics.showError(e);
  parts.view.plan();
  parts.stale.refused(); // the field's lines and the Rule Viewer of an earlier scene go (stale-marks.js)
  parts.status.set(`Calculate: ${e.message}`, "error");
}

/**
 * The figures of a plan shown (window.fuzzypassPage.stats) and the timing line. A plan that
 * answers drag moves also records where their time went (`stats.planPhases`): `wait` from the
 * oldest move it answers to its request leaving (the request in flight before it), `fetch` the
 * round trip (of which `server` on the server) and `render` its drawing up to the table.
 */
function planTimed(page, v, changedAt, { t0, tAnswer, serverMs }) {
  const { stats, state, els } = page;
  const now = performance.now();
  stats.plans += 1;
  stats.renderedVersion = v;
  stats.lastPlanRenderedAt = now;
  stats.lastLatency = now - changedAt;
  // every drag move this plan covers (its scene is at least as new) is answered now
  const answered = S.answeredMoves(state, v);
  for (const t of answered) stats.dragLatencies.push(now - t);
  if (answered.length) {
    const wait = Math.max(0, t0 - answered[0]);
    stats.planPhases.push({ wait, fetch: tAnswer - t0, server: serverMs, render: now - tAnswer, moves: answered.length });
    if (stats.planPhases.length > PHASES_KEPT) stats.planPhases.shift();
    requestAnimationFrame(() => {
      const painted = performance.now();
      for (const t of answered) stats.dragPaintLatencies.push(painted - t);
    });
  }
  stats.planRoundTrips.push(now - t0);
  if (stats.planRoundTrips.length > ROUND_TRIPS_KEPT) stats.planRoundTrips.shift();
  stats.planServerMs = serverMs;
  // a plan that answers after the page went into a replay or a live game speaks of no scene shown
  const mode = document.body.dataset.mode;
  if (mode === "replay" || mode === "live") return;
  els.calculate.timing.textContent = timingText(serverMs, now - t0);
  els.calculate.timing.dataset.serverMs = serverMs === null ? "" : String(serverMs);
}
