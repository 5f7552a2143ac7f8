/* The plan on the field: a pass line per option (casings, the line in its grade's colour, the
 * receiver's run, the pass point, the grade label), the best drawn last, and the Apollonius disks
 * (or realistic reach regions) with their candidate points: the rated ones in their grade's
 * colour, the ones a rule of the game refused as small grey crosses (the rule in their hover
 * text). A shot: its line into the goal mouth, the open interval and a cross at the aim; a chip:
 * dashed in the air up to its first landing, solid after. Only what changed is redrawn.
 */

import { actionKey, actionKind, landingPoint, openInterval, sameAction } from "./actions.js";
import { svg } from "./dom.js";
import { gradeText } from "./format.js";
import { MARGIN } from "./field-pitch.js";

/**
 * Where a pass's grade label goes: beside the receiver, kept inside the drawing (its width
 * estimated from the text).
 * @param {{length: number, width: number}} dims
 * @param {{x: number, y: number}} b the receiver
 * @param {number} r the drawing radius (m)
 * @param {string} text
 * @returns {{x: number, y: number, fontSize: number}} in drawing coordinates (y down)
 */
export function gradeLabelAt(dims, b, r, text) {
  const fs = r * 1.1;
  const tw = text.length * fs * 0.62;
  const x = Math.min(dims.length / 2 + MARGIN - tw - 0.02, Math.max(-dims.length / 2 - MARGIN + 0.02, b.x + r * 1.1));
  const y = Math.min(dims.width / 2 + MARGIN - fs * 0.25, Math.max(-dims.width / 2 - MARGIN + fs, -b.y - r * 1.1));
  return { x, y, fontSize: fs };
}

/**
 * The plan's drawing.
 * @param {object} f the field (field.js): `els`, `dims`, `radius()`
 * @returns {{render: (view: object) => void, reset: () => void}}
 */
export function createPasses(f) {
  const passes = { f, lines: new Map(), disks: null }; // receiver id -> {key, g}; {plan, ramp, radius} the disks layer shows
  return {
    render: (view) => render(passes, view),
    /** A new pitch: nothing drawn is kept. */
    reset() {
      passes.disks = null;
      passes.lines.clear();
      f.els.passes.replaceChildren();
    },
  };
}

/**
 * Pass lines (with grades) and Apollonius disks with candidates.
 * @param {object} passes
 * @param {object} view `{plan, stale, possessor, destination, robotOf(id), linesOn, disksOn, ramp}`
 */
function render(passes, { plan, stale, possessor, destination, robotOf, linesOn, disksOn, ramp }) {
  const { els } = passes.f;
  els.passes.setAttribute("visibility", linesOn ? "visible" : "hidden");
  els.disks.setAttribute("visibility", disksOn ? "visible" : "hidden");
  const r = passes.f.radius();
  // hundreds of candidate dots: redrawn only for a new plan, ramp or size (not on every drag frame)
  const wanted = { plan: disksOn ? plan : null, ramp, radius: r };
  const d = passes.disks;
  const redraw = !d || d.plan !== wanted.plan || d.ramp !== ramp || d.radius !== r;
  if (redraw) {
    els.disks.replaceChildren();
    passes.disks = wanted;
  }
  if (plan && disksOn && redraw) drawDisks(els.disks, plan, r, ramp, passes.f.refusalText);
  if (!(plan && linesOn && possessor)) {
    els.passes.replaceChildren();
    passes.lines.clear();
    return;
  }
  drawLines(passes, { plan, stale, a: possessor, destination, robotOf, ramp, r });
}

