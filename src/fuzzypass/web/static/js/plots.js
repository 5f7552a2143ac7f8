/* Membership-function plots (SVG), for the Rule Viewer and the system panel. A set of an interval
 * type-2 system (a term with a "lower" curve) is drawn as its footprint of uncertainty: the region
 * between its upper and lower membership functions, filled, with both curves on its edges.
 */

import { svg } from "./dom.js";
import { fmt, tick } from "./format.js";

/** Estimated width of a character of a term label (10 px font), px. */
const LABEL_CHAR_PX = 6;
/** Height of a row of term labels, px. */
const LABEL_ROW_PX = 11;

/** SVG points text of `[px, py]` pairs. */
const pointsText = (pts) => pts.map(([px, py]) => `${px.toFixed(2)},${py.toFixed(2)}`).join(" ");

/**
 * The polygon of a footprint of uncertainty: the upper curve forward, then the lower one backward.
 * @param {number[][]} upper `[px, py]` points of the upper curve, left to right
 * @param {number[][]} lower `[px, py]` points of the lower curve on the same x
 * @returns {number[][]}
 */
export function fouPolygon(upper, lower) {
  return [...upper, ...[...lower].reverse()];
}

/** Whether a term of /api/system is a type-2 set: a lower curve as long as its (upper) curve. */
export const isType2Term = (t) => Array.isArray(t.lower) && t.curve.length > 0 && t.lower.length === t.curve.length;

function plotFrame(w, h, pad) {
  const s = svg("svg", { viewBox: `0 0 ${w} ${h}`, class: "plot", width: w, height: h });
  svg("rect", { x: pad.l, y: pad.t, width: w - pad.l - pad.r, height: h - pad.t - pad.b, class: "plot-bg" }, s);
  return s;
}

/**
 * Draw the membership curves of a variable of /api/system.
 * @param {{range: number[], x: number[], terms: {name: string, curve: (number|null)[], lower?: (number|null)[]}[]}} variable
 *   a term with `lower` (a type-2 set) gets its footprint of uncertainty filled between the curves
 * @param {object} [options]
 * @param {number} [options.w] width (px)
 * @param {number} [options.h] height (px)
 * @param {number|null} [options.value] a value to mark with a line
 * @param {(number|null)[]|null} [options.degrees] the terms' degrees (hot terms are highlighted)
 * @param {boolean} [options.labels] term names above the curves
 * @param {number[][]|null} [options.fillCurve] `[xs, ys]` of an aggregated output to fill
 * @param {number[][]|null} [options.fillLower] `[xs, ys]` of a type-2 output's lower aggregated curve
 * @param {number[]|null} [options.interval] `[y_l, y_r]` of a type-2 output, marked as a band
 * @param {string|null} [options.marker] class of the value line
 * @returns {SVGSVGElement}
 */
