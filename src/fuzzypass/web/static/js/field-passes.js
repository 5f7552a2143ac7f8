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

/** Where around its marker a grade label may go, tried in this order: [dx, dy] in marker radii (y down). */
const LABEL_SPOTS = [
  [1, -1], [1, 0], [-1, -1], [-1, 0], [0, -1], [0, 1], [1, 1], [-1, 1],
  [2, -1.5], [2, 0], [-2, -1.5], [-2, 0], [0, -2], [0, 2], [2, 1.5], [-2, 1.5],
];

/**
 * A grade label's box from its text: measured in the page's font (a canvas), else estimated.
 * @param {string} text
 * @param {number} fs the font size (drawing units)
 * @param {string} [font] the CSS font family
 * @returns {{w: number, ascent: number, descent: number}} drawing units
 */
export function labelSize(text, fs, font = "") {
  const m = measureText(text, font);
  return { w: m.w * fs, ascent: m.ascent * fs, descent: m.descent * fs };
}

const measured = new Map(); // font + text -> {w, ascent, descent} per unit of font size
let measureCtx;
function measureText(text, font) {
  const k = `${font}|${text}`;
  let m = measured.get(k);
  if (m) return m;
  if (measureCtx === undefined) measureCtx = typeof document !== "undefined" ? document.createElement("canvas").getContext("2d") : null;
  m = { w: text.length * 0.62, ascent: 0.95, descent: 0.26 }; // a generous estimate without a canvas
  if (measureCtx && font) {
    measureCtx.font = `700 100px ${font}`;
    const t = measureCtx.measureText(text);
    // 4 % wider than measured: SVG text at other sizes may lay out a little wider
    m = { w: (t.width / 100) * 1.04, ascent: Math.max(0.8, (t.fontBoundingBoxAscent || 95) / 100), descent: Math.max(0.2, (t.fontBoundingBoxDescent || 26) / 100) };
  }
  if (measured.size > 5000) measured.clear(); // grades are few distinct texts; a bound all the same
  measured.set(k, m);
  return m;
}

/**
 * Grade labels placed so that no two overlap: each, in order of priority (best first), takes the
 * first spot around its marker (LABEL_SPOTS) whose box stays clear of the labels placed before
 * it and, if one can, of every robot; a label with no clear spot is folded (null: its grade is
 * in its marker's hover text). Boxes are kept inside `bounds`.
 * @param {{id: *, x: number, y: number, r: number, w: number, ascent: number, descent: number}[]} items
 *   in priority order: marker centre (drawing coordinates, y down), its radius, the text's box
 * @param {{x0: number, y0: number, x1: number, y1: number}} bounds the drawing
 * @param {{x: number, y: number, r: number}[]} [avoid] robots (drawing coordinates)
 * @param {number} [gap] clearance between two labels (drawing units)
 * @returns {Map<*, {x: number, y: number, box: number[]}|null>} baseline start of the text, box `[x0, y0, x1, y1]`
 */
export function placeLabels(items, bounds, avoid = [], gap = 0) {
  const placed = [];
  const out = new Map();
  for (const it of items) {
    let free = null;
    let clearOfLabels = null;
    for (const [sx, sy] of LABEL_SPOTS) {
      const box = spotBox(it, sx, sy, bounds);
      if (placed.some((b) => boxesMeet(b, box, gap))) continue;
      if (!clearOfLabels) clearOfLabels = box;
      if (!avoid.some((a) => boxMeetsDisk(box, a))) {
        free = box;
        break;
      }
    }
    const box = free || clearOfLabels;
    if (!box) {
      out.set(it.id, null);
      continue;
    }
    placed.push(box);
    out.set(it.id, { x: box[0], y: box[1] + it.ascent, box });
  }
  return out;
}

/** The box of a label at spot (sx, sy) of its marker, moved inside the bounds: [x0, y0, x1, y1]. */
function spotBox(it, sx, sy, bounds) {
  const h = it.ascent + it.descent;
  const d = it.r * 1.1;
  let x = sx > 0 ? it.x + d * sx : sx < 0 ? it.x + d * sx - it.w : it.x - it.w / 2;
  let y = sy < 0 ? it.y + d * sy - h : sy > 0 ? it.y + d * sy : it.y - h / 2;
  x = Math.min(bounds.x1 - it.w, Math.max(bounds.x0, x));
  y = Math.min(bounds.y1 - h, Math.max(bounds.y0, y));
  return [x, y, x + it.w, y + h];
}