/** Each receiver's disk (or reach region), its rated candidates and its refused ones. */
function drawDisks(layer, plan, r, ramp, words) {
  for (const rec of plan.receivers || []) {
    const d = rec.disk;
    if (rec.region && rec.region.length > 2) {
      // realistic physics: the reach region's edge along the candidate rays
      const points = rec.region.map(([x, y]) => `${x},${-y}`).join(" ");
      svg("polygon", { points, class: "disk", "data-receiver": rec.receiver }, layer);
    } else svg("circle", { cx: d.x, cy: -d.y, r: d.r, class: "disk", "data-receiver": rec.receiver }, layer);
    for (const c of rec.candidates) {
      // a dark casing and a light ring: one of them stands out on the pitch and on any heatmap colour
      svg("circle", { cx: c[0], cy: -c[1], r: r * 0.3, class: "candidate-casing" }, layer);
      svg("circle", { cx: c[0], cy: -c[1], r: r * 0.22, fill: ramp.css(c[2]), class: "candidate" }, layer);
    }
    for (const c of rec.refused || []) drawRefused(layer, c, r, words);
  }
}

/**
 * A candidate a rule of the game refused: a small grey cross with a dark casing, the rule in
 * its hover text (an invisible disk under it takes the pointer).
 * @param {SVGGElement} layer
 * @param {number[]} c `[x, y, code]`
 * @param {number} r the drawing radius (m)
 * @param {(code: number) => string} words the rule of a code
 */
function drawRefused(layer, [x, y, code], r, words) {
  const g = svg("g", { class: "refused-candidate", "data-refused": code }, layer);
  svg("title", {}, g).textContent = `refused: ${words(code)}`;
  svg("circle", { cx: x, cy: -y, r: r * 0.32, class: "refused-hit" }, g);
  const s = r * 0.21;
  const d = `M ${x - s} ${-y - s} L ${x + s} ${-y + s} M ${x - s} ${-y + s} L ${x + s} ${-y - s}`;
  svg("path", { d, class: "refused-casing", "stroke-width": r * 0.2 }, g);
  svg("path", { d, class: "refused-cross", "stroke-width": r * 0.1 }, g);
}

/** Every action's line (passes, a shot, chips), best last; a line is rebuilt only when something it shows changed. */
function drawLines(passes, { plan, stale, a, destination, robotOf, ramp, r }) {
  const layer = passes.f.els.passes;
  const lw = Math.max(0.04, passes.f.dims.length / 250);
  const keep = new Set();
  let previous = null;
  const bestOne = plan.bestAction || plan.best;
  for (const o of [...(plan.actions || plan.options)].reverse()) {
    const kind = actionKind(o);
    const id = actionKey(o);
    const best = sameAction(o, bestOne);
    const b = kind === "shot" ? null : robotOf(o.receiver);
    const dest = kind !== "shot" && o.receiver === destination;
    // during a drag only the dragged robot's lines are redrawn, not the whole field (software raster is the cost)
    const key = [a.x, a.y, b ? b.x : "", b ? b.y : "", o.pass_point[0], o.pass_point[1], o.grade, o.move, best, dest, stale, lw, r, ramp.range].join(" ");
    let entry = passes.lines.get(id);
    if (!entry || entry.key !== key) {
      const attrs = kind === "pass" ? { "data-pass": o.receiver } : { "data-action": kind, "data-receiver": o.receiver ?? "" };
      const g = svg("g", attrs);
      const draw = kind === "shot" ? drawShot : drawPass;
      draw(passes.f.dims, g, { a, b, o, best, dest, stale, lw, r, ramp, kind });
      if (entry) entry.g.replaceWith(g);
      entry = { key, g };
      passes.lines.set(id, entry);
    }
    keep.add(id);
    // order: best last; a node is moved only when it is out of place
    const want = previous ? previous.nextSibling : layer.firstChild;
    if (entry.g !== want) layer.insertBefore(entry.g, want);
    previous = entry.g;
  }
  for (const [id, entry] of passes.lines) {
    if (!keep.has(id)) {
      entry.g.remove();
      passes.lines.delete(id);
    }
  }
}

/**
 * A shot: the line from the ball to its aim in the goal mouth, the open interval on the goal
 * line and a mark across the line at the aim, with its grade beside the aim.
 */