export function mfPlot(variable, { w = 260, h = 110, value = null, degrees = null, labels = true, fillCurve = null, fillLower = null, interval = null, marker = null } = {}) {
  const many = variable.terms.length > 6;
  // term labels: placed first, on as many rows as it takes for none to overlap (staggered)
  const placed = []; // {k, text, x, row, x0, x1}
  const pad0 = { l: 6, r: 6 };
  const X0 = (x) => pad0.l + ((x - variable.range[0]) / (variable.range[1] - variable.range[0] || 1)) * (w - pad0.l - pad0.r);
  if (labels) {
    variable.terms.forEach((t, k) => {
      if (!t.curve.length || (many && k % 5 !== 0)) return;
      let im = 0;
      t.curve.forEach((c, i) => {
        if ((c ?? 0) > (t.curve[im] ?? 0)) im = i;
      });
      const text = degrees ? `${t.name} ${degrees[k] === null ? "" : fmt(degrees[k])}` : t.name;
      const half = (text.length * LABEL_CHAR_PX) / 2 + 2;
      const x = Math.max(pad0.l + half, Math.min(w - pad0.r - half, X0(variable.x[im])));
      let row = 0;
      while (placed.some((q) => q.row === row && x - half < q.x1 && x + half > q.x0)) row++;
      placed.push({ k, text, x, row, x0: x - half, x1: x + half });
    });
  }
  const rows = placed.reduce((m, q) => Math.max(m, q.row + 1), 1);
  const pad = { l: 6, r: 6, t: labels ? 16 + LABEL_ROW_PX * (rows - 1) : 6, b: 18 };
  const s = plotFrame(w, h + (pad.t - (labels ? 16 : 6)), pad);
  h += pad.t - (labels ? 16 : 6);
  const [lo, hi] = variable.range;
  const X = (x) => pad.l + ((x - lo) / (hi - lo || 1)) * (w - pad.l - pad.r);
  const Y = (y) => h - pad.b - y * (h - pad.t - pad.b);
  variable.terms.forEach((t, k) => {
    if (!t.curve.length) return;
    const up = variable.x.map((x, i) => [X(x), Y(t.curve[i] ?? 0)]);
    const hot = degrees && degrees[k] > 0;
    const cls = `${hot ? " hot" : ""}${many ? " thin" : ""}`;
    if (isType2Term(t)) {
      const low = variable.x.map((x, i) => [X(x), Y(t.lower[i] ?? 0)]);
      svg("polygon", { points: pointsText(fouPolygon(up, low)), class: `fou${cls}`, "data-term": t.name }, s);
      svg("polyline", { points: pointsText(low), class: `mf mf-lower${cls}`, "data-term": t.name, "data-curve": "lower" }, s);
      svg("polyline", { points: pointsText(up), class: `mf${cls}`, "data-term": t.name, "data-curve": "upper" }, s);
    } else svg("polyline", { points: pointsText(up), class: `mf${cls}`, "data-term": t.name }, s);
  });
  for (const q of placed) {
    const txt = svg("text", { x: q.x, y: 12 + LABEL_ROW_PX * q.row, class: "mf-label", "text-anchor": "middle", "data-row": q.row }, s);
    txt.textContent = q.text;
  }
  const fill = (curve, cls) => {
    const [xs, ys] = curve;
    const pts = xs.map((x, i) => `${X(x).toFixed(2)},${Y(ys[i] ?? 0).toFixed(2)}`);
    svg("polygon", { points: `${X(xs[0])},${Y(0)} ${pts.join(" ")} ${X(xs[xs.length - 1])},${Y(0)}`, class: cls }, s);
  };
  if (fillCurve) fill(fillCurve, fillLower ? "aggregated aggregated-upper" : "aggregated");
  if (fillLower && fillLower[0].length) fill(fillLower, "aggregated aggregated-lower");
  if (interval && interval.every((v) => v !== null && Number.isFinite(v))) {
    const [a, b] = interval.map((v) => X(Math.max(lo, Math.min(hi, v))));
    svg("rect", { x: a, y: h - pad.b - 4, width: Math.max(b - a, 1), height: 4, class: "interval-band" }, s);
    for (const vx of [a, b]) svg("line", { x1: vx, x2: vx, y1: pad.t - 2, y2: h - pad.b, class: "interval-line" }, s);
  }
  for (const tx of [lo, (lo + hi) / 2, hi]) {
    const anchor = tx === lo ? "start" : tx === hi ? "end" : "middle";
    const tt = svg("text", { x: X(tx), y: h - 5, class: "tick", "text-anchor": anchor }, s);
    tt.textContent = tick(tx);
  }
  if (value !== null && Number.isFinite(value)) {
    const vx = X(Math.max(lo, Math.min(hi, value)));
    svg("line", { x1: vx, x2: vx, y1: pad.t - 2, y2: h - pad.b, class: marker || "value-line" }, s);
  }
  return s;
}

/**
 * The name of a rule's term: index 1.. into the variable's terms, negative for "not".
 * @param {{terms: {name: string}[]}} variable
 * @param {number} idx 0 for "any"
 * @returns {string|null} null for "any"
 */
export function termName(variable, idx) {
  if (!idx) return null;
  const t = variable.terms[Math.abs(idx) - 1];
  const name = t ? t.name : `#${Math.abs(idx)}`;
  return idx < 0 ? `not ${name}` : name;
}
