/* The words "out of date" on every result of an older scene: the Best Pass box, the table, the
 * Rule Viewer and the heatmap (and the faded pass lines). What is marked is worked out by
 * `staleMarks`, without the DOM.
 */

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
 * The notes beside each result.
 * @param {{note: string, planStale: boolean, hasPlan: boolean, rulesStale: boolean, dragging: boolean, mapStale: boolean}} m
 * @returns {{best: string, table: string, rules: string, heatmap: string}}
 */
export function staleMarks({ note, planStale, hasPlan, rulesStale, dragging, mapStale }) {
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

  function render() {
    const { state, els } = page;
    if (!state || !state.scene || page.watching) return;
    const failed = state.planError !== null && state.planVersion === state.version;
    const rulesStale = !S.explainCurrent(state);
    const mapStale = els.overlays.heatmap.checked && state.gradeKey !== S.gradeMapKey(state);
    const marks = staleMarks({
      note: staleNote(state.offline, els.calculate.live.checked),
      planStale: planShown() && !failed,
      hasPlan: !!state.plan,
      rulesStale,
      dragging: !!state.dragging,
      mapStale,
    });
    els.stale.best.textContent = marks.best;
    els.stale.table.textContent = marks.table;
    els.ruleViewer.root.classList.toggle("stale", rulesStale);
    els.stale.rules.textContent = marks.rules;
    els.field.heatmap.classList.toggle("stale", mapStale);
    els.stale.heatmap.textContent = marks.heatmap;
  }

  return { planShown, render };
}