function drawShot(dims, g, { a, o, best, stale, lw, r, ramp }) {
  const c = o.pass_point;
  const colour = ramp.css(o.grade);
  const ends = { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1] };
  svg("line", { ...ends, class: "pass-casing dark", "stroke-width": lw * (best ? 3.2 : 2.5) }, g);
  const cls = `shot-line${best ? " best" : ""}${stale ? " stale" : ""}`;
  svg("line", { ...ends, class: cls, stroke: colour, "stroke-width": lw * (best ? 1.8 : 1.1), "data-action": "shot" }, g);
  const open = openInterval(a, c, o.open_angle);
  if (open) svg("line", { x1: c[0], y1: -open[0], x2: c[0], y2: -open[1], class: "shot-open", stroke: colour, "stroke-width": lw * 2.2 }, g);
  const s = r * 0.6; // the aim's mark: a cross on the goal line
  const d = `M ${c[0] - s} ${-c[1] - s} L ${c[0] + s} ${-c[1] + s} M ${c[0] - s} ${-c[1] + s} L ${c[0] + s} ${-c[1] - s}`;
  svg("path", { d, class: "shot-aim", stroke: colour, "stroke-width": lw * 1.4, "data-testid": "shot-aim" }, g);
  const text = `shot ${gradeText(o.grade, o.refused)}`;
  const at = gradeLabelAt(dims, { x: c[0] - r * 4, y: c[1] + r * 2 }, r, text);
  svg("text", { x: at.x, y: at.y, class: "grade-label", "font-size": at.fontSize, "data-action": "shot" }, g).textContent = text;
}

/** One pass: casings, the line in its grade's colour, the receiver's run, the pass point, the grade label. */
function drawPass(dims, g, { a, b, o, best, dest, stale, lw, r, ramp, kind = "pass" }) {
  const c = o.pass_point;
  const colour = ramp.css(o.grade);
  const cls = `pass-line${best ? " best" : ""}${dest ? " dest" : ""}${stale ? " stale" : ""}`;
  const ends = { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1] };
  // casings: dark outside, light inside, so the line stays >= 3:1 against the pitch and the heatmap
  svg("line", { ...ends, class: "pass-casing dark", "stroke-width": lw * (best ? 3.2 : 2.5) }, g);
  svg("line", { ...ends, class: "pass-casing light", "stroke-width": lw * (best ? 2.5 : 1.8) }, g);
  if (kind === "chip") drawChip(g, { a, o, cls, colour, lw: lw * (best ? 1.8 : 1.1) });
  else svg("line", { ...ends, class: cls, stroke: colour, "stroke-width": lw * (best ? 1.8 : 1.1), "data-receiver": o.receiver }, g);
  if (b && o.move > 1e-6) {
    svg("line", { x1: b.x, y1: -b.y, x2: c[0], y2: -c[1], class: "move-line", "stroke-width": lw * 0.7, "marker-end": "url(#arrow-head)" }, g);
  }
  svg("circle", { cx: c[0], cy: -c[1], r: r * 0.35, class: "pass-point", fill: colour }, g);
  if (b) {
    const text = gradeText(o.grade, o.refused);
    const at = gradeLabelAt(dims, b, r, text);
    const t = svg("text", { x: at.x, y: at.y, class: "grade-label", "font-size": at.fontSize, "data-receiver": o.receiver }, g);
    t.textContent = text;
  }
}

/** A chip's flight: dashed in the air up to its first landing, solid on from there, a ring where it lands. */
function drawChip(g, { a, o, cls, colour, lw }) {
  const c = o.pass_point;
  const [lx, ly] = landingPoint(a, c, o.landing);
  const air = { x1: a.x, y1: -a.y, x2: lx, y2: -ly, stroke: colour, "stroke-width": lw };
  svg("line", { ...air, class: `${cls} chip-air`, "stroke-dasharray": `${lw * 3} ${lw * 2}`, "data-receiver": o.receiver }, g);
  svg("line", { x1: lx, y1: -ly, x2: c[0], y2: -c[1], class: `${cls} chip-ground`, stroke: colour, "stroke-width": lw }, g);
  svg("circle", { cx: lx, cy: -ly, r: lw * 2, class: "chip-landing", stroke: colour, "data-testid": "chip-landing" }, g);
}
