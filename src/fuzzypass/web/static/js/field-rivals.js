/* The rivals' choices on the field: for each rival policy in the plan's "peers" (POST /api/plan
 * with "peers": true; fuzzypass.web.rivals) a hollow marker at its pass point (a diamond for UBC
 * Thunderbots, a triangle for TIGERs Mannheim), its label ("T", "TM") and a thin dashed line
 * from the passer, above fuzzypass's own pass lines. Redrawn only when what it shows changed.
 */

import { svg } from "./dom.js";
import { fmtPoint } from "./format.js";

/** The rival policies the plan may carry, in the order they are drawn and listed. */
export const RIVALS = Object.freeze([
  Object.freeze({ name: "thunderbots", label: "T", team: "UBC Thunderbots", shape: "diamond" }),
  Object.freeze({ name: "tigers", label: "TM", team: "TIGERs Mannheim", shape: "triangle" }),
]);

/**
 * The rivals' choices a plan carries, in RIVALS order (a rival it lacks is left out).
 * @param {object|null} plan the body of /api/plan
 * @returns {{name: string, label: string, team: string, shape: string, receiver: number, point: number[]}[]}
 */
export function rivalChoices(plan) {
  const peers = plan && plan.peers && typeof plan.peers === "object" ? plan.peers : {};
  return RIVALS.filter((r) => {
    const c = peers[r.name];
    return !!c && Array.isArray(c.pass_point) && c.pass_point.length === 2 && c.pass_point.every(Number.isFinite);
  }).map((r) => ({ ...r, receiver: peers[r.name].receiver, point: peers[r.name].pass_point }));
}

/**
 * The outline of a rival's marker about `(x, y)` (drawing coordinates): a diamond, or a
 * triangle pointing up, both `s` from the centre to a corner.
 * @param {string} shape "diamond" or "triangle"
 * @param {number} x
 * @param {number} y
 * @param {number} s
 * @returns {string} an SVG path
 */
export function markerPath(shape, x, y, s) {
  if (shape === "triangle") {
    const dx = s * Math.sqrt(3) / 2;
    return `M ${x} ${y - s} L ${x + dx} ${y + s / 2} L ${x - dx} ${y + s / 2} Z`;
  }
  return `M ${x} ${y - s} L ${x + s} ${y} L ${x} ${y + s} L ${x - s} ${y} Z`;
}

/**
 * Where a rival's label goes (its baseline): the first rival's below and left of its marker, the
 * others' below and right, so that two rivals choosing the same point keep both labels readable
 * and a receiver's grade label (above and right of the robot) is seldom covered.
 * @param {number} index the rival's place in RIVALS
 * @param {number} x the marker's centre (drawing coordinates)
 * @param {number} y
 * @param {number} s the marker's size
 * @returns {{x: number, y: number, anchor: string}}
 */
export function labelAt(index, x, y, s) {
  const left = index === 0;
  return { x: left ? x - s * 0.7 : x + s * 0.7, y: y + s * 1.6, anchor: left ? "end" : "start" };
}

/**
 * The rivals' drawing.
 * @param {object} f the field (field.js): `els.rivals`, `dims`, `radius()`
 * @returns {{render: (view: object) => void, reset: () => void}}
 */
export function createRivals(f) {
  const rv = { f, key: null };
  return {
    render: (view) => render(rv, view),
    /** A new pitch: nothing drawn is kept. */
    reset() {
      rv.key = null;
      f.els.rivals.replaceChildren();
    },
  };
}

/**
 * Every rival's choice, or none (the box off, no plan, no possessor).
 * @param {object} rv
 * @param {object} view `{plan, stale, possessor, rivalsOn}`
 */
function render(rv, { plan, stale, possessor, rivalsOn }) {
  const layer = rv.f.els.rivals;
  const choices = rivalsOn && plan && possessor ? rivalChoices(plan) : [];
  const r = rv.f.radius();
  const lw = Math.max(0.02, rv.f.dims.length / 600);
  const a = possessor ? [possessor.x, possessor.y] : null;
  const key = JSON.stringify([choices.map((c) => [c.name, c.receiver, c.point]), a, !!stale, r, lw]);
  if (key === rv.key) return;
  rv.key = key;
  layer.replaceChildren();
  layer.dataset.count = String(choices.length);
  for (const c of choices) drawChoice(layer, c, { a, r, lw, stale });
}

/** One rival's choice: the dashed line from the passer, the hollow marker, the label. */
function drawChoice(layer, c, { a, r, lw, stale }) {
  const x = c.point[0];
  const y = -c.point[1];
  const g = svg("g", { class: `rival-choice ${c.name}${stale ? " stale" : ""}`, "data-rival": c.name, "data-receiver": c.receiver }, layer);
  svg("title", {}, g).textContent = `${c.team}'s choice (${c.label}, our re-implementation): me ${c.receiver} at ${fmtPoint(c.point)}`;
  const ends = { x1: a[0], y1: -a[1], x2: x, y2: y, "stroke-dasharray": `${lw * 7} ${lw * 5}` };
  svg("line", { ...ends, class: "rival-line casing", "stroke-width": lw * 2.6 }, g);
  svg("line", { ...ends, class: "rival-line", "stroke-width": lw }, g);
  const s = r * 0.85;
  const d = markerPath(c.shape, x, y, s);
  svg("path", { d, class: "rival-marker casing", "stroke-width": lw * 4 }, g);
  svg("path", { d, class: "rival-marker", "stroke-width": lw * 2 }, g);
  const at = labelAt(RIVALS.findIndex((k) => k.name === c.name), x, y, s);
  const t = svg("text", { x: at.x, y: at.y, "text-anchor": at.anchor, "font-size": r * 1.15, class: "rival-label" }, g);
  t.textContent = c.label;
}
