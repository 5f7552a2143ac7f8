/* The status line under the page's title: errors, a server that does not answer (every result is
 * then marked out of date until a call is answered), a move refused because robots would overlap.
 */

import { NOT_ANSWERING } from "./api.js";

/**
 * The status line.
 * @param {object} page the page (main.js): `els.status`, `state`, `stats`
 * @param {object} parts the page's parts: `stale` (the out-of-date marks), `physics` (its panel)
 * @returns {object} `{set, report, down, up, refuse, accept, calculated}`
 */
export function createStatusLine(page, parts) {
  const line = page.els.status;

  function set(msg, kind = "") {
    line.textContent = msg;
    line.className = `status ${kind}`;
  }

  /** The server does not answer: said in the status line; every result is marked out of date. */
  function down() {
    set(NOT_ANSWERING, "error");
    line.dataset.network = "1";
    const { state } = page;
    if (state && state.scene) {
      state.offline = true;
      parts.stale.render();
    }
  }

  /** A call was answered: a "not answering" status goes. */
  function up() {
    const { state } = page;
    if (!state || !state.offline) return;
    state.offline = false;
    if (line.dataset.network) {
      delete line.dataset.network;
      set("");
    }
    parts.stale.render();
  }

  return {
    set,
    down,
    up,
    /** An error of a call: said (beside a physics parameter too when it names one) and counted. */
    report(e) {
      const msg = String(e && e.message ? e.message : e);
      page.stats.errors.push(msg);
      if (parts.physics) parts.physics.showError(e);
      if (e && e.network) down();
      else set(msg, "error");
    },
    /** A move refused (robots would overlap): said until a move is accepted. */
    refuse(msg) {
      set(msg, "error");
      line.dataset.refused = "overlap";
    },
    accept() {
      if (line.dataset.refused !== "overlap") return;
      delete line.dataset.refused;
      set("");
    },
    /** A plan came: an error of an earlier Calculate goes. */
    calculated() {
      if (line.classList.contains("error") && line.textContent.startsWith("Calculate")) set("");
    },
  };
}
