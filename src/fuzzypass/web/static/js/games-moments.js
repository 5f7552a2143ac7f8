/* The replay's moments: the best passing chances of the log (GET /api/replay/moments?n=, best
 * first as the server orders them), a row each that goes there (a click anywhere on the row, or
 * its button by keyboard: Enter or Space; the arrow keys, Home and End move between the rows),
 * and the link that exports them as JSON lines. Its state is one object (`{list}`); what the list shows is `momentsView`,
 * without the DOM.
 */

import { NOT_ANSWERING } from "./api.js";
import { el } from "./dom.js";
import { momentText } from "./games.js";

/** How many moments the list asks for. */
export const MOMENTS = 10;

/** The word a moment's row ends with when its best action is not a pass (a decider with shots or chips). */
export const ACTION_WORDS = { shot: "shot", chip: "chip" };

/**
 * A moment's row text: `momentText`, and the best action's word when it is a shot or a chip.
 * @param {object} m a moment (`{t, possessor, receiver, grade, action?}`)
 * @returns {string}
 */
export function momentRowText(m) {
  const word = ACTION_WORDS[m.action];
  return word ? `${momentText(m)} (${word})` : momentText(m);
}

/**
 * The request of the moments (`format`: "jsonl" for the export link).
 * @param {number} [n]
 * @param {string|null} [format]
 * @returns {string}
 */
export function momentsQuery(n = MOMENTS, format = null) {
  return `/api/replay/moments?n=${n}${format ? `&format=${format}` : ""}`;
}

/**
 * What the moments list shows: a row per moment in the server's order (best first), the status
 * line, and whether the export link is hidden. A moment whose best action is a shot or a chip
 * says so (its row's `action`, and the word at the end of its text).
 * @param {object[]} list the moments (`{t, possessor, receiver, grade, action?}`)
 * @param {boolean} stripWhole whether the grade strip is computed (an empty list then says so)
 * @returns {{rows: {t: number, index: number, text: string, action?: string}[], status: string, exportHidden: boolean}}
 */
export function momentsView(list, stripWhole) {
  const rows = list.map((m, index) => {
    const row = { t: m.t, index, text: momentRowText(m) };
    return ACTION_WORDS[m.action] ? { ...row, action: m.action } : row;
  });
  const status = rows.length ? "" : stripWhole ? "moments: no passing chance in this log" : "";
  return { rows, status, exportHidden: !rows.length };
}

/**
 * Where a key moves the focus in the moments list: a row up or down, the first or the last.
 * @param {string} key a KeyboardEvent's `key`
 * @returns {number|"first"|"last"|null} null: not a key of the list
 * @example
 * [rowStep("ArrowDown"), rowStep("ArrowUp"), rowStep("Home"), rowStep("a")]; // [1, -1, "first", null]
 */
export function rowStep(key) {
  return { ArrowDown: 1, ArrowUp: -1, Home: "first", End: "last" }[key] ?? null;
}

/**
 * The moments list of the replay.
 * @param {{moments: HTMLElement, momentsStatus: HTMLElement, exportMoments: HTMLAnchorElement}} els
 * @param {object} bar the Games bar (games-view.js): `api`, `session`
 * @param {{seek: (t: number) => void, stripWhole: () => boolean}} hooks a moment's row seeks
 * @returns {{state: {list: object[]}, reset(), load(my: number), render()}}
 */
export function createMoments(els, bar, hooks) {
  const state = { list: [] };
  els.moments.addEventListener("click", (ev) => {
    const li = ev.target.closest("li");
    const b = li && li.querySelector("button.moment");
    if (b) hooks.seek(Number(b.dataset.t));
  });
  els.moments.addEventListener("keydown", (ev) => {
    const to = rowStep(ev.key);
    const b = ev.target.closest("button.moment");
    if (to === null || !b) return;
    const all = [...els.moments.querySelectorAll("button.moment")];
    const i = all.indexOf(b);
    const next = all[to === "first" ? 0 : to === "last" ? all.length - 1 : Math.min(all.length - 1, Math.max(0, i + to))];
    if (!next) return;
    ev.preventDefault();
    next.focus();
  });

  function render() {
    const v = momentsView(state.list, hooks.stripWhole());
    const items = v.rows.map((r) => {
      const li = el("li", { "data-t": r.t, title: "go to this moment" });
      const attrs = { type: "button", class: "moment", "data-t": r.t, "data-index": r.index };
      if (r.action) attrs["data-action"] = r.action;
      li.appendChild(el("button", attrs, r.text));
      return li;
    });
    els.moments.replaceChildren(...items);
    els.momentsStatus.textContent = v.status;
    els.exportMoments.hidden = v.exportHidden;
  }

  /** A new replay: no moments yet, the export link for its moments. */
  function reset() {
    state.list = [];
    els.exportMoments.href = momentsQuery(MOMENTS, "jsonl");
    render();
  }

  /** Load the moments (an answer for an older action than `my` is dropped). */
  async function load(my) {
    els.momentsStatus.textContent = "moments: loading…";
    let list;
    try {
      list = await bar.api(momentsQuery());
    } catch (e) {
      if (my === bar.session.gen) els.momentsStatus.textContent = `moments: ${e.network ? NOT_ANSWERING : e.message}`;
      return;
    }
    if (my !== bar.session.gen) return;
    state.list = Array.isArray(list) ? list : [];
    render();
  }

  return { state, reset, load, render };
}
