/* The words "out of date" on every result of an older scene: the Best Pass box, the table, the
 * Rule Viewer and the heatmap (and the faded pass lines); a scene the server refuses (a physics
 * parameter it cannot take) clears them instead and says, on each, what to fix; the outcome line
 * of a pass goes once the scene has changed after it. What is marked is worked out by
 * `staleMarks`, without the DOM.
 */

import { parameterLabel } from "./physics.js";
import * as S from "./state.js";

/** While a live drag is answered within this many ms, its results are not marked out of date in between. */
export const DRAG_GRACE_MS = 250;

/**
 * The note of a result out of date.
 * @param {boolean} offline the server did not answer
 * @param {boolean} live the page recalculates after every change
 * @returns {string}
 */
export function staleNote(offline, live) {
  if (offline) return "out of date — the server is not answering";
  return live ? "out of date — recalculating…" : "out of date — press Calculate";
}

/**
 * Whether the server refused the current scene (its plan request answered with an error, not a
 * server that does not answer): nothing of it can be calculated until the input is fixed.
 * @param {object} state
 * @returns {boolean}
 */
export function sceneRefused(state) {
  return state.planError !== null && state.planVersion === state.version;
}

/**
 * What to fix, in words, from the server's refusal: a physics parameter by its label.
 * @param {string} message the error's message, e.g. "physics.robot.v_max: 0.0 must be positive"
 * @param {(path: string) => string|null} [labelOf] a physics parameter's label by its path
 * @returns {string}
 * @example
 * fixText("physics.robot.v_max: 0.0 must be positive", () => "robot top speed");
 * // 'robot top speed is refused (0.0 must be positive): fix it under "physics parameters"'
 */
export function fixText(message, labelOf = () => null) {
  const text = String(message);
  const m = /^(?:scenario\.)?physics\.([\w.]+): ([\s\S]*)$/.exec(text);
  if (m) return `${labelOf(m[1]) || m[1]} is refused (${m[2]}): fix it under "physics parameters"`;
  return `the server refused the scene (${text}): fix what it names`;
}

/**
 * The notes beside each result. A refused scene (`refused`: what to fix) has no results: each
 * says so instead of "out of date".
 * @param {{note: string, planStale: boolean, hasPlan: boolean, rulesStale: boolean, dragging: boolean, mapStale: boolean, refused?: string}} m
 * @returns {{best: string, table: string, rules: string, heatmap: string}}
 */
export function staleMarks({ note, planStale, hasPlan, rulesStale, dragging, mapStale, refused = "" }) {
  if (refused) {
    const none = `not calculated — ${refused}`;
    return { best: none, table: none, rules: `no pass shown — ${refused}`, heatmap: mapStale ? `heatmap not calculated — ${refused}` : "" };
  }
  return {
    best: planStale ? note : "",
    table: planStale && hasPlan ? note : "",
    rules: rulesStale ? (dragging ? "out of date — follows when the drag ends" : note) : "",
    heatmap: mapStale ? "heatmap out of date — recalculating…" : "",
  };
}

/**
 * The out-of-date marks.
 * @param {object} page the page (main.js): `els`, `state`, `stats`, `watching`
 * @param {object} parts the page's parts: `view` (redrawn when a drag's grace ends)
 * @returns {{planShown: () => boolean, render: () => void}}
 */
export function createStaleMarks(page, parts) {
  const grace = { timer: null };

  /**
   * Whether the plan on screen is shown as out of date (faded lines, faded table, the words
   * "out of date"). During a live drag the plan is a frame or two behind and follows within a
   * round trip: marking and unmarking it at every move would only flicker. It is marked when no
   * plan has come for DRAG_GRACE_MS (a slow or absent server), and at once in every other case.
   */
  function planShown() {
    const { state, els, stats } = page;
    if (S.planCurrent(state)) return false;
    if (!state.dragging || !els.calculate.live.checked || state.offline) return true;
    const waited = performance.now() - Math.max(stats.lastPlanRenderedAt, state.dragStartedAt);
    if (waited >= DRAG_GRACE_MS) return true;
    clearTimeout(grace.timer);
    grace.timer = setTimeout(() => {
      parts.view.overlays();
      parts.view.plan();
    }, DRAG_GRACE_MS - waited + 1);
    return false;
  }

  const labelOf = (path) => parameterLabel(page.physicsInfo, path);

  /** What to fix for the current scene ("" when nothing is refused): its plan's refusal, else the Rule Viewer's. */
  function refusal() {
    const { state } = page;
    if (sceneRefused(state)) return fixText(state.planError, labelOf);
    const own = parts.rules && parts.rules.refusal ? parts.rules.refusal() : null;
    return own ? fixText(own, labelOf) : "";
  }

  function render() {
    const { state, els } = page;
    if (!state || !state.scene || page.watching) return;
    const failed = sceneRefused(state);
    const refused = refusal();
    const rulesStale = !S.explainCurrent(state) || !!refused;
    const mapStale = els.overlays.heatmap.checked && state.gradeKey !== S.gradeMapKey(state);
    const marks = staleMarks({
      note: staleNote(state.offline, els.calculate.live.checked),
      planStale: planShown() && !failed,
      hasPlan: !!state.plan,
      rulesStale,
      dragging: !!state.dragging,
      mapStale,
      refused,
    });
    els.stale.best.textContent = marks.best;
    els.stale.table.textContent = marks.table;
    els.ruleViewer.root.classList.toggle("stale", rulesStale);
    els.stale.rules.textContent = marks.rules;
    els.field.heatmap.classList.toggle("stale", mapStale);
    els.stale.heatmap.textContent = marks.heatmap;
    outcomeFollows(els.outcome, state.version);
  }

  /**
   * The server refused the scene's plan: what showed the plan of an earlier scene goes (the
   * field's pass lines and grades, the Rule Viewer's pass), and each result says what to fix.
   */
  function refused() {
    parts.view.overlays();
    parts.rules.render();
  }

  return { planShown, render, refused, refusal: () => refusal() || null };
}

/**
 * The outcome line of a pass (or of its undoing) goes once the scene has changed after it: it
 * speaks of a scene that is no longer on the field. `data-version` is the scene it was said for.
 * @param {HTMLElement} out the outcome line
 * @param {number} version the scene's version now
 */
function outcomeFollows(out, version) {
  const said = out.dataset.version;
  if (said === undefined || Number(said) === version) return;
  out.textContent = "";
  delete out.dataset.outcome;
  delete out.dataset.version;
}
