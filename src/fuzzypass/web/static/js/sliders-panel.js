/* The x position / y position sliders: a player chooser and a slider per axis that move the
 * selected player (the sliders' labels name it, their outputs show its coordinates).
 */

import { fmt } from "./format.js";
import * as S from "./state.js";
import { el } from "./dom.js";

/**
 * The sliders' ranges: the field, centred on the origin.
 * @param {{length: number, width: number}} dims
 * @returns {{x: number[], y: number[]}} `[min, max]` per axis
 */
export function sliderRanges(dims) {
  return { x: [-dims.length / 2, dims.length / 2], y: [-dims.width / 2, dims.width / 2] };
}

/**
 * The sliders.
 * @param {object} page the page (main.js): `els.sliders` (`{player, x, y, xValue, yValue}`), `state`
 * @param {object} parts the page's parts: `editor` (select and move a robot)
 * @returns {{rebuild: (dims: object) => void, sync: (source: string) => void}}
 */
export function createSlidersPanel(page, parts) {
  const els = page.els.sliders;
  els.player.addEventListener("change", (ev) => {
    const [label, id] = ev.target.value.split("-");
    parts.editor.select(S.SIDE_OF_LABEL[label], Number(id));
  });
  for (const [axis, slider] of [
    ["x", els.x],
    ["y", els.y],
  ]) {
    slider.addEventListener("input", (ev) => {
      const { state } = page;
      const sel = state.selected;
      if (!sel || state.animating) return;
      const p = S.robot(state, sel.side, sel.id);
      const v = Number(ev.target.value);
      parts.editor.moveRobot(sel.side, sel.id, axis === "x" ? v : p.x, axis === "y" ? v : p.y, "slider");
    });
  }
  return { rebuild: (dims) => rebuild(els, page.state, dims), sync: (source) => sync(els, page.state, source) };
}

/** Every player in the chooser (grouped by side), the sliders' ranges the field's. */
function rebuild(els, state, dims) {
  const groups = S.SIDES.map(([side, label]) => {
    const grp = el("optgroup", { label });
    for (const p of S.players(state, side)) grp.appendChild(el("option", { value: S.keyOf(side, p.id) }, `${label} ${p.id}`));
    return grp;
  });
  els.player.replaceChildren(...groups);
  const r = sliderRanges(dims);
  [els.x.min, els.x.max] = r.x;
  [els.y.min, els.y.max] = r.y;
}

/**
 * Show the selected player on the sliders.
 * @param {object} els
 * @param {object} state
 * @param {string} source what changed the scene ("slider" leaves the sliders' own value alone)
 */
function sync(els, state, source) {
  const sel = state.selected;
  if (!sel) return;
  const p = S.robot(state, sel.side, sel.id);
  if (!p) return;
  els.player.value = S.keyOf(sel.side, sel.id);
  if (source !== "slider") {
    els.x.value = p.x;
    els.y.value = p.y;
  }
  // the sliders' labels name the player ("x of me 3")
  const who = `${S.LABEL[sel.side]} ${sel.id}`;
  for (const [input, axis] of [
    [els.x, "x"],
    [els.y, "y"],
  ]) {
    const text = `${axis} of ${who}`;
    if (input.labels && input.labels[0] && input.labels[0].textContent !== text) input.labels[0].textContent = text;
  }
  els.xValue.textContent = fmt(p.x);
  els.yValue.textContent = fmt(p.y);
}