function boxesMeet(a, b, gap) {
  return a[0] < b[2] + gap && b[0] < a[2] + gap && a[1] < b[3] + gap && b[1] < a[3] + gap;
}

function boxMeetsDisk(b, { x, y, r }) {
  const dx = x - Math.min(b[2], Math.max(b[0], x));
  const dy = y - Math.min(b[3], Math.max(b[1], y));
  return dx * dx + dy * dy < r * r;
}

/**
 * The plan's drawing.
 * @param {object} f the field (field.js): `els`, `dims`, `radius()`
 * @returns {{render: (view: object) => void, reset: () => void}}
 */
export function createPasses(f) {
  // action key -> {key, g}; receiver -> {key, ramp, g} of its disk; the {plan, r, ramp} the disks show
  const passes = { f, lines: new Map(), disks: new Map(), disksOf: null };
  return {
    render: (view) => render(passes, view),
    /** A new pitch: nothing drawn is kept. */
    reset() {
      passes.disks.clear();
      passes.disksOf = null;
      passes.lines.clear();
      f.els.disks.replaceChildren();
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
  show(els.passes, linesOn);
  show(els.disks, disksOn);
  const r = passes.f.radius();
  // hundreds of candidate dots: a receiver's are redrawn only when its own candidates, the ramp or the size changed
  if (plan && disksOn) drawDisks(passes, plan, r, ramp);
  else if (passes.disks.size) {
    els.disks.replaceChildren();
    passes.disks.clear();
    passes.disksOf = null;
  }
  if (!(plan && linesOn && possessor)) {
    els.passes.replaceChildren();
    passes.lines.clear();
    return;
  }
  drawLines(passes, { plan, stale, a: possessor, destination, robotOf, ramp, r });
}

/** A layer shown or hidden; its attribute is written only when it changes (a drag frame writes nothing). */
function show(layer, on) {
  const v = on ? "visible" : "hidden";
  if (layer.getAttribute("visibility") !== v) layer.setAttribute("visibility", v);
}

/**
 * Each receiver's disk (or reach region), its rated candidates and its refused ones, a group per
 * receiver, rebuilt only when what it shows changed (during a drag: mostly the dragged robot's).
 */
function drawDisks(passes, plan, r, ramp) {
  const drawn = passes.disksOf;
  if (drawn && drawn.plan === plan && drawn.r === r && drawn.ramp === ramp) return; // a drag frame: the same plan
  passes.disksOf = { plan, r, ramp };
  const layer = passes.f.els.disks;
  const keep = new Set();
  for (const rec of plan.receivers || []) {
    const key = JSON.stringify([rec.disk, rec.region, rec.candidates, rec.refused, r, ramp.range]);
    let entry = passes.disks.get(rec.receiver);
    if (!entry || entry.key !== key || entry.ramp !== ramp) {
      const g = svg("g", { "data-disk": rec.receiver });
      drawDisk(g, rec, r, ramp, passes.f.refusalText);
      if (entry) entry.g.replaceWith(g);
      else layer.appendChild(g);
      entry = { key, ramp, g };
      passes.disks.set(rec.receiver, entry);
    }
    keep.add(rec.receiver);
  }
  for (const [id, entry] of passes.disks) {
    if (!keep.has(id)) {
      entry.g.remove();
      passes.disks.delete(id);
    }
  }
}

/** One receiver's disk (or reach region) and its candidates, into `g`. */
function drawDisk(g, rec, r, ramp, words) {
  const d = rec.disk;
  if (rec.region && rec.region.length > 2) {
    // realistic physics: the reach region's edge along the candidate rays
    const points = rec.region.map(([x, y]) => `${x},${-y}`).join(" ");
    svg("polygon", { points, class: "disk", "data-receiver": rec.receiver }, g);
  } else svg("circle", { cx: d.x, cy: -d.y, r: d.r, class: "disk", "data-receiver": rec.receiver }, g);
  for (const c of rec.candidates) {
    // a dark casing and a light ring: one of them stands out on the pitch and on any heatmap colour
    svg("circle", { cx: c[0], cy: -c[1], r: r * 0.3, class: "candidate-casing" }, g);
    svg("circle", { cx: c[0], cy: -c[1], r: r * 0.22, fill: ramp.css(c[2]), class: "candidate" }, g);
  }
  for (const c of rec.refused || []) drawRefused(g, c, r, words);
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
  const actions = [...(plan.actions || plan.options)];
  const labels = layOutLabels(passes, actions, { a, bestOne, destination, robotOf, r });
  for (const o of actions.reverse()) {
    const kind = actionKind(o);
    const id = actionKey(o);
    const best = sameAction(o, bestOne);
    const b = kind === "shot" ? null : robotOf(o.receiver);
    const dest = kind !== "shot" && o.receiver === destination;
    const label = labels.get(id);
    const at = label ? `${label.x} ${label.y}` : "folded";
    // during a drag only the dragged robot's lines are redrawn, not the whole field (software raster is the cost)
    const key = [a.x, a.y, b ? b.x : "", b ? b.y : "", o.pass_point[0], o.pass_point[1], o.grade, o.move, best, dest, stale, lw, r, ramp.range, at].join(" ");
    let entry = passes.lines.get(id);
    if (!entry || entry.key !== key) {
      const attrs = kind === "pass" ? { "data-pass": o.receiver } : { "data-action": kind, "data-receiver": o.receiver ?? "" };
      const g = svg("g", attrs);
      const draw = kind === "shot" ? drawShot : drawPass;
      draw(g, { a, b, o, best, dest, stale, lw, r, ramp, kind, label });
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
 * Where each action's grade label goes (placeLabels): the best first, then the Destination's,
 * then by grade; a receiver's label around its robot, the shot's around its aim.
 * @returns {Map<string, {x: number, y: number, text: string, fontSize: number}|null>} by action key; null: folded
 */
function layOutLabels(passes, actions, { a, bestOne, destination, robotOf, r }) {
  const { dims } = passes.f;
  if (passes.font === undefined) passes.font = typeof getComputedStyle === "function" ? getComputedStyle(passes.f.els.passes).fontFamily : "";
  const fs = r * 1.1;
  const rank = (o) => (sameAction(o, bestOne) ? 2 : actionKind(o) !== "shot" && o.receiver === destination ? 1 : 0);
  const items = [];
  const avoid = [{ x: a.x, y: -a.y, r }];
  for (const o of actions) {
    const shot = actionKind(o) === "shot";
    const b = shot ? null : robotOf(o.receiver);
    if (!shot && !b) continue;
    const text = shot ? `shot ${gradeText(o.grade, o.refused)}` : gradeText(o.grade, o.refused);
    const at = shot ? { x: o.pass_point[0], y: -o.pass_point[1] } : { x: b.x, y: -b.y };
    if (b) avoid.push({ ...at, r });
    items.push({ id: actionKey(o), o, text, ...at, r, ...labelSize(text, fs, passes.font) });
  }
  items.sort((p, q) => rank(q.o) - rank(p.o) || (q.o.grade ?? -Infinity) - (p.o.grade ?? -Infinity));
  const m = MARGIN - 0.02;
  const bounds = { x0: -dims.length / 2 - m, y0: -dims.width / 2 - m, x1: dims.length / 2 + m, y1: dims.width / 2 + m };
  const spots = placeLabels(items, bounds, avoid, fs * 0.08);
  const out = new Map();
  for (const it of items) {
    const at = spots.get(it.id);
    out.set(it.id, at ? { x: at.x, y: at.y, text: it.text, fontSize: fs } : null);
  }
  return out;
}

/**
 * A grade label, or (folded: no room for it) its text in the group's hover text.
 * @param {SVGGElement} g
 * @param {{x: number, y: number, text: string, fontSize: number}|null|undefined} label
 * @param {string} text
 * @param {object} attrs the label's data attributes
 */
function drawLabel(g, label, text, attrs) {
  if (!label) {
    g.dataset.folded = "1";
    svg("title", {}, g).textContent = `grade ${text} (no room for its label)`;
    return;
  }
  const t = svg("text", { x: label.x, y: label.y, class: "grade-label", "font-size": label.fontSize, ...attrs }, g);
  t.textContent = text;
}

/**
 * A shot: the line from the ball to its aim in the goal mouth, the open interval on the goal
 * line and a mark across the line at the aim, with its grade beside the aim.
 */
function drawShot(g, { a, o, best, stale, lw, r, ramp, label }) {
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
  drawLabel(g, label, `shot ${gradeText(o.grade, o.refused)}`, { "data-action": "shot" });
}

/** One pass: casings, the line in its grade's colour, the receiver's run, the pass point, the grade label. */
function drawPass(g, { a, b, o, best, dest, stale, lw, r, ramp, kind = "pass", label }) {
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
  if (b) drawLabel(g, label, gradeText(o.grade, o.refused), { "data-receiver": o.receiver });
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
