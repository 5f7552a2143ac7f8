/* The Possessor and Destination choosers: who has the ball (a change re-plans), and the teammate
 * that "send to DEST" passes to (a change shows its pass in the Rule Viewer).
 */

import { el } from "./dom.js";
import * as S from "./state.js";

/**
 * The teammates that can be the Destination: every one but the possessor, in the scene's order.
 * @param {object} state
 * @returns {string[]} their ids, as the chooser's values
 */
export function destinationChoices(state) {
  return S.players(state, "team")
    .filter((p) => p.id !== state.scene.possessor)
    .map((p) => String(p.id));
}

/**
 * The choosers.
 * @param {object} page the page (main.js): `els.possessor` (`{possessor, destination}`), `state`
 * @param {object} parts the page's parts: `editor` (the scene's changes)
 * @returns {{rebuild: () => void, clear: () => void, sync: () => void, showDestination: () => void}}
 */
export function createPossessorPanel(page, parts) {
  const els = page.els.possessor;
  els.possessor.addEventListener("change", (ev) => {
    parts.editor.afterChange(S.setPossessor(page.state, Number(ev.target.value), performance.now()), "possessor");
  });
  els.destination.addEventListener("change", (ev) => parts.editor.setDestination(Number(ev.target.value)));
  return {
    /** New robots: the possessor chooser lists our team. */
    rebuild() {
      els.possessor.replaceChildren(...S.players(page.state, "team").map((p) => el("option", { value: p.id }, `me ${p.id}`)));
    },
    /** No editable scene (a game's frame is on the field): both choosers say so (and are disabled, page-mode.js). */
    clear() {
      for (const select of [els.possessor, els.destination]) select.replaceChildren(el("option", { value: "" }, "— no scene"));
    },
    /** Show the scene's possessor and Destination (the Destination's options rebuilt when the teammates changed). */
    sync() {
      const { state } = page;
      els.possessor.value = String(state.scene.possessor);
      const dest = els.destination;
      const want = destinationChoices(state);
      const have = [...dest.options].map((o) => o.value);
      if (want.join() !== have.join()) dest.replaceChildren(...want.map((id) => el("option", { value: id }, `me ${id}`)));
      if (state.destination !== null) dest.value = String(state.destination);
    },
    /** The Destination changed elsewhere (a click on the table or the field, a plan's best pass). */
    showDestination() {
      els.destination.value = String(page.state.destination);
    },
  };
}
