/* The pitch of the field: its surround, lines, centre circle, defense areas, goals, labels and
 * ticks, and the clip and heatmap rectangles sized to it. Field metres, y up (drawn as -y).
 */

import { svg } from "./dom.js";

/** Metres drawn around the field. */
export const MARGIN = 0.7;

/**
 * The viewBox of a field with its margin.
 * @param {{length: number, width: number}} d
 * @returns {string}
 */
export function viewBoxOf(d) {
  return `${-d.length / 2 - MARGIN} ${-d.width / 2 - MARGIN} ${d.length + 2 * MARGIN} ${d.width + 2 * MARGIN}`;
}

/**
 * The two defense areas of a field in drawing coordinates (y down): `defense_width` along each
 * goal line, centred on the goal, `defense_depth` into the field; none when either is 0 or missing.
 * @param {{length: number, width: number, defense_width?: number, defense_depth?: number}} d
 * @returns {{side: string, x: number, y: number, width: number, height: number}[]} ours, then the one we attack
 */
export function defenseAreas(d) {
  const w = Math.min(+d.defense_width || 0, d.width);
  const depth = Math.min(+d.defense_depth || 0, d.length / 2);
  if (!(w > 0 && depth > 0)) return [];
  const y = -w / 2;
  return [
    { side: "own", x: -d.length / 2, y, width: depth, height: w },
    { side: "attack", x: d.length / 2 - depth, y, width: depth, height: w },
  ];
}

/**
 * The defense areas: hatched, tinted rectangles with their boundary (a pattern of their own,
 * its spacing following the field's size), under the field lines.
 * @param {SVGGElement} lines the lines layer
 * @param {object} d the field
 * @param {number} lw the field lines' width
 */
function drawDefenseAreas(lines, d, lw) {
  const areas = defenseAreas(d);
  if (!areas.length) return;
  const step = Math.max(0.18, d.length / 60);
  const defs = svg("defs", {}, lines);
  const hatch = svg("pattern", { id: "area-hatch", patternUnits: "userSpaceOnUse", width: step, height: step, patternTransform: "rotate(45)" }, defs);
  svg("line", { x1: 0, y1: 0, x2: 0, y2: step, class: "area-hatch", "stroke-width": step * 0.28 }, hatch);
  for (const a of areas) {
    const r = svg("rect", { x: a.x, y: a.y, width: a.width, height: a.height, class: `defense-area ${a.side}`, fill: "url(#area-hatch)", "stroke-width": lw * 1.3, "data-area": a.side }, lines);
    svg("title", {}, r).textContent = `defense area (${a.side === "own" ? "ours" : "theirs"}): only the goalkeeper may be in it; a pass into it is refused`;
  }
}

/**
 * Draw the pitch of a field.
 * @param {object} els `{svg, pitch, lines, heatmap, clipRect}`
 * @param {{length: number, width: number, goal_width: number, defense_width?: number, defense_depth?: number}} d
 */
export function drawPitch(els, d) {
  const L = d.length;
  const W = d.width;
  els.svg.setAttribute("viewBox", viewBoxOf(d));
  const g = els.pitch;
  g.replaceChildren();
  svg("rect", { x: -L / 2 - MARGIN, y: -W / 2 - MARGIN, width: L + 2 * MARGIN, height: W + 2 * MARGIN, class: "surround" }, g);
  svg("rect", { x: -L / 2, y: -W / 2, width: L, height: W, class: "pitch" }, g);
  const lines = els.lines;
  lines.replaceChildren();
  const lw = Math.max(0.03, L / 400);
  const line = { class: "pitch-line", "stroke-width": lw };
  drawDefenseAreas(lines, d, lw);
  svg("rect", { x: -L / 2, y: -W / 2, width: L, height: W, ...line }, lines);
  svg("line", { x1: 0, y1: -W / 2, x2: 0, y2: W / 2, ...line }, lines);
  svg("circle", { cx: 0, cy: 0, r: Math.min(W, L) / 10, ...line }, lines);
  svg("circle", { cx: 0, cy: 0, r: lw * 1.5, class: "pitch-spot" }, lines);
  const gw = d.goal_width;
  const depth = Math.min(0.45, MARGIN * 0.6);
  // the goal we attack (right) and ours (left)
  svg("rect", { x: L / 2, y: -gw / 2, width: depth, height: gw, class: "goal attack", "stroke-width": lw }, lines);
  svg("rect", { x: -L / 2 - depth, y: -gw / 2, width: depth, height: gw, class: "goal own", "stroke-width": lw }, lines);
  drawLabels(lines, L, W);
  for (const [k, v] of Object.entries({ x: -L / 2, y: -W / 2, width: L, height: W })) els.clipRect.setAttribute(k, v);
  const hm = els.heatmap;
  hm.setAttribute("x", -L / 2);
  hm.setAttribute("y", -W / 2);
  hm.setAttribute("width", L);
  hm.setAttribute("height", W);
}

/** The goal we attack, the field's size, and x ticks at the ends and the middle. */
function drawLabels(lines, L, W) {
  const fs = Math.max(0.22, L / 55);
  const t = svg("text", { x: L / 2 - 0.1, y: -W / 2 - MARGIN * 0.3, class: "pitch-label", "font-size": fs, "text-anchor": "end" }, lines);
  t.textContent = "goal we attack →";
  const t2 = svg("text", { x: -L / 2 + 0.1, y: -W / 2 - MARGIN * 0.3, class: "pitch-label", "font-size": fs }, lines);
  t2.textContent = `${L} × ${W} m`;
  for (const x of [-L / 2, 0, L / 2]) {
    const tx = svg("text", { x, y: W / 2 + MARGIN * 0.65, class: "pitch-tick", "font-size": fs * 0.8, "text-anchor": "middle" }, lines);
    tx.textContent = `x ${x > 0 ? "+" : ""}${x}`;
  }
}
